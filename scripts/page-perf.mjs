#!/usr/bin/env node
// A benchmark of the page in headless Chromium (not a test: speed is measured, never asserted by
// the suite): control steps per second per side and the page's frame rate, for the default race
// (DEFAULT_SCENARIO of www/scenarios.js, 4 cars, MPPI 750 against CE 150×5) at ×1 (real time =
// 10 steps/s), the 1-car race at 1125 effective samples (MPPI 1125 against CE 375×3) as fast as
// it goes, and 4 cars with MPPI 1500 against CE 375×4 at ×1, each for SECONDS (8) after two
// steps. Prints each and writes test-artifacts/perf.json; --strict demands the speed issue's
// targets (≥ 30 steps/s per side for the 1-car race, ≥ 10 steps/s per side and ≥ 55 fps for
// 4 cars) and exits 1 below them. Exits 1 on a console error or a race that did not advance.
//   bash scripts/build-web.sh && node scripts/page-perf.mjs [SECONDS] [--strict]
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, waitStatus } from '../tests/browser/helpers.mjs';

const SECONDS = Number(process.argv.slice(2).find((a) => /^\d+$/.test(a))) || 8;

async function measure(context, query, seconds = SECONDS) {
  const { page, errors } = await openPage(context, query);
  await waitStatus(page, (s) => s.a.steps >= 2 && s.b.steps >= 2, null, 30000);
  const s0 = await status(page);
  const t0 = Date.now();
  const fps = [], draw = [];
  while (Date.now() - t0 < seconds * 1000) {
    await page.waitForTimeout(1000);
    const s = await status(page);
    fps.push(s.fps);
    if (s.drawMs != null) draw.push(s.drawMs);
  }
  const s1 = await status(page);
  const dt = (Date.now() - t0) / 1000;
  await page.close();
  const side = (k) => ({
    method: s1[k].method, samples: s1[k].samples, iterations: s1[k].iterations,
    stepsPerSecond: +((s1[k].steps - s0[k].steps) / dt).toFixed(2),
    msPerStep: +s1[k].msPerStep.toFixed(1),
    rolloutsPerSecond: Math.round(s1[k].rolloutsPerSecond),
  });
  return { query, seconds: +dt.toFixed(1), fpsMean: +(fps.reduce((a, b) => a + b, 0) / fps.length).toFixed(1), fpsMin: +Math.min(...fps).toFixed(1),
    drawMsPerFrame: draw.length ? +(draw.reduce((a, b) => a + b, 0) / draw.length).toFixed(2) : null, a: side('a'), b: side('b'), errors };
}

const { context, close } = await openBrowser();
const race1125 = 'env=car-racing&cars=1&a.method=mppi&a.samples=1125&b.method=ce&b.samples=375&b.ais_iterations=3';
const cars4 = 'env=car-racing&cars=4&a.method=mppi&a.samples=1500&b.method=ce&b.samples=375&b.ais_iterations=4';
const results = {};
try {
  results.default_x1 = await measure(context, '');
  results.race1125_max = await measure(context, `${race1125}&speed=max`);
  results.cars4_x1 = await measure(context, cars4);
} finally {
  await close();
}
fs.mkdirSync(ARTIFACTS, { recursive: true });
fs.writeFileSync(path.join(ARTIFACTS, 'perf.json'), JSON.stringify(results, null, 2) + '\n');
for (const [name, r] of Object.entries(results)) {
  console.log(`${name}: A ${r.a.method} ${r.a.samples}x${r.a.iterations} ${r.a.stepsPerSecond} steps/s (${r.a.msPerStep} ms/step), `
    + `B ${r.b.method} ${r.b.samples}x${r.b.iterations} ${r.b.stepsPerSecond} steps/s (${r.b.msPerStep} ms/step), fps mean ${r.fpsMean} min ${r.fpsMin}, main thread ${r.drawMsPerFrame} ms/frame drawing`);
}
console.log(`wrote ${path.relative(process.cwd(), path.join(ARTIFACTS, 'perf.json'))}`);
for (const [name, r] of Object.entries(results)) {
  assert.ok(r.a.stepsPerSecond > 0 && r.b.stepsPerSecond > 0, `${name}: both sides advanced`);
  assert.ok(r.fpsMean > 0, `${name}: the page drew frames`);
  assert.deepEqual(r.errors, [], `${name}: console errors`);
}
if (process.argv.includes('--strict')) {
  const atLeast = (r, name, need) => assert.ok(r.a.stepsPerSecond >= need && r.b.stepsPerSecond >= need,
    `${name}: ${r.a.stepsPerSecond} / ${r.b.stepsPerSecond} steps/s (need ${need})`);
  atLeast(results.default_x1, 'default race at ×1', 9.5);
  assert.ok(results.default_x1.fpsMean >= 55, `frame rate ${results.default_x1.fpsMean}`);
  atLeast(results.race1125_max, '1-car race at 1125, as fast as it goes', 30);
  atLeast(results.cars4_x1, '4 cars at ×1', 10);
  assert.ok(results.cars4_x1.fpsMean >= 55, `4-car frame rate ${results.cars4_x1.fpsMean}`);
}
process.exit(0);
