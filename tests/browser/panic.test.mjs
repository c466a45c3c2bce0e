// A panic inside one controller's wasm reaches the page as a message; the other controller
// keeps racing, and Reset restarts the crashed one.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, status, waitStatus } from './helpers.mjs';

test('a wasm panic is shown, not a frozen canvas', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page } = await openPage(context, 'env=car-racing&seed=5&a.method=mppi&a.samples=200&b.method=ce&b.samples=100&b.ais_iterations=2');
  await waitStatus(page, (s) => s.a.steps >= 2 && s.b.steps >= 2);
  await page.evaluate(() => window.mpopi.panic('b', 'deliberate test panic'));
  const st = await waitStatus(page, (s) => s.b.fatal && s.b.lastError);
  assert.match(st.b.lastError, /wasm panic/);
  assert.match(st.b.lastError, /deliberate test panic/);
  assert.equal(await page.isVisible('#banner'), true);
  assert.match(await page.textContent('#banner'), /deliberate test panic/);
  const a0 = st.a.steps;
  await waitStatus(page, (s, n) => s.a.steps >= n + 3, a0);
  assert.equal((await status(page)).a.fatal, false);
  await page.click('#btn-reset');
  const after = await waitStatus(page, (s) => !s.b.fatal && s.b.steps >= 2 && s.a.steps >= 2);
  assert.equal(after.b.lastError, null);
  assert.equal(await page.isVisible('#banner'), false);
});
