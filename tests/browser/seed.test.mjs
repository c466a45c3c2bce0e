// "New seed": a fresh seed drawn in the wasm core from the platform's randomness; it lands in
// the seed field and the link, and the race restarts with it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, waitStatus } from './helpers.mjs';

test('New seed draws a fresh seed and restarts the race with it', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=car1-1125');
  await waitStatus(page, (s) => s.a.steps >= 3);
  await page.click('#tab-settings');
  const seeds = [];
  for (let k = 0; k < 2; k++) {
    await page.click('#btn-seed');
    const seed = await page.evaluate(() => window.mpopi.seed());
    assert.match(seed, /^[1-9][0-9]{0,5}$/);
    seeds.push(seed);
    assert.equal(new URL(page.url()).searchParams.get('seed'), seed, 'the link carries it');
    assert.equal(await page.inputValue('#f-seed'), seed, 'the seed field shows it');
    assert.equal(new URL(page.url()).searchParams.get('scenario'), 'car1-1125', 'still the same scenario');
    // The race restarted: it runs again from step 0 with the new seed.
    await waitStatus(page, (s) => s.a.steps >= 1 && s.a.steps < 200 && s.a.historyLength === s.a.steps);
    assert.match(await page.textContent('#scenario-seed'), new RegExp(`This race uses seed ${seed}\\.`));
  }
  assert.notEqual(seeds[0], seeds[1], `two clicks, two seeds (${seeds.join(', ')})`);
  // Many draws are all in range and not all equal.
  const many = await page.evaluate(async () => { const m = await import('./pkg/mpopi.js'); return Array.from({ length: 200 }, () => m.random_seed()); });
  assert.ok(many.every((x) => Number.isInteger(x) && x >= 1 && x <= 999999));
  assert.ok(new Set(many).size > 190);
  assert.deepEqual(errors, []);
});
