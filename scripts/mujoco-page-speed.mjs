// Control steps per second per side of the page's live HalfCheetah race (MPPI 250 vs CE 50×5)
// in headless Chromium, after a warm-up, as the workers run it: as fast as they go, in
// lockstep, recording on, the main thread drawing. Prints one line per 5 s and the rate; with
// --write it also writes results/speed/half-cheetah-live.json, from which
// scripts/scenario-texts.mjs generates the speed the scenario's texts state.
//   bash scripts/build-web.sh && node scripts/mujoco-page-speed.mjs [SECONDS=90] [--write]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { ROOT, openBrowser, openPage, status } from '../tests/browser/helpers.mjs';

const seconds = Number(process.argv.find((a) => /^\d+$/.test(a))) || 90;
const write = process.argv.includes('--write');
const { context, close } = await openBrowser();
const { page, errors } = await openPage(context, 'scenario=half-cheetah-live');
const t0 = Date.now();
const rows = [];
while (Date.now() - t0 < seconds * 1000) {
  await new Promise((r) => setTimeout(r, 5000));
  const s = await status(page);
  rows.push({ t: (Date.now() - t0) / 1000, a: s.a.steps, b: s.b.steps, fps: s.fps });
  console.log(`t ${rows.at(-1).t.toFixed(0)} s: A ${s.a.steps} steps (${s.a.msPerStep?.toFixed(0)} ms/step), B ${s.b.steps} steps (${s.b.msPerStep?.toFixed(0)} ms/step), ${s.fps.toFixed(0)} fps`);
}
const from = rows[Math.min(2, rows.length - 2)], to = rows.at(-1);
const rate = (k) => ((to[k] - from[k]) / (to.t - from.t)).toFixed(2);
console.log(`steps/s per side from ${from.t.toFixed(0)} s to ${to.t.toFixed(0)} s: A (MPPI 250) ${rate('a')}, B (CE 50x5) ${rate('b')}; console errors: ${errors.length}`);
if (write && !errors.length) {
  const out = path.join(ROOT, 'results', 'speed', 'half-cheetah-live.json');
  fs.mkdirSync(path.dirname(out), { recursive: true });
  const record = {
    scenario: 'half-cheetah-live', browser: 'headless Chromium', cores: os.cpus().length,
    from_s: Math.round(from.t), to_s: Math.round(to.t), steps_per_s: { a: Number(rate('a')), b: Number(rate('b')) },
    command: `node scripts/mujoco-page-speed.mjs ${seconds} --write`,
  };
  fs.writeFileSync(out, `${JSON.stringify(record, null, 2)}\n`);
  console.log(`wrote ${path.relative(ROOT, out)}`);
}
await close();
process.exit(errors.length ? 1 : 0);
