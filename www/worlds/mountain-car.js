// @ts-check
// MountainCar's presentation (world `mountain-car`, drawn by render.js on the hill): steps to the
// goal as the reference counts them, rewards shown without the 100 000 goal bonus (in the table,
// the chart, the Experiment tab and its CSV), the state x · v, and the default race of Fig. 2.
import { generic, BUDGET, ESS, msPerStep, WORKERS, ROLLOUTS, DIGEST, ESS_CHART, trialNumber } from './common.js';
import { fmt } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('./common.js').WorldPage} WorldPage */
/** @typedef {import('../protocol.js').TrialResult} TrialResult */

/** MountainCar's reward for reaching the goal (src/env/mountain_car.rs); the scenario is judged by
 *  reaching the goal and the steps to it, so rewards are shown without it. */
const GOAL_BONUS = 100000;

/** A MountainCar trial's reward per step without the goal bonus (the Experiment tab's measure).
 *  @param {TrialResult} r */
function mcRewardPerStep(r) { return r.steps ? (r.total_reward - (r.success ? GOAL_BONUS : 0)) / r.steps : null; }

/** @param {WorldInfo} w @returns {WorldPage} */
export function mountainCar(w) {
  return {
    ...generic(w),
    summary: [
      BUDGET,
      // One count: the steps so far, and once the goal is reached the steps to it as the reference
      // counts them (the actions before the one that reached it), as everywhere on the page.
      {
        label: 'Steps', tip: 'Control steps taken so far; once the goal is reached, the steps to the goal as the reference counts them (the actions before the one that reached it: one fewer than the actions applied)',
        text: ({ v }) => { const success = v('success'), done = v('done'), steps = v('steps'); return success ? `${steps - 1} to goal` : done ? `${steps}, no goal` : `${steps}`; },
      },
      {
        label: 'Reward − goal', tip: 'Total reward without the 100 000 for reaching the goal (which would swamp the −1 per step)',
        text: ({ v }) => { const total = v('total_reward'), success = v('success'); return fmt(total - (success ? GOAL_BONUS : 0), 2); },
      },
      { label: 'x · v', tip: 'MountainCar state: position x and velocity v', text: ({ v }) => `${fmt(v('position'), 3)} · ${fmt(v('velocity'), 4)}` },
      ESS, msPerStep(2), WORKERS, ROLLOUTS, DIGEST,
    ],
    charts: [
      { stat: 'position', title: 'Position x (goal at 0.45)', digits: 3 },
      // The goal bonus would flatten the curve: it is drawn without it.
      { stat: 'total_reward', title: 'Cumulative reward without the 100 000 goal bonus', digits: 1, value: (v) => (v > GOAL_BONUS / 2 ? v - GOAL_BONUS : v) },
      { stat: 'velocity', title: 'Velocity v', digits: 4 },
      ESS_CHART,
    ],
    over: (v) => { const success = v('success'), steps = v('steps'); return success ? `goal: ${steps - 1} steps to goal` : `out of time: ${w.max_steps} steps`; },
    clock: (t) => `step ${t}`,
    // Fig. 2: MPOPI K = 20 per iteration, MPPI K = 20·L.
    race: { a: { samples: 100, ais_iterations: 1 }, b: { samples: 20, ais_iterations: 5 } },
    noiseHelp: ['Std of the noise on the engine force (range −1…1) per time step.'],
    // Its steps have no duration of their own (control_period_s 1): the page plays 10 a second.
    pace_s: 0.1,
    experiment: {
      rows: [
        { label: 'Goal reached', kind: 'rate' },
        { label: 'Steps to goal', kind: 'mean', field: 'steps_to_goal', digits: 1, better: 'low' },
        { label: 'Reward / step, no goal bonus', kind: 'mean', field: 'reward_per_step_no_goal_bonus', digits: 3, better: 'high', value: mcRewardPerStep },
      ],
      cell: (r) => (r.success ? `${trialNumber(r, 'steps_to_goal')} steps` : 'no goal'),
      note: '✓ goal reached · steps to the goal · small: reward per step without the 100 000 goal bonus, the measure of the table above and of the CSV’s reward columns (the CLI’s total_reward includes the bonus). Click a row to race that seed.',
      plots: [{ field: 'steps_to_goal', title: 'steps to goal per seed · × no goal' }],
      // Its count is steps to goal (the reference's cnt − 1, as everywhere on the page), so the
      // CSV has that column and not the action count beside it; its rewards leave out the goal
      // bonus, as the race's table and chart do.
      omit: ['steps', 'total_reward', 'reward_per_step'],
      reward: {
        label: 'reward per step without the 100 000 goal bonus', digits: 3, value: mcRewardPerStep,
        columns: {
          total_reward_no_goal_bonus: (r) => (Number.isFinite(r.total_reward) ? r.total_reward - (r.success ? GOAL_BONUS : 0) : null),
          reward_per_step_no_goal_bonus: mcRewardPerStep,
        },
      },
    },
  };
}
