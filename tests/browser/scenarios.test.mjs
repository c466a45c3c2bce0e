// The scenario presets: www/scenarios.js is what scripts/scenario-texts.mjs makes of
// results/scenarios/*.jsonl; every preset opens from its link (scenario=ID) and from the menu
// with its planners and typical seed; the header's claim and the "This race" block follow the
// measured verdict (a tie says tie, and no preset claims a difference its intervals do not show).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ARTIFACTS, ROOT, openBrowser, openPage, waitStatus } from './helpers.mjs';
import { SCENARIOS } from '../../www/scenarios.js';

const apart = (x, y) => x[2] < y[1] || y[2] < x[1]; // [mean, lo, hi]

test('scenario presets', async (t) => {
  await t.test('www/scenarios.js is up to date with results/scenarios/', () => {
    execFileSync('node', [path.join(ROOT, 'scripts', 'scenario-texts.mjs'), '--check'], { encoding: 'utf8' });
  });

  await t.test('a verdict is claimed only where the intervals are apart', () => {
    for (const sc of SCENARIOS) {
      const nums = sc.numbers;
      for (const [key, v] of Object.entries(nums)) {
        if (!v || !Array.isArray(v.a) || v.a.length !== 3) continue;
        assert.equal(v.winner != null, apart(v.a, v.b), `${sc.id} ${key}`);
      }
      if (sc.verdict === 'tie') assert.match(sc.sentence, /^A tie/);
    }
  });

  const { context, close } = await openBrowser();
  t.after(close);
  for (const sc of SCENARIOS) {
    await t.test(`${sc.id} opens from its link`, async () => {
      const { page, errors } = await openPage(context, `scenario=${sc.id}&paused=1`);
      const st = await waitStatus(page, (s) => s.a.samples != null && s.b.samples != null);
      assert.equal(st.env, sc.env);
      for (const id of ['a', 'b']) {
        assert.equal(st[id].method, sc[id].method);
        assert.equal(st[id].samples, sc[id].samples);
        assert.equal(st[id].iterations, sc[id].ais_iterations);
      }
      const url = new URL(page.url()).searchParams;
      assert.equal(url.get('seed'), String(sc.seed));
      assert.equal(url.get('scenario'), sc.id);
      assert.equal(await page.inputValue('#sel-scenario'), sc.id);
      const claim = await page.textContent('#claim');
      // One verdict, the same words: a tie or a small win reads as (near) tie in the header too.
      if (sc.verdict === 'tie' || sc.strength === 'small') assert.match(claim, /tie/);
      else assert.doesNotMatch(claim, /tie/);
      if (sc.strength === 'small') assert.match(await page.textContent('#scenario-verdict'), /near tie/);
      assert.equal(await page.textContent('#scenario-sentence'), `Measured: ${sc.sentence}`);
      assert.match(await page.textContent('#scenario-cli'), /mpopi run .*--trials \d+ --seed 1( --disturb \S+)? --json/);
      await page.screenshot({ path: path.join(ARTIFACTS, `scenario-${sc.id}.png`) });
      assert.deepEqual(errors, []);
      await page.close();
    });
  }

  await t.test('the menu switches scenarios; edited settings show as custom', async () => {
    const { page, errors } = await openPage(context, `scenario=${SCENARIOS[0].id}&paused=1`);
    const other = SCENARIOS[SCENARIOS.length - 1];
    await page.selectOption('#sel-scenario', other.id);
    const st = await waitStatus(page, (s, o) => s.a.samples === o.a.samples && s.b.samples === o.b.samples && s.a.steps >= 1, other, 60000);
    assert.equal(st.env, other.env);
    assert.equal(new URL(page.url()).searchParams.get('scenario'), other.id);
    await page.click('#tab-settings');
    await page.fill('#f-seed', '77');
    await page.click('#btn-reset');
    await waitStatus(page, (s) => s.a.steps >= 1);
    assert.equal(await page.inputValue('#sel-scenario'), other.id, 'another seed is still the scenario');
    await page.fill('[data-side="b"][data-key="lambda"]', '5');
    await page.click('#btn-reset');
    await page.waitForFunction(() => window.mpopi.scenario() === null);
    assert.equal(await page.inputValue('#sel-scenario'), '');
    assert.match(await page.textContent('#claim'), /not always/);
    assert.equal(new URL(page.url()).searchParams.get('scenario'), null);
    assert.deepEqual(errors, []);
    await page.close();
  });
});
