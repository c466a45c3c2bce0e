// @ts-check
// The page's own presentation of each world, keyed by the core's world name (core.js worlds()):
// the summary table's rows, the live charts, the HUD's words for an episode that is over, the
// foot line's clock, the default race of the Settings tab, the noise rows' help, the episode
// cap's help, the pace of real time and the Experiment tab's table. A world of the core without
// an entry gets a generic one built from its stats. checkPresentations() runs every entry
// against the core's tables at start (and tests/js does), so an entry that reads a stat the core
// renamed, or names a world the core no longer has, stops the page with that name instead of
// blanking a row.
import { world, worlds, methods } from './core.js';
import { RUN_STATS, StatLayout } from './protocol.js';
import { fmt, capitalise } from './format.js';

/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').StatName} StatName */
/** @typedef {import('./protocol.js').TrialResult} TrialResult */

/** The world views the page draws (render.js; 'robot': mujoco-view.js; 'plane': plane-view.js; 'cart-pole':
 *  cart-pole-view.js). A world whose view is not here is not offered: the Settings menu and links leave it out. */
export const DRAWN_VIEWS = ['track', 'hill', 'robot', 'plane', 'cart-pole'];

/** The worlds the page offers, in the core's order. */
export function offeredWorlds() { return worlds().filter((w) => DRAWN_VIEWS.includes(w.view)); }

/** A stat of the shown frame, by name; throws for a stat the world lacks. @typedef {(name: StatName) => number} StatReader */

/**
 * What a summary row reads of one side.
 * @typedef {object} RowContext
 * @property {StatReader} v
 * @property {ControllerInfo} info
 * @property {number|null} msEma               ms per step, smoothed
 * @property {number|null} rolloutsPerSecond
 * @property {string} digest                   the digest as shown (with the time-budget note)
 */
/** @typedef {{ label: string, tip: string, text: (c: RowContext) => string, mono?: boolean }} SummaryRow */
/**
 * One live chart: a stat over the steps. `share`: ESS drawn as % of the batch's K; `value`: the
 * stat mapped before it is drawn; `clean`: the running share of penalty-free samples (the page's
 * own history of each step's batches, not a core stat).
 * @typedef {{ stat: StatName|'clean', title: string, digits: number, share?: boolean, value?: (v: number) => number }} ChartDef
 */
/**
 * One row of the Experiment tab's summary: a completion rate, or the mean of a trial field.
 * @typedef {{ label: string, kind: 'rate' } | { label: string, kind: 'mean', field: string, digits: number,
 *   better: 'low'|'high', value?: (r: TrialResult) => number|null }} ExperimentRow
 */
/**
 * @typedef {object} ExperimentPage
 * @property {ExperimentRow[]} rows
 * @property {(r: TrialResult) => string} cell      a finished trial's outcome in the per-seed table
 * @property {string} note                          under the per-seed table
 * @property {{ field: string, title: string }[]} plots   the per-seed plot shows the first field some trial has
 * @property {string[]} omit                        CSV columns left out
 * @property {RewardMeasure} [reward]               the reward measure of the table, the rows and the CSV (default: the CLI's reward per step)
 */
/**
 * The one reward measure the Experiment tab uses for a world, in its summary, its per-seed rows
 * and its CSV alike: `label` names it in the UI, `value` is a trial's reward per step under it,
 * `columns` the CSV columns it adds (the CLI's columns it replaces are in `omit`).
 * @typedef {{ label: string, digits: number, value: (r: TrialResult) => number|null,
 *   columns?: Record<string, (r: TrialResult) => number|null> }} RewardMeasure
 */
/** K, L, T of one side of the default race, on top of the core's defaults. @typedef {{ samples: number, ais_iterations: number, horizon?: number }} RaceSide */
/**
 * @typedef {object} WorldPage
 * @property {SummaryRow[]} summary
 * @property {ChartDef[]} charts
 * @property {(v: StatReader) => string} over      the HUD line once the episode is over
 * @property {(t: number) => string} clock          the foot line's clock, from time_s
 * @property {{ a: RaceSide, b: RaceSide }|null} race   the default race (MPPI against CE); null: the core's defaults
 * @property {string[]} noiseHelp                   help of each noise row of the settings form
 * @property {string} capHelp                       help of the episode cap
 * @property {number} pace_s                        wall seconds per control step at speed 1
 * @property {boolean} [immediate]                  a change of the settings or a new seed re-plans the shown step at once (the 2-D lesson)
 * @property {ExperimentPage} experiment
 */

/** A trial field as a number, or null. @param {TrialResult} r @param {string} field */
export function trialNumber(r, field) {
  const v = r[field];
  return typeof v === 'number' && Number.isFinite(v) ? v : null;
}

/** The CLI's reward per step: the Experiment tab's measure of a world that names no other. @type {RewardMeasure} */
export const CLI_REWARD = { label: 'reward per step', digits: 2, value: (r) => trialNumber(r, 'reward_per_step') };

/** The reward measure of world `name`'s Experiment tab. @param {string} name @returns {RewardMeasure} */
export function rewardMeasure(name) { return presentation(name).experiment.reward ?? CLI_REWARD; }

// --- rows every world shares -------------------------------------------------------------------

/** @type {SummaryRow} */
const BUDGET = {
  label: 'Budget K×L', tip: 'Samples per batch K × batches per step L = rollouts per control step',
  text: ({ info: i }) => (i.time_budget_ms == null ? `${i.samples}×${i.ais_iterations}=${i.effective_samples}` : `${i.time_budget_ms} ms/step`),
};
/** @param {WorldInfo} w @param {number} digits @returns {SummaryRow} */
const stepsTime = (w, digits) => ({
  label: 'Steps · time', tip: `Control steps taken and simulated time (${w.control_period_s} s per step)`,
  text: ({ v }) => `${v('steps')} · ${fmt(v('time_s'), digits)} s`,
});
/** @type {SummaryRow} */
const TOTAL = { label: 'Total reward', tip: 'Sum of the rewards so far (reward = −cost)', text: ({ v }) => fmt(v('total_reward'), 1) };
/** @param {string} tip @returns {SummaryRow} */
const perStep = (tip) => ({
  label: 'Reward / step', tip,
  text: ({ v }) => { const steps = v('steps'), total = v('total_reward'); return fmt(steps ? total / steps : NaN, 2); },
});
/** @type {SummaryRow} */
const ESS = {
  label: 'ESS (final)', tip: 'Effective sample size 1/Σw² of the final batch, of its K samples',
  text: ({ v, info }) => {
    const ess = v('ess'), rollouts = v('rollouts'), iterations = v('iterations');
    return `${fmt(ess, 1)} of ${info.time_budget_ms == null ? info.samples : rollouts / iterations}`;
  },
};
/** @param {number} digits @returns {SummaryRow} */
const msPerStep = (digits) => ({ label: 'ms / step', tip: 'Wall time to plan and take one control step (in this browser)', text: (c) => fmt(c.msEma, digits) });
/** @type {SummaryRow} */
const WORKERS = {
  label: 'Workers', tip: 'Rollout workers this side plans with (the link’s cores, else the machine’s cores less one, split between the sides); 1: its own worker rolls out (always for MuJoCo, whose simulator lives there, and for a time budget)',
  text: ({ info }) => { const p = info.pool; return !p ? '—' : p.size > 1 ? `${p.size} pooled` : p.why && p.asked > 1 ? `1 (${p.why})` : '1'; },
};
/** @type {SummaryRow} */
const ROLLOUTS = { label: 'Rollouts / s', tip: 'Simulated futures per second of wall time', text: (c) => fmt(c.rolloutsPerSecond, 0) };
/** @type {SummaryRow} */
const DIGEST = {
  label: 'Digest', mono: true,
  tip: 'Running FNV-1a hash of every action and reward: equal digests mean the same run to the bit (the CLI prints it too)',
  text: (c) => c.digest,
};

/** @type {ChartDef} */
const REWARD = { stat: 'reward', title: 'Reward per step', digits: 1 };
/** @type {ChartDef} */
const TOTAL_CHART = { stat: 'total_reward', title: 'Cumulative reward', digits: 1 };
/** @type {ChartDef} */
const ESS_CHART = { stat: 'ess', title: 'ESS as % of K (final batch)', digits: 1, share: true };
/** The running mean over the race so far of each step's share of samples that met no penalty:
 *  A's one batch, B's first batch (dashed) and its last, so the steady difference shows and not
 *  one noisy step. @type {ChartDef} */
const CLEAN_CHART = { stat: 'clean', title: 'Clean samples % (ℓ0 dashed)', digits: 0 };

/** @type {ExperimentPage} */
const GENERIC_EXPERIMENT = {
  rows: [
    { label: 'Success', kind: 'rate' },
    { label: 'Total reward', kind: 'mean', field: 'total_reward', digits: 1, better: 'high' },
    { label: 'Reward / step', kind: 'mean', field: 'reward_per_step', digits: 2, better: 'high' },
  ],
  cell: (r) => fmt(trialNumber(r, 'total_reward'), 1),
  note: '✓ success · total reward · small: reward per step. Click a row to race that seed.',
  plots: [{ field: 'total_reward', title: 'total reward per seed' }],
  omit: [],
};

/** A generic presentation from the world's own stats (a world without an entry).
 *  @param {WorldInfo} w @returns {WorldPage} */
function generic(w) {
  return {
    summary: [BUDGET, stepsTime(w, 2), TOTAL, perStep('Total reward divided by steps'),
      ...w.stats.map((s) => ({
        label: capitalise(s.label), tip: `${capitalise(s.label)} (the world's stat ${s.name})`,
        text: /** @param {RowContext} c */ ({ v }) => `${fmt(v(/** @type {StatName} */ (s.name)), 2)}${s.unit ? ` ${s.unit}` : ''}`,
      })),
      ESS, msPerStep(1), WORKERS, ROLLOUTS, DIGEST],
    charts: [REWARD, TOTAL_CHART,
      ...w.stats.map((s) => ({ stat: /** @type {StatName} */ (s.name), title: `${capitalise(s.label)}${s.unit ? ` (${s.unit})` : ''}`, digits: 2 })),
      ESS_CHART],
    over: (v) => { const steps = v('steps'), total = v('total_reward'); return `over: ${steps} steps, total reward ${fmt(total, 1)}`; },
    clock: (t) => `t = ${fmt(t, 2)} s`,
    race: null,
    noiseHelp: [],
    capHelp: `Control steps before the episode stops (default ${w.max_steps}).`,
    pace_s: w.control_period_s,
    experiment: GENERIC_EXPERIMENT,
  };
}

// --- car racing --------------------------------------------------------------------------------

/** @param {WorldInfo} w @returns {WorldPage} */
function carRacing(w) {
  return {
    ...generic(w),
    summary: [
      BUDGET, stepsTime(w, 1), TOTAL,
      perStep('Total reward divided by steps: speed bonus minus distance from the centre line, minus penalties'),
      {
        label: 'Laps', tip: 'Laps counted at the start line; in brackets the slowest car’s share of a lap, by distance',
        text: ({ v }) => { const laps = v('laps'), progress = v('progress_laps'); return `${laps}${Number.isFinite(progress) ? ` (${(100 * progress).toFixed(0)} %)` : ''}`; },
      },
      {
        label: 'Lap times', tip: 'Time of lap 1, then of lap 2',
        text: ({ v }) => {
          const l1 = v('lap1_time'), l2 = v('lap2_time');
          if (!Number.isFinite(l1)) return '—';
          return Number.isFinite(l2) ? `${l1.toFixed(1)} s, ${(l2 - l1).toFixed(1)} s` : `${l1.toFixed(1)} s`;
        },
      },
      { label: 'Speed · |β|', tip: 'Mean speed over the cars and the largest drift angle β', text: ({ v }) => `${fmt(v('speed'), 1)} m/s · ${fmt(v('beta_deg'), 1)}°` },
      {
        label: 'Steps β·trk·col', tip: 'Violations: steps with some car drifting past |β| = 45° / some car off the track / two cars within 4 m',
        text: ({ v }) => `${v('viol_beta')} / ${v('viol_track')} / ${v('viol_collision')}`,
      },
      ESS, msPerStep(1), WORKERS, ROLLOUTS, DIGEST,
    ],
    // The running clean share takes the cumulative reward's place (the table gives the total).
    charts: [
      REWARD,
      { stat: 'speed', title: 'Speed (m/s, mean over cars)', digits: 1 },
      { stat: 'beta_deg', title: '|β| drift angle (°, max over cars)', digits: 1 },
      CLEAN_CHART,
      ESS_CHART,
    ],
    // Why an episode ended, in a few words (short enough for every HUD width).
    over: (v) => {
      const success = v('success'), laps = v('laps'), steps = v('steps');
      const beta = v('viol_beta'), track = v('viol_track'), collision = v('viol_collision');
      if (success) return `over: ${laps} laps, clean`;
      if (laps >= 2) return `over: ${laps} laps, ${beta + track + collision} violation steps`;
      if (track > 10) return 'over: off track > 1 s';
      if (beta > 50) return 'over: drifting > 5 s';
      return `over: step cap ${steps}`;
    },
    clock: (t) => `t = ${fmt(t, 1)} s`,
    // The paper's single-car point: MPOPI reaches MPPI's peak with 375 samples × 3 iterations.
    race: { a: { samples: 1125, ais_iterations: 1, horizon: 50 }, b: { samples: 375, ais_iterations: 3, horizon: 50 } },
    noiseHelp: ['Std of the noise on the steering command (range −1…1) per time step.',
      'Std of the noise on the throttle/brake pedal (−1 brake … +1 throttle).'],
    capHelp: `Control steps before the race stops (default ${w.max_steps} = ${w.max_steps * w.control_period_s} s); 2 laps end it sooner.`,
    experiment: {
      rows: [
        { label: 'Clean 2 laps', kind: 'rate' },
        { label: 'Lap 1 (s)', kind: 'mean', field: 'lap_1_time', digits: 1, better: 'low' },
        { label: '2 laps (s)', kind: 'mean', field: 'lap_2_time', digits: 1, better: 'low' },
        { label: 'Reward / step', kind: 'mean', field: 'reward_per_step', digits: 2, better: 'high' },
        {
          label: 'Violations β+trk+col', kind: 'mean', field: 'violations', digits: 1, better: 'low',
          value: (r) => (trialNumber(r, 'beta_violations') ?? 0) + (trialNumber(r, 'track_violations') ?? 0) + (trialNumber(r, 'collision_violations') ?? 0),
        },
      ],
      cell: (r) => {
        const t = trialNumber(r, 'lap_2_time'), laps = trialNumber(r, 'laps');
        return t != null ? `${t.toFixed(1)} s` : `${laps} lap${laps === 1 ? '' : 's'}`;
      },
      note: '✓ clean 2 laps · time for 2 laps (or laps driven) · small: reward per step. Click a row to race that seed.',
      plots: [{ field: 'lap_2_time', title: '2 laps (s) per seed · × unfinished' }, { field: 'reward_per_step', title: 'reward/step per seed (none finished)' }],
      omit: [],
    },
  };
}

// --- MountainCar -------------------------------------------------------------------------------

/** MountainCar's reward for reaching the goal (src/env/mountain_car.rs); the scenario is judged by
 *  reaching the goal and the steps to it, so rewards are shown without it. */
const GOAL_BONUS = 100000;

/** A MountainCar trial's reward per step without the goal bonus (the Experiment tab's measure).
 *  @param {TrialResult} r */
function mcRewardPerStep(r) { return r.steps ? (r.total_reward - (r.success ? GOAL_BONUS : 0)) / r.steps : null; }

/** @param {WorldInfo} w @returns {WorldPage} */
function mountainCar(w) {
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

// --- the MuJoCo robots -------------------------------------------------------------------------

/** @param {WorldInfo} w @returns {WorldPage} */
function robot(w) {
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
      DIGEST,
    ],
    charts: [
      REWARD, TOTAL_CHART,
      { stat: 'speed', title: 'Forward speed (m/s)', digits: 1 },
      { stat: 'position', title: 'Torso x (m)', digits: 3 },
      ESS_CHART,
    ],
  };
}

// --- the 2-D lesson ----------------------------------------------------------------------------

/** @param {WorldInfo} w @returns {WorldPage} */
function valley(w) {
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

// --- CartPole ----------------------------------------------------------------------------------

/** @param {WorldInfo} w @returns {WorldPage} */
function cartPole(w) {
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

/** The entries, by the core's world name. */
const PAGES = /** @type {Record<string, (w: WorldInfo) => WorldPage>} */ ({
  'car-racing': carRacing,
  'mountain-car': mountainCar,
  'half-cheetah': robot,
  ant: robot,
  valley,
  'cart-pole': cartPole,
});

/** @type {Map<string, WorldPage>} */
const built = new Map();

/** The page's presentation of world `name` (generic when it has no entry). @param {string} name */
export function presentation(name) {
  let p = built.get(name);
  if (!p) {
    const w = world(name);
    p = (PAGES[name] || generic)(w);
    built.set(name, p);
  }
  return p;
}

/** The stats layout a world's controllers report: RUN_STATS, then the world's own. @param {WorldInfo} w */
export function statLayout(w) { return new StatLayout([...RUN_STATS, ...w.stats.map((s) => s.name)], w.name); }

/** Runs every presentation against the core's tables; throws, naming the world and the row,
 *  for an entry of a world the core lacks or a row, chart or HUD text that reads a stat the
 *  world does not have. */
export function checkPresentations() {
  for (const name of Object.keys(PAGES)) {
    if (!worlds().some((w) => w.name === name)) throw new Error(`worlds.js has a presentation of '${name}', a world the core does not have`);
  }
  for (const w of worlds()) {
    const page = presentation(w.name);
    const layout = statLayout(w);
    const stats = new Float64Array(layout.names.length);
    /** @type {StatReader} */
    const v = (name) => layout.get(stats, name);
    const m = methods()[0];
    /** @type {ControllerInfo} */
    const info = {
      env: w.name, cars: 1, seed: '1', max_steps: null, method: m.name, label: m.label, samples: 1, ais_iterations: 1,
      effective_samples: 1, horizon: 1, trace_len: w.trace_len, action_dim: w.channels.length, car_state_len: 0,
      stat_names: layout.names, disturb: '', cost_terms: [], time_budget_ms: 1, control_period_s: w.control_period_s,
      settings: { method: m.name, samples: 1, ais_iterations: 1, horizon: 1, lambda: 1, action_std: [1] },
    };
    const where = (/** @type {string} */ what, /** @type {() => unknown} */ f) => {
      try { f(); } catch (e) { throw new Error(`worlds.js, ${w.name}, ${what}: ${e instanceof Error ? e.message : e}`); }
    };
    for (const row of page.summary) where(`summary row '${row.label}'`, () => row.text({ v, info, msEma: 1, rolloutsPerSecond: 1, digest: '' }));
    for (const chart of page.charts) if (chart.stat !== 'clean') { const stat = chart.stat; where(`chart '${chart.title}'`, () => layout.at(stat)); }
    where('HUD line of an episode that is over', () => page.over(v));
  }
}
