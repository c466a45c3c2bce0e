// @ts-check
// What every world's presentation (www/worlds/*.js, registered in www/worlds.js) is made of:
// the WorldPage type and the types of its parts, the summary rows and charts most worlds share
// (budget, steps and time, rewards, ESS, ms per step, workers, rollouts, digest), and the generic
// presentation built from a world's own stats, which a world without a module gets and a
// module starts from.
import { fmt, capitalise } from '../format.js';

/** @typedef {import('../core.js').WorldInfo} WorldInfo */
/** @typedef {import('../protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('../protocol.js').StatName} StatName */
/** @typedef {import('../protocol.js').TrialResult} TrialResult */

/** A stat of the shown frame, by name; throws for a stat the world lacks. @typedef {(name: StatName) => number} StatReader */

/**
 * What a summary row reads of one side.
 * @typedef {object} RowContext
 * @property {StatReader} v
 * @property {ControllerInfo} info
 * @property {number|null} msEma               ms per step, smoothed
 * @property {number|null} rolloutsPerSecond
 * @property {string} digest                   the digest as shown (with the time-budget note)
 * @property {import('../pool.js').PoolStats} [pool]   what the side's rollout pool measured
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

// --- rows most worlds share -------------------------------------------------------------------

/** @type {SummaryRow} */
export const BUDGET = {
  label: 'Budget K×L', tip: 'Samples per batch K × batches per step L = rollouts per control step',
  text: ({ info: i }) => (i.time_budget_ms == null ? `${i.samples}×${i.ais_iterations}=${i.effective_samples}` : `${i.time_budget_ms} ms/step`),
};
/** @param {WorldInfo} w @param {number} digits @returns {SummaryRow} */
export const stepsTime = (w, digits) => ({
  label: 'Steps · time', tip: `Control steps taken and simulated time (${w.control_period_s} s per step)`,
  text: ({ v }) => `${v('steps')} · ${fmt(v('time_s'), digits)} s`,
});
/** @type {SummaryRow} */
export const TOTAL = { label: 'Total reward', tip: 'Sum of the rewards so far (reward = −cost)', text: ({ v }) => fmt(v('total_reward'), 1) };
/** @param {string} tip @returns {SummaryRow} */
export const perStep = (tip) => ({
  label: 'Reward / step', tip,
  text: ({ v }) => { const steps = v('steps'), total = v('total_reward'); return fmt(steps ? total / steps : NaN, 2); },
});
/** @type {SummaryRow} */
export const ESS = {
  label: 'ESS (final)', tip: 'Effective sample size 1/Σw² of the final batch, of its K samples',
  text: ({ v, info }) => {
    const ess = v('ess'), rollouts = v('rollouts'), iterations = v('iterations');
    return `${fmt(ess, 1)} of ${info.time_budget_ms == null ? info.samples : rollouts / iterations}`;
  },
};
/** @param {number} digits @returns {SummaryRow} */
export const msPerStep = (digits) => ({ label: 'ms / step', tip: 'Wall time to plan and take one control step (in this browser)', text: (c) => fmt(c.msEma, digits) });
/** @type {SummaryRow} */
export const WORKERS = {
  label: 'Workers', tip: 'Rollout workers this side plans with (the link’s cores, else the machine’s cores less one, split between the sides); 1: its own worker rolls out (always for a replay and a time budget). A batch goes to the workers only while that has been faster per sample than rolling it out in the side’s own worker (measured as it runs); the share says how many of this side’s batches went to them',
  text: ({ info, pool }) => {
    const p = info.pool;
    if (!p) return '—';
    if (p.size > 1) return pool && pool.pooled + pool.kept ? `${p.size} · ${Math.round((100 * pool.pooled) / (pool.pooled + pool.kept))} % sent` : `${p.size} pooled`;
    return p.why && p.asked > 1 ? `1 (${p.why})` : '1';
  },
};
/** @type {SummaryRow} */
export const ROLLOUTS = { label: 'Rollouts / s', tip: 'Simulated futures per second of wall time', text: (c) => fmt(c.rolloutsPerSecond, 0) };
/** @type {SummaryRow} */
export const DIGEST = {
  label: 'Digest', mono: true,
  tip: 'Running FNV-1a hash of every action and reward: equal digests mean the same run to the bit (the CLI prints it too)',
  text: (c) => c.digest,
};

/** @type {ChartDef} */
export const REWARD = { stat: 'reward', title: 'Reward per step', digits: 1 };
/** @type {ChartDef} */
export const TOTAL_CHART = { stat: 'total_reward', title: 'Cumulative reward', digits: 1 };
/** @type {ChartDef} */
export const ESS_CHART = { stat: 'ess', title: 'ESS as % of K (final batch)', digits: 1, share: true };
/** The running mean over the race so far of each step's share of samples that met no penalty:
 *  A's one batch, B's first batch (dashed) and its last, so the steady difference shows and not
 *  one noisy step. @type {ChartDef} */
export const CLEAN_CHART = { stat: 'clean', title: 'Clean samples % (ℓ0 dashed)', digits: 0 };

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
export function generic(w) {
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
