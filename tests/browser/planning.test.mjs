// A side that takes long over one step says so: its HUD shows "planning step N… t s", timed by
// the page from when the step was asked for, and the ordinary line returns with the frame.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, waitStatus, frames } from './helpers.mjs';

test('a side still planning shows it in its HUD', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // B is MPPI with 40000 samples on 4 cars: one step takes well over a second; A a fraction of one.
  const { page, errors } = await openPage(context, 'env=car-racing&cars=4&paused=1&a.samples=300&b.method=mppi&b.samples=40000');
  await waitStatus(page, (s) => s.b.samples === 40000);
  assert.equal((await status(page)).b.planning, null);
  await page.click('#btn-step');
  const st = await waitStatus(page, (s) => s.b.planning != null, null, 20000);
  assert.equal(st.b.steps, 0, 'B is still on its first step');
  assert.match(st.b.planning, /^planning step 1… \d+\.\d s$/);
  assert.equal(st.b.hud, st.b.planning, 'the HUD shows it');
  const t0 = Number(/… (\d+\.\d) s/.exec(st.b.planning)[1]);
  assert.ok(t0 >= 0.5, `shown only after 0.5 s (${t0} s)`);
  // The clock runs live.
  const later = await waitStatus(page, (s, t0) => s.b.planning == null || Number(/… (\d+\.\d) s/.exec(s.b.planning)[1]) >= t0 + 0.2, t0, 20000);
  if (later.b.planning) {
    await frames(page, 2);
    await page.screenshot({ path: path.join(ARTIFACTS, 'planning-hud.png') });
  }
  const done = await waitStatus(page, (s) => s.b.steps === 1, null, 60000);
  assert.equal(done.b.planning, null);
  assert.match(done.b.hud, /ms\/step/);
  assert.equal(done.a.planning, null);
  assert.deepEqual(errors, []);
});
