// Settings through the UI: switching a planner and K takes effect at Reset; invalid values
// show the core's message next to the field while the race keeps running.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, status, waitStatus } from './helpers.mjs';

// A smaller budget keeps the test quick.
const QUERY = 'env=car-racing&cars=1&seed=3&a.method=mppi&a.samples=300&b.method=ce&b.samples=100&b.ais_iterations=3';

test('settings', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, QUERY);
  await waitStatus(page, (s) => s.a.steps >= 2 && s.b.steps >= 2);
  await page.click('#tab-settings');

  await t.test('switching a planner and K through the UI takes effect at Reset', async () => {
    await page.selectOption('[data-side="b"][data-key="method"]', 'pmc');
    await page.fill('[data-side="b"][data-key="samples"]', '120');
    // The equal-budget lock gives MPPI K = 120 · 3.
    assert.equal(await page.inputValue('[data-side="a"][data-key="samples"]'), '360');
    assert.equal(await page.isVisible('#pending'), true, 'pending changes are announced');
    assert.match(await page.textContent('#btn-reset'), /Apply/);
    await page.click('#btn-reset');
    const st = await waitStatus(page, (s) => s.b.method === 'pmc' && s.b.samples === 120 && s.a.samples === 360 && s.a.steps >= 2 && s.b.steps >= 2);
    assert.equal(st.b.iterations, 3);
    assert.equal(st.b.label, 'MPOPI PMC');
    assert.equal(await page.isVisible('#pending'), false);
    const url = new URL(page.url());
    assert.equal(url.searchParams.get('b.method'), 'pmc');
    assert.equal(url.searchParams.get('b.samples'), '120');
  });

  await t.test('K = 0 shows the core\u2019s message and the race keeps running', async () => {
    const before = await status(page);
    await page.fill('[data-side="b"][data-key="samples"]', '0');
    const err = page.locator('[data-err="planner.samples"]');
    assert.match(await err.textContent(), /B: invalid samples: got 0, expected a whole number ≥ 1/);
    assert.equal(await page.getAttribute('[data-side="b"][data-key="samples"]', 'class'), 'invalid');
    await page.click('#btn-reset'); // refused
    // The banner names the side and the field (issue 23 §6.1), then the core's message.
    const banner = await page.textContent('#banner');
    assert.match(banner, /^Not applied: B’s samples per batch K: invalid samples: got 0, expected a whole number ≥ 1/);
    assert.match(banner, /keeps running with the previous settings/);
    const after = await waitStatus(page, (s, n) => s.b.steps >= n + 3 && s.a.steps >= n + 3, before.b.steps);
    assert.equal(after.b.method, 'pmc');
    assert.equal(after.b.samples, 120, 'the running race was not replaced');
    assert.equal(after.b.lastError, null);
  });

  await t.test('text in a number field and λ < 0 are explained', async () => {
    await page.fill('[data-side="b"][data-key="samples"]', '120');
    await page.fill('[data-side="a"][data-key="lambda"]', 'abc');
    assert.match(await page.textContent('[data-err="planner.lambda"]'), /A: invalid lambda: got "abc", expected a number/);
    await page.fill('[data-side="a"][data-key="lambda"]', '-1');
    assert.match(await page.textContent('[data-err="planner.lambda"]'), /A: invalid lambda: got -1, expected a finite number > 0/);
    await page.fill('[data-side="a"][data-key="lambda"]', '10');
    assert.equal((await page.textContent('[data-err="planner.lambda"]')).trim(), '');
    await page.fill('#f-seed', 'x1');
    assert.match(await page.textContent('[data-err="env.seed"]'), /invalid seed/);
    await page.fill('#f-seed', '3');
    const st = await status(page);
    assert.equal(st.a.lastError, null);
    assert.equal(st.b.lastError, null);
  });

  await t.test('no console errors', () => assert.deepEqual(errors, []));
});

test('a legal but degenerate λ in a link runs, and the banner says what it does (issue 23 §6.7)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${QUERY}&b.lambda=1e9&paused=1`);
  const st = await status(page);
  assert.equal(st.b.lambda, 1e9, 'the link is applied');
  assert.match(await page.textContent('#banner'), /B: λ = 1e9 is legal but degenerate: .*the weights are nearly uniform: every sample counts the same, and the plan is the plain mean of the batch/);
  await page.click('#tab-settings');
  assert.match(await page.textContent('[data-err="planner.lambda"]'), /plain mean of the batch/);
  assert.deepEqual(errors, []);
});
