// @ts-check
// The MuJoCo robots' presentation (worlds `half-cheetah` and `ant`, drawn by mujoco-view.js): the
// torso's position and forward speed, and whether the tab plans live or replays a native run.
import { generic, BUDGET, stepsTime, TOTAL, perStep, ESS, msPerStep, WORKERS, DIGEST, REWARD, TOTAL_CHART, ESS_CHART } from './common.js';
import { fmt } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('./common.js').WorldPage} WorldPage */

/** @param {WorldInfo} w @returns {WorldPage} */
export function robot(w) {
  return {
    ...generic(w),
    summary: [
      BUDGET, stepsTime(w, 2), TOTAL, perStep('Total reward divided by steps'),
      { label: 'Torso x', tip: 'The torso’s forward position', text: ({ v }) => `${fmt(v('position'), 2)} m` },
      { label: 'Forward speed', tip: 'The torso’s forward speed over the last step', text: ({ v }) => `${fmt(v('speed'), 2)} m/s` },
      { label: 'Shown', tip: 'Planned live in this tab, or a replay of a native run', text: ({ info }) => (info.replay ? `native, seed ${info.replay.seed}` : 'live') },
      // A replay plays a native run's states: nothing is sampled or planned in the tab.
      { ...ESS, text: (c) => (c.info.replay ? 'none (replay)' : ESS.text(c)) },
      { ...msPerStep(1), text: (c) => (c.info.replay ? 'none (replay)' : fmt(c.msEma, 1)) },
      WORKERS, DIGEST,
    ],
    charts: [
      REWARD, TOTAL_CHART,
      { stat: 'speed', title: 'Forward speed (m/s)', digits: 1 },
      { stat: 'position', title: 'Torso x (m)', digits: 3 },
      ESS_CHART,
    ],
  };
}
