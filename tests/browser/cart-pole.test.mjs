// CartPole: the reference's continuous cart-pole as the page draws it (cart, pole, the tips of the
// sampled futures and their angles over the horizon); a whole episode replays in the CLI to the
// same digests, and a sample picked on the angle strip opens its card.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ROOT, ARTIFACTS, openBrowser, openPage, waitStatus, frames, pickedCard, canvasStats } from './helpers.mjs';

const CLI = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');

test('CartPole runs to the end, and the CLI commands on the page replay it', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=cart-pole&seed=3&speed=max');
  const end = await waitStatus(page, (s) => s.a.done && s.b.done, null, 60000);
  assert.equal(end.env, 'cart-pole');
  assert.deepEqual([end.a.method, end.a.samples, end.a.iterations], ['mppi', 100, 1]);
  assert.deepEqual([end.b.method, end.b.samples, end.b.iterations], ['ce', 20, 5]);
  // A balanced episode is 201 steps with 200 earned; one that fell earned one less than its steps.
  for (const s of [end.a, end.b]) assert.ok(s.totalReward === s.steps - 1 && s.steps <= 201, JSON.stringify(s));
  await page.waitForFunction(() => /Steps upright/.test(document.querySelector('#summary').textContent));
  const rows = await page.evaluate(() => [...document.querySelectorAll('#summary tbody tr')].map((tr) => [...tr.cells].map((c) => c.textContent)));
  assert.deepEqual(rows.find((r) => r[0] === 'Steps upright'), ['Steps upright', String(end.a.totalReward), String(end.b.totalReward)]);
  await t.test('both CLI commands give the page’s digests', { skip: !fs.existsSync(CLI) && `no CLI at ${CLI}` }, async () => {
    const commands = (await page.textContent('#cli')).split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.equal(commands.length, 2);
    for (const [cmd, side] of [[commands[0], end.a], [commands[1], end.b]]) {
      assert.match(cmd, /--env cart-pole /);
      const out = execFileSync(CLI, ['run', ...cmd.split(/\s+/).slice(2), '--threads', '1'], { encoding: 'utf8' });
      const trial = JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"')));
      assert.equal(trial.digest, side.digest, cmd);
      assert.equal(trial.steps, side.steps, cmd);
    }
  });
  assert.deepEqual(errors, []);
});

test('CartPole draws every kept future on its angle strip, and a picked future opens its card', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=cart-pole&seed=3&steps=30&paused=1');
  await waitStatus(page, (s) => s.a.steps === 30 && s.b.steps === 30 && !s.a.running && !s.b.running, null, 30000);
  await page.waitForFunction(() => window.mpopi.poles().length === 2 && window.mpopi.poles().every((p) => p.futures > 0), null, { timeout: 10000 });
  await frames(page, 3);
  const poles = await page.evaluate(() => window.mpopi.poles());
  const st = await page.evaluate(() => window.mpopi.status());
  assert.deepEqual(poles.map((p) => p.side), ['a', 'b']);
  for (const p of poles) {
    assert.ok(p.span >= 2 && p.span <= 15 + 1e-9, `span ±${p.span}°`);
    assert.equal(p.limitsShown, p.span >= 12 - 1e-6, 'the ±12° lines are drawn exactly when the scale reaches them');
  }
  // A's one batch of 100 and B's last batch of at most 20, each future a line.
  assert.ok(poles[0].futures > 20 && poles[0].futures <= 100 && poles[1].futures <= 20, JSON.stringify(poles));
  const px = await canvasStats(page, { orange: '#ff9f43', blue: '#4ea8ff' });
  assert.ok(px.counts.orange > 30 && px.counts.blue > 30 && px.colourful > 1500, JSON.stringify(px.counts));
  await page.screenshot({ path: path.join(ARTIFACTS, 'cart-pole-view.png') });
  // Pick the best kept future of A at its 8th step: its card opens with the one cost term.
  const pt = await page.evaluate(() => {
    const s = window.mpopi.poles()[0];
    const last = window.mpopi.polePoint('a', 0, 7);
    return { last, s };
  });
  assert.ok(pt.last && pt.last[1] > pt.s.y && pt.last[1] < pt.s.y + pt.s.h, JSON.stringify(pt));
  await page.mouse.click(pt.last[0], pt.last[1]);
  const card = await pickedCard(page);
  assert.ok(card.terms.some(([name]) => name === 'upright'), JSON.stringify(card));
  const sum = card.terms.reduce((a, [, v]) => a + v, 0);
  assert.ok(Math.abs(sum - card.total) < 1e-6 * Math.max(1, Math.abs(card.total)), `terms ${sum} vs total ${card.total}`);
  assert.equal(st.env, 'cart-pole');
  assert.deepEqual(errors, []);
});

test('the tapped CartPole scenario: its pushes apply, and CE stops after one batch while its best futures stay up', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { SCENARIOS } = await import('../../www/scenarios.js');
  const sc = SCENARIOS.find((x) => x.id === 'cart-pole-taps');
  assert.ok(sc, 'the scenario is measured');
  // The title says MPOPI loses: the measured verdict is MPPI's (side A), by intervals apart.
  assert.match(sc.title, /MPOPI loses/);
  assert.deepEqual([sc.verdict, sc.a.method, sc.b.method], ['a', 'mppi', 'ce']);
  for (const cmd of sc.commands) assert.match(cmd, new RegExp(`--disturb ${sc.disturb} `));
  const { page, errors } = await openPage(context, `scenario=cart-pole-taps&steps=20&paused=1`);
  await waitStatus(page, (s) => s.a.steps === 20 && s.b.steps === 20 && !s.a.running && !s.b.running, null, 30000);
  assert.equal(await page.evaluate(() => window.mpopi.disturb()), sc.disturb);
  // Before the first tap the pole is near upright: B's shown step stopped after its first batch,
  // its 4 elites (round(20 · 0.2)) costing the same.
  await page.waitForFunction(() => /stopped early after 1 of 5 batches \(20 of 100 rollouts\): its 4 best samples cost the same/.test(document.body.textContent), null, { timeout: 10000 });
  assert.deepEqual(errors, []);
});
