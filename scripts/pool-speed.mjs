#!/usr/bin/env node
// @ts-check
// Measures the rollout pool in headless Chromium: one side's own worker (www/worker.js, the
// page's code) plans alone, with no page drawing beside it, for pools of 1, 2, … workers, and
// what the pool's rule measured (batches sent out, the overhead of a pooled batch). The first
// third of the steps is left out: a new worker's wasm (MuJoCo's most) runs V8's baseline code
// until its hot functions are compiled to optimized code, over its first batches. Writes results/speed/pool.json, from which the figures
// the docs state are read: --write also rewrites docs/performance.md's section (pool-table.mjs).
//   node scripts/pool-speed.mjs [steps] [--write] [--only=TEXT]   (--only: the runs whose name has TEXT)
import fs from 'node:fs';
import path from 'node:path';
import { ROOT, openBrowser, baseUrl } from '../tests/browser/helpers.mjs';
import { poolSection } from './pool-table.mjs';

const STEPS = Number(process.argv.find((a) => /^\d+$/.test(a)) || 12);
const WRITE = process.argv.includes('--write');
const ONLY = process.argv.find((a) => a.startsWith('--only='))?.slice(7);
// The runs: a world's configuration (the Controller's, as the page builds it) and the pools.
const RUNS = [
  { name: 'car-racing, 4 cars, MPPI 1536', config: { env: 'car-racing', cars: 4, seed: '1', planner: { method: 'mppi', samples: 1536 } } },
  { name: 'car-racing, 4 cars, CE 150×5', config: { env: 'car-racing', cars: 4, seed: '1', planner: { method: 'ce', samples: 150, ais_iterations: 5 } } },
  { name: '2-D lesson, MPPI 2048', config: { env: 'valley', cars: 1, seed: '1', planner: { method: 'mppi', samples: 2048 } } },
  { name: 'HalfCheetah, MPPI 250', config: { env: 'half-cheetah', cars: 1, seed: '1', planner: { method: 'mppi', samples: 250 } } },
  { name: 'HalfCheetah, CE 50×5', config: { env: 'half-cheetah', cars: 1, seed: '1', planner: { method: 'ce', samples: 50, ais_iterations: 5 } } },
  { name: 'Ant, MPPI 250', config: { env: 'ant', cars: 1, seed: '1', planner: { method: 'mppi', samples: 250 } }, steps: 12 },
];
const POOLS = [1, 2, 3];
if (ONLY && WRITE) throw new Error('--only measures some runs: it cannot --write the whole file');

const { context, close } = await openBrowser();
const page = await context.newPage();
await page.goto(`${await baseUrl()}/?paused=1`);
const cores = await page.evaluate(() => navigator.hardwareConcurrency);
/** @type {any[]} */
const rows = [];
for (const run of RUNS.filter((r) => !ONLY || r.name.includes(ONLY))) {
  for (const pool of POOLS) {
    // Steps of the side's worker alone: INIT with the pool, then RUN as fast as it goes.
    const r = await page.evaluate(async ({ config, pool, steps }) => {
      const w = new Worker(new URL('./worker.js', location.href), { type: 'module' });
      /** @type {number[]} */
      const ms = [];
      /** @type {any} */
      const info = {};
      /** @type {any} */
      let stats = null;
      const done = new Promise((resolve, reject) => {
        w.onmessage = (e) => {
          const m = e.data;
          if (m.type === 'error') reject(new Error(m.message));
          if (m.type === 'frame' && m.step > 0) { ms.push(m.msPerStep); stats = m.pool ?? null; }
          // Done at `steps`, or once the episode is over before (the lesson's flag).
          if ((m.type === 'frame' && m.step >= steps) || (m.type === 'state' && m.done)) resolve(undefined);
          if (m.type === 'ready') info.pool = m.info.pool;
          if (m.type === 'ready') w.postMessage({ type: 'run', seq: 1, speed: Infinity, limit: Infinity, until: steps });
        };
      });
      w.postMessage({ type: 'init', id: 'a', epoch: 1, config, pace_s: 0.1, pool });
      await done;
      w.terminate();
      return { ms, pool: info.pool, stats };
    }, { config: run.config, pool, steps: run.steps ?? STEPS });
    // The first third of the steps warms the workers up: left out.
    const warm = r.ms.slice(Math.ceil(r.ms.length / 3));
    if (r.pool.size !== pool) throw new Error(`asked for ${pool} workers, got ${JSON.stringify(r.pool)}`);
    const mean = warm.reduce((a, b) => a + b, 0) / warm.length;
    /** @type {any} */
    const row = { run: run.name, pool, ms_per_step: Number(mean.toFixed(1)), steps: warm.length };
    if (r.stats) {
      const st = r.stats;
      Object.assign(row, { batches_pooled: st.pooled, batches_kept: st.kept, overhead_ms: Number.isFinite(st.overhead_ms) ? Number(st.overhead_ms.toFixed(2)) : null });
    }
    rows.push(row);
    console.log(`${run.name}: pool ${pool}: ${mean.toFixed(1)} ms a step (${warm.length} steps)${r.stats ? `, ${JSON.stringify(r.stats)}` : ''}`);
  }
}
await close();
const out = { command: `node scripts/pool-speed.mjs ${STEPS} --write`, cores, date: new Date().toISOString().slice(0, 10), rows };
for (const run of RUNS.filter((r) => rows.some((x) => x.run === r.name))) {
  const one = rows.find((x) => x.run === run.name && x.pool === 1).ms_per_step;
  for (const x of rows.filter((x) => x.run === run.name)) x.speedup = Number((one / x.ms_per_step).toFixed(2));
}
console.log(JSON.stringify(out, null, 1));
if (WRITE) {
  fs.writeFileSync(path.join(ROOT, 'results', 'speed', 'pool.json'), `${JSON.stringify(out, null, 1)}\n`);
  const docs = path.join(ROOT, 'docs', 'performance.md');
  const text = fs.readFileSync(docs, 'utf8').replace(/(<!-- pool-speed:begin -->\n)[\s\S]*?(<!-- pool-speed:end -->)/, (_, a, b) => `${a}${poolSection(out)}${b}`);
  fs.writeFileSync(docs, text);
}
process.exit(0);
