// What a student sees (issue 17): Pause shows both sides at the same control step; one sample's
// cost terms in the inspector equal the core's (and add up to its cost); the adaptation view
// (±1σ band, the mean's move, ESS as a share of K on one scale, the ESS ≈ 1 note and its larger-λ
// button); the other method re-planning a paused step from the same state without touching the
// race; a planner setting changed mid-race replaying with the CLI's digest; screenshots of the
// inspector, the adaptation view and the one-state comparison at three sizes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ARTIFACTS, ROOT, openBrowser, openPage, status, waitStatus, frames, pickedCard } from './helpers.mjs';

const ONE = 'env=car-racing&cars=1&seed=3&a.method=mppi&a.samples=300&b.method=ce&b.samples=100&b.ais_iterations=3';
const SIZES = [[1280, 720], [1024, 640], [390, 844]];

async function stepTo(page, n) {
  const from = (await status(page)).a.steps;
  for (let i = from + 1; i <= n; i++) {
    await page.click('#btn-step');
    await waitStatus(page, (s, i) => s.a.steps === i && s.b.steps === i && !s.a.running && !s.b.running, i);
  }
}

const inspected = (page) => waitStatus(page, (s) => s.inspecting && s.a.steps === s.b.steps && !s.a.running && !s.b.running
  && s.a.inspectedIterations > 0 && s.b.inspectedIterations > 0, null, 60000);

test('Pause shows both sides at the same control step', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // The default race (4 cars) as fast as it goes: the lockstep lets one side run ahead.
  const { page, errors } = await openPage(context, 'speed=max');
  for (const wait of [1500, 2300, 3100]) {
    await page.evaluate(() => window.mpopi.play());
    await page.waitForTimeout(wait);
    await page.evaluate(() => window.mpopi.pause());
    const st = await inspected(page);
    assert.equal(st.a.steps, st.b.steps);
    assert.ok(st.a.steps > 0);
  }
  assert.deepEqual(errors, []);
});

test('the speed shown is the speed reached', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'speed=4');
  await waitStatus(page, (s) => s.a.steps >= 5, null, 30000);
  const s0 = await status(page), t0 = Date.now();
  await page.waitForTimeout(4000);
  const s1 = await status(page), t1 = Date.now();
  const measured = (Math.min(s1.a.steps, s1.b.steps) - Math.min(s0.a.steps, s0.b.steps)) / ((t1 - t0) / 1000) / 10;
  assert.ok(s1.reachedSpeed != null, 'the reached speed is measured while playing');
  assert.ok(Math.abs(s1.reachedSpeed - measured) < 0.35 * Math.max(1, measured), `shown ×${s1.reachedSpeed}, measured ×${measured}`);
  assert.deepEqual(errors, []);
});

test('the inspector shows one sample’s cost terms, as the core recorded them', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${ONE}&paused=1`);
  // Every one of the 300 samples drawn (Settings › Trajectories drawn): ranks 1, 2, 3, …
  await page.evaluate(() => { const c = document.querySelector('#sel-cap'); c.value = '500'; c.dispatchEvent(new Event('change')); });
  await stepTo(page, 6);
  await inspected(page);
  await page.keyboard.press(']');
  await page.keyboard.press(']');
  await page.keyboard.press(']');
  const card = await pickedCard(page);
  assert.ok(card && card.pick.side === 'a' && Number.isInteger(card.pick.j), JSON.stringify(card));
  assert.deepEqual(card.terms.map(([n]) => n), ['speed bonus', 'centre distance', 'drift β', 'off track']);
  const sum = card.terms.reduce((x, [, v]) => x + v, 0);
  assert.ok(Math.abs(sum - card.total) <= 1e-9 * Math.max(1, Math.abs(card.total)), `${sum} vs ${card.total}`);
  assert.match(card.lines[0], /^rank 3 of 300/);
  const text = await page.textContent('#sample-card');
  assert.ok(text.includes('speed bonus') && text.includes('cost S ='), text);

  // An independent controller in the page, built from the same configuration and stepped as
  // far: its inspection holds the same sample with the same terms.
  const mine = await page.evaluate(async ({ j }) => {
    // The page's own modules (the core is installed by its start): the link's race, side A's config.
    const wasm = await import('./pkg/mpopi.js');
    await wasm.default();
    const { readLink } = await import('./link.js');
    const { configOf } = await import('./form.js');
    const form = readLink(location.search).form;
    const ctl = new wasm.Controller(configOf(form, 'a', { race: true }));
    for (let i = 0; i < 6; i++) ctl.step();
    const it = ctl.inspect(500)[0];
    const names = ctl.info().cost_terms;
    const width = names.length + 1;
    return { names, terms: Array.from(it.terms.slice(j * width, j * width + width)), cost: it.cost[j], sample: it.sample[j] };
  }, { j: card.pick.j });
  assert.deepEqual(mine.names, card.terms.map(([n]) => n));
  mine.names.forEach((n, i) => assert.equal(card.terms[i][1], mine.terms[i], n));
  assert.equal(mine.terms[mine.names.length], 0, 'α = 1: no control cost');
  assert.equal(card.total, mine.cost);
  assert.ok(card.title.includes(`#${mine.sample}`));

  // Pointing at the plan picks it.
  // The card follows the pick at the next drawn frame: wait for it rather than read it at once.
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => window.mpopi.card() === null, null, { timeout: 10000 });
  await page.keyboard.press('[');
  const plan = await pickedCard(page);
  assert.equal(plan.pick.j, 'plan');
  assert.ok(Math.abs(plan.terms.reduce((x, [, v]) => x + v, 0) - plan.total) < 1e-6 * Math.max(1, Math.abs(plan.total)));
  assert.deepEqual(errors, []);
});

test('the 4-car sample card says what its terms mean and that ] steps through the drawn samples (issue 23 §6.4)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=cars4-750&steps=5');
  await waitStatus(page, (s) => s.a.steps === 5 && s.b.steps === 5 && !s.playing && s.a.inspectedIterations > 0 && s.b.inspectedIterations > 0, null, 60000);
  await page.keyboard.press(']');
  const first = await pickedCard(page);
  assert.equal(first.pick.side, 'a');
  assert.ok(first.terms.some(([n, v]) => n === 'pair distance' && v > 0), JSON.stringify(first.terms));
  assert.match(first.notes[0], /pair distance = the distances between every pair of cars, which pulls the pack together/);
  assert.match(await page.textContent('#sample-card'), /pair distance = the distances between every pair of cars/);
  // MPPI's 750 samples drawn thinned to 200: the card says ] skips ranks, and it does.
  assert.match(first.lines[0], /^rank 1 of 750/);
  assert.ok(first.lines.some((l) => /^200 of 750 samples are drawn, evenly by rank \(best and worst kept\), so \] and \[ step about 3\.8 ranks at a time$/.test(l)), first.lines.join(' | '));
  await page.keyboard.press(']');
  await page.waitForFunction(() => /^rank 5 of 750/.test(window.mpopi.card().lines[0]), null, { timeout: 5000 });
  assert.doesNotMatch(JSON.stringify(await pickedCard(page)), /underflow/);
  assert.deepEqual(errors, []);
});

test('MountainCar: pointing at a future in its strip shows that sample’s terms', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=mountain-car&seed=2&paused=1');
  await stepTo(page, 5);
  await inspected(page);
  await page.keyboard.press(']');
  const card = await pickedCard(page);
  assert.deepEqual(card.terms.map(([n]) => n), ['goal bonus', 'speed bonus', 'time']);
  assert.equal(card.terms[2][1], 15, 'T = 15 steps of time cost, none at the goal');
  assert.ok(Math.abs(card.terms.reduce((x, [, v]) => x + v, 0) - card.total) < 1e-9 * Math.max(1, Math.abs(card.total)));
  // The mouse over A's strip picks a sample or the plan there.
  await page.keyboard.press('Escape');
  // Sweep the pointer over the canvas (in the page, as mouse pointermove events) until it picks.
  const hit = await page.evaluate(() => {
    const c = document.querySelector('#scene'), r = c.getBoundingClientRect();
    for (let y = r.top + 0.4 * r.height; y < r.bottom; y += 3) {
      for (let x = r.left + 10; x < r.right - 10; x += 3) {
        c.dispatchEvent(new PointerEvent('pointermove', { clientX: x, clientY: y, pointerType: 'mouse', bubbles: true }));
        const p = window.mpopi.pick();
        if (p) return p;
      }
    }
    return null;
  });
  assert.ok(hit && hit.side === 'a', `the pointer picks a line of A’s strip: ${JSON.stringify(hit)}`);
  await frames(page);
  assert.ok((await page.evaluate(() => window.mpopi.card())).title.startsWith('A · MPPI'));
  assert.deepEqual(errors, []);
});

test('the adaptation view and the ESS ≈ 1 note with its larger λ', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${ONE}&paused=1`);
  await stepTo(page, 5);
  await inspected(page);
  const textB = await page.textContent('.insp[data-side="b"] .insp-text');
  assert.match(textB, /±1σ band [\d.]+ m/);
  assert.match(textB, /mean moved [\d.]+ m since ℓ = 1/);
  await page.fill('#scrub', '1');
  await page.dispatchEvent('#scrub', 'input');
  await frames(page);
  assert.match(await page.textContent('.insp[data-side="b"] .insp-text'), /mean moved [\d.]+ m since ℓ = 0/);
  assert.match(await page.textContent('#scrub-hint'), /refitted 1×/);
  const note = page.locator('.insp[data-side="b"] .ess-note');
  assert.ok(await note.isVisible(), 'λ = 10 against costs of thousands: ESS ≈ 1 is explained');
  assert.match(await note.textContent(), /ESS ≈ 1 of 100: the runner-up costs .* λ = 10/);
  // The λ offered is ten times the best two samples' cost gap, rounded up to one digit.
  const offer = await note.locator('button').textContent();
  const lambda = Number(offer.match(/λ = (\d+)/)[1]);
  assert.match(String(lambda), /^[1-9]0*$/, offer);
  const gap = Number((await note.textContent()).match(/the runner-up costs ([\d.]+) more/)[1]);
  assert.ok(lambda >= 10 * gap * 0.99 && lambda <= 20 * gap * 1.01, `λ ${lambda} for a gap of ${gap}`);
  await note.locator('button').click();
  await waitStatus(page, (_, v) => new URL(location.href).searchParams.get('disturb') === `5:set:b.lambda=${v}`, lambda);
  await stepTo(page, 12);
  const st = await status(page);
  assert.equal(st.b.lambda, lambda);
  // The experiment's consequence, from the run: B's drive before and after the change.
  assert.match(await page.textContent('.insp[data-side="b"] .lambda-result'), new RegExp(`^B at λ = ${lambda} since step 6, over 7 steps against the 5 before: reward per step -?[\\d.]+ \\(before: -?[\\d.]+\\), speed [\\d.]+ \\(before: [\\d.]+\\), ESS [\\d.]+ \\(before: [\\d.]+\\): it drove (better|worse)`));
  assert.equal(st.a.lambda, 10);
  assert.ok(st.b.ess > 1.5, `ESS ${st.b.ess} with λ = ${lambda}`);
  assert.match(await page.textContent('#cli'), new RegExp(`--planner ce .*--disturb 5:set:lambda=${lambda}`));
  assert.doesNotMatch((await page.textContent('#cli')).split('\n').find((l) => l.includes('--planner mppi')), /--disturb/);
  assert.deepEqual(errors, []);
});

test('the other method re-plans a paused step from the same state; the race is untouched', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${ONE}&paused=1`);
  await stepTo(page, 8);
  await inspected(page);
  const before = await status(page);
  await page.click('.btn-compare[data-side="a"]');
  const cmp = await waitStatus(page, () => window.mpopi.compare() !== null).then(() => page.evaluate(() => window.mpopi.compare()));
  assert.equal(cmp.from, 'a');
  assert.equal(cmp.step, 8);
  assert.equal(cmp.iterations, 3, 'CE 100×3 from A’s state draws its 3 batches');
  await frames(page);
  assert.deepEqual((await page.evaluate(() => window.mpopi.compare())).drawn, ['a', 'a2']);
  // A larger λ offered in either box changes the race's side, never the copy (issue 23 §6.8).
  for (const id of ['a', 'b']) {
    const text = await page.textContent(`.insp[data-side="${id}"] .btn-lambda`);
    assert.match(text, new RegExp(`^Try λ = \\d+ for ${id.toUpperCase()} in the race, from the next step${id === 'b' ? ' \\(not for the copy shown here\\)' : '$'}`), text);
  }
  const after = await status(page);
  assert.equal(after.a.digest, before.a.digest);
  assert.equal(after.b.digest, before.b.digest);
  // Going on from here gives the run a page without the re-plan gives.
  await page.click('.btn-compare[data-side="a"]');
  await stepTo(page, 11);
  const on = await status(page);
  const plain = await openPage(context, `${ONE}&steps=11`);
  const p = await waitStatus(plain.page, (s) => !s.playing && s.a.steps === 11 && s.b.steps === 11, null, 60000);
  assert.equal(on.a.digest, p.a.digest);
  assert.equal(on.b.digest, p.b.digest);
  await plain.page.close();
  assert.deepEqual(errors, []);
});

test('in the one-state comparison a larger λ is offered for the race’s side, never the copy shown (issue 23 §6.8)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // λ = 0.1 against costs of thousands: every batch has ESS ≈ 1, so both boxes offer a larger λ.
  const { page, errors } = await openPage(context, `${ONE}&a.lambda=0.1&b.lambda=0.1&steps=4`);
  await waitStatus(page, (s) => !s.playing && s.a.steps === 4 && s.b.steps === 4 && s.a.inspectedIterations > 0 && s.b.inspectedIterations > 0, null, 60000);
  await page.click('.btn-compare[data-side="a"]');
  await waitStatus(page, () => window.mpopi.compare() !== null);
  await frames(page, 3);
  assert.equal(await page.textContent('.insp[data-side="b"] h4'), 'B’s CE from A’s state');
  for (const id of ['a', 'b']) assert.ok(await page.locator(`.insp[data-side="${id}"] .btn-lambda`).isVisible(), `${id} offers a larger λ`);
  assert.match(await page.textContent('.insp[data-side="a"] .btn-lambda'), /^Try λ = \d+ for A in the race, from the next step$/);
  assert.match(await page.textContent('.insp[data-side="b"] .btn-lambda'), /^Try λ = \d+ for B in the race, from the next step \(not for the copy shown here\)$/);
  // Taking it changes B in the race (a schedule entry of B), and the copy is not re-planned.
  await page.click('.insp[data-side="b"] .btn-lambda');
  await waitStatus(page, () => /^4:set:b\.lambda=\d+$/.test(new URL(location.href).searchParams.get('disturb') || ''));
  assert.deepEqual(errors, []);
});

test('a planner setting changed mid-race is part of the run and replays', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${ONE}&paused=1`);
  await stepTo(page, 4);
  // Settings: B's λ and K (the lock off, so A keeps its K), then "Apply from the next step".
  await page.click('#tab-settings');
  await page.uncheck('[data-key="lock"]');
  await page.fill('[data-side="b"][data-key="lambda"]', '40');
  await page.fill('[data-side="b"][data-key="samples"]', '60');
  await page.click('#btn-live');
  const q = await waitStatus(page, () => /set/.test(new URL(location.href).searchParams.get('disturb') || '')).then(() => new URL(page.url()).searchParams.get('disturb'));
  assert.equal(q, '4:set:b.samples=60,4:set:b.lambda=40');
  await stepTo(page, 12);
  const st = await status(page);
  assert.equal(st.b.samples, 60);
  assert.equal(st.b.lambda, 40);
  assert.equal(st.b.steps, 12);

  await t.test('reopening the link replays it', async () => {
    const url = new URL(page.url()).search.slice(1).replace('&paused=1', '');
    const again = await openPage(context, `${url}&steps=12`);
    const r = await waitStatus(again.page, (s) => !s.playing && s.a.steps === 12 && s.b.steps === 12, null, 60000);
    assert.equal(r.a.digest, st.a.digest);
    assert.equal(r.b.digest, st.b.digest);
    await again.page.close();
  });

  await t.test('the CSV holds it', async () => {
    const csv = await page.evaluate(() => window.mpopi.csv());
    const [head, ...rows] = csv.trim().split('\n').map((l) => l.split(','));
    const k = head.indexOf('samples'), s = head.indexOf('steps');
    const b = rows.filter((r) => r[0] === 'b');
    assert.equal(b.find((r) => Number(r[s]) === 4)[k], '100');
    assert.equal(b.find((r) => Number(r[s]) === 5)[k], '60');
    const set = head.indexOf('set');
    assert.deepEqual(rows.filter((r) => r[set]).map((r) => [r[0], Number(r[s]), r[set]]), [['b', 5, 'samples=60;lambda=40']]);
  });

  const cli = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');
  await t.test('the CLI replays both sides', { skip: !fs.existsSync(cli) && `no CLI at ${cli}` }, async () => {
    const lines = (await page.textContent('#cli')).split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.match(lines[1], /--disturb 4:set:samples=60,4:set:lambda=40/);
    for (const [cmd, expected] of [[lines[0], st.a.digest], [lines[1], st.b.digest]]) {
      const out = execFileSync(cli, ['run', ...cmd.split(/\s+/).slice(2), '--threads', '1'], { encoding: 'utf8' });
      const trial = JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"')));
      assert.equal(trial.digest, expected, cmd);
    }
  });
  assert.deepEqual(errors, []);
});

test('screenshots: the inspector, the adaptation view and the one-state comparison', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const [width, height] of SIZES) {
    const { page, errors } = await openPage(context, 'scenario=car1-starved&paused=1', { viewport: { width, height } });
    await stepTo(page, 12);
    await inspected(page);
    // The inspector: B's third-best sample picked.
    await page.keyboard.press(']');
    await page.keyboard.press(']');
    await frames(page, 3);
    const card = await page.evaluate(() => window.mpopi.card());
    assert.ok(card, 'a sample is picked');
    await frames(page, 4);
    await page.locator('.stage').screenshot({ path: path.join(ARTIFACTS, `inspector-${width}x${height}.png`) });
    // The adaptation: B's batches side by side (ℓ = 1 shown: band, mean and its move).
    await page.keyboard.press('Escape');
    await page.selectOption('#sel-multiples', 'b');
    await page.fill('#scrub', '1');
    await page.dispatchEvent('#scrub', 'input');
    await frames(page, 4);
    await page.locator('.stage').screenshot({ path: path.join(ARTIFACTS, `adaptation-${width}x${height}.png`) });
    await page.selectOption('#sel-multiples', '');
    // One state, both methods.
    await page.click('.btn-compare[data-side="a"]');
    await waitStatus(page, () => window.mpopi.compare() !== null);
    await frames(page, 6);
    await page.locator('.stage').screenshot({ path: path.join(ARTIFACTS, `one-state-${width}x${height}.png`) });
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('"Back to the race" does not outlive its comparison: another scenario ends it (issue 29 §6.4)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, `${ONE}&paused=1`);
  await stepTo(page, 4);
  await inspected(page);
  await page.click('.btn-compare[data-side="a"]');
  await waitStatus(page, () => window.mpopi.compare() !== null);
  assert.equal(await page.textContent('.btn-compare[data-side="a"]'), 'Back to the race');
  await page.selectOption('#sel-scenario', 'car1-1125');
  await waitStatus(page, () => window.mpopi.scenario() === 'car1-1125' && window.mpopi.compare() === null);
  await frames(page);
  assert.equal(await page.textContent('.btn-compare[data-side="a"]'), 'What would B do from A’s state?');
  assert.deepEqual(errors, []);
});
