// The 2-D lesson (world valley): it opens by link and from the tour, draws both sides on the
// cost landscape with every batch and its proposal, a click places the nominal plan U both
// proposals start from and re-plans that step at once (in the link, the CLI replays it to the
// same digest), a change of the settings and a new seed re-plan at the step shown.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { ROOT, ARTIFACTS, openBrowser, openPage, waitStatus } from './helpers.mjs';

/** @param {import('playwright-core').Page} page */
const views = (page) => page.evaluate(() => window.mpopi.views());
/** @param {import('playwright-core').Page} page */
const planes = (page) => page.evaluate(() => window.mpopi.planes());

/** Both sides paused at `n` with their lens of that step. @param {import('playwright-core').Page} page @param {number} n */
async function settled(page, n) {
  await waitStatus(page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n && !s.a.running && !s.b.running, n, 60000);
  await page.waitForFunction((n) => { const v = window.mpopi.views(); return v.sides.a.lens && v.sides.b.lens && v.sides.a.lens.step === n && v.sides.b.lens.step === n; }, n, { timeout: 20000, polling: 100 });
  return views(page);
}

test('the 2-D lesson', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=lesson-2d&paused=1&steps=3', { viewport: { width: 1280, height: 800 } });

  await t.test('opens by link and draws both sides through the lens of their two channels', async () => {
    const v = await settled(page, 3);
    for (const id of ['a', 'b']) {
      const lens = v.sides[id].lens;
      assert.deepEqual(lens.names, ['hop x at t = 0', 'hop y at t = 0']);
      assert.equal(lens.cells, 48);
      assert.equal(lens.gridCosts, 48 * 48);
      // The hop plane through 0: its axes are the two channels.
      assert.deepEqual(lens.axes, [1, 0, 0, 1]);
    }
    assert.equal(v.sides.a.lens.batches, 1, 'MPPI: one batch');
    assert.equal(v.sides.b.lens.batches, 5, 'μ-AIS 40×5: five batches');
    // μ-AIS moves only the mean: every batch's 1σ ellipse is the first one's (what the scenario says).
    const cov = v.sides.b.lens.cov;
    for (const c of cov) assert.deepEqual(c, cov[0], JSON.stringify(cov));
    const [m0, m4] = [v.sides.b.lens.means[0], v.sides.b.lens.means[4]];
    assert.deepEqual(m0, [0, 0], 'ℓ = 0 starts at U = 0 (stay put)');
    assert.ok(Math.hypot(m4[0], m4[1]) > 0.5, `the mean walked: ${m4}`);
    const p = await planes(page);
    assert.deepEqual(p.map((x) => x.side), ['a', 'b']);
    for (const panel of p) assert.ok(panel.w > 200 && panel.h > 200 && panel.s > 20, JSON.stringify(panel));
    await page.screenshot({ path: path.join(ARTIFACTS, 'lesson-2d.png') });
    assert.deepEqual(errors, []);
  });

  await t.test('the key under each panel is whole: the box, where samples beyond it land, every mark', async () => {
    for (const panel of await planes(page)) {
      const key = panel.key.join(' · ');
      for (const part of ['box: every hop within ±2 m', 'a sample beyond it hops to its edge', '★ plan', '◌ chosen', 'grey: other batches']) {
        assert.ok(key.includes(part), `${panel.side}: ${part} in ${JSON.stringify(panel.key)}`);
      }
      assert.ok(panel.key.every((/** @type {string} */ l) => !l.endsWith('…')), `no line shortened: ${JSON.stringify(panel.key)}`);
    }
    // The landscape's legend: rocks, the floor's centre line, the goal, the bright band.
    assert.match(await page.textContent('#lesson-legend'), /bright band is the valley floor.*brown discs are rocks.*dashed line is the floor’s centre.*ring and flag are the goal/);
    // The legend names B's method as the paper does, and the table shows the step the canvas shows.
    assert.match(await page.textContent('#legend'), /B MPOPI-μ-AIS/);
    const hops = await page.$$eval('#summary tbody tr', (rows) => rows.filter((r) => r.cells[0].textContent === 'Hops').map((r) => [r.cells[1].textContent, r.cells[2].textContent])[0]);
    assert.deepEqual(hops, ['3', '3']);
    // ▶ ℓ walks the step's batches from ℓ = 0 to the last.
    await page.click('#btn-scrub-play');
    await page.waitForFunction(() => document.querySelector('#scrub-label').textContent === 'ℓ = 0 (0–4)', null, { timeout: 5000 });
    await page.waitForFunction(() => document.querySelector('#scrub-label').textContent === 'ℓ = 4 (0–4)', null, { timeout: 10000 });
    // The lesson's own λ control replaces the race's "Try λ" offer.
    for (const b of await page.$$('.btn-lambda')) assert.equal(await b.isVisible(), false);
  });

  let placed = null;
  await t.test('a click places U for the shown step, both sides re-plan it, and it is in the link', async () => {
    const before = await page.evaluate(() => window.mpopi.status());
    const [pa] = await planes(page);
    // 1.2 m right and 0.8 m up of where A's third hop started.
    await page.mouse.click(pa.px[0] + 1.2 * pa.s, pa.px[1] - 0.8 * pa.s);
    await page.waitForFunction(() => /2:nominal:/.test(window.mpopi.disturb()), null, { timeout: 10000 });
    const v = await settled(page, 3);
    const entry = (await page.evaluate(() => window.mpopi.disturb())).match(/2:nominal:(-?[\d.]+)\/(-?[\d.]+)/);
    assert.ok(entry, 'the schedule holds the placed plan');
    const hop = [Number(entry[1]), Number(entry[2])];
    assert.ok(Math.abs(hop[0] - 1.2) < 0.05 && Math.abs(hop[1] - 0.8) < 0.05, `hop ${hop}`);
    for (const id of ['a', 'b']) assert.deepEqual(v.sides[id].lens.means[0], hop, `${id}'s first batch is drawn around U`);
    const after = await page.evaluate(() => window.mpopi.status());
    assert.notEqual(after.b.digest, before.b.digest, 'the step was planned again');
    const url = new URL(page.url());
    assert.match(url.searchParams.get('disturb'), /2:nominal:/);
    assert.equal(url.searchParams.get('steps'), '3');
    assert.equal(url.searchParams.get('paused'), '1');
    placed = { url: url.search.slice(1), a: after.a.digest, b: after.b.digest };
    // The scenario bar says the click was expected, not that the race is merely "not measured".
    assert.equal(await page.textContent('#scenario-verdict'), 'The 2-D lesson, your start point');
    assert.match(await page.getAttribute('#scenario-verdict', 'title'), /a click placed the nominal plan U both proposals start from: this step is your experiment, not a measured run/);
    // No banner: nothing pushes the landscape down under the pointer.
    assert.equal(await page.isVisible('#banner'), false);
  });

  await t.test('the link reopens the same placed step', async () => {
    const again = await openPage(context, placed.url);
    await settled(again.page, 3);
    const st = await again.page.evaluate(() => window.mpopi.status());
    assert.equal(st.a.digest, placed.a);
    assert.equal(st.b.digest, placed.b);
    await again.page.close();
  });

  const cli = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');
  await t.test('the CLI replays the placed run to the same digest', { skip: !fs.existsSync(cli) && `no CLI at ${cli}` }, async () => {
    const text = await page.textContent('#cli');
    const commands = text.split('\n').filter((l) => l.startsWith('mpopi run'));
    assert.equal(commands.length, 2);
    for (const [cmd, expected] of [[commands[0], placed.a], [commands[1], placed.b]]) {
      assert.match(cmd, /--disturb \S*2:nominal:/);
      const args = cmd.split(/\s+/).slice(2).concat(['--threads', '1']);
      const out = execFileSync(cli, ['run', ...args], { encoding: 'utf8' });
      const trial = JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"')));
      assert.equal(trial.digest, expected, cmd);
    }
  });

  await t.test('a change of the settings and a new seed re-plan the step shown, at once', async () => {
    await page.click('#tab-settings');
    await page.fill('[data-side="b"][data-key="samples"]', '20');
    await page.waitForFunction(() => window.mpopi.status().b.samples === 20, null, { timeout: 20000 });
    const v = await settled(page, 3);
    assert.equal(v.sides.b.lens.batches, 5);
    const seed = await page.evaluate(() => window.mpopi.seed());
    await page.click('#btn-seed');
    await page.waitForFunction((seed) => window.mpopi.seed() !== seed, seed, { timeout: 20000 });
    await settled(page, 3);
    assert.deepEqual(errors, []);
  });

  await t.test('the equal-budget lock keeps the budget when B’s L changes', async () => {
    const fresh = await openPage(context, 'scenario=lesson-2d&paused=1&steps=1');
    await settled(fresh.page, 1);
    await fresh.page.click('#tab-settings');
    await fresh.page.fill('[data-side="b"][data-key="ais_iterations"]', '2');
    const st = await waitStatus(fresh.page, (s) => s.b.iterations === 2 && !s.a.running && !s.b.running, null, 20000);
    assert.deepEqual([st.a.samples, st.b.samples], [200, 100], 'A keeps 200; B takes K = 100 for 100 × 2 = 200');
    await fresh.page.close();
  });
});

test('a batch that stopped early says so, in the batch figures and the inspector', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // Step 5 of the CE lesson's start seed: CE's 8 elites agree after 4 of its 5 batches.
  const { page, errors } = await openPage(context, 'scenario=lesson-2d-ce&paused=1&steps=5');
  await waitStatus(page, (s) => !s.playing && s.b.steps === 5 && !s.b.running, null, 30000);
  await page.waitForFunction(() => (window.mpopi.batches().b || []).length === 4, null, { timeout: 10000 });
  assert.match(await page.textContent('#batch-figures'), /B: \d+ → \d+ → \d+ → \d+ % \(stopped early: 4 of 5 batches\)/);
  await page.waitForFunction(() => /stopped early/.test(document.querySelector('.insp[data-side="b"] .insp-text').textContent), null, { timeout: 10000 });
  assert.match(await page.textContent('.insp[data-side="b"] .insp-text'), /stopped early after 4 of 5 batches \(160 of 200 rollouts\): its 8 best samples cost the same to within 0\.01/);
  assert.deepEqual(errors, []);
});

test('the λ control: one λ for both sides from the λ test, the step re-planned, the measured curve and each side’s ESS', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=lesson-2d&paused=1&steps=3', { viewport: { width: 1280, height: 720 } });
  const { LESSON_LAMBDA } = await import('../../www/scenarios.js');
  await settled(page, 3);
  assert.equal(await page.isVisible('#lesson-lambda'), true);
  let drawn = await page.evaluate(() => window.mpopi.lambda());
  assert.equal(drawn.lambda, 1, 'the lesson runs at λ = 1');
  const row = (/** @type {string} */ m, /** @type {number} */ k) => LESSON_LAMBDA.rows.find((r) => r.method === m && r.samples === k && (r.lambda_ais === null || r.lambda_ais === 1));
  const at = (/** @type {number} */ l) => LESSON_LAMBDA.lambdas.indexOf(l);
  assert.equal(drawn.sides.a.cost, row('mppi', 200).cost[at(1)][0]);
  assert.equal(drawn.sides.b.cost, row('mu', 40).cost[at(1)][0]);
  const before = await page.evaluate(() => window.mpopi.status());
  // Paused at ℓ = 4 of the step, Inside one step stays within the page's column at 1280×720.
  const over = await page.evaluate(() => {
    const stage = document.querySelector('.stage').getBoundingClientRect().bottom;
    return Math.max(...[...document.querySelectorAll('.inspector *')].map((e) => e.getBoundingClientRect().bottom)) - stage;
  });
  assert.ok(over <= 0, `the inspector runs ${over} px past its column`);
  await page.screenshot({ path: path.join(ARTIFACTS, 'lesson-lambda-1.png') });

  // The grid's largest λ: MPPI's weights flatten (ESS up), its measured cost is the grid's worst.
  await page.$eval('#lambda-range', (el) => {
    const r = /** @type {HTMLInputElement} */ (el);
    r.value = r.max; r.dispatchEvent(new Event('input')); r.dispatchEvent(new Event('change'));
  });
  const last = LESSON_LAMBDA.lambdas[LESSON_LAMBDA.lambdas.length - 1];
  await waitStatus(page, (s, l) => s.a.lambda === l && s.b.lambda === l, last, 20000);
  await settled(page, 3);
  const after = await page.evaluate(() => window.mpopi.status());
  assert.ok(after.a.ess > 2 * before.a.ess, `A's ESS at λ = ${last}: ${after.a.ess} against ${before.a.ess} at λ = 1`);
  drawn = await page.evaluate(() => window.mpopi.lambda());
  assert.equal(drawn.lambda, last);
  assert.equal(drawn.sides.a.cost, row('mppi', 200).cost[at(last)][0]);
  // Each side's ESS joins the text once its re-planned step's inspection has arrived.
  await page.waitForFunction(() => (document.querySelector('#lambda-text').textContent.match(/this step: ESS/g) || []).length === 2, null, { timeout: 10000 });
  const text = await page.textContent('#lambda-text');
  const shown = Number((text.match(/trip cost ([\d.]+) \(1000 seeds\)/) || [])[1]);
  assert.ok(Math.abs(shown - row('mppi', 200).cost[at(last)][0]) < 0.5, text);
  assert.match(text, /this step: ESS [\d.]+ of 200/);
  const url = new URL(page.url());
  assert.deepEqual([url.searchParams.get('a.lambda'), url.searchParams.get('b.lambda')], [String(last), String(last)], 'the link holds the λ');
  assert.equal(await page.textContent('#scenario-verdict'), `The 2-D lesson, λ = ${last}: measured (λ chart)`);
  await page.screenshot({ path: path.join(ARTIFACTS, 'lesson-lambda-30.png') });

  // One click doubles MPPI's samples (off the equal budget): its measured cost joins the chart.
  await page.click('#btn-double');
  await waitStatus(page, (s) => s.a.samples === 400 && s.b.samples === 40 && !s.a.running, null, 20000);
  await settled(page, 3);
  await page.waitForFunction((c) => window.mpopi.lambda().sides.a.cost === c, row('mppi', 400).cost[at(last)][0], { timeout: 10000 });
  assert.equal(await page.textContent('#scenario-verdict'), `The 2-D lesson, λ = ${last}, A at K = 400: measured (λ chart)`);
  assert.match(await page.textContent('#btn-double'), /^Back to 200 for A/);
  await page.click('#btn-double');
  await waitStatus(page, (s) => s.a.samples === 200, null, 20000);
  assert.deepEqual(errors, []);
});

test('a rock dragged onto B’s plan: both re-plan on the new landscape, the link holds the layout and the CLI replays it', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=lesson-2d&paused=1&steps=3', { viewport: { width: 1280, height: 720 } });
  await settled(page, 3);
  const before = await page.evaluate(() => window.mpopi.status());
  const rocks = await page.evaluate(() => window.mpopi.rocks());
  assert.equal(rocks.length, 3);
  // B's panel: where its plan lands (the hop from where the step started), and the rock nearest it.
  const panel = (await page.evaluate(() => window.mpopi.planes())).find((p) => p.side === 'b');
  const plan = (await views(page)).sides.b.lens.plan;
  // The hop is clamped to the box of ±2 m (valley::REACH) before it lands.
  const hop = (/** @type {number[]} */ p) => p.map((x) => Math.max(-2, Math.min(2, x)));
  const land = [panel.from[0] + hop(plan)[0], panel.from[1] + hop(plan)[1]];
  const px = (/** @type {number[]} */ m) => [panel.px[0] + (m[0] - panel.from[0]) * panel.s, panel.px[1] - (m[1] - panel.from[1]) * panel.s];
  const index = rocks.map((r, i) => [Math.hypot(r[0] - land[0], r[1] - land[1]), i]).sort((x, y) => x[0] - y[0])[0][1];
  const [x0, y0] = px(rocks[index]), [x1, y1] = px(land);
  assert.ok(x0 > panel.x && x0 < panel.x + panel.w && y0 > panel.y && y0 < panel.y + panel.h, 'the rock is on B’s panel, to be grabbed');
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) await page.mouse.move(x0 + ((x1 - x0) * k) / 8, y0 + ((y1 - y0) * k) / 8);
  await page.mouse.up();
  await page.waitForFunction(() => { const r = new URL(location.href).searchParams.get('rocks'); return r && r.split('/').length === 3; }, null, { timeout: 10000 });
  // B planned around the rock that now lies where its plan landed: its run changes.
  const changed = await page.waitForFunction((d) => window.mpopi.status().b.digest !== d, before.b.digest, { timeout: 20000 }).then(() => true, () => false);
  assert.ok(changed, 'B planned around the rock that now lies where its plan landed');
  await settled(page, 3);
  const moved = await page.evaluate(() => window.mpopi.rocks());
  assert.ok(Math.hypot(moved[index][0] - land[0], moved[index][1] - land[1]) < 0.1, `rock ${index} now at ${moved[index]}, B's plan landed at ${land}`);
  const after = await page.evaluate(() => window.mpopi.status());
  assert.equal(after.b.steps, 3, 'run again to the step shown');
  const newPlan = (await views(page)).sides.b.lens.plan;
  const newLand = [panel.from[0] + hop(newPlan)[0], panel.from[1] + hop(newPlan)[1]];
  assert.ok(Math.hypot(newLand[0] - moved[index][0], newLand[1] - moved[index][1]) > 0.7, `B's new plan lands off the rock: ${newLand}`);
  assert.equal(await page.textContent('#scenario-verdict'), 'The 2-D lesson, your rocks: not measured');
  assert.equal(await page.isVisible('#btn-rocks'), true);
  await page.screenshot({ path: path.join(ARTIFACTS, 'lesson-rock-dragged.png') });

  // The link opens the same layout to the same digests; the CLI command it shows replays them.
  const link = new URL(page.url()).search.slice(1);
  const again = await openPage(context, link);
  const st = await waitStatus(again.page, (s) => !s.playing && s.a.steps === 3 && s.b.steps === 3, null, 30000);
  assert.deepEqual([st.a.digest, st.b.digest], [after.a.digest, after.b.digest]);
  await again.page.close();
  const cli = process.env.MPOPI_CLI || path.join(ROOT, 'target', 'release', 'mpopi');
  if (fs.existsSync(cli)) {
    const commands = (await page.textContent('#cli')).split('\n').filter((l) => l.startsWith('mpopi run'));
    for (const [cmd, digest] of [[commands[0], after.a.digest], [commands[1], after.b.digest]]) {
      assert.match(cmd, / --rocks [\d.]+,[\d.]+\/[\d.]+,[\d.]+\/[\d.]+,[\d.]+ /);
      const out = execFileSync(cli, ['run', ...cmd.split(/\s+/).slice(2), '--threads', '1'], { encoding: 'utf8' });
      assert.equal(JSON.parse(out.split('\n').find((l) => l.includes('"type":"trial"'))).digest, digest, cmd);
    }
  }
  // Put back: the measured lesson again, to its digests.
  await page.click('#btn-rocks');
  await page.waitForFunction(() => !new URL(location.href).searchParams.get('rocks'), null, { timeout: 10000 });
  await page.waitForFunction((d) => window.mpopi.status().b.digest === d, before.b.digest, { timeout: 20000 });
  await settled(page, 3);
  const back = await page.evaluate(() => window.mpopi.status());
  assert.deepEqual([back.a.digest, back.b.digest], [before.a.digest, before.b.digest]);
  assert.equal(await page.isVisible('#btn-rocks'), false);
  assert.deepEqual(errors, []);
});

test('the covariance view of the CE lesson: σ collapses and the ellipse tilts, and the captions say so (the README’s figures)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'scenario=lesson-2d-ce&paused=1&steps=3&inspect=covariance');
  await page.waitForFunction(() => { const v = window.mpopi.views(); return v.sides.a.covariance && v.sides.b.covariance; }, null, { timeout: 30000, polling: 100 });
  const sb = (await views(page)).sides.b.covariance.spread;
  assert.ok(sb[0] === 1 && sb[4] < 0.1, `CE's σ ÷ the prior's by batch: ${sb}`);
  const captions = await page.evaluate(() => window.mpopi.covarianceCaptions());
  assert.match(captions.b.correlation, /^largest \|r\| off the diagonal (0\.9\d|1\.00): the channels move together: the cloud is a tilted ellipse\.$/);
  assert.match(captions.b.spread, /^ℓ = 4: σ is 0\.0\d of the prior’s \(mean over channels\)\.$/);
  assert.match(captions.a.correlation, /no correlation between the channels/);
  await page.screenshot({ path: path.join(ARTIFACTS, 'lesson-ce-covariance.png') });
  assert.deepEqual(errors, []);
});

test('what the lesson scenarios’ notes say of their pictures holds for the step shown (issue 29 §4)', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const med = (/** @type {number[]} */ xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
  const batches = async (page, id, n) => { const out = []; for (let l = 0; l < n; l++) out.push(await page.evaluate(([id, l]) => window.mpopi.lensBatch(id, l), [id, l])); return out; };
  for (const sc of ['lesson-2d', 'lesson-2d-ce']) {
    const { page, errors } = await openPage(context, `scenario=${sc}&paused=1&steps=3`);
    await settled(page, 3);
    const [a] = await batches(page, 'a', 1);
    const b = await batches(page, 'b', 5);
    if (sc === 'lesson-2d') {
      // "MPPI's 200 samples … only a few reach the cheap band of the valley": under a tenth land
      // as cheaply as the median of μ-AIS's last batch.
      const band = med(b[4].costs);
      assert.ok(a.costs.filter((c) => c <= band).length < 0.1 * a.costs.length, `A: ${a.costs.filter((c) => c <= band).length} of 200 at or under ${band}`);
      // "μ-AIS's first batch of 40 is as blind": its median within a quarter of MPPI's.
      assert.ok(Math.abs(med(b[0].costs) - med(a.costs)) < 0.25 * med(a.costs), `medians ${med(b[0].costs)} and ${med(a.costs)}`);
      // "(the ellipse keeps its size), so its later batches sample nearer the band".
      for (const x of b) assert.deepEqual(x.cov, b[0].cov);
      assert.ok(med(b[4].costs) < 0.75 * med(b[0].costs), `B's medians ${b.map((x) => med(x.costs))}`);
    } else {
      // "each batch refits it to its 8 best samples (the elites), so it moves and changes shape
      // from batch to batch": the refit batches choose their 8 cheapest, and the ellipse differs.
      for (let l = 0; l < 4; l++) {
        const chosen = b[l].chosen.map((c, k) => [c, k]).filter(([c]) => c > 0).map(([, k]) => k).sort((x, y) => x - y);
        const cheapest = b[l].costs.map((c, k) => [c, k]).sort((x, y) => x[0] - y[0]).slice(0, 8).map(([, k]) => k).sort((x, y) => x - y);
        assert.deepEqual(chosen, cheapest, `batch ${l}'s elites are its 8 cheapest`);
        assert.notDeepEqual(b[l + 1].cov, b[l].cov, `batch ${l + 1}'s ellipse is refitted`);
      }
    }
    assert.deepEqual(errors, []);
    await page.close();
  }
});
