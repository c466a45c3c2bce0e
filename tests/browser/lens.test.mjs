// The paused step's views of the race: the lens (every batch on a plane of the plans, the cost
// landscape of the plane under them) and the joint covariance across time open by link and by
// hand, draw both sides, put A's batch on B's plane, and leave the race's digest as it was; the
// cost-per-batch chart shows every batch of both sides while racing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus } from './helpers.mjs';

const RACE = 'scenario=cars4-750';
const N = 12;

/** @param {import('playwright-core').Page} page */
const views = (page) => page.evaluate(() => window.mpopi.views());

test('the lens, the covariance view and the cost per batch', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);

  // The same race to the same step, looked into and not.
  const plain = await openPage(context, `${RACE}&paused=1&steps=${N}`);
  const ref = await waitStatus(plain.page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, N, 90000);

  const { page, errors } = await openPage(context, `${RACE}&paused=1&steps=${N}&inspect=lens`);
  await t.test('?inspect=lens opens the lens: both sides on B’s plane, the grid rolled out', async () => {
    await waitStatus(page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, N, 90000);
    await page.waitForFunction((n) => { const v = window.mpopi.views(); return v.sides.a.lens && v.sides.b.lens && v.sides.a.lens.step === n && v.sides.b.lens.step === n; }, N, { timeout: 30000, polling: 100 });
    const v = await views(page);
    assert.equal(v.inspect, 'lens');
    assert.deepEqual(v.sides.a.lens.axes, v.sides.b.lens.axes, 'A is drawn on B’s plane');
    assert.equal(v.sides.b.lens.batches, 5);
    assert.equal(v.sides.a.lens.cells, 24);
    assert.equal(v.sides.a.lens.gridCosts, 24 * 24);
    assert.equal(v.sides.b.lens.names, null, 'the default plane is where B’s proposal moved');
    const st = await page.evaluate(() => window.mpopi.status());
    assert.equal(st.a.digest, ref.a.digest, 'the lens leaves A’s run as it was');
    assert.equal(st.b.digest, ref.b.digest, 'the lens leaves B’s run as it was');
    await page.screenshot({ path: path.join(ARTIFACTS, 'lens.png') });
  });

  await t.test('named coordinates by the Plane menu, and in the link', async () => {
    await page.selectOption('#sel-lens-axes', '0:0,10:0');
    await page.waitForFunction(() => { const v = window.mpopi.views(); return v.sides.a.lens && v.sides.b.lens && v.sides.b.lens.names; }, null, { timeout: 30000, polling: 100 });
    const v = await views(page);
    assert.deepEqual(v.sides.b.lens.names, ['car 1 steering at t = 0', 'car 1 steering at t = 10']);
    assert.deepEqual(v.sides.a.lens.names, v.sides.b.lens.names);
    assert.equal(new URL(page.url()).searchParams.get('lens_axes'), '0:0,10:0');
  });

  await t.test('the covariance view by hand: every batch’s correlation image, the race untouched', async () => {
    await page.selectOption('#sel-inspect', 'covariance');
    await page.waitForFunction(() => { const v = window.mpopi.views(); return v.sides.a.covariance && v.sides.b.covariance; }, null, { timeout: 30000, polling: 100 });
    const v = await views(page);
    assert.equal(v.sides.a.covariance.count, 1, 'MPPI: one batch, its fixed Σ');
    assert.equal(v.sides.b.covariance.count, 5);
    assert.equal(v.sides.b.covariance.size, 256);
    assert.equal(new URL(page.url()).searchParams.get('inspect'), 'covariance');
    const st = await page.evaluate(() => window.mpopi.status());
    assert.equal(st.b.digest, ref.b.digest);
    await page.screenshot({ path: path.join(ARTIFACTS, 'covariance.png') });
    // Back to the futures in the world.
    await page.selectOption('#sel-inspect', '');
    assert.equal(new URL(page.url()).searchParams.get('inspect'), null);
  });

  await t.test('the cost per batch: one strip for MPPI, one per batch for CE, with its clean share', async () => {
    await page.waitForFunction(() => { const b = window.mpopi.batches(); return b.a && b.b && b.a.length && b.b.length; }, null, { timeout: 20000 });
    const b = await page.evaluate(() => window.mpopi.batches());
    assert.equal(b.a.length, 1);
    assert.equal(b.b.length, 5);
    for (const x of [...b.a, ...b.b]) {
      assert.ok(x.clean >= 0 && x.clean <= 1, JSON.stringify(x));
      assert.ok(x.best >= 0 && x.median >= x.best, JSON.stringify(x));
    }
    assert.match(await page.textContent('#batch-figures'), /A: \d+ % · B: \d+ → \d+ → \d+ → \d+ → \d+ %/);
    assert.deepEqual(errors, []);
  });
});
