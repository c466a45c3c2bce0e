// The same-time budget: both sides get the same milliseconds per control step. MPPI keeps adding
// chunks of 64 samples to its one batch until the time is spent, MPOPI stops its AIS batches;
// the HUD shows the rollouts each side managed per step and the digest says it is not
// reproducible to the bit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, status, waitStatus } from './helpers.mjs';

const QUERY = 'env=car-racing&cars=1&seed=3&a.method=mppi&a.samples=300&b.method=ce&b.samples=100&b.ais_iterations=60';

test('same time per step', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${QUERY}&budget=time&budget_ms=40&steps=8`);
  const st = await waitStatus(page, (s) => !s.playing && s.a.steps === 8 && s.b.steps === 8, null, 60000);

  await t.test('both sides plan within the time and report what they drew', () => {
    assert.equal(st.a.timeBudgetMs, 40);
    assert.equal(st.b.timeBudgetMs, 40);
    assert.equal(st.a.rollouts % 64, 0, `MPPI drew whole chunks: ${st.a.rollouts}`);
    assert.ok(st.a.rollouts > 300 && st.a.rollouts <= 8192, `MPPI grew its batch past K = 300: ${st.a.rollouts}`);
    assert.equal(st.b.rollouts % 100, 0);
    assert.ok(st.b.rollouts >= 100 && st.b.rollouts < 6000, `CE stopped before its 60 batches: ${st.b.rollouts}`);
    assert.ok(st.a.msPerStep < 40 * 3, `MPPI step ${st.a.msPerStep} ms`);
    assert.match(st.a.hud, /rollouts\/step/);
    assert.match(st.b.hud, new RegExp(`${st.b.rollouts} rollouts/step`));
  });

  await t.test('the digest is marked as not reproducible; the URL keeps the mode', async () => {
    assert.match(await page.textContent('#summary'), /time budget: not reproducible/);
    assert.match(await page.textContent('#cli'), /not reproducible to the bit/);
    const url = new URL(page.url());
    assert.equal(url.searchParams.get('budget'), 'time');
    assert.equal(url.searchParams.get('budget_ms'), '40');
  });

  await t.test('a planner setting changed mid-race takes effect from the next step in this mode too', async () => {
    await page.click('#tab-settings');
    if (await page.isChecked('[data-key="lock"]').catch(() => false)) await page.uncheck('[data-key="lock"]');
    await page.fill('[data-side="b"][data-key="samples"]', '70');
    await page.click('#btn-live');
    await waitStatus(page, () => /8:set:b\.samples=70/.test(new URL(location.href).searchParams.get('disturb') || ''));
    for (let i = 9; i <= 11; i++) {
      await page.click('#btn-step');
      await waitStatus(page, (s, i) => s.a.steps === i && s.b.steps === i && !s.a.running && !s.b.running, i, 30000);
    }
    const now = await status(page);
    assert.equal(now.b.samples, 70);
    assert.equal(now.b.rollouts % 70, 0, `CE draws batches of the new K: ${now.b.rollouts}`);
    assert.equal(now.b.timeBudgetMs, 40, 'still the same time per step');
    assert.equal(now.a.samples, st.a.samples, 'A is untouched');
  });

  await t.test('a bad time is explained beside its field', async () => {
    await page.click('#tab-settings');
    await page.fill('#f-budget_ms', '0');
    assert.match(await page.textContent('[data-err="env.budget_ms"]'), /invalid time_budget_ms: got 0/);
    await page.fill('#f-budget_ms', '40');
    assert.equal((await page.textContent('[data-err="env.budget_ms"]')).trim(), '');
  });

  await t.test('switching back to same samples gives the reproducible race', async () => {
    await page.selectOption('#f-budget', 'samples');
    await page.click('#btn-reset');
    await waitStatus(page, (s) => s.a.method && s.b.method && s.a.timeBudgetMs === null);
    await page.click('#btn-play');
    const s = await waitStatus(page, (s) => s.a.steps >= 2 && s.b.steps >= 2 && s.a.timeBudgetMs === null);
    assert.equal(s.a.rollouts, 300);
    assert.equal(s.b.rollouts % 100, 0);
    assert.doesNotMatch(await page.textContent('#summary'), /not reproducible/);
    assert.equal(new URL(page.url()).searchParams.get('budget'), null);
    assert.equal((await status(page)).b.lastError, null);
  });

  await t.test('no console errors', () => assert.deepEqual(errors, []));
});
