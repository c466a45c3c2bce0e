// @ts-check
// What the page says about a side in words (no DOM): its budget, the line about the AIS batch
// shown, the HUD's live line, and how each method names the samples its AIS step chose (the
// core's methods()[i].chosen: CE's and CMA-ES's elites, PMC's resampled set, μ-AIS's and
// μΣ-AIS's weighted samples).
import { method } from './core.js';
import { presentation } from './worlds.js';
import { fmt } from './format.js';

/** @typedef {import('./page-state.js').Side} Side */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./protocol.js').StatName} StatName */
/** @typedef {import('./core.js').MethodInfo} MethodInfo */
/** An AIS batch as shown: the batch, its index and the step's batch count. @typedef {{ it: Iteration, index: number, count: number }} Shown */

/** A side that is slower than this per step says so in its HUD. */
const SLOW_STEP_S = 0.5;

/** How a method's AIS step names what it chose: the noun, and `count` for n of them in the
 *  inspector's line. @type {Record<MethodInfo['chosen'], { noun: string|null, count: (n: number) => string }>} */
const CHOSEN = {
  nothing: { noun: null, count: (n) => `${n} chosen` },
  elites: { noun: 'elites', count: (n) => `${n} elites` },
  resampled: { noun: 'resampled', count: (n) => `${n} distinct resampled` },
  weighted: { noun: 'weighted', count: (n) => `${n} weighted (w > 0)` },
};

/** What method `name`'s AIS step chose, as a noun ('elites', 'resampled', 'weighted'), or null
 *  for a method that chooses nothing (MPPI). @param {string} name */
export function chosenNoun(name) { return CHOSEN[method(name).chosen].noun; }

/** K × L, or in a same-time race the batch cap and the milliseconds per step. @param {ControllerInfo} info */
export function budgetOf(info) {
  if (info.time_budget_ms == null) return `K ${info.samples} × L ${info.ais_iterations}`;
  return `${info.ais_iterations > 1 ? `K ${info.samples} × L ≤ ${info.ais_iterations}` : `K ≤ ${info.samples}`} in ${info.time_budget_ms} ms`;
}

/** The label of a planner as the paper names its methods: "MPPI", "MPOPI-CE" (the header's
 *  title says MPPI vs MPOPI, so side B says which MPOPI). @param {ControllerInfo} info */
export function paperLabel(info) { return info.label.replace('MPOPI ', 'MPOPI-'); }

/** The label of a planner without "MPOPI ". @param {ControllerInfo} info */
export function shortLabel(info) { return info.label.replace('MPOPI ', ''); }

/** The short label for the narrow table header: a replay's mark left to the table's Shown row.
 *  @param {ControllerInfo} info */
export function tableLabel(info) { return info.replay ? shortLabel(info).replace(/ \(replay\)$/, '') : shortLabel(info); }

/** The inspector's line about the AIS batch shown. @param {ControllerInfo|null} info @param {Shown|null} shown */
export function iterationText(info, shown) {
  if (!shown || !info) return info && info.replay ? 'replay of a native run · nothing is planned in this tab' : 'no step yet';
  const it = shown.it;
  const parts = [shown.count === 1 ? 'one batch (ℓ = 0)' : `ℓ = ${shown.index} of ${shown.count} batches`];
  if (it.final) parts.push('final batch → plan');
  parts.push(`ESS ${fmt(it.ess)} of ${it.samples}`);
  const chosen = method(info.method).chosen;
  if (chosen === 'elites' && it.final && it.selected > 0 && shown.count < info.ais_iterations) {
    parts.push(`stopped early after ${shown.count} of ${info.ais_iterations} batches (${shown.count * it.samples} of ${info.ais_iterations * it.samples} rollouts): its ${it.selected} best samples cost the same to within 0.01`);
  } else if (it.selected > 0) {
    parts.push(CHOSEN[chosen].count(it.selected));
  }
  return parts.join(' · ');
}

/** The shown frame's stat `name` of a side (throws for a stat its world lacks). @param {Side} side */
export function statReader(side) {
  const layout = side.layout, frame = side.frame;
  if (!layout || !frame) throw new Error(`side ${side.id} has no frame yet`);
  return (/** @type {StatName} */ name) => layout.get(frame.stats, name);
}

/** Rollouts per second of wall time, or null before a step was timed. @param {Side} side */
export function rolloutsPerSecond(side) {
  if (!side.frame || side.msEma == null || side.msEma <= 0) return null;
  return (statReader(side)('rollouts') / side.msEma) * 1000;
}

/** "planning step N… t s" while a side has been planning one step for more than SLOW_STEP_S. @param {Side} side */
export function planningText(side) {
  if (!side.planning || side.fatal || side.done) return null;
  const t = (performance.now() - side.planning.since) / 1000;
  return t > SLOW_STEP_S ? `planning step ${side.planning.step}… ${t.toFixed(1)} s` : null;
}

/** A side's live HUD line (ms per step, rollouts, ESS, and its rollout workers when it has a
 *  pool), or why its episode is over. `sameTime`: the race has a time budget. @param {Side} side @param {boolean} sameTime */
export function hudLineOf(side, sameTime) {
  const info = /** @type {ControllerInfo} */ (side.info);
  const v = statReader(side);
  if (side.done) return presentation(info.env).over(v);
  if (info.replay) return `replay · step ${v('steps')} of ${info.replay.steps} · native digest ${info.replay.digest}`;
  const kick = v('kick') ? `pushed ${fmt(v('kick'), 1)} · ` : '';
  const workers = info.pool && info.pool.size > 1 ? ` · ${info.pool.size} workers` : '';
  if (kick && !planningText(side)) return `${kick}${fmt(side.msEma, 1)} ms/step · ESS ${fmt(v('ess'))}${workers}`;
  if (sameTime) return planningText(side) || `${fmt(side.msEma, 1)} ms/step · ${fmt(v('rollouts'), 0)} rollouts/step · ESS ${fmt(v('ess'))}`;
  return planningText(side) || `${fmt(side.msEma, 1)} ms/step · ${fmt(rolloutsPerSecond(side), 0)} rollouts/s · ESS ${fmt(v('ess'))}${workers}`;
}
