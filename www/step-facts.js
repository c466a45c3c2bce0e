// @ts-check
// What a learner asks of one paused control step, computed from the snapshots the workers sent
// (the page holds no simulation state): which drawn sample is under the pointer, one sample's
// cost terms, weight and rank, how the proposal moved between AIS iterations (the mean's move and
// a ±1σ band of the batch around the mean), and why ESS may stay near 1.
import { INFO_STRIDE } from './protocol.js';
import { method, world } from './core.js';
import { fmt } from './format.js';

/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/**
 * Where a pickable view last drew a side, set where it is drawn: `P(arr, at, t)` gives the CSS px
 * point(s) of future step t of the trace that starts at arr[at], flat [x0, y0, x1, y1, …] (the
 * track: one point per car; the hill's and CartPole's strips: one).
 * @typedef {{ P: (arr: ArrayLike<number>, at: number, t: number) => number[] }} DrawnView
 */
/** A picked sample: { side (a scene side's id), j (index among the kept, or 'plan') }. @typedef {{ side: string, j: number|'plan' }} Pick */
/**
 * What the sample card shows: values in cost units (cost = −reward); `notes`: what its terms
 * mean.
 * @typedef {{ title: string, lines: string[], terms: [string, number][], total: number, j: number|'plan', notes: string[] }} SampleFacts
 */
/** How a batch differs from the one before: { move, band, band0 } (m). @typedef {{ move: number|null, band: number, band0: number }} Adaptation */

/** The kept sample (index j among `it.traces`, or 'plan') of the scene sides nearest to the
 *  canvas point (x, y) in CSS px, within `radius` px, or null. `views[id]`: how side `id` was
 *  drawn, for each side a pickable view drew.
 *  @param {SceneSide[]} sides @param {Record<string, DrawnView>} views @param {number} x @param {number} y @returns {Pick|null} */
export function hitTest(sides, views, x, y, radius = 8) {
  /** @type {Pick|null} */
  let best = null, bestD = radius * radius;
  for (const s of sides) {
    const v = views[s.id];
    if (!v) continue;
    const tl = s.info.trace_len;
    /** @param {ArrayLike<number>} arr @param {number} at @param {number} T */
    const near = (arr, at, T) => {
      let d = Infinity;
      for (let t = 0; t < T; t++) {
        const p = v.P(arr, at, t);
        for (let i = 0; i + 1 < p.length; i += 2) { const dx = p[i] - x, dy = p[i + 1] - y; d = Math.min(d, dx * dx + dy * dy); }
      }
      return d;
    };
    if (s.planned && s.planned.length) {
      const d = near(s.planned, 0, s.planned.length / tl);
      if (d < bestD) { bestD = d; best = { side: s.id, j: 'plan' }; }
    }
    const it = s.iteration;
    if (!it || !it.terms || !s.showSamples) continue;
    const per = it.traces.length / it.kept, T = per / tl;
    for (let j = it.kept - 1; j >= 0; j--) {
      const d = near(it.traces, j * per, T);
      if (d < bestD) { bestD = d; best = { side: s.id, j }; }
    }
  }
  return best;
}

/** The next pick by rank from `pick` in a side's shown iteration: dir = +1 toward worse samples,
 *  −1 toward better ones; the plan comes before the best sample.
 *  @param {SceneSide} side @param {Pick|null} pick @param {number} dir @returns {Pick} */
export function nextPick(side, pick, dir) {
  const it = side.iteration;
  if (!it || !it.terms || !it.kept) return { side: side.id, j: 'plan' };
  // Kept samples are ordered worst → best: the best is j = kept − 1.
  /** @type {(number|'plan')[]} */
  const order = ['plan', ...Array.from({ length: it.kept }, (_, i) => it.kept - 1 - i)];
  const at = pick && pick.side === side.id ? order.indexOf(pick.j) : -1;
  const next = at < 0 ? (dir > 0 ? 1 : 0) : Math.max(0, Math.min(order.length - 1, at + dir));
  return { side: side.id, j: order[Math.min(next, order.length - 1)] };
}

/** What cost term `name` of a controller means, in a sentence (the card's tooltip), or null:
 *  the core's help (info.term_help, written from the constants of the world's reward in
 *  src/env), each term its share of a sample's cost S (cost = −reward), summed over its T steps.
 *  @param {ControllerInfo} info @param {string} name */
export function termHelp(info, name) { return info.term_help?.[name]?.[1] ?? null; }

/** The card's line on what a sample's nonzero terms mean (those the core says), or none.
 *  @param {SceneSide} s @param {[string, number][]} terms */
function termNotes(s, terms) {
  const help = s.info.term_help ?? {};
  const known = terms.filter(([n, v]) => v !== 0 && Number.isFinite(v) && help[n]);
  if (!known.length) return [];
  return [`Each term is summed over the plan’s ${s.info.horizon} steps: ${known.map(([n]) => `${n} = ${help[n][0]}`).join(' · ')}.`];
}

/** Everything the sample card shows for `pick` in scene side `s`.
 *  @param {SceneSide} s @param {Pick} pick @param {string[]} termNames @param {Float64Array|null|undefined} planTerms @returns {SampleFacts} */
export function sampleFacts(s, pick, termNames, planTerms) {
  const it = s.iteration;
  const names = termNames || [];
  if (pick.j === 'plan' || !it || !it.terms) {
    /** @type {[string, number][]} */
    const terms = planTerms && planTerms.length === names.length + 1 ? names.map((n, i) => [n, planTerms[i]]) : [];
    return {
      title: `${s.name}: the plan`,
      lines: ['The weighted mean of the final batch (bold line), rolled out from this state: the control the car applies first comes from it.'],
      terms, total: planTerms && planTerms.length ? planTerms[planTerms.length - 1] : NaN, j: 'plan', notes: termNotes(s, terms),
    };
  }
  const j = pick.j, K = it.samples, allTerms = it.terms;
  const rankFrac = it.info[j * INFO_STRIDE], w = it.info[j * INFO_STRIDE + 1], sel = it.info[j * INFO_STRIDE + 2];
  const rank = Math.round(rankFrac * (K - 1)) + 1;
  const width = names.length + 1;
  /** @type {[string, number][]} */
  const terms = names.map((n, i) => [n, allTerms[j * width + i]]);
  const control = allTerms[j * width + names.length];
  if (control !== 0 && Number.isFinite(control)) terms.push(['control cost', control]);
  const m = method(s.info.method);
  const lambda = Number(s.info.settings?.lambda);
  const above = it.cost ? it.cost[j] - it.minCost : NaN;
  let role;
  // Its part in the AIS step, as the method names what it chose (core.js MethodInfo.chosen).
  if (it.final && w > 0) role = `final batch: it moves the plan with weight w = ${fmtW(w)}${it.count > 1 ? ' (the AIS step does not run after the last batch)' : ''}`;
  else if (it.final) {
    role = `final batch, but it does not move the plan: its weight is exactly 0${Number.isFinite(above) && lambda > 0 ? `, because it costs ${fmt(above, 1)} more than the best sample and at λ = ${lambda} its weight e^(−${fmt(above / lambda, 0)}) is too small for the computer to hold` : ''}`;
  }
  else if (m.chosen === 'resampled') role = sel > 0 ? `resampled ${sel}× by ${m.short}: the next proposal is built from it` : `not resampled by ${m.short}: the next proposal ignores it`;
  else if (m.chosen === 'elites') role = sel > 0 ? `elite (best ${it.elites} of ${K}): ${m.short} refits the next proposal to it` : `not an elite (the best ${it.elites} of ${K} are)`;
  else role = sel > 0 ? 'used by the AIS update (weight > 0)' : 'no weight in the AIS update';
  const lines = [`rank ${rank} of ${K} by cost (1 = best) · weight w = ${fmtW(w)} (uniform 1/K = ${fmtW(1 / K)})`, role];
  // Only the drawn samples can be picked: when thinned, ] and [ skip the ranks between them.
  if (it.thinned && it.kept > 1) {
    const stride = (K - 1) / (it.kept - 1);
    lines.push(`${it.kept} of ${K} samples are drawn, evenly by rank (best and worst kept), so ] and [ step about ${fmt(stride, stride < 10 ? 1 : 0)} ranks at a time`);
  }
  return { title: `${s.name} · ℓ = ${it.index} · sample #${it.sample ? it.sample[j] : '?'}`, lines, terms, total: it.cost ? it.cost[j] : NaN, j, notes: termNotes(s, terms) };
}

/** @param {number} w */
function fmtW(w) {
  if (!Number.isFinite(w)) return '—';
  if (w === 0) return '0';
  return w >= 0.001 ? w.toFixed(3) : w.toExponential(1);
}

/** Per car and time step of one batch on the track: the spread of its kept samples around the
 *  proposal mean trace (RMS distance, metres), for the ±1σ band: T × cars.
 *  @param {Iteration} it @param {ControllerInfo} info */
export function spread(it, info) {
  const tl = info.trace_len, cars = info.cars;
  const T = it.mean.length / tl, per = it.traces.length / Math.max(1, it.kept);
  const out = new Float32Array(T * cars);
  if (!it.kept) return out;
  for (let t = 0; t < T; t++) {
    for (let c = 0; c < cars; c++) {
      const mx = it.mean[t * tl + 2 * c], my = it.mean[t * tl + 2 * c + 1];
      let ss = 0;
      for (let j = 0; j < it.kept; j++) {
        const dx = it.traces[j * per + t * tl + 2 * c] - mx, dy = it.traces[j * per + t * tl + 2 * c + 1] - my;
        ss += dx * dx + dy * dy;
      }
      out[t * cars + c] = Math.sqrt(ss / it.kept);
    }
  }
  return out;
}

/** How iteration `i` of `its` changed from i − 1: { move (RMS distance between the two mean
 *  traces, m; null for the first), band (mean ±1σ half-width over the horizon, m), band0 (the
 *  same at ℓ = 0) }, for a world drawn on the track (else null).
 *  @param {Iteration[]|null} its @param {number} i @param {ControllerInfo} info @returns {Adaptation|null} */
export function adaptation(its, i, info) {
  if (!its || !its[i] || world(info.env).view !== 'track') return null;
  /** @param {Float32Array} a */
  const avg = (a) => a.reduce((x, y) => x + y, 0) / Math.max(1, a.length);
  const band = avg(spread(its[i], info));
  const band0 = avg(spread(its[0], info));
  let move = null;
  if (i > 0) {
    const a = its[i].mean, b = its[i - 1].mean;
    let ss = 0;
    for (let k = 0; k + 1 < a.length; k += 2) ss += (a[k] - b[k]) ** 2 + (a[k + 1] - b[k + 1]) ** 2;
    move = Math.sqrt(ss / Math.max(1, a.length / 2));
  }
  return { move, band, band0 };
}

/** The cost spread max S − min S of a batch's kept samples (thinning keeps the best and the
 *  worst), or null without one. @param {Iteration|null} it */
export function costSpread(it) {
  if (!it || !it.kept || !it.info) return null;
  let lo = Infinity, hi = -Infinity;
  for (let j = 0; j < it.kept; j++) {
    const c = it.info[j * INFO_STRIDE + 3];
    if (Number.isFinite(c)) { lo = Math.min(lo, c); hi = Math.max(hi, c); }
  }
  return hi >= lo ? hi - lo : null;
}

/** A sample with less than this share of the best one's weight takes no real part in the plan. */
export const ONE_SAMPLE_SHARE = 0.05;

/** One line on why ESS is near 1, from the shown batch's weights: how much weight the runner-up
 *  gets against the best sample, the cost gap that means at this λ, and how many samples then
 *  make the plan (those with at least ONE_SAMPLE_SHARE of the best one's weight: at ESS 1.5 the
 *  runner-up may still hold a quarter, and then two do); null when ESS is not near 1.
 *  @param {Iteration|null} it @param {number} lambda */
export function essNote(it, lambda) {
  if (!it || it.ess >= 1.5 || !it.weights || it.weights.length < 2) return null;
  let w1 = 0, w2 = 0;
  for (const w of it.weights) { if (w > w1) { w2 = w1; w1 = w; } else if (w > w2) w2 = w; }
  if (!(w1 > 0)) return null;
  let makers = 0;
  for (const w of it.weights) if (w >= ONE_SAMPLE_SHARE * w1) makers++;
  const share = w2 > 0 ? `e^(−${fmt(Math.log(w1 / w2), 1)}) ≈ ${(w2 / w1).toExponential(0)}` : 'less than 10⁻³⁸';
  const gap = w2 > 0 ? `${fmt(lambda * Math.log(w1 / w2), 1)}` : `over ${fmt(87 * lambda, 0)}`;
  const who = makers <= 1 ? 'one sample makes the plan' : `the best ${makers} samples make the plan`;
  return `ESS ≈ 1 of ${it.samples}: the runner-up costs ${gap} more than the best; at λ = ${lambda} that leaves it ${share} of the best one's weight, so ${who}.`;
}

/** What a λ changed mid-race did to a side, from its history: the mean reward per step, speed
 *  (car racing) and ESS over the steps since the change against as many steps before it (up to
 *  30 each), in one sentence; null before the change has run 5 steps. The page states the
 *  experiment's consequence from the run itself: a larger ESS is not a better drive in itself.
 *  @param {{ steps: number[], cols: Record<string, number[]> }} h @param {number} at the change's step
 *  @param {string} lambda @param {string} who */
export function lambdaOutcome(h, at, lambda, who) {
  const indices = h.steps.map((_, i) => i);
  const since = indices.filter((i) => h.steps[i] > at);
  if (since.length < 5) return null;
  const n = Math.min(30, since.length);
  const after = since.slice(0, n), before = indices.filter((i) => h.steps[i] <= at).slice(-n);
  if (!before.length) return null;
  const mean = (/** @type {string} */ k, /** @type {number[]} */ idx) => { const c = h.cols[k]; return c ? idx.reduce((a, i) => a + c[i], 0) / idx.length : NaN; };
  const part = (/** @type {string} */ k, /** @type {string} */ what, /** @type {number} */ d) => {
    const a = mean(k, after), b = mean(k, before);
    return Number.isFinite(a) && Number.isFinite(b) ? `${what} ${fmt(a, d)} (before: ${fmt(b, d)})` : null;
  };
  const parts = [part('reward', 'reward per step', 1), part('speed', 'speed', 1), part('ess', 'ESS', 1)].filter(Boolean);
  const r = mean('reward', after) - mean('reward', before);
  const verdict = r > 0 ? 'it drove better' : 'it drove worse';
  return `${who} at λ = ${lambda} since step ${at + 1}, over ${n} steps against the ${before.length} before: ${parts.join(', ')}: ${verdict}${r <= 0 && mean('ess', after) > mean('ess', before) ? ', with more samples sharing the weight' : ''}.`;
}

/** A larger λ to try where ESS ≈ 1: ten times the cost gap between the best two samples (so
 *  the runner-up keeps e^(−0.1) of the best one's weight), rounded up to one significant digit; the
 *  gap scales with the world (thousands for the cars, a few units for HalfCheetah).
 *  @param {Iteration} it @param {number} lambda */
export function largerLambda(it, lambda) {
  let w1 = 0, w2 = 0;
  for (const w of it.weights || []) { if (w > w1) { w2 = w1; w1 = w; } else if (w > w2) w2 = w; }
  const gap = w1 > 0 && w2 > 0 ? lambda * Math.log(w1 / w2) : 87 * lambda;
  const want = Math.max(10 * gap, 2 * lambda);
  const p = 10 ** Math.floor(Math.log10(want));
  return Number((Math.ceil(want / p - 1e-9) * p).toPrecision(1));
}
