// The resource guard: a link that used to crash side B with a wasm "capacity overflow" panic
// (6 cars, CE with 100000 samples and horizon 1000), and one that made it plan for minutes, now
// show the refused setting beside its field with the estimate, and the default race runs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, waitStatus } from './helpers.mjs';

test('settings beyond the tab\u2019s memory or ~10 s per step are refused, not crashed', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('the capacity-overflow link', async () => {
    const { page, errors } = await openPage(context, 'env=car-racing&cars=6&b.method=ce&b.samples=100000&b.horizon=1000');
    const err = page.locator('[data-err="planner.samples"]');
    assert.match(await err.textContent(), /B: invalid samples: got 100000 \(the planner would hold ≈ [0-9.]+ GiB\), expected settings that fit in 1\.0 GiB/);
    assert.match(await page.textContent('#banner'), /This link’s settings are invalid: b\.samples=100000: invalid samples/);
    const st = await waitStatus(page, (s) => s.a.steps >= 2 && s.b.steps >= 2);
    assert.equal(st.b.fatal, false);
    assert.equal(st.b.lastError, null);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('the minutes-per-step link', async () => {
    const { page, errors } = await openPage(context, 'env=car-racing&cars=6&b.samples=2000&b.horizon=400');
    assert.match(await page.textContent('[data-err="planner.samples"]'), /B: invalid samples: got 2000 \(one control step would take ≈ [0-9.]+ s\)/);
    const st = await waitStatus(page, (s) => s.a.steps >= 1 && s.b.steps >= 1);
    assert.equal(st.b.fatal, false);
    assert.deepEqual(errors, []);
    await page.close();
  });
});
