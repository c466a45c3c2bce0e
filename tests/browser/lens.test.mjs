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
  await t.test('?inspect=lens opens the lens of one state: both methods from A’s state, one grid, the race untouched', async () => {
    await waitStatus(page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, N, 90000);
    await page.waitForFunction(() => { const v = window.mpopi.views(); return v.oneState && v.oneState.panels.a && v.oneState.panels.b; }, null, { timeout: 60000, polling: 100 });
    const v = await views(page);
    assert.equal(v.lensFrom, 'a');
    const { a, b } = v.oneState.panels;
    assert.equal(a.grid, b.grid, 'one heatmap: the same costs, bit for bit');
    assert.deepEqual(a.axes, b.axes, 'one plane');
    assert.equal(a.batches, 1, 'A: MPPI’s one batch as it ran');
    assert.equal(b.batches, 5, 'B: CE 150×5 planned again from A’s state');
    // The default plane's rule: its first axis runs from A's plan to B's plan.
    assert.ok(Math.abs(a.plan[1] - b.plan[1]) < 1e-6 && b.plan[0] > a.plan[0], `${a.plan} → ${b.plan}`);
    // Every batch's drawn samples average inside that batch's projected 1σ ellipse.
    for (const p of [a, b]) {
      p.drawnMeans.forEach((/** @type {number[]} */ m, /** @type {number} */ i) => {
        const [saa, sab, sbb] = p.cov[i], [da, db] = [m[0] - p.means[i][0], m[1] - p.means[i][1]];
        const d2 = (sbb * da * da - 2 * sab * da * db + saa * db * db) / (saa * sbb - sab * sab);
        assert.ok(d2 < 1, `batch ${i}: the draws' mean is ${Math.sqrt(d2).toFixed(2)}σ from the proposal's`);
      });
    }
    const st = await page.evaluate(() => window.mpopi.status());
    assert.equal(st.a.digest, ref.a.digest, 'the lens leaves A’s run as it was');
    assert.equal(st.b.digest, ref.b.digest, 'the lens leaves B’s run as it was');
    await page.screenshot({ path: path.join(ARTIFACTS, 'lens-one-state.png') });
    // B's box speaks of what B's panel draws (its method from A's state), not of B's own race.
    await page.waitForFunction(() => /from A’s state/.test(document.querySelector('.insp[data-side="b"] h4').textContent), null, { timeout: 10000 });
    assert.match(await page.textContent('.insp[data-side="b"] .insp-text'), new RegExp(`^planned again from A’s state of step ${N} \\(a copy: the race is untouched\\) · ℓ = 4 of 5 batches · ESS [\\d.]+ of 150 · \\d+ of 150 samples met no penalty$`));
    assert.equal(await page.isHidden('.insp[data-side="b"] .ess-note'), true, 'no note about B’s own race');
    assert.doesNotMatch(await page.textContent('.insp[data-side="a"] h4'), /from/, 'A’s box: its own step');
    // Cost per batch then draws both methods' batches of that one state, on one axis.
    await page.waitForFunction(() => /both from A’s state/.test(document.querySelector('#batch-title').textContent), null, { timeout: 10000 });
    const drawn = await page.evaluate(() => window.mpopi.batches());
    assert.deepEqual([drawn.a.length, drawn.b.length], [1, 5]);
    assert.ok(Math.min(...[...drawn.a, ...drawn.b].map((x) => x.best)) === 0, 'one zero: the better side’s best');
    // A click enlarges it for a class; Esc puts it back.
    await page.click('.batch-chart');
    const big = await page.evaluate(() => document.querySelector('#batch-costs').getBoundingClientRect().height);
    assert.ok(big >= 300, `enlarged: ${big} px tall`);
    await page.keyboard.press('Escape');
    await page.waitForFunction(() => !document.querySelector('.batch-chart.enlarged'), null, { timeout: 5000 });
  });

  await t.test('Enlarge gives each lens panel a class’s room, and Esc brings the page back', async () => {
    await page.setViewportSize({ width: 1280, height: 720 });
    assert.equal(await page.isVisible('#btn-enlarge'), true);
    await page.click('#btn-enlarge');
    await page.waitForFunction(() => document.querySelector('#scene').getBoundingClientRect().width >= 1200, null, { timeout: 5000 });
    const r = await page.evaluate(() => { const b = document.querySelector('#scene').getBoundingClientRect(); return { w: b.width, h: b.height }; });
    // Two panels side by side (8 px gaps): each over 600 px wide, as the README says, and 400 tall.
    assert.ok((r.w - 24) / 2 > 600 && r.h - 16 >= 400, JSON.stringify(r));
    await page.screenshot({ path: path.join(ARTIFACTS, 'lens-enlarged-1280x720.png') });
    await page.keyboard.press('Escape');
    await page.waitForFunction(() => !document.body.classList.contains('focus-view'), null, { timeout: 5000 });
  });

  await t.test('each its own state: both sides on B’s plane, the grid rolled out', async () => {
    await page.selectOption('#sel-lens-from', 'own');
    assert.equal(new URL(page.url()).searchParams.get('lens_from'), 'own');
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
    // The spread, per time step and channel against the prior's: MPPI's is the prior's, CE's
    // first batch too (drawn from the prior); CE's refits narrow the cloud (issue 29 §3).
    assert.ok(Math.abs(v.sides.a.covariance.spread[0] - 1) < 1e-9, `A: σ / σ_prior ${v.sides.a.covariance.spread}`);
    assert.ok(Math.abs(v.sides.b.covariance.spread[0] - 1) < 1e-9, `B ℓ = 0: ${v.sides.b.covariance.spread}`);
    const sb = v.sides.b.covariance.spread;
    // (The README: "about 0.9 of the prior's σ".)
    assert.ok(sb.every((x, k) => k === 0 || x < sb[k - 1]) && sb[4] > 0.85 && sb[4] < 0.95, `B: each refit a little narrower: ${sb}`);
    // The captions say what the same data show: σ's change at both ends of the horizon, and
    // (|r| at most about 0.05 here) no manoeuvre.
    const captions = await page.evaluate(() => window.mpopi.covarianceCaptions());
    assert.match(captions.a.spread, /MPPI never refits/);
    assert.match(captions.b.spread, /^ℓ = 4: σ is [\d.]+ of the prior’s at t = 0 and [\d.]+ at t = 49 \(mean over channels\)\.$/);
    assert.match(captions.b.correlation, /the refits add almost no correlation across time/);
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
    // The running chart of the clean share: A's one batch, B's first → last (issue 29 §2).
    assert.match(await page.textContent('[data-chart="clean"] .vals'), /^\d+ · \d+ → \d+$/);
    assert.deepEqual(errors, []);
  });
});

test('two splits of one method from one state, batch by batch: CE 375×2 against CE 150×5 (issue 29 §2)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=cars4-split&paused=1&steps=6&inspect=lens');
  await waitStatus(page, (s) => !s.playing && s.a.steps === 6 && s.b.steps === 6, null, 90000);
  await page.waitForFunction(() => { const v = window.mpopi.views(); return v.oneState && v.oneState.panels.a && v.oneState.panels.b; }, null, { timeout: 60000, polling: 100 });
  const { a, b } = (await views(page)).oneState.panels;
  assert.deepEqual([a.batches, b.batches], [2, 5], 'A: 375×2 as it ran; B: 150×5 from A’s state');
  assert.equal(a.grid, b.grid, 'one landscape');
  const drawn = await page.evaluate(() => window.mpopi.batches());
  assert.deepEqual([drawn.a.length, drawn.b.length], [2, 5], 'cost per batch: both splits’ batches of the one state');
  assert.deepEqual(errors, []);
});
