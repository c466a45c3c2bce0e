// HalfCheetah in the page: the car page never fetches MuJoCo; the live scenario plans with the
// Rust core over MuJoCo's wasm build in each worker (both sides advance in lockstep, the AIS
// iteration slider and the side-by-side view redraw the robot's clouds); the replay scenario
// plays the committed native runs in real time and says so. In every lane and side-by-side
// panel, paused or playing, the robot's bodies and its drawn cloud stay inside the part of the
// lane between its label strips (window.mpopi.robots(): what the view last drew), for
// HalfCheetah (seen from the side) and Ant (from above); a replay draws no weight-rank key and
// its table shows no planning figures.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, waitStatus, frames, canvasStats, pickedCard } from './helpers.mjs';

const RANKS = { green: '#1a9850', red: '#d73027' };

/** Whether rectangle a lies inside b (0.5 px of slack). */
const inside = (a, b) => a.x >= b.x - 0.5 && a.y >= b.y - 0.5 && a.x + a.w <= b.x + b.w + 0.5 && a.y + a.h <= b.y + b.h + 0.5;

/** Every drawn lane or panel of the last frame, checked: the robot drawn, inside the lane's part
 *  between its strips (and its cloud too), that part inside the canvas. Returns the faults. */
async function boxFaults(page) {
  return page.evaluate((insideSrc) => {
    const inside = eval(insideSrc);
    const c = document.querySelector('#scene').getBoundingClientRect();
    const canvas = { x: c.left, y: c.top, w: c.width, h: c.height };
    const out = [];
    for (const b of window.mpopi.robots()) {
      const at = `${b.side}${b.panel == null ? '' : ` panel ${b.panel}`}`;
      if (!b.robot) out.push(`${at}: no robot drawn`);
      else if (!inside(b.robot, b.content)) out.push(`${at}: robot ${JSON.stringify(b.robot)} leaves ${JSON.stringify(b.content)}`);
      if (b.cloud && !inside(b.cloud, b.content)) out.push(`${at}: cloud ${JSON.stringify(b.cloud)} leaves ${JSON.stringify(b.content)}`);
      if (!inside(b.content, canvas)) out.push(`${at}: lane ${JSON.stringify(b.content)} leaves the canvas`);
    }
    return out;
  }, inside.toString());
}

/** Checks the robots' boxes at every animation frame until `stop()`: { frames, faults (the
 *  first few), lanes }. */
async function watchBoxes(page) {
  await page.evaluate((insideSrc) => {
    const inside = eval(insideSrc);
    const w = /** @type {any} */ (window);
    w.boxWatch = { frames: 0, faults: [], lanes: 0, steps: new Set(), stepFaults: [] };
    const tick = () => {
      const watch = w.boxWatch;
      if (!watch) return;
      const c = document.querySelector('#scene').getBoundingClientRect();
      const canvas = { x: c.left, y: c.top, w: c.width, h: c.height };
      const boxes = w.mpopi.robots();
      if (boxes.length) { watch.frames++; watch.lanes = Math.max(watch.lanes, boxes.length); watch.steps.add(w.mpopi.status().a.steps); }
      // A replay's lane reads "replay · step N of M": N is the table's step count of that side.
      const rows = [...document.querySelectorAll('#summary tbody tr')].find((tr) => /^Steps/.test(tr.cells[0].textContent));
      for (const [k, id] of ['a', 'b'].entries()) {
        const drawn = ((w.mpopi.hud()[id] || {}).text || '').match(/^replay · step (\d+) of/);
        const table = rows ? rows.cells[k + 1].textContent.match(/^(\d+)/) : null;
        if (drawn && (!table || drawn[1] !== table[1]) && watch.stepFaults.length < 5) watch.stepFaults.push(`${id}: lane step ${drawn[1]}, table ${table && table[1]}`);
      }
      for (const b of boxes) {
        const ok = b.robot && inside(b.robot, b.content) && inside(b.content, canvas) && (!b.cloud || inside(b.cloud, b.content));
        if (!ok && watch.faults.length < 5) watch.faults.push({ step: w.mpopi.status().a.steps, ...b });
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }, inside.toString());
  return () => page.evaluate(() => {
    const w = /** @type {any} */ (window);
    const r = w.boxWatch; w.boxWatch = null;
    return { frames: r.frames, faults: r.faults, lanes: r.lanes, steps: r.steps.size, stepFaults: r.stepFaults };
  });
}

/** The summary table's rows as { label: [a, b] } (a cell cut by its ellipsis gets a trailing " [cut]"). */
const summaryRows = (page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#summary tbody tr')].map((tr) => [tr.cells[0].textContent,
  [tr.cells[1], tr.cells[2]].map((c) => `${c.textContent}${c.scrollWidth > c.clientWidth + 1 ? ' [cut]' : ''}`)])));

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
    // Paused: both lanes, each robot and cloud between its lane's strips.
    assert.equal((await page.evaluate(() => window.mpopi.robots())).length, 2);
    assert.deepEqual(await boxFaults(page), []);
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
    // Side by side: one panel per batch, each with the whole robot and that batch's whole cloud.
    const panels = await page.evaluate(() => window.mpopi.robots());
    assert.deepEqual(panels.map((b) => b.panel), [0, 1, 2, 3, 4]);
    assert.ok(panels.every((b) => b.cloud && b.cloud.w > 20), `every batch's cloud is drawn: ${JSON.stringify(panels.map((b) => b.cloud))}`);
    assert.deepEqual(await boxFaults(page), []);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-side-by-side.png') });
    await page.selectOption('#sel-multiples', '');
    // Play, then Pause while a step is in progress: both sides stop at one control step.
    await page.click('#btn-play');
    await waitStatus(page, (s) => s.a.steps >= 4 || s.b.steps >= 4, null, 60000);
    await page.click('#btn-play');
    const paused = await waitStatus(page, (s) => !s.playing && !s.a.running && !s.b.running && s.a.steps === s.b.steps && s.b.inspectedIterations === 5, null, 60000);
    assert.ok(paused.a.steps >= 4);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('replay: the native runs play in real time, marked as a replay', async () => {
    const { page, errors } = await openPage(context, 'scenario=half-cheetah-replay');
    const stop = await watchBoxes(page);
    const st = await waitStatus(page, (s) => s.a.steps >= 30 && s.b.steps >= 30, null, 20000);
    assert.match(st.a.label, /replay/);
    assert.match(st.a.digest, /native/);
    assert.ok(Math.abs(st.a.steps - st.b.steps) <= 2, `lockstep: ${st.a.steps} vs ${st.b.steps}`);
    await frames(page);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-replay.png') });
    // No samples, so no weight-rank key on the canvas and no planning figures in the table.
    const stats = await canvasStats(page, RANKS);
    assert.deepEqual(stats.counts, { green: 0, red: 0 }, 'a replay draws no weight-rank key');
    const rows = await summaryRows(page);
    for (const [label, cells] of Object.entries(rows)) {
      for (const cell of cells) assert.doesNotMatch(cell, /— of|^0\.0$/, `${label}: ${cell}`);
    }
    assert.deepEqual(rows['ESS (final)'], ['none (replay)', 'none (replay)']);
    assert.deepEqual(rows['ms / step'], ['none (replay)', 'none (replay)']);
    assert.deepEqual(rows.Shown, ['native, seed 1', 'native, seed 1']);
    // The table's header names the planners whole (the Shown row says it is a replay); the
    // inspector draws no empty weight or ESS axes; the cost-per-batch chart says why it is empty.
    assert.deepEqual([await page.textContent('#sum-a'), await page.textContent('#sum-b')], ['A · MPPI', 'B · CE']);
    assert.deepEqual(await page.$$eval('.insp figure', (fs) => fs.map((f) => /** @type {HTMLElement} */ (f).hidden)), [true, true, true, true]);
    assert.equal(await page.evaluate(() => window.mpopi.batchChartNote()), 'a replay: nothing is planned in this tab');
    const charts = await page.$$eval('#charts .chart', (cs) => cs.map((c) => /** @type {HTMLElement} */ (c).dataset.chart));
    assert.ok(charts.length > 0 && !charts.includes('ess'), `no ESS chart in a replay: ${charts}`);
    // The whole replay, to its last step, then paused: the robot never leaves its lane.
    await waitStatus(page, (s) => s.a.done && s.b.done, null, 40000);
    await frames(page, 5);
    const watched = await stop();
    assert.deepEqual(watched.faults, []);
    assert.ok(watched.frames > 100 && watched.steps > 200 && watched.lanes === 2, `watched ${JSON.stringify(watched)}`);
    assert.deepEqual(await boxFaults(page), []);
    // The Experiment tab says where MuJoCo trials run instead of starting workers that cannot.
    await page.click('#tab-experiment');
    await page.click('#exp-run');
    assert.match(await page.textContent('#exp-error'), /MuJoCo trials take minutes/);
    assert.deepEqual(errors, []);
    await page.close();
    // Ant: a replay, seen from above.
    const ant = await openPage(context, 'scenario=ant-replay');
    const stopAnt = await watchBoxes(ant.page);
    const sa = await waitStatus(ant.page, (s) => s.a.steps >= 60 && s.b.steps >= 60, null, 20000);
    assert.equal(sa.env, 'ant');
    await frames(ant.page);
    await ant.page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-ant-replay.png') });
    assert.deepEqual((await canvasStats(ant.page, RANKS)).counts, { green: 0, red: 0 }, 'no weight-rank key');
    // Paused mid-run, then on to the end.
    await ant.page.click('#btn-play');
    await waitStatus(ant.page, (s) => !s.playing && !s.a.running && !s.b.running, null, 10000);
    await frames(ant.page, 5);
    assert.deepEqual(await boxFaults(ant.page), []);
    await ant.page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-ant-replay-paused.png') });
    await ant.page.click('#btn-play');
    await waitStatus(ant.page, (s) => s.a.done && s.b.done, null, 40000);
    const watchedAnt = await stopAnt();
    // The table and the lanes show one step: every frame's drawn line names the table's count.
    assert.deepEqual(watchedAnt.stepFaults, []);
    assert.deepEqual(watchedAnt.faults, []);
    assert.ok(watchedAnt.frames > 100 && watchedAnt.steps > 200, `watched ${JSON.stringify(watchedAnt)}`);
    assert.deepEqual(ant.errors, []);
    await ant.page.close();
  });

  await t.test('Ant live at Table II’s budget: the scenario plans a step on both sides, and states its measured rate', async () => {
    const { page, errors } = await openPage(context, 'scenario=ant-live&steps=1');
    const st = await waitStatus(page, (s) => s.a.steps === 1 && s.b.steps === 1 && !s.playing && s.b.inspectedIterations === 5, null, 90000);
    assert.equal(st.env, 'ant');
    assert.deepEqual([st.a.samples, st.b.samples, st.b.iterations], [250, 50, 5]);
    const { PAGE_SPEED } = await import('../../www/scenarios.js');
    const m = PAGE_SPEED['ant-live'];
    const rate = Math.min(m.steps_per_s.a, m.steps_per_s.b);
    assert.match(await page.textContent('#scenario-about'), new RegExp(`about ${rate.toFixed(rate < 1 ? 2 : 1).replace('.', '\\.')} control steps per second per side`));
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('Ant live (a small budget): paused and side by side, the robot and every cloud stay in their panels', async () => {
    const { page, errors } = await openPage(context, 'env=ant&seed=1&lock=0&a.method=mppi&a.samples=40&b.method=ce&b.samples=12&b.ais_iterations=3&steps=2');
    await waitStatus(page, (s) => s.a.steps === 2 && s.b.steps === 2 && !s.playing && s.a.inspectedIterations === 1 && s.b.inspectedIterations === 3, null, 60000);
    await frames(page);
    assert.equal((await page.evaluate(() => window.mpopi.robots())).length, 2);
    assert.deepEqual(await boxFaults(page), []);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-ant-live.png') });
    await page.selectOption('#sel-multiples', 'b');
    await frames(page);
    const panels = await page.evaluate(() => window.mpopi.robots());
    assert.deepEqual(panels.map((b) => b.panel), [0, 1, 2]);
    assert.ok(panels.every((b) => b.cloud), 'every batch drawn');
    assert.deepEqual(await boxFaults(page), []);
    await page.screenshot({ path: path.join(ARTIFACTS, 'mujoco-ant-side-by-side.png') });
    assert.deepEqual(errors, []);
    await page.close();
  });
});

test('HalfCheetah on a phone: the robot fills its lane and the labels and HUD are whole (issue 32 §5.6)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=half-cheetah-replay', { viewport: { width: 390, height: 844 } });
  await waitStatus(page, (s) => s.a.steps >= 20 && s.b.steps >= 20, null, 60000);
  await frames(page, 3);
  const boxes = await page.evaluate(() => window.mpopi.robots());
  assert.ok(boxes.length >= 2);
  for (const b of boxes) {
    assert.ok(b.robot, `${b.side}: a robot is drawn`);
    // Not a tiny robot in a tall empty lane: it spans a good part of the lane's drawn area.
    assert.ok(b.robot.w >= 0.3 * b.content.w || b.robot.h >= 0.3 * b.content.h, `${b.side}: robot ${JSON.stringify(b.robot)} in ${JSON.stringify(b.content)}`);
  }
  for (const [id, h] of Object.entries(await page.evaluate(() => window.mpopi.hud()))) assert.ok(h.full, `${id}'s HUD line is whole: ${JSON.stringify(h)}`);
  await page.screenshot({ path: path.join(ARTIFACTS, 'half-cheetah-390x844.png') });
  assert.deepEqual(errors, []);
});
