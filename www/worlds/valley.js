// @ts-check
// The 2-D lesson's presentation (world `valley`, drawn by plane-view.js): hops, the trip's cost,
// the distance to go and off the floor, one hop a second at ×1, and settings that re-plan the
// shown step at once (`immediate`; its controls are lesson.js's).
import { generic, BUDGET, ESS, msPerStep, WORKERS, DIGEST, ESS_CHART } from './common.js';
import { fmt } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('./common.js').WorldPage} WorldPage */

/** @param {WorldInfo} w @returns {WorldPage} */
export function valley(w) {
  const cost = (/** @type {number} */ total) => -total;
  return {
    ...generic(w),
    summary: [
      BUDGET,
      { label: 'Hops', tip: 'Control steps taken: one hop each', text: ({ v }) => `${v('steps')}` },
      { label: 'Cost so far', tip: 'The trip’s cost so far (−total reward): every landing’s distance still to go and wall term, and every hop’s effort; lower is better', text: ({ v }) => fmt(cost(v('total_reward')), 1) },
      { label: 'To go', tip: 'Distance still to go along the valley floor to the flag', text: ({ v }) => `${fmt(v('to_go'), 2)} m` },
      { label: 'Off the floor', tip: 'Distance from the valley floor’s centre line after the last hop (the floor is 0.25 m wide each side)', text: ({ v }) => `${fmt(v('off_floor'), 2)} m` },
      { label: 'x · y', tip: 'The point’s position', text: ({ v }) => `${fmt(v('x'), 2)} · ${fmt(v('y'), 2)} m` },
      ESS, msPerStep(2), WORKERS, DIGEST,
    ],
    charts: [
      { stat: 'to_go', title: 'Distance to go along the floor (m)', digits: 2 },
      { stat: 'reward', title: 'Cost of the last hop (−reward)', digits: 1, value: (x) => -x },
      { stat: 'off_floor', title: 'Distance from the floor (m)', digits: 2 },
      ESS_CHART,
    ],
    over: (v) => { const success = v('success'), steps = v('steps'); return success ? `over: at the flag in ${steps} hops` : `over: out of hops (${steps})`; },
    clock: (t) => `hop ${t}`,
    race: null,
    noiseHelp: ['Std of the hop’s x (m) per sample: how wide the first cloud of hops is.', 'Std of the hop’s y (m) per sample.'],
    capHelp: `Hops before the episode stops (default ${w.max_steps}); the flag ends it sooner.`,
    // One hop a second at ×1: slow enough to look at every cloud.
    pace_s: 1,
    immediate: true,
    experiment: {
      rows: [
        { label: 'Flag reached', kind: 'rate' },
        { label: 'Trip cost (−total reward)', kind: 'mean', field: 'cost', digits: 1, better: 'low', value: (r) => -r.total_reward },
        { label: 'Hops', kind: 'mean', field: 'steps', digits: 2, better: 'low' },
      ],
      cell: (r) => `${(-r.total_reward).toFixed(1)}`,
      note: '✓ flag reached · the trip’s cost (lower is better) · small: hops. Click a row to watch that seed.',
      plots: [{ field: 'total_reward', title: 'total reward per seed (−cost)' }],
      omit: [],
    },
  };
}
