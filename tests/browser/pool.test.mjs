// The rollout pool (www/pool.js, src/pool.rs): with `cores=N` each side rolls its batches out
// on N workers, and a run gives the same digests as with one (and as the CLI) in car racing,
// the 2-D lesson, MountainCar and CartPole, and as the page's own pool of 1 in HalfCheetah
// (each rollout worker its own MuJoCo); the paused step's tools work with a pool of 3; a
// rollout worker that throws or is terminated stops its side with a message naming it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ROOT, openBrowser, openPage, waitStatus, pickedCard } from './helpers.mjs';

const CLI = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');

/** Runs `query` to `steps` with `cores` workers a side; the status there. */
async function runTo(context, query, cores, steps) {
  const { page, errors } = await openPage(context, `${query}&cores=${cores}&steps=${steps}&speed=max`);
  // Both sides at `steps`, or done before (the lesson's flag).
  const st = await waitStatus(page, (s, n) => !s.playing && [s.a, s.b].every((x) => x.steps === n || (x.done && !x.running)), steps, 90000);
  const pools = await page.evaluate(() => window.mpopi.pools());
  return { page, errors, st, pools };
}

// K above one chunk of 64 samples on both sides, so a pool of 2 or 3 splits every batch.
const RACES = [
  ['car-racing', 'env=car-racing&cars=2&seed=5&a.samples=200&b.method=ce&b.samples=150&b.ais_iterations=3', 6],
  ['valley', 'env=valley&seed=4&a.samples=200&b.method=cma&b.samples=130&b.ais_iterations=4&lock=0', 8],
  ['mountain-car', 'env=mountain-car&seed=3&a.samples=150&b.method=mu&b.samples=130&b.ais_iterations=3&lock=0&disturb=4:kick:3', 20],
  ['cart-pole', 'env=cart-pole&seed=2&a.samples=140&b.method=mu-sigma&b.samples=140&b.ais_iterations=3&lock=0&disturb=5:kick:10', 30],
  // The pool's pieces are units of 8 samples, so CE's batches of 50 split too.
  ['half-cheetah', 'env=half-cheetah&seed=1&lock=0&a.samples=100&b.method=ce&b.samples=50&b.ais_iterations=3', 3],
];

test('a run has the same digests with 1, 2 and 3 rollout workers a side, and the CLI’s', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const [env, query, steps] of RACES) {
    await t.test(env, async () => {
      const one = await runTo(context, query, 1, steps);
      assert.deepEqual(one.pools.a, { size: 1, asked: 1, why: 'one worker asked' });
      for (const cores of [2, 3]) {
        const pooled = await runTo(context, query, cores, steps);
        assert.equal(pooled.pools.a.size, cores, JSON.stringify(pooled.pools));
        assert.equal(pooled.pools.b.size, cores);
        assert.equal(pooled.st.a.digest, one.st.a.digest, `${env}, A with ${cores} workers`);
        assert.equal(pooled.st.b.digest, one.st.b.digest, `${env}, B with ${cores} workers`);
        const rows = await pooled.page.evaluate(() => [...document.querySelectorAll('#summary tbody tr')].map((tr) => [...tr.cells].map((c) => c.textContent)));
        const workers = rows.find((r) => r[0] === 'Workers');
        for (const cell of workers.slice(1)) {
          // The rule sends the first two batches out (the first is its warm-up) whatever it decides then.
          const m = cell.match(new RegExp(`^${cores} · (\\d+) % sent$`));
          assert.ok(m && Number(m[1]) > 0, `${env}: ${cell}`);
        }
        // The HUD says so too (while the episode runs: after it, the HUD gives the outcome).
        for (const side of [pooled.st.a, pooled.st.b]) if (!side.done) assert.match(side.hud, new RegExp(` · ${cores} workers$`), side.hud);
        assert.deepEqual(pooled.errors, []);
        await pooled.page.close();
      }
      // MuJoCo's robots run natively on another MuJoCo build: the page's own pool of 1 is the reference.
      if (fs.existsSync(CLI) && env !== 'half-cheetah') {
        const commands = (await one.page.textContent('#cli')).split('\n').filter((l) => l.startsWith('mpopi run'));
        for (const [cmd, side] of [[commands[0], one.st.a], [commands[1], one.st.b]]) {
          const args = cmd.split(/\s+/).slice(2);
          // Worlds with a settable cap carry --max-steps; the others are cut at `steps` by hand.
          if (!args.includes('--max-steps')) continue;
          const out = execFileSync(CLI, ['run', ...args, '--threads', '1'], { encoding: 'utf8' });
          assert.equal(JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"'))).digest, side.digest, cmd);
        }
      }
      assert.deepEqual(one.errors, []);
      await one.page.close();
    });
  }
});

test('with a pool of 3: Step, the inspection and the AIS slider, the sample card, the lens, a re-plan and a mid-race change', async () => {
  const { context, close } = await openBrowser();
  try {
    const query = 'env=car-racing&cars=1&seed=8&a.samples=200&b.method=cma&b.samples=150&b.ais_iterations=3';
    /** The paused page after 4 steps with the Step button, and what its tools show. @param {number} cores */
    const paused = async (cores) => {
      const { page, errors } = await openPage(context, `${query}&cores=${cores}&paused=1`);
      await waitStatus(page, (s) => s.a.samples != null && s.b.samples != null);
      for (let i = 1; i <= 4; i++) {
        await page.click('#btn-step');
        await waitStatus(page, (s, i) => s.a.steps === i && s.b.steps === i && !s.a.running && !s.b.running, i);
      }
      const st = await waitStatus(page, (s) => s.b.inspectedIterations > 0);
      // The AIS slider at its first batch, and a sample's card (the best of A's shown batch).
      await page.$eval('#scrub', (el) => { el.value = '0'; el.dispatchEvent(new Event('input', { bubbles: true })); });
      await page.keyboard.press(']');
      const card = await pickedCard(page);
      await page.keyboard.press('Escape');
      // The lens of the paused step.
      // The lens of one state (both methods from A's state, one grid).
      await page.selectOption('#sel-inspect', 'lens');
      await page.waitForFunction(() => { const v = window.mpopi.views(); return v.oneState && v.oneState.panels.a && v.oneState.panels.b; }, null, { timeout: 60000, polling: 100 });
      const lens = await page.evaluate(() => window.mpopi.views().oneState);
      await page.keyboard.press('Escape');
      await page.selectOption('#sel-inspect', '');
      // What would B do from A's state: a re-plan on a copy, read once its scene is drawn (A as it
      // ran beside its twin 'a2'; the frame before the re-plan arrived still shows A and B).
      await page.click('.btn-compare[data-side="a"]');
      await page.waitForFunction(() => { const c = window.mpopi.compare(); return c != null && c.drawn.includes('a2'); }, null, { timeout: 30000 });
      const compare = await page.evaluate(() => window.mpopi.compare());
      return { page, errors, st, card, lens, compare };
    };
    const one = await paused(1);
    const three = await paused(3);
    assert.equal(three.st.a.digest, one.st.a.digest);
    assert.equal(three.st.b.digest, one.st.b.digest);
    assert.equal(three.st.b.inspectedIterations, one.st.b.inspectedIterations);
    assert.deepEqual(three.card, one.card, 'the same sample card');
    assert.deepEqual(three.lens, one.lens, 'the same lens');
    assert.deepEqual(three.compare, one.compare, 'the same re-plan');
    assert.deepEqual([...one.errors, ...three.errors], []);
    // A mid-race change of K, pooled, as the unpooled run with the same change.
    const changed = `${query}&disturb=4:set:b.samples=130`;
    const ref = await runTo(context, changed, 1, 6);
    const pooled = await runTo(context, changed, 3, 6);
    assert.equal(pooled.st.b.samples, 130);
    assert.equal(pooled.st.b.digest, ref.st.b.digest, 'a change of K mid-race, pooled');
    assert.deepEqual(pooled.errors, []);
  } finally {
    await close();
  }
});

test('a rollout worker that throws, or is terminated, stops its side with a message naming it', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const how of ['throw', 'terminate']) {
    await t.test(how, async () => {
      const { page } = await openPage(context, 'env=car-racing&cars=1&seed=3&a.samples=200&cores=3&paused=1');
      await waitStatus(page, (s) => s.a.samples != null && s.b.samples != null);
      await page.evaluate((how) => window.mpopi.poolFault('a', 1, how), how);
      await page.click('#btn-step');
      const st = await waitStatus(page, (s) => s.a.lastError, null, 20000);
      assert.match(st.a.lastError, /rollout worker 2 of 3 (failed: .*test failure of a rollout worker|was terminated).*this side stopped mid-step/);
      assert.ok(st.a.fatal, 'the side is stopped');
      await page.close();
    });
  }
});

test('Settings’ Workers per side sets the pool at Reset, and the link carries it', async () => {
  const { context, close } = await openBrowser();
  try {
    const { page, errors } = await openPage(context, 'env=car-racing&cars=1&seed=3&a.samples=200&paused=1&tab=settings');
    await waitStatus(page, (s) => s.a.samples != null && s.b.samples != null);
    const auto = await page.evaluate(() => Math.max(1, Math.floor((navigator.hardwareConcurrency - 1) / 2)));
    assert.equal((await page.evaluate(() => window.mpopi.pools())).a.size, auto, 'auto: the machine’s cores less one, split between the sides');
    assert.equal(await page.inputValue('#f-cores'), 'auto');
    await page.selectOption('#f-cores', '2');
    assert.equal(new URL(page.url()).searchParams.get('cores'), '2');
    await page.click('#btn-reset');
    await page.waitForFunction(() => { const p = window.mpopi.pools(); return p.a && p.a.size === 2 && p.b && p.b.size === 2; }, null, { timeout: 20000 });
    assert.deepEqual(errors, []);
    // A time-budgeted race plans in each side's own worker, and the Workers row says why.
    const timed = await openPage(context, 'env=car-racing&cars=1&seed=3&budget=time&budget_ms=40&cores=2&paused=1');
    await timed.page.waitForFunction(() => { const p = window.mpopi.pools(); return p.a && p.b; }, null, { timeout: 20000 });
    assert.deepEqual((await timed.page.evaluate(() => window.mpopi.pools())).a, { size: 1, asked: 2, why: 'time budget' });
    await timed.page.waitForFunction(() => /1 \(time budget\)/.test(document.querySelector('#summary').textContent), null, { timeout: 10000 });
  } finally {
    await close();
  }
});
