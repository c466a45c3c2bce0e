// HalfCheetah in the page: the car page never fetches MuJoCo; the live scenario plans with the
// Rust core over MuJoCo's wasm build in each worker (both sides advance in lockstep, the AIS
// iteration slider and the side-by-side view redraw the robot's clouds); the replay scenario
// plays the committed native runs in real time and says so.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, frames, canvasStats, pickedCard } from './helpers.mjs';

const RANKS = { green: '#1a9850', red: '#d73027' };

test('HalfCheetah scenarios', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('the default car page fetches no MuJoCo code or data', async () => {
    const requests = [];
    context.on('request', (r) => requests.push(r.url()));
    const { page, errors } = await openPage(context, '');
    await waitStatus(page, (s) => s.a.steps >= 3 && s.b.steps >= 3);
    context.removeAllListeners('request');
    // Only the menu's scenario text (scenarios-mujoco.js) loads; the simulator (11 MB), its
    // model driver and the view come with a MuJoCo scenario.
    assert.deepEqual(requests.filter((u) => /mujoco(_wasm|-sim|-worker|-view)|\/data\//i.test(u)), []);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('live: both sides plan, pause at the same step, the iteration views work', async () => {
    const { page, errors } = await openPage(context, 'scenario=half-cheetah-live&steps=3');
    const st = await waitStatus(page, (s) => s.a.steps === 3 && s.b.steps === 3 && !s.playing && s.b.inspectedIterations === 5 && s.a.inspectedIterations === 1, null, 50000);
    assert.equal(st.env, 'half-cheetah');
    assert.equal(st.a.samples, 250);
    assert.deepEqual([st.b.samples, st.b.iterations], [50, 5]);
    assert.match(st.a.digest, /^[0-9a-f]{16}$/);
    assert.ok(Number.isFinite(st.a.totalReward) && Number.isFinite(st.b.totalReward));
    // The sample card splits a HalfCheetah sample's cost into its own terms, which sum to it.
    await page.keyboard.press(']');
    const card = await pickedCard(page, 20000);
    assert.deepEqual(card.terms.map(([n]) => n), ['forward speed', 'control']);
    const sum = card.terms.reduce((x, [, v]) => x + v, 0);
    assert.ok(Math.abs(sum - card.total) <= 1e-9 * Math.max(1, Math.abs(card.total)), `${sum} vs ${card.total}`);
    await page.keyboard.press('Escape');
    await frames(page);
    const live = await canvasStats(page, RANKS);
    assert.ok(live.counts.green > 30 && live.counts.red > 30, `sample clouds by rank: ${JSON.stringify(live.counts)}`);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-live.png') });
    // ℓ = 0: CE's unadapted first batch.
    await page.fill('#scrub', '0');
    await page.dispatchEvent('#scrub', 'input');
    await frames(page);
    assert.match(await page.textContent('#scrub-label'), /ℓ = 0/);
    assert.notEqual((await canvasStats(page)).hash, live.hash, 'the first batch is drawn');
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-iteration-0.png') });
    await page.selectOption('#sel-multiples', 'b');
    await frames(page);
    const multiples = await canvasStats(page, RANKS);
    assert.ok(multiples.counts.green > 30, `every batch drawn: ${JSON.stringify(multiples.counts)}`);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-side-by-side.png') });
    await page.selectOption('#sel-multiples', '');
    // Play, then Pause while a step is in progress: both sides stop at one control step.
    await page.click('#btn-play');
    await waitStatus(page, (s) => s.a.steps >= 4 || s.b.steps >= 4, null, 20000);
    await page.click('#btn-play');
    const paused = await waitStatus(page, (s) => !s.playing && !s.a.running && !s.b.running && s.a.steps === s.b.steps && s.b.inspectedIterations === 5, null, 20000);
    assert.ok(paused.a.steps >= 4);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('replay: the native runs play in real time, marked as a replay', async () => {
    const { page, errors } = await openPage(context, 'scenario=half-cheetah-replay');
    const st = await waitStatus(page, (s) => s.a.steps >= 30 && s.b.steps >= 30, null, 20000);
    assert.match(st.a.label, /replay/);
    assert.match(st.a.digest, /native/);
    assert.ok(Math.abs(st.a.steps - st.b.steps) <= 2, `lockstep: ${st.a.steps} vs ${st.b.steps}`);
    await frames(page);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-replay.png') });
    // The Experiment tab says where MuJoCo trials run instead of starting workers that cannot.
    await page.click('#tab-experiment');
    await page.click('#exp-run');
    assert.match(await page.textContent('#exp-error'), /MuJoCo trials take minutes/);
    assert.deepEqual(errors, []);
    await page.close();
    // Ant: a replay only (too slow to plan live), drawn through the same view.
    const ant = await openPage(context, 'scenario=ant-replay');
    const sa = await waitStatus(ant.page, (s) => s.a.steps >= 10 && s.b.steps >= 10, null, 20000);
    assert.equal(sa.env, 'ant');
    await frames(ant.page);
    await ant.page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-ant-replay.png') });
    assert.deepEqual(ant.errors, []);
    await ant.page.close();
  });

  await t.test('the camera rises with a robot that leaves the lane upward, and only then', async () => {
    const { page } = await openPage(context, 'scenario=half-cheetah-replay&paused=1');
    const rise = await page.evaluate(async () => {
      const { cameraRise } = await import('./mujoco-view.js');
      // One sphere of radius 0.1 m, its centre at height z (a pose: position, then rotation).
      const side = (z) => ({ info: { geoms: { ngeom: 1, type: [2], size: [0.1, 0, 0] } }, bodies: [0, 0, z, 1, 0, 0, 0, 1, 0, 0, 0, 1] });
      return [cameraRise(side(0.5), 1.05), cameraRise(side(1.5), 1.05), cameraRise(side(1.5), 2)];
    });
    assert.equal(rise[0], 0);
    assert.ok(Math.abs(rise[1] - (1.6 - 0.95)) < 1e-12, String(rise[1]));
    assert.equal(rise[2], 0);
    await page.close();
  });
});
