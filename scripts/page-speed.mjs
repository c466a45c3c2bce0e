#!/usr/bin/env node
// @ts-check
// Control steps per second per side of one of the page's scenarios in headless Chromium, as the
// page runs it: both sides as fast as they go (speed=max), in lockstep, recording on, the main
// thread drawing, each side with the page's automatic pool of rollout workers (or `--cores=N`).
// Prints one line per 5 s and the rate after a warm-up; with --write it also writes
// results/speed/SCENARIO.json, from which scripts/scenario-texts.mjs generates the speeds the
// scenario texts state (PAGE_SPEED in www/scenarios.js).
//   bash scripts/build-web.sh && node scripts/page-speed.mjs SCENARIO [SECONDS=90] [--cores=N] [--write]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { ROOT, openBrowser, openPage, status } from '../tests/browser/helpers.mjs';

const scenario = process.argv[2];
if (!scenario || scenario.startsWith('-')) throw new Error('usage: node scripts/page-speed.mjs SCENARIO [SECONDS] [--cores=N] [--write]');
const seconds = Number(process.argv.slice(3).find((a) => /^\d+$/.test(a))) || 90;
const cores = process.argv.find((a) => a.startsWith('--cores='))?.slice(8);
const write = process.argv.includes('--write');
const { context, close } = await openBrowser();
const { page, errors } = await openPage(context, `scenario=${scenario}&speed=max${cores ? `&cores=${cores}` : ''}`);
const t0 = Date.now();
/** @type {{ t: number, a: number, b: number, fps: number }[]} */
const rows = [];
while (Date.now() - t0 < seconds * 1000) {
  await new Promise((r) => setTimeout(r, 5000));
  const s = await status(page);
  rows.push({ t: (Date.now() - t0) / 1000, a: s.a.steps, b: s.b.steps, fps: s.fps });
  console.log(`t ${rows[rows.length - 1].t.toFixed(0)} s: A ${s.a.steps} steps (${s.a.msPerStep?.toFixed(0)} ms/step), B ${s.b.steps} steps (${s.b.msPerStep?.toFixed(0)} ms/step), ${s.fps.toFixed(0)} fps`);
  if (s.a.done || s.b.done) break;
}
const pools = await page.evaluate(() => window.mpopi.pools());
const from = rows[Math.min(2, rows.length - 2)], to = rows[rows.length - 1];
/** @param {'a'|'b'} k */
const rate = (k) => Number(((to[k] - from[k]) / (to.t - from.t)).toFixed(2));
console.log(`steps/s per side from ${from.t.toFixed(0)} s to ${to.t.toFixed(0)} s: A ${rate('a')}, B ${rate('b')} (pools ${pools.a.size} + ${pools.b.size}); console errors: ${errors.length}`);
if (write && !errors.length) {
  const out = path.join(ROOT, 'results', 'speed', `${scenario}.json`);
  fs.mkdirSync(path.dirname(out), { recursive: true });
  const record = {
    scenario, browser: 'headless Chromium', cores: os.cpus().length, pool: { a: pools.a.size, b: pools.b.size },
    from_s: Math.round(from.t), to_s: Math.round(to.t), steps_per_s: { a: rate('a'), b: rate('b') },
    command: `node scripts/page-speed.mjs ${scenario} ${seconds}${cores ? ` --cores=${cores}` : ''} --write`,
  };
  fs.writeFileSync(out, `${JSON.stringify(record, null, 2)}\n`);
  console.log(`wrote ${path.relative(ROOT, out)}`);
}
await close();
process.exit(errors.length ? 1 : 0);
