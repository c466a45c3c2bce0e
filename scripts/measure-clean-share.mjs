#!/usr/bin/env node
// @ts-check
// The running chart "Penalty-free samples" of the default race, measured with the page's own wasm
// build in node over several seeds (none picked for a picture): for each seed, the mean over the
// first STEPS control steps of the share of samples whose rollout met no penalty, in A's one
// batch (MPPI 750) and in B's first and last batch (CE 150×5), then the mean over seeds and the
// seeds' range. The steady difference the page's chart shows is this one.
//   node scripts/measure-clean-share.mjs [STEPS] [FIRST_SEED] [SEEDS]   # default 100 1 5
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import init, * as wasm from '../www/pkg/mpopi.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
await init({ module_or_path: fs.readFileSync(path.join(ROOT, 'www', 'pkg', 'mpopi_bg.wasm')) });
const STEPS = Number(process.argv[2] || 100), FIRST = Number(process.argv[3] || 1), SEEDS = Number(process.argv[4] || 5);

/** @param {string} method @param {number} samples @param {number} l @param {number} seed */
const side = (method, samples, l, seed) =>
  new wasm.Controller({ env: 'car-racing', cars: 4, seed: String(seed), planner: { method, samples, ais_iterations: l } });
const mean = (/** @type {number[]} */ x) => x.reduce((p, q) => p + q, 0) / x.length;

/** @type {{ seed: number, a: number, first: number, last: number, steps: number }[]} */
const rows = [];
for (let seed = FIRST; seed < FIRST + SEEDS; seed++) {
  const A = side('mppi', 750, 1, seed), B = side('ce', 150, 5, seed);
  /** @type {{ a: number[], first: number[], last: number[] }} */
  const share = { a: [], first: [], last: [] };
  for (let s = 0; s < STEPS && !A.done() && !B.done(); s++) {
    A.step();
    B.step();
    const a = /** @type {import('../www/protocol.js').Batches} */ (A.batches());
    const b = /** @type {import('../www/protocol.js').Batches} */ (B.batches());
    share.a.push(a.clean[0] / a.samples[0]);
    share.first.push(b.clean[0] / b.samples[0]);
    const l = b.samples.length - 1;
    share.last.push(b.clean[l] / b.samples[l]);
  }
  rows.push({ seed, a: mean(share.a), first: mean(share.first), last: mean(share.last), steps: share.a.length });
  A.free(); B.free();
}
const pct = (/** @type {number} */ x) => `${(100 * x).toFixed(1)} %`;
console.log(`default race (4 cars, MPPI 750 vs CE 150×5), ${STEPS} steps, seeds ${FIRST}–${FIRST + SEEDS - 1}, wasm in node ${process.version}`);
console.log('| seed | steps | A: MPPI’s batch | B: first batch (ℓ = 0) | B: last batch |\n|---:|---:|---:|---:|---:|');
for (const r of rows) console.log(`| ${r.seed} | ${r.steps} | ${pct(r.a)} | ${pct(r.first)} | ${pct(r.last)} |`);
const col = (/** @type {'a'|'first'|'last'} */ k) => rows.map((r) => r[k]);
const span = (/** @type {'a'|'first'|'last'} */ k) => `${pct(mean(col(k)))} (seeds ${pct(Math.min(...col(k)))}–${pct(Math.max(...col(k)))})`;
console.log(`mean over seeds: A ${span('a')}; B first ${span('first')}; B last ${span('last')}`);
console.log(`B's last batch cleaner than A's batch on ${rows.filter((r) => r.last > r.a).length} of ${rows.length} seeds`);
