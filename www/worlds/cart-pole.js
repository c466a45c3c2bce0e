// @ts-check
// CartPole's presentation (world `cart-pole`, drawn by cart-pole-view.js): steps upright (its
// total reward), the cart's position and the pole's angle, why an episode ended, the reference
// example's default race (K = 20, L = 5 against MPPI's 100) and its Experiment tab.
import { generic, BUDGET, stepsTime, ESS, msPerStep, WORKERS, ROLLOUTS, DIGEST, TOTAL_CHART, ESS_CHART, trialNumber } from './common.js';
import { fmt } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('./common.js').WorldPage} WorldPage */

/** @param {WorldInfo} w @returns {WorldPage} */
export function cartPole(w) {
  const balanced = w.max_steps - 1;
  return {
    ...generic(w),
    summary: [
      BUDGET, stepsTime(w, 2),
      { label: 'Steps upright', tip: `Total reward: 1 for every step after which the pole is within its limit and the cart on the rail (${balanced} at most)`, text: ({ v }) => fmt(v('total_reward'), 0) },
      { label: 'x · θ', tip: 'The cart’s position and the pole’s angle from upright', text: ({ v }) => `${fmt(v('position'), 2)} m · ${fmt(v('angle_deg'), 1)}°` },
      ESS, msPerStep(2), WORKERS, ROLLOUTS, DIGEST,
    ],
    charts: [
      { stat: 'angle_deg', title: 'Pole angle θ (°), ends past ±12°', digits: 1 },
      { stat: 'position', title: 'Cart x (m), ends past ±2.4 m', digits: 2 },
      TOTAL_CHART,
      ESS_CHART,
    ],
    over: (v) => (v('success') ? `over: balanced, ${fmt(v('total_reward'), 0)} of ${balanced}` : `over: fell after ${v('steps')} steps`),
    clock: (t) => `t = ${fmt(t, 2)} s`,
    // The reference example's K = 20, L = 5, and MPPI with the same 100 rollouts a step.
    race: { a: { samples: 100, ais_iterations: 1 }, b: { samples: 20, ais_iterations: 5 } },
    noiseHelp: ['Std of the noise on the push (range −1…1, times 10 N) per time step.'],
    experiment: {
      rows: [
        { label: 'Balanced to the end', kind: 'rate' },
        { label: 'Steps upright', kind: 'mean', field: 'total_reward', digits: 1, better: 'high' },
      ],
      cell: (r) => (r.success ? `${r.total_reward}` : `${trialNumber(r, 'cart_off_rail') ? 'off the rail' : 'fell'} at ${trialNumber(r, 'failed_at_step')}`),
      note: `✓ balanced all ${balanced} steps · steps upright, or the step the pole fell (or the cart ran off the rail) at. Click a row to watch that seed.`,
      plots: [{ field: 'total_reward', title: 'steps upright per seed' }],
      omit: [],
    },
  };
}
