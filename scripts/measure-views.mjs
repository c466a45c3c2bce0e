#!/usr/bin/env node
// @ts-check
// Figures of the page's inspector views, measured with the page's own wasm build in node:
//  1. the lens's cost: rolling out its 24 × 24 grid of sequences from a paused 4-car step,
//     against the control step itself (both timed here, one after another, on one thread);
//  2. the cost-per-batch chart over the default race: for both sides, each batch's share of
//     samples that met no penalty, its median and best cost above the side's best, over the
//     first STEPS control steps (default 100), as means over the steps.
//   node scripts/measure-views.mjs [STEPS]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import init, * as wasm from '../www/pkg/mpopi.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
await init({ module_or_path: fs.readFileSync(path.join(ROOT, 'www', 'pkg', 'mpopi_bg.wasm')) });
const STEPS = Number(process.argv[2] || 100);

// The default race: 4 cars, MPPI 750 against CE 150×5, seed 6 (www/scenarios.js).
const side = (/** @type {string} */ method, /** @type {number} */ samples, /** @type {number} */ l) =>
  new wasm.Controller({ env: 'car-racing', cars: 4, seed: '6', planner: { method, samples, ais_iterations: l } });
const A = side('mppi', 750, 1), B = side('ce', 150, 5);

/** @type {{ a: number[][], b: number[][] }} per batch: clean shares */
const clean = { a: [], b: [] };
/** @type {{ a: number[][], b: number[][] }} per batch: log10(1 + median − best) */
const median = { a: [], b: [] };
const stepMs = [], lensMs = [];
for (let s = 0; s < STEPS; s++) {
  for (const [id, c] of /** @type {const} */ ([['a', A], ['b', B]])) {
    const t0 = performance.now();
    c.step();
    const t1 = performance.now();
    if (id === 'b') stepMs.push(t1 - t0);
    const b = /** @type {import('../www/protocol.js').Batches} */ (c.batches());
    const best = Math.min(...b.best);
    for (let l = 0; l < b.best.length; l++) {
      (clean[id][l] ||= []).push(b.clean[l] / b.samples[l]);
      (median[id][l] ||= []).push(Math.log10(1 + b.median[l] - best));
    }
    if (id === 'b' && s % 10 === 9) {
      const t2 = performance.now();
      c.lens(null, 24, undefined);
      lensMs.push(performance.now() - t2);
    }
  }
}
const mean = (/** @type {number[]} */ x) => x.reduce((p, q) => p + q, 0) / x.length;
const sorted = (/** @type {number[]} */ x) => [...x].sort((p, q) => p - q);
const med = (/** @type {number[]} */ x) => sorted(x)[Math.floor(x.length / 2)];
console.log(`default race (4 cars, MPPI 750 vs CE 150×5, seed 6), ${STEPS} steps, wasm in node ${process.version}`);
for (const id of /** @type {const} */ (['a', 'b'])) {
  const rows = clean[id].map((c, l) => `ℓ${l}: clean ${(100 * mean(c)).toFixed(1)} % (steps ${c.length}), median ${(10 ** mean(median[id][l]) - 1).toFixed(0)} above best (geometric)`);
  console.log(`${id.toUpperCase()}: ${rows.join(' | ')}`);
}
const later = clean.b.slice(1).map((c) => c.filter((x, s) => x > clean.b[0][s]).length);
console.log(`B: steps where batch ℓ beats ℓ0 on the clean share: ${later.map((n, l) => `ℓ${l + 1} ${n}/${clean.b[0].length}`).join(', ')}`);
console.log(`B's last batch cleaner than A's one batch in ${clean.b[clean.b.length - 1].filter((x, s) => x > clean.a[0][s]).length} of ${clean.a[0].length} steps`);
console.log(`lens, 24 × 24 grid of B's 4-car step: median ${med(lensMs).toFixed(1)} ms against a control step's median ${med(stepMs).toFixed(1)} ms: ${(med(lensMs) / med(stepMs)).toFixed(2)} steps' time (${lensMs.length} lenses)`);
A.free(); B.free();
