// MountainCar mode: the hill, both cars and their sampled futures; it runs to the goal.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, canvasStats, frames } from './helpers.mjs';

test('MountainCar mode runs', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // Run 40 steps as fast as possible, then pause, so the screenshot shows one consistent step.
  const { page, errors } = await openPage(context, 'env=mountain-car&seed=2&speed=max&steps=40');
  const st = await waitStatus(page, (s) => s.a.steps === 40 && s.b.steps === 40 && !s.a.running && !s.b.running, null, 30000);
  assert.equal(st.env, 'mountain-car');
  assert.equal(st.a.method, 'mppi');
  assert.equal(st.a.samples, 100);
  assert.equal(st.b.method, 'ce');
  assert.equal(st.b.samples, 20);
  assert.equal(st.b.iterations, 5);
  await frames(page, 5);
  const px = await canvasStats(page, { orange: '#ff9f43', blue: '#4ea8ff' });
  assert.ok(px.counts.orange > 30 && px.counts.blue > 30, JSON.stringify(px.counts));
  assert.ok(px.colourful > 2000, 'sampled futures are drawn');
  await page.screenshot({ path: path.join(ARTIFACTS, 'mountain-car-view.png') });
  await page.click('#btn-play');
  // Both reach the goal (x ≥ 0.45) well within the 200-step cap.
  const end = await waitStatus(page, (s) => s.a.done && s.b.done, null, 60000);
  // The summary table is refreshed a few times a second.
  // One count everywhere: steps to the goal as the reference counts them (actions − 1), in one
  // row: the table does not show the action count beside it (issue 23 §6.9).
  await page.waitForFunction(() => (document.querySelector('#summary').textContent.match(/\d+ to goal/g) || []).length === 2, null, { timeout: 5000 });
  const rows = await page.evaluate(() => [...document.querySelectorAll('#summary tbody tr')].map((tr) => [...tr.cells].map((c) => c.textContent)));
  const steps = rows.filter((r) => /^Steps\b/.test(r[0]));
  assert.deepEqual(steps, [['Steps', `${end.a.steps - 1} to goal`, `${end.b.steps - 1} to goal`]], JSON.stringify(rows));
  assert.ok(!rows.some((r) => r.slice(1).includes(String(end.a.steps))), `no cell shows the action count ${end.a.steps}: ${JSON.stringify(rows)}`);
  assert.ok(end.a.steps < 200 && end.b.steps < 200, `goal reached: ${end.a.steps}, ${end.b.steps} steps`);
  assert.deepEqual(errors, []);
});
