#!/usr/bin/env node
// @ts-check
// Writes www/scenarios.js, the page's scenario presets, from the measurements in
// results/scenarios/*.jsonl (made by `mpopi run ... --json`, see the `cli` of each side below;
// the same runs as scripts/measure-scenarios.sh on main). For every preset it reads both sides'
// trial lines and summary, compares them with 95 % intervals (mean ± 1.96·SE; Wilson for
// completion counts) and writes one sentence that claims a difference only where the intervals
// do not overlap. It also picks the start seed: the measured seed whose paired difference in
// the preset's main outcome is closest to the median difference (the typical race).
//   node scripts/scenario-texts.mjs           # writes www/scenarios.js and prints the numbers
//   node scripts/scenario-texts.mjs --check   # fails if www/scenarios.js is out of date
// The methods' short names, whether they adapt (--iterations) and which worlds have cars come
// from the core's tables (www/pkg, as scripts/build-web.sh builds it; www/core.js).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import init, * as wasm from '../www/pkg/mpopi.js';
import { installCore, method, adapts, world, defaultSettings } from '../www/core.js';

/** A preset side: its planner and the measurement file. @typedef {{ method: string, samples: number, ais_iterations: number, file: string }} PresetSide */
/** `lambdaTest`: the preset was also measured at other λ (results/race-lambda); `disturb`: the pushes of every run (`--disturb`). @typedef {{ id: string, watch: string, title: string, env: string, cars: number, a: PresetSide, b: PresetSide, lambdaTest?: boolean, disturb?: string }} Preset */
/** One side's trial lines and summary line of `mpopi run --json`. @typedef {{ trials: any[], summary: any }} Measured */
/** A mean with its interval. @typedef {{ n: number, mean: number, lo: number, hi: number }} Stat */
/** @typedef {{ key: string, a: Stat, b: Stat, winner: 'a'|'b'|null, what: string, unit: string, digits: number }} Comparison */

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
await init({ module_or_path: fs.readFileSync(path.join(ROOT, 'www', 'pkg', 'mpopi_bg.wasm')) });
installCore(wasm);
const DIR = path.join(ROOT, 'results', 'scenarios');
const OUT = path.join(ROOT, 'www', 'scenarios.js');

// The presets: env, cars and each side's planner; `file` is the measurement, `cli` its flags.
/** @type {Preset[]} */
const PRESETS = [
  { id: 'lesson-2d', watch: 'the dots of each batch on the cost landscape: MPPI’s 200 samples sit around “stay put” (the plan of one hop starts at 0 every step) and only a few reach the cheap band of the valley; μ-AIS’s first batch of 40 is as blind, but each update moves the centre of its cloud to the batch’s average weighted toward its cheapest samples (μ-AIS adapts only the mean: the ellipse keeps its size), so its later batches sample nearer the band. Over the measured seeds, both at λ = {lambda}, the whole trip costs {mean:a:cost} for MPPI against {mean:b:cost} for μ-AIS, in {mean:a:steps} hops against {mean:b:steps}. Click the landscape to start both proposals somewhere else.', title: 'The 2-D lesson: MPPI 200 vs μ-AIS 40×5', env: 'valley', cars: 1,
    a: { method: 'mppi', samples: 200, ais_iterations: 1, file: 'lesson-2d-mppi-200' },
    b: { method: 'mu', samples: 40, ais_iterations: 5, file: 'lesson-2d-mu-40x5' } },
  { id: 'lesson-2d-ce', watch: 'CE’s ellipse: each batch refits it to its 8 best samples (the elites), so it moves and changes shape from batch to batch, where μ-AIS’s only moves. Here that does not pay: over the measured seeds, both at λ = {lambda}, the whole trip costs {mean:a:cost} for MPPI against {mean:b:cost} for CE, in {mean:a:steps} hops against {mean:b:steps}. Drag λ in the lesson’s controls to see where CE does better.', title: 'The 2-D lesson, not always: MPPI 200 vs CE 40×5', env: 'valley', cars: 1,
    a: { method: 'mppi', samples: 200, ais_iterations: 1, file: 'lesson-2d-mppi-200' },
    b: { method: 'ce', samples: 40, ais_iterations: 5, file: 'lesson-2d-ce-40x5' } },
  { id: 'cars4-750', watch: 'the Speed curve and the Laps row: CE’s five adapted batches keep all four of its cars on a clean, fast line (mean speed {mean:b:mean_speed} against {mean:a:mean_speed} m/s over the measured seeds); MPPI’s single cloud of 750 samples over 8 action channels crawls, and on some seeds one of its cars slides past |β| = 45°. On this seed CE finishes 2 laps at {seed:b:lap_2_time} s; MPPI has {seed:a:laps} lap at the {seed:a:steps}-step cap.', title: '4 cars at 750: MPPI 750 vs CE 150×5', env: 'car-racing', cars: 4,
    a: { method: 'mppi', samples: 750, ais_iterations: 1, file: 'cars4-750-mppi-750' },
    b: { method: 'ce', samples: 150, ais_iterations: 5, file: 'cars4-750-ce-150x5' }, lambdaTest: true },
  { id: 'car1-starved', watch: 'the lap times and the reward curve: with 150 rollouts per step, CMA-ES’s three adapted batches find a faster line than MPPI’s single batch, and the two cars drift apart lap by lap. Pause and drag AIS iteration: each batch is drawn from the proposal CMA-ES adapted to the previous batch’s best samples (the inspector gives each batch’s ±1σ band and how far its mean moved).', title: '1 starved car: MPPI 150 vs CMA-ES 50×3', env: 'car-racing', cars: 1,
    a: { method: 'mppi', samples: 150, ais_iterations: 1, file: 'car1-starved-mppi-150' },
    b: { method: 'cma', samples: 50, ais_iterations: 3, file: 'car1-starved-cma-50x3' } },
  { id: 'mountain-car-40', watch: 'the position curve: both rock back and forth to build up speed; with the same 40 rollouts per step CE 20×2 reaches the goal in fewer steps on average (the typical seed shows a small gap; some seeds show none).', title: 'MountainCar at 40: MPPI 40 vs CE 20×2', env: 'mountain-car', cars: 1,
    a: { method: 'mppi', samples: 40, ais_iterations: 1, file: 'mountain-car-40-mppi' },
    b: { method: 'ce', samples: 20, ais_iterations: 2, file: 'mountain-car-40-ce-20x2' } },
  { id: 'cars4-split', watch: 'the same method and budget split two ways: 150×5 keeps all four cars clean and fast; 375×2, with a single adaptation step, keeps them clean too but far slower (see the Lap times row): none of its races finishes 2 laps within the 2500-step cap.', title: '4 cars, CE at 750, two splits: 375×2 vs 150×5', env: 'car-racing', cars: 4,
    a: { method: 'ce', samples: 375, ais_iterations: 2, file: 'cars4-750-ce-375x2' },
    b: { method: 'ce', samples: 150, ais_iterations: 5, file: 'cars4-750-ce-150x5' } },
  { id: 'car1-1125', watch: 'the lap times: with 1125 rollouts per step both cars drive the same line to within a few tenths of a second, and the measured 2-lap times tie; only the reward per step (speed minus distance from the centre line) is slightly higher for CE, by about 0.3 of 47. At this generous budget adapting buys almost nothing.', title: '1 car at 1125: MPPI 1125 vs CE 375×3', env: 'car-racing', cars: 1,
    a: { method: 'mppi', samples: 1125, ais_iterations: 1, file: 'car1-1125-mppi-1125' },
    b: { method: 'ce', samples: 375, ais_iterations: 3, file: 'car1-1125-ce-375x3' } },
  { id: 'cart-pole-taps', watch: 'the θ strips and B’s “stopped early”: with α = 1 a sampled future’s cost is minus the steps its pole stays up, so any two futures that both stay up cost the same. Whenever CE’s 4 best futures stay up, its elites agree to within 0.01 and it stops after its first batch, planning from 20 futures where MPPI weighs 100. Three taps on the pole (steps 50, 100 and 150) disturb both. On this seed MPPI earns {seed:a:total_reward} and CE {seed:b:total_reward} of 200; the difference is in how often CE falls short (Measured).', title: 'CartPole, tapped: MPPI 100 vs CE 20×5 (MPOPI loses)', env: 'cart-pole', cars: 1,
    disturb: '50:kick:10,100:kick:-10,150:kick:10',
    a: { method: 'mppi', samples: 100, ais_iterations: 1, file: 'cart-pole-taps-mppi-100' },
    b: { method: 'ce', samples: 20, ais_iterations: 5, file: 'cart-pole-taps-ce-20x5' } },
];

// The scenario the page opens on: the clearest measured difference that runs in real time on a
// 2-core machine; its completions come from its result lines, its speed from
// results/speed/cars4-750.json (scripts/page-speed.mjs in headless Chromium), never typed.
const DEFAULT = 'cars4-750';
/** The default's reason, once its numbers are built. @param {any} numbers */
const defaultWhy = (numbers) => {
  const speed = PAGE_SPEED[DEFAULT];
  const rate = Math.min(speed.steps_per_s.a, speed.steps_per_s.b);
  return `: the clearest measured difference (${numbers.completed.a[0]}/${numbers.n} against ${numbers.completed.b[0]}/${numbers.n} clean 2-lap finishes) `
    + `that runs in real time on ${speed.cores} cores (headless Chromium: about ${rate.toFixed(0)} steps/s per side as fast as it goes, where real time is 10; \`${speed.command}\`)`;
};

/** A side in a few characters: the method's short name and K (× L). @param {PresetSide} s */
const short = (s) => `${method(s.method).short} ${adapts(s.method) ? `${s.samples}×${s.ais_iterations}` : s.samples}`;

/** @param {string} name @returns {Measured|null} */
function read(name) {
  const file = path.join(DIR, `${name}.jsonl`);
  if (!fs.existsSync(file)) return null;
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const summary = lines[lines.length - 1];
  if (summary.type !== 'summary') return null;
  return { trials: lines.filter((l) => l.type === 'trial'), summary };
}

/** @param {Preset} p @param {PresetSide} s @param {number} n */
function cli(p, s, n) {
  const parts = ['mpopi run', `--env ${p.env}`];
  if (world(p.env).cars) parts.push(`--cars ${p.cars}`);
  parts.push(`--planner ${s.method}`, `--samples ${s.samples}`);
  if (adapts(s.method)) parts.push(`--iterations ${s.ais_iterations}`);
  parts.push(`--trials ${n}`, '--seed 1');
  if (p.disturb) parts.push(`--disturb ${p.disturb}`);
  parts.push('--json');
  return parts.join(' ');
}

/** Wilson 95 % interval of k successes in n. @param {number} k @param {number} n @returns {[number, number]} */
export function wilson(k, n, z = 1.96) {
  if (n === 0) return [0, 1];
  const p = k / n, d = 1 + (z * z) / n;
  const c = (p + (z * z) / (2 * n)) / d, h = (z * Math.sqrt((p * (1 - p)) / n + (z * z) / (4 * n * n))) / d;
  return [Math.max(0, c - h), Math.min(1, c + h)];
}

/** @param {number[]} x @param {number[]} y */
const overlap = (x, y) => x[0] <= y[1] && y[0] <= x[1];
/** @param {number} v @param {number} d */
const num = (v, d) => Number(v.toFixed(d));
/** @param {any} sum @param {string} key @returns {Stat|null} */
const stat = (sum, key) => (sum[key] && sum[key].n ? { n: sum[key].n, mean: sum[key].mean, lo: sum[key].ci95_low, hi: sum[key].ci95_high } : null);
/** @param {Stat} s @param {number} d */
const iv = (s, d) => `${s.mean.toFixed(d)} [${s.lo.toFixed(d)}, ${s.hi.toFixed(d)}]`;

/** Compares one mean outcome. `better`: 'low' or 'high'.
 *  @param {Measured} A @param {Measured} B @param {string} key
 *  @param {{ what: string, unit: string, digits: number, better: 'low'|'high' }} how @returns {Comparison|null} */
function compare(A, B, key, { what, unit, digits, better }) {
  const a = stat(A.summary, key), b = stat(B.summary, key);
  if (!a || !b) return null;
  const tie = overlap([a.lo, a.hi], [b.lo, b.hi]);
  const winner = tie ? null : (better === 'low' ? (a.mean < b.mean ? 'a' : 'b') : (a.mean > b.mean ? 'a' : 'b'));
  return { key, a, b, winner, what, unit, digits };
}

/** The 2-lap time when both sides finished 2 laps at least twice, else the first lap's time.
 *  @param {Measured} A @param {Measured} B */
function lapsCompare(A, B) {
  const two = [A, B].every((X) => X.summary.lap_2_time && X.summary.lap_2_time.n >= 2);
  return two ? compare(A, B, 'lap_2_time', { what: '2 laps', unit: ' s', digits: 1, better: 'low' })
    : compare(A, B, 'lap_1_time', { what: 'lap 1', unit: ' s', digits: 1, better: 'low' });
}

/** How the trials of a side that did not succeed ended (car racing), e.g. "4 stopped by |β| > 45°".
 *  @param {Measured} X @param {boolean} car @param {boolean} balance */
function failures(X, car, balance = false) {
  const bad = X.trials.filter((t) => !t.success);
  if (!bad.length) return null;
  if (balance) {
    const at = bad.map((t) => t.failed_at_step).sort((x, y) => x - y), rail = bad.filter((t) => t.cart_off_rail).length;
    const how = [bad.length - rail && `${bad.length - rail} with the pole past 12°`, rail && `${rail} with the cart off the rail`].filter(Boolean).join(', ');
    return `${bad.length} failed after ${at[0]} to ${at[at.length - 1]} steps (${how})`;
  }
  if (!car) return `${bad.length} without the goal by the episode cap`;
  const beta = bad.filter((t) => t.beta_violations > 0).length;
  const track = bad.filter((t) => t.beta_violations === 0 && t.track_violations > 0).length;
  const coll = bad.filter((t) => t.beta_violations === 0 && t.track_violations === 0 && t.collision_violations > 0).length;
  const slow = bad.length - beta - track - coll;
  const parts = [];
  if (beta) parts.push(`${beta} with a car past |β| = 45°`);
  if (track) parts.push(`${track} with a car off the track`);
  if (coll) parts.push(`${coll} with cars within 4 m`);
  if (slow) parts.push(`${slow} clean but short of 2 laps at the episode cap`);
  return parts.join(', ');
}

/** Fills {mean:SIDE:FIELD} (the measured mean) and {seed:SIDE:FIELD} (the start seed's value);
 *  the field `cost` is −total_reward (the 2-D lesson's episode cost).
 *  @param {string} text @param {Measured} A @param {Measured} B @param {any} pick */
function fill(text, A, B, pick) {
  const lambdas = [...new Set([...A.trials, ...B.trials].map((t) => t.settings && t.settings.lambda))];
  if (text.includes('{lambda}') && (lambdas.length !== 1 || typeof lambdas[0] !== 'number')) throw new Error(`{lambda}: the two sides' trials ran at λ ${lambdas.join(', ')}, not one λ`);
  return text.replaceAll('{lambda}', String(lambdas[0])).replace(/\{(mean|seed):(a|b):(\w+)\}/g, (_, kind, side, field) => {
    const key = field === 'cost' ? 'total_reward' : field;
    const raw = kind === 'mean' ? (side === 'a' ? A : B).summary[key].mean : pick[side][key];
    const v = field === 'cost' ? -raw : raw;
    return Number.isInteger(v) ? String(v) : v.toFixed(1);
  });
}

/** The 2-D lesson's episode cost (−total reward; lower is better). @param {Measured} A @param {Measured} B @returns {Comparison|null} */
function costCompare(A, B) {
  const c = compare(A, B, 'total_reward', { what: 'episode cost', unit: '', digits: 1, better: 'high' });
  if (!c) return null;
  /** @param {Stat} s @returns {Stat} */
  const neg = (s) => ({ n: s.n, mean: -s.mean, lo: -s.hi, hi: -s.lo });
  return { ...c, key: 'cost', a: neg(c.a), b: neg(c.b) };
}

/** The mean cost with its 95 % interval of a list of episode costs. @param {number[]} xs @returns {Stat} */
function costStat(xs) {
  const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
  const sd = Math.sqrt(xs.reduce((a, x) => a + (x - mean) ** 2, 0) / (xs.length - 1));
  const h = (1.96 * sd) / Math.sqrt(xs.length);
  return { n: xs.length, mean, lo: mean - h, hi: mean + h };
}

/** The lesson's λ test (results/lesson-lambda: MPPI 200 and 400 and every MPOPI method at 40×5,
 *  at every λ of the grid, and every λ_ais for the methods that read it; 1000 seeds a cell):
 *  one row per method, split and λ_ais with its cost at each λ, and each method's own best.
 *  @returns {{ n: number, lambdas: number[], rows: { method: string, samples: number, ais_iterations: number, lambda_ais: number|null, cost: [number, number, number][] }[] }|null} */
function lessonLambda() {
  const file = path.join(ROOT, 'results', 'lesson-lambda', 'trials.jsonl');
  if (!fs.existsSync(file)) return null;
  /** @type {Map<string, { method: string, samples: number, ais_iterations: number, lambda_ais: number|null, by: Map<number, number[]> }>} */
  const rows = new Map();
  for (const line of fs.readFileSync(file, 'utf8').split('\n')) {
    if (!line) continue;
    const t = JSON.parse(line), s = t.settings;
    const reads = method(s.method).params.includes('lambda_ais');
    const key = `${s.method} ${s.samples}x${s.ais_iterations} ${reads ? s.lambda_ais : ''}`;
    if (!rows.has(key)) rows.set(key, { method: s.method, samples: s.samples, ais_iterations: s.ais_iterations, lambda_ais: reads ? s.lambda_ais : null, by: new Map() });
    const by = /** @type {any} */ (rows.get(key)).by;
    if (!by.has(s.lambda)) by.set(s.lambda, []);
    by.get(s.lambda).push(-t.total_reward);
  }
  const lambdas = [...new Set([...rows.values()].flatMap((r) => [...r.by.keys()]))].sort((x, y) => x - y);
  const out = [...rows.values()].map((r) => ({
    method: r.method, samples: r.samples, ais_iterations: r.ais_iterations, lambda_ais: r.lambda_ais,
    cost: lambdas.map((l) => { const c = costStat(/** @type {number[]} */ (r.by.get(l))); return /** @type {[number, number, number]} */ ([num(c.mean, 6), num(c.lo, 6), num(c.hi, 6)]); }),
  }));
  const n = Math.min(...[...rows.values()].flatMap((r) => [...r.by.values()].map((x) => x.length)));
  return { n, lambdas, rows: out };
}
const LAMBDA = lessonLambda();
// The page's speeds, as scripts/page-speed.mjs measured them in Chromium (never typed by hand):
// results/speed/SCENARIO.json for the default race and the live MuJoCo scenarios.
const PAGE_SPEED = Object.fromEntries(['cars4-750', 'half-cheetah-live', 'ant-live'].map((id) =>
  [id, JSON.parse(fs.readFileSync(path.join(ROOT, 'results', 'speed', `${id}.json`), 'utf8'))]));

/** Each method (and split) at its own cheapest (λ, λ_ais) of the λ test.
 *  @returns {{ method: string, samples: number, ais_iterations: number, lambda: number, lambda_ais: number|null, cost: [number, number, number] }[]} */
function ownBest() {
  if (!LAMBDA) return [];
  /** @type {Map<string, any>} */
  const best = new Map();
  for (const r of LAMBDA.rows) {
    r.cost.forEach((c, i) => {
      const key = `${r.method} ${r.samples}x${r.ais_iterations}`;
      const b = best.get(key);
      if (!b || c[0] < b.cost[0]) best.set(key, { method: r.method, samples: r.samples, ais_iterations: r.ais_iterations, lambda: LAMBDA.lambdas[i], lambda_ais: r.lambda_ais, cost: c });
    });
  }
  return [...best.values()];
}

/** The lesson's λ test in a sentence: each method at its own best λ against MPPI at its own best,
 *  a difference claimed only where the 95 % intervals are apart, and how far each cost moves over
 *  the λ grid. */
function lessonSweep() {
  if (!LAMBDA) return '';
  const best = ownBest();
  const label = (/** @type {any} */ b) => `${method(b.method).short} ${adapts(b.method) ? `${b.samples}×${b.ais_iterations}` : b.samples}`;
  const mppi = best.filter((b) => b.method === 'mppi').sort((x, y) => x.samples - y.samples);
  const [small, big] = [mppi[0], mppi[mppi.length - 1]];
  const others = best.filter((b) => b.method !== 'mppi');
  const cheaper = (/** @type {any} */ x, /** @type {any} */ y) => x.cost[2] < y.cost[1];
  const beatBig = others.filter((b) => cheaper(b, big)).map(label);
  const beatSmall = others.filter((b) => cheaper(b, small) && !cheaper(b, big)).map(label);
  const lose = others.filter((b) => cheaper(small, b)).map(label);
  const at = (/** @type {any} */ b) => `${label(b)} ${b.cost[0].toFixed(1)} (λ ${b.lambda}${b.lambda_ais != null ? `, λ_ais ${b.lambda_ais}` : ''})`;
  const span = (/** @type {any} */ b) => {
    const row = LAMBDA.rows.find((r) => r.method === b.method && r.samples === b.samples && r.lambda_ais === b.lambda_ais);
    const means = /** @type {any} */ (row).cost.map((/** @type {number[]} */ c) => c[0]);
    return `${label(b)} ${Math.min(...means).toFixed(0)}–${Math.max(...means).toFixed(0)}`;
  };
  const ce = others.find((b) => b.method === 'ce'), mu = others.find((b) => b.method === 'mu');
  return ` With each method at its own best λ on the λ test (results/lesson-lambda, ${LAMBDA.n} seeds a cell, λ from ${LAMBDA.lambdas[0]} to ${LAMBDA.lambdas[LAMBDA.lambdas.length - 1]}, λ_ais from 0.1 to 100 where read): ${[...mppi, ...others].map(at).join(', ')}.`
    + (beatBig.length ? ` ${beatBig.join(', ')} cost${beatBig.length === 1 ? 's' : ''} less than ${label(big)} at its best` : '')
    + (beatSmall.length ? `; ${beatSmall.join(', ')} less than ${label(small)}` : '')
    + (lose.length ? `; ${lose.join(', ')} cost more than a well-tuned ${label(small)} (intervals apart)` : '')
    + `. Over the λ grid the mean cost spans ${[small, mu, ce].filter(Boolean).map(span).join(', ')}: MPPI depends on λ far more than the MPOPI methods.`;
}

/** The default race at other λ (results/race-lambda: MPPI 750 and CE 150×5 with 4 cars at λ = 1,
 *  100 and 1000 on the scenario's seeds; λ = 10, the paper's, is the scenario's own measurement):
 *  per λ, each side's clean 2-lap finishes and, where both finish at least twice, their 2-lap
 *  times; a difference in times is claimed only where the 95 % intervals are apart.
 *  @param {Preset} p @param {Measured} A @param {Measured} B
 *  @returns {{ sentence: string, rows: { lambda: number, a: [number, number], b: [number, number], laps: { a: Stat|null, b: Stat|null } }[] }|null} */
function raceLambda(p, A, B) {
  const file = path.join(ROOT, 'results', 'race-lambda', 'trials.jsonl');
  if (!p.lambdaTest || !fs.existsSync(file)) return null;
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const seeds = new Set(A.trials.map((t) => t.seed));
  /** @param {any} t @param {PresetSide} side */
  const of = (t, side) => t.planner === side.method && t.samples === side.samples && t.ais_iterations === side.ais_iterations && seeds.has(t.seed);
  // λ of the scenario's own lines (older lines carry no settings: the world's default then).
  const own = /** @type {number} */ (A.trials[0].settings ? A.trials[0].settings.lambda : defaultSettings(p.env, p.a.method, p.cars).lambda);
  const lambdas = [...new Set([own, ...lines.map((t) => t.settings.lambda)])].sort((x, y) => x - y);
  /** @param {any[]} ts */
  const laps = (ts) => { const xs = ts.filter((t) => t.success).map((t) => t.lap_2_time); return xs.length >= 2 ? costStat(xs) : null; };
  const rows = lambdas.map((l) => {
    const a = l === own ? A.trials : lines.filter((t) => of(t, p.a) && t.settings.lambda === l);
    const b = l === own ? B.trials : lines.filter((t) => of(t, p.b) && t.settings.lambda === l);
    const count = (/** @type {any[]} */ ts) => /** @type {[number, number]} */ ([ts.filter((t) => t.success).length, ts.length]);
    return { lambda: l, a: count(a), b: count(b), laps: { a: laps(a), b: laps(b) } };
  });
  if (rows.some((r) => r.a[1] < seeds.size || r.b[1] < seeds.size)) return null; // not complete yet
  const part = (/** @type {any} */ r) => {
    let t = `λ = ${r.lambda}${r.lambda === own ? ' (the paper’s)' : ''}: ${r.a[0]}/${r.a[1]} vs ${r.b[0]}/${r.b[1]}`;
    if (r.laps.a && r.laps.b) {
      const apart = !overlap([r.laps.a.lo, r.laps.a.hi], [r.laps.b.lo, r.laps.b.hi]);
      t += `, 2 laps in ${r.laps.a.mean.toFixed(1)} s vs ${r.laps.b.mean.toFixed(1)} s${apart ? ` (${short(r.laps.a.mean < r.laps.b.mean ? p.a : p.b)} faster, intervals apart)` : ' (intervals overlap)'}`;
    } else if (r.laps.a || r.laps.b) {
      const [who, st] = r.laps.a ? [p.a, r.laps.a] : [p.b, r.laps.b];
      t += ` (${short(who)}: 2 laps in ${st.mean.toFixed(1)} s)`;
    }
    return t;
  };
  const holds = rows.filter((r) => r.a[0] === 0 && r.b[0] === r.b[1]).map((r) => r.lambda);
  const others = rows.filter((r) => !(r.a[0] === 0 && r.b[0] === r.b[1]));
  const sentence = ` The same ${seeds.size} seeds at other λ (results/race-lambda), clean 2-lap finishes ${short(p.a)} vs ${short(p.b)}: ${rows.map(part).join('; ')}.`
    + ` So ${A.trials.filter((t) => t.success).length}/${A.trials.length} against ${B.trials.filter((t) => t.success).length}/${B.trials.length} holds at λ = ${holds.join(', ')}`
    + (others.length ? `, not at λ = ${others.map((r) => `${r.lambda}, where ${short(p.a)} finishes ${r.a[0]}/${r.a[1]} and ${short(p.b)} ${r.b[0]}/${r.b[1]}`).join('; ')}` : '')
    + '.';
  return { sentence, rows };
}

/** The λ test as Markdown for docs/results.md (a table of cost against λ, each method's row at
 *  its own best λ_ais, then each method at its own best λ) and one sentence for the README;
 *  both are written between `<!-- lesson-lambda:begin -->` and `<!-- lesson-lambda:end -->`. */
function lessonMarkdown() {
  if (!LAMBDA) return null;
  const best = ownBest();
  const label = (/** @type {any} */ b) => `${method(b.method).short} ${adapts(b.method) ? `${b.samples}×${b.ais_iterations}` : b.samples}`;
  const rowOf = (/** @type {any} */ b) => /** @type {any} */ (LAMBDA.rows.find((r) => r.method === b.method && r.samples === b.samples && r.lambda_ais === b.lambda_ais));
  const pm = (/** @type {number[]} */ c) => `${c[0].toFixed(1)} ± ${(c[2] - c[0]).toFixed(1)}`;
  const head = best.map((b) => `${label(b)}${b.lambda_ais != null ? ` (λ_ais ${b.lambda_ais})` : ''}`);
  let docs = `| λ | ${head.join(' | ')} |\n|---:|${'---:|'.repeat(best.length)}\n`;
  LAMBDA.lambdas.forEach((l, i) => {
    docs += `| ${l} | ${best.map((b) => { const c = rowOf(b).cost[i]; return b.lambda === l ? `**${pm(c)}**` : pm(c); }).join(' | ')} |\n`;
  });
  docs += `\nEpisode cost, mean ± 1.96·SE over ${LAMBDA.n} seeds a cell (lower is better); **bold**: the method's own best λ. `
    + 'Each column is the method at its own best λ_ais (the full grid, every λ_ais, is in `results/lesson-lambda/report/report.md`).\n';
  const mppi = best.filter((b) => b.method === 'mppi').sort((x, y) => x.samples - y.samples);
  const small = mppi[0], big = mppi[mppi.length - 1];
  const mu = /** @type {any} */ (best.find((b) => b.method === 'mu')), ce = /** @type {any} */ (best.find((b) => b.method === 'ce'));
  const span = (/** @type {any} */ b) => { const m = rowOf(b).cost.map((/** @type {number[]} */ c) => c[0]); return `${Math.min(...m).toFixed(0)}–${Math.max(...m).toFixed(0)}`; };
  const readme = `with each method at its own best λ (${LAMBDA.n} seeds a cell, λ from ${LAMBDA.lambdas[0]} to ${LAMBDA.lambdas[LAMBDA.lambdas.length - 1]}), `
    + `${label(mu)} costs ${mu.cost[0].toFixed(1)} a trip against ${label(small)}'s ${small.cost[0].toFixed(1)} and ${label(big)}'s ${big.cost[0].toFixed(1)}, `
    + `while ${label(ce)} costs ${ce.cost[0].toFixed(1)}: here adapting the mean beats doubling MPPI's samples, and CE's refit does not beat a well-tuned MPPI. `
    + `Over the λ grid ${label(small)}'s cost spans ${span(small)}, ${label(mu)}'s ${span(mu)} and ${label(ce)}'s ${span(ce)}.`;
  return { docs, readme };
}

/** Replaces (or, with `check`, compares) the text between the lesson-lambda markers of a file.
 *  @param {string} file @param {string} text @param {boolean} check @param {string} [name] the markers' name
 *  @returns {boolean} whether it was up to date */
function splice(file, text, check, name = 'lesson-lambda') {
  const old = fs.readFileSync(file, 'utf8');
  const m = old.match(new RegExp(`(<!-- ${name}:begin -->\\n?)([\\s\\S]*?)(\\n?<!-- ${name}:end -->)`));
  if (!m) throw new Error(`${file}: no <!-- ${name}:begin --> … <!-- ${name}:end --> markers`);
  if (m[2] === text) return true;
  if (!check) fs.writeFileSync(file, old.replace(m[0], `${m[1]}${text}${m[3]}`));
  return false;
}

/** @param {Preset} p @returns {any} */
function build(p) {
  const A = read(p.a.file), B = read(p.b.file);
  if (!A || !B) return { ...p, missing: [!A && p.a.file, !B && p.b.file].filter(Boolean) };
  const n = Math.min(A.trials.length, B.trials.length);
  // The races of cars are judged by their laps, the MountainCar hill by its goal, the 2-D
  // lesson by the cost of the whole trip and its hops.
  const car = !!world(p.env).cars;
  const lesson = world(p.env).layout === 'lesson', balance = world(p.env).layout === 'balance';
  const ka = A.trials.filter((t) => t.success).length, kb = B.trials.filter((t) => t.success).length;
  const wa = wilson(ka, A.trials.length), wb = wilson(kb, B.trials.length);
  const successTie = overlap(wa, wb);
  const parts = [];
  /** @type {('a'|'b')[]} */
  const claims = [];
  const what = car ? 'clean 2-lap finishes' : lesson ? 'flag reached' : balance ? 'balanced to the end' : 'goal reached';
  const countText = `${what} ${ka}/${A.trials.length} vs ${kb}/${B.trials.length}`;
  if (ka === A.trials.length && kb === B.trials.length) parts.push(`${countText} (both every time)`);
  else if (successTie) parts.push(`${countText} (Wilson 95 % intervals overlap: not distinguishable)`);
  else { /** @type {'a'|'b'} */ const w = ka > kb ? 'a' : 'b'; claims.push(w); parts.push(`${countText} (${short(p[w])} better; Wilson 95 % intervals apart)`); }
  const cmps = car
    ? [lapsCompare(A, B),
       compare(A, B, 'reward_per_step', { what: 'reward/step', unit: '', digits: 2, better: 'high' })]
    : lesson ? [costCompare(A, B), compare(A, B, 'steps', { what: 'hops', unit: '', digits: 2, better: 'low' })]
    : balance ? [compare(A, B, 'total_reward', { what: 'steps upright', unit: '', digits: 1, better: 'high' })]
    : [compare(A, B, 'steps_to_goal', { what: 'steps to the goal', unit: '', digits: 1, better: 'low' })];
  for (const c of /** @type {Comparison[]} */ (cmps.filter(Boolean))) {
    const nn = c.a.n === n && c.b.n === n ? '' : ` over ${c.a.n} and ${c.b.n} finished races`;
    parts.push(`${c.what} ${iv(c.a, c.digits)}${c.unit} vs ${iv(c.b, c.digits)}${c.unit}${nn} (${c.winner ? `${short(p[c.winner])} better` : 'tie'})`);
    if (c.winner) claims.push(c.winner);
  }
  const verdict = claims.length === 0 ? 'tie' : claims.every((c) => c === claims[0]) ? claims[0] : 'mixed';
  // Small: the only difference is in reward per step, by under 2 % (finishes and lap times tie).
  const reward = car ? cmps[1] : null;
  const small = car && claims.length === 1 && reward && reward.winner === verdict
    && Math.abs(reward.a.mean - reward.b.mean) < 0.02 * Math.abs(reward.a.mean);
  const strength = verdict === 'a' || verdict === 'b' ? (small ? 'small' : 'clear') : verdict;
  const head = verdict === 'tie' ? `A tie: no difference the 95 % intervals show at n = ${n}`
    : verdict === 'mixed' ? `Mixed: each side is better on some outcome`
    : small ? `A near tie: equal finishes and lap times; ${short(p[verdict])} is ahead only on reward per step, and only slightly`
    : `${short(p[verdict])} does better than ${short(p[verdict === 'a' ? 'b' : 'a'])}`;
  const fails = /** @type {['a'|'b', string|null][]} */ ([['a', failures(A, car, balance)], ['b', failures(B, car, balance)]]).filter(([, f]) => f);
  if (fails.length) parts.push(`not successful: ${fails.map(([id, f]) => `${short(p[id])} ${f}`).join('; ')}`);
  const race = raceLambda(p, A, B);
  const sentence = `${head}. ${short(p.a)} vs ${short(p.b)}, ${n} seeds each, mean [95 % interval]: ${parts.join('; ')}.${lesson ? lessonSweep() : ''}${race ? race.sentence : ''}`;

  // The typical seed: paired difference in the main outcome closest to its median.
  const main = car || balance ? (ka !== kb && !successTie ? 'success' : car ? 'lap_2_time' : 'total_reward') : lesson ? 'cost' : 'steps_to_goal';
  const value = (/** @type {any} */ t) => (main === 'success' ? (t.success ? 1 : 0) : main === 'cost' ? -t.total_reward : t[main] ?? 1e9);
  const bySeed = new Map(B.trials.map((t) => [t.seed, t]));
  const diffs = A.trials.filter((t) => bySeed.has(t.seed)).map((t) => ({ seed: t.seed, d: value(t) - value(bySeed.get(t.seed)), a: t, b: bySeed.get(t.seed) }));
  const sorted = diffs.map((x) => x.d).sort((x, y) => x - y);
  const med = sorted.length % 2 ? sorted[(sorted.length - 1) / 2] : 0.5 * (sorted[sorted.length / 2 - 1] + sorted[sorted.length / 2]);
  // Ties (e.g. every seed has the same completion difference) go to the seed whose reward-per-step
  // difference is closest to its median.
  const rd = diffs.map((x) => x.a.reward_per_step - x.b.reward_per_step).sort((x, y) => x - y);
  const rmed = rd.length % 2 ? rd[(rd.length - 1) / 2] : 0.5 * (rd[rd.length / 2 - 1] + rd[rd.length / 2]);
  const score = (/** @type {any} */ x) => [Math.abs(x.d - med), Math.abs(x.a.reward_per_step - x.b.reward_per_step - rmed)];
  const pick = diffs.reduce((/** @type {any} */ best, x) => { const [s1, s2] = score(x), [b1, b2] = score(best); return s1 < b1 - 1e-12 || (Math.abs(s1 - b1) <= 1e-12 && s2 < b2) ? x : best; }, diffs[0]);
  const outcome = (/** @type {any} */ t) => (lesson ? `${t.steps} hops costing ${(-t.total_reward).toFixed(1)}` : balance ? (t.success ? `balanced, ${t.total_reward} of 200` : `${t.cart_off_rail ? 'off the rail' : 'fell'} after ${t.failed_at_step} steps`) : car ? (t.lap_2_time != null ? `${t.lap_2_time.toFixed(1)} s for 2 laps${t.success ? '' : ', with violations'}` : `${t.laps} lap${t.laps === 1 ? '' : 's'}${t.beta_violations || t.track_violations || t.collision_violations ? ', with violations' : ''} in ${t.steps} steps`)
    : (t.reached_goal || t.success ? `goal in ${t.steps_to_goal} steps` : 'no goal'));
  const tied = diffs.filter((x) => Math.abs(x.d - med) <= 1e-12).length > 1;
  const seedNote = `Start seed ${pick.seed} shows the typical outcome (the median paired difference in ${main === 'success' ? 'completion' : main === 'cost' ? 'episode cost' : main.replaceAll('_', ' ').replace('lap 2 time', '2-lap time')}${tied ? ', then in reward per step' : ''}): ${short(p.a)} ${outcome(pick.a)}, ${short(p.b)} ${outcome(pick.b)}.`;

  /** @type {Record<string, any>} */
  const numbers = {
    n, completed: { a: [ka, A.trials.length], b: [kb, B.trials.length] },
    wilson: { a: wa.map((x) => num(x, 3)), b: wb.map((x) => num(x, 3)) },
  };
  for (const c of /** @type {Comparison[]} */ (cmps.filter(Boolean))) numbers[c.key] = { a: [num(c.a.mean, 3), num(c.a.lo, 3), num(c.a.hi, 3)], b: [num(c.b.mean, 3), num(c.b.lo, 3), num(c.b.hi, 3)], winner: c.winner };
  return {
    id: p.id, title: p.title, watch: fill(p.watch, A, B, pick), env: p.env, cars: p.cars, seed: pick.seed, verdict, strength,
    ...(p.disturb ? { disturb: p.disturb } : {}),
    a: { method: p.a.method, samples: p.a.samples, ais_iterations: p.a.ais_iterations },
    b: { method: p.b.method, samples: p.b.samples, ais_iterations: p.b.ais_iterations },
    sentence, seedNote, numbers,
    commands: [cli(p, p.a, A.trials.length), cli(p, p.b, B.trials.length)],
    files: [`results/scenarios/${p.a.file}.jsonl`, `results/scenarios/${p.b.file}.jsonl`, ...(race ? ['results/race-lambda/trials.jsonl'] : [])],
    ...(race ? { raceLambda: race.sentence } : {}),
  };
}

const built = PRESETS.map(build);
const text = `// @ts-check
// GENERATED by scripts/scenario-texts.mjs from results/scenarios/*.jsonl — do not edit by hand.
// The page's scenario presets: each sets env, cars, both planners (other fields: the reference
// defaults) and a start seed, and says what the measured statistics show (n seeds, mean with its
// 95 % interval mean ± 1.96·SE, completion counts with Wilson 95 % intervals) and which
// \`mpopi run\` commands measured it. A difference is claimed only where the intervals are apart.
// \`verdict\`: 'a' or 'b' (that side wins every outcome that differs), 'mixed', or 'tie';
// \`strength\`: 'small' when a win is only in reward per step by under 2 %, else 'clear' (or the verdict).
export const SCENARIOS = ${JSON.stringify(built.filter((p) => !p.missing).map(({ raceLambda: _, ...p }) => p), null, 2)};

/** The scenario the page opens on${defaultWhy(built.find((p) => p.id === DEFAULT)?.numbers)}. */
export const DEFAULT_SCENARIO = '${built.some((p) => p.id === DEFAULT && !p.missing) ? DEFAULT : built.find((p) => !p.missing).id}';

/** The 2-D lesson's λ test (results/lesson-lambda): every λ of the grid, and one row per method,
 *  split and λ_ais (null: the method does not read it) with the episode cost [mean, low, high]
 *  (95 % interval) at each λ over n seeds; the lesson draws the rows of its two sides. */
export const LESSON_LAMBDA = ${JSON.stringify(LAMBDA)};

/** Control steps per second per side of the default race and the live MuJoCo races, measured
 *  in the page by scripts/page-speed.mjs (results/speed/SCENARIO.json, each with its command). */
export const PAGE_SPEED = ${JSON.stringify(PAGE_SPEED)};
`;
for (const p of built) {
  if (p.missing) { console.log(`${p.id}: MISSING ${p.missing.join(', ')}`); continue; }
  console.log(`${p.id} (seed ${p.seed}, verdict ${p.verdict}): ${p.sentence}\n  ${p.seedNote}\n  ${JSON.stringify(p.numbers)}`);
}
const md = lessonMarkdown();
const check = process.argv.includes('--check');
const race = built.map((/** @type {any} */ p) => p.raceLambda).find(Boolean);
const docsFresh = [
  !md || splice(path.join(ROOT, 'docs', 'results.md'), md.docs, check),
  !md || splice(path.join(ROOT, 'README.md'), md.readme, check),
  !race || splice(path.join(ROOT, 'README.md'), race.trim(), check, 'race-lambda'),
  !race || splice(path.join(ROOT, 'docs', 'results.md'), race.trim(), check, 'race-lambda'),
].every(Boolean);
if (check) {
  const old = fs.existsSync(OUT) ? fs.readFileSync(OUT, 'utf8') : '';
  if (old !== text) { console.error(`${OUT} is out of date: run node scripts/scenario-texts.mjs`); process.exit(1); }
  if (!docsFresh) { console.error('the λ tests in README.md or docs/results.md are out of date: run node scripts/scenario-texts.mjs'); process.exit(1); }
} else {
  fs.writeFileSync(OUT, text);
  console.log(`wrote ${path.relative(ROOT, OUT)}`);
}
