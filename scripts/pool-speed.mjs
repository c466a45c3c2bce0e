#!/usr/bin/env node
// @ts-check
// Measures the rollout pool in headless Chromium: one side's own worker (www/worker.js, the
// page's code) plans alone, with no page drawing beside it, for pools of 1, 2, … workers, and
// the pool's cost per batch (the time the side's worker spends outside the rollouts: drawing the
// batch, sending it and taking it back). Writes results/speed/pool.json, from which the figures
// the docs state are read.
//   node scripts/pool-speed.mjs [steps] [--write]
import fs from 'node:fs';
import path from 'node:path';
import { ROOT, openBrowser, baseUrl } from '../tests/browser/helpers.mjs';

const STEPS = Number(process.argv.find((a) => /^\d+$/.test(a)) || 12);
const WRITE = process.argv.includes('--write');
// The runs: a world's configuration (the Controller's, as the page builds it) and the pools.
const RUNS = [
  { name: 'car-racing, 4 cars, MPPI 1536', config: { env: 'car-racing', cars: 4, seed: '1', planner: { method: 'mppi', samples: 1536 } } },
  { name: 'car-racing, 4 cars, CE 150×5', config: { env: 'car-racing', cars: 4, seed: '1', planner: { method: 'ce', samples: 150, ais_iterations: 5 } } },
  { name: '2-D lesson, MPPI 2048', config: { env: 'valley', cars: 1, seed: '1', planner: { method: 'mppi', samples: 2048 } } },
];
const POOLS = [1, 2, 3];

const { context, close } = await openBrowser();
const page = await context.newPage();
await page.goto(`${await baseUrl()}/?paused=1`);
const cores = await page.evaluate(() => navigator.hardwareConcurrency);
/** @type {any[]} */
const rows = [];
for (const run of RUNS) {
  for (const pool of POOLS) {
    // Steps of the side's worker alone: INIT with the pool, then RUN as fast as it goes.
    const r = await page.evaluate(async ({ config, pool, steps }) => {
      const w = new Worker(new URL('./worker.js', location.href), { type: 'module' });
      /** @type {number[]} */
      const ms = [];
      /** @type {any} */
      const info = {};
      const done = new Promise((resolve, reject) => {
        w.onmessage = (e) => {
          const m = e.data;
          if (m.type === 'error') reject(new Error(m.message));
          if (m.type === 'frame' && m.step > 0) ms.push(m.msPerStep);
          // Done at `steps`, or once the episode is over before (the lesson's flag).
          if ((m.type === 'frame' && m.step >= steps) || (m.type === 'state' && m.done)) resolve(undefined);
          if (m.type === 'ready') info.pool = m.info.pool;
          if (m.type === 'ready') w.postMessage({ type: 'run', seq: 1, speed: Infinity, limit: Infinity, until: steps });
        };
      });
      w.postMessage({ type: 'init', id: 'a', epoch: 1, config, pace_s: 0.1, pool });
      await done;
      w.terminate();
      return { ms, pool: info.pool };
    }, { config: run.config, pool, steps: STEPS });
    // The first step warms the workers up: left out.
    const warm = r.ms.slice(1);
    if (r.pool.size !== pool) throw new Error(`asked for ${pool} workers, got ${JSON.stringify(r.pool)}`);
    const mean = warm.reduce((a, b) => a + b, 0) / warm.length;
    rows.push({ run: run.name, pool, ms_per_step: Number(mean.toFixed(1)), steps: warm.length });
    console.log(`${run.name}: pool ${pool}: ${mean.toFixed(1)} ms a step (${warm.length} steps)`);
  }
}
await close();
const out = { command: `node scripts/pool-speed.mjs ${STEPS} --write`, cores, date: new Date().toISOString().slice(0, 10), rows };
for (const run of RUNS) {
  const one = rows.find((x) => x.run === run.name && x.pool === 1).ms_per_step;
  for (const x of rows.filter((x) => x.run === run.name)) x.speedup = Number((one / x.ms_per_step).toFixed(2));
}
console.log(JSON.stringify(out, null, 1));
if (WRITE) fs.writeFileSync(path.join(ROOT, 'results', 'speed', 'pool.json'), `${JSON.stringify(out, null, 1)}\n`);
process.exit(0);
