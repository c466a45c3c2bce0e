// "Iterations: side by side": every AIS iteration of one side's paused step as small multiples
// (as the paper's Fig. 1), one viewport, samples by weight rank, elites bold, the mean dashed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, frames, canvasStats } from './helpers.mjs';

test('every AIS iteration side by side', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // 1 car, A: MPPI 1350, B: CE K = 150, L = 9; run 12 steps, then pause (the page inspects).
  const { page, errors } = await openPage(context, 'env=car-racing&cars=1&seed=3&lock=0&a.method=mppi&a.samples=1350&b.method=ce&b.samples=150&b.ais_iterations=9&steps=12');
  const st = await waitStatus(page, (s) => s.a.steps === 12 && s.b.steps === 12 && !s.playing && s.b.inspectedIterations === 9, null, 60000);
  assert.equal(st.b.iterations, 9);
  await frames(page);
  const before = await canvasStats(page);
  await page.selectOption('#sel-multiples', 'b');
  await frames(page);
  const s2 = await page.evaluate(() => window.mpopi.status());
  assert.equal(s2.multiples, 'b');
  const after = await canvasStats(page, { green: '#1a9850', red: '#d73027' });
  assert.notEqual(after.hash, before.hash, 'the canvas changed');
  assert.ok(after.counts.green > 200 && after.counts.red > 50, `rank colours drawn: ${JSON.stringify(after.counts)}`);
  await page.screenshot({ path: path.join(ARTIFACTS, 'small-multiples.png') });
  // The slider outlines the iteration it points at; playing returns to the race.
  await page.fill('#scrub', '3');
  await page.dispatchEvent('#scrub', 'input');
  await frames(page);
  assert.notEqual((await canvasStats(page)).hash, after.hash);
  await page.selectOption('#sel-multiples', '');
  assert.equal((await page.evaluate(() => window.mpopi.status())).multiples, '');
  assert.deepEqual(errors, []);
});
