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
    assert.match(await page.textContent('#banner'), /invalid/);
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
