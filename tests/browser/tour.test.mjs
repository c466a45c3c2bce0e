// The guided tour ("Show me"): every stop opens its scenario, runs to its control step and
// pauses there with its targets outlined; "Explore from here" leaves the race exactly as it is
// and "Resume tour" comes back. The stops' measured claims are verbatim parts of the scenario
// texts (www/scenarios.js), so the tour says nothing the measurements do not; what each stop says
// of its picture is checked against what the page shows there (PICTURE_CHECKS).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, frames } from './helpers.mjs';
import { STOPS } from '../../www/tour.js';
import { SCENARIOS, LESSON_LAMBDA } from '../../www/scenarios.js';

const tour = (page) => page.evaluate(() => window.mpopi.tour());

const dist = (/** @type {number[]} */ p, /** @type {number[]} */ q) => Math.hypot(p[0] - q[0], p[1] - q[1]);
/** A row of the λ test's table (the λ chart's data). */
const lambdaRow = (/** @type {string} */ m, /** @type {number} */ k, /** @type {number|null} */ ais) => LESSON_LAMBDA.rows.find((r) => r.method === m && r.samples === k && r.lambda_ais === ais);
/** A row's largest over smallest measured cost across the λ grid. */
const swing = (/** @type {{ cost: number[][] }} */ r) => Math.max(...r.cost.map((c) => c[0])) / Math.min(...r.cost.map((c) => c[0]));

/**
 * What each stop says about its picture, checked against what the page shows at that stop (issue
 * 29 §4): a stop without a check, or a check that fails, fails the walk.
 * @type {Record<string, (page: import('playwright-core').Page) => Promise<void>>}
 */
const PICTURE_CHECKS = {
  'A whole plan as one dot': async (page) => {
    const sides = (await page.evaluate(() => window.mpopi.views())).sides;
    const [a, b] = [sides.a.lens, sides.b.lens];
    // "A, MPPI 200: one cloud of 200 dots around “stay put”."
    assert.deepEqual([a.batches, a.drawn], [1, [200]]);
    assert.ok(dist(a.means[0], [0, 0]) < 1e-9, `A's cloud is centred on the hop (0, 0): ${a.means[0]}`);
    // "B, μ-AIS 40×5: five batches of 40; between batches μ-AIS moves the centre of its cloud to
    // the batch's average weighted by exp(−cost/λ_ais), which its cheapest samples dominate."
    assert.deepEqual(b.drawn, [40, 40, 40, 40, 40]);
    for (let l = 0; l + 1 < b.batches; l++) {
      const { points, costs } = await page.evaluate((l) => window.mpopi.lensBatch('b', l), l);
      const lo = Math.min(...costs);
      const w = costs.map((c) => Math.exp(-(c - lo) / 1)); // λ_ais = 1
      const sum = w.reduce((x, y) => x + y, 0);
      const mean = [0, 1].map((d) => w.reduce((acc, wk, k) => acc + (wk / sum) * points[2 * k + d], 0));
      assert.ok(dist(mean, b.means[l + 1]) < 1e-4, `batch ${l + 1}'s centre ${b.means[l + 1]} is batch ${l}'s weighted average ${mean}`);
      const top = [...w].sort((x, y) => y - x).slice(0, 4).reduce((x, y) => x + y, 0) / sum;
      assert.ok(top > 0.5, `batch ${l}: its 4 cheapest of 40 hold ${top} of the weight`);
    }
    // "The slider shows the last batch, ℓ = 4."
    assert.equal(await page.inputValue('#scrub'), '4');
  },
  'What λ does': async (page) => {
    const drawn = await page.evaluate(() => window.mpopi.lambda());
    // "Both sides run here at λ = 1, where each is near its own best" (within 5 % of it).
    assert.equal(drawn.lambda, 1);
    const at = LESSON_LAMBDA.lambdas.indexOf(1);
    for (const r of [lambdaRow('mppi', 200, null), lambdaRow('mu', 40, 1)]) {
      const best = Math.min(...r.cost.map((c) => c[0]));
      assert.ok(r.cost[at][0] <= 1.05 * best, `${r.method}: ${r.cost[at][0]} at λ = 1 against ${best} at its best`);
    }
    assert.deepEqual([drawn.sides.a.cost, drawn.sides.b.cost], [lambdaRow('mppi', 200, null).cost[at][0], lambdaRow('mu', 40, 1).cost[at][0]]);
    // "MPPI depends on λ far more than the MPOPI methods": its swing over the grid is larger than
    // every MPOPI row's, and over five times that of the μ-AIS row drawn beside it.
    const mppi = swing(lambdaRow('mppi', 200, null));
    for (const r of LESSON_LAMBDA.rows.filter((x) => x.method !== 'mppi')) assert.ok(mppi > swing(r), `${r.method} (λ_ais ${r.lambda_ais}) swings ${swing(r)}, MPPI ${mppi}`);
    assert.ok(mppi > 5 * swing(lambdaRow('mu', 40, 1)));
    // "μ-AIS 40×5 costs less than MPPI 400 at its best."
    const best = (/** @type {{ cost: number[][] }} */ r) => Math.min(...r.cost.map((c) => c[1]));
    const muBest = Math.min(...LESSON_LAMBDA.rows.filter((x) => x.method === 'mu').map((r) => Math.min(...r.cost.map((c) => c[2]))));
    assert.ok(muBest < best(lambdaRow('mppi', 400, null)), 'μ-AIS’s best interval lies below MPPI 400’s best');
  },
  'Two clouds of sampled futures': async (page) => {
    const st = await status(page);
    // "MPPI's single cloud of 750 samples over 8 action channels; B: CE 150×5, 5 batches of 150."
    assert.deepEqual([st.a.samples, st.a.iterations, st.b.samples, st.b.iterations, st.b.inspectedIterations], [750, 1, 150, 5, 5]);
    assert.equal((await page.evaluate(() => window.mpopi.views())).sides.a.lens, null);
  },
  'The same, in 400 dimensions': async (page) => {
    // "50 steps of 4 cars × 2 channels: 400 numbers"; the chart draws each batch with its share
    // of penalty-free samples.
    const st = await status(page);
    assert.deepEqual([st.b.horizon, st.b.actionDim], [50, 8]);
    await page.waitForFunction(() => { const b = window.mpopi.batches(); return b.a && b.b && b.a.length === 1 && b.b.length === 5; }, null, { timeout: 10000 });
    assert.match(await page.textContent('#batch-figures'), /A: \d+ % · B: \d+ → \d+ → \d+ → \d+ → \d+ %/);
  },
  'Through the lens': async (page) => {
    // "both methods plan from A's state …, on the plane from A's plan to B's plan, over one
    // heatmap with one colour scale".
    await page.waitForFunction(() => { const v = window.mpopi.views(); return v.oneState && v.oneState.panels.a && v.oneState.panels.b; }, null, { timeout: 60000, polling: 100 });
    const v = await page.evaluate(() => window.mpopi.views());
    const { a, b } = v.oneState.panels;
    assert.equal(v.oneState.from, 'a');
    assert.equal(a.grid, b.grid, 'one heatmap');
    assert.ok(Math.abs(a.plan[1] - b.plan[1]) < 1e-6 && b.plan[0] > a.plan[0], 'the plane’s first axis runs from A’s plan to B’s');
  },
  'The elites, batch by batch': async (page) => {
    // "All 3 batches of CMA-ES 50×3 in this step in one viewport"; the inspector gives each
    // batch's ±1σ band and how far its mean moved.
    const st = await status(page);
    assert.deepEqual([st.multiples, st.b.method, st.b.samples, st.b.iterations, st.b.inspectedIterations], ['b', 'cma', 50, 3, 3]);
    assert.match(await page.textContent('.insp[data-side="b"] .insp-text'), /±1σ band [\d.]+ m \(ℓ = 0: [\d.]+ m\) · mean moved [\d.]+ m since ℓ = 1/);
  },
  'Ask the step yourself': async (page) => {
    // "the card … splits that sample's cost into its terms … with its weight, rank".
    await page.keyboard.press(']');
    await page.waitForFunction(() => window.mpopi.card() !== null, null, { timeout: 10000 });
    const card = await page.evaluate(() => window.mpopi.card());
    const sum = card.terms.reduce((/** @type {number} */ s, /** @type {[string, number]} */ t) => s + t[1], 0);
    assert.ok(Math.abs(sum - card.total) < 1e-6 * (1 + Math.abs(card.total)), `terms ${sum} against the total ${card.total}`);
    assert.match(card.lines.join(' · '), /weight/);
    assert.match(card.lines.join(' · '), /rank/);
    await page.keyboard.press('Escape');
    assert.equal(await page.isVisible('.btn-compare[data-side="a"]'), true, '“What would B do from A’s state?” is there');
  },
  'Four cars: the Speed curve': async (page) => {
    // "Mean speed over each team's 4 cars in this run so far."
    assert.equal(await page.textContent('[data-chart="speed"] h5 span'), 'Speed (m/s, mean over cars)');
    const st = await status(page);
    assert.deepEqual([st.a.historyLength, st.b.historyLength], [120, 120]);
  },
  'Not always': async (page) => {
    // "a near tie, CE 375×3 is ahead only on reward per step, and only slightly (the header and
    // the tag say the same)".
    const header = await page.textContent('#claim'), tag = await page.textContent('#scenario-verdict');
    assert.match(tag, /near tie|tie/i, tag);
    assert.match(header, /tie|adapting buys almost nothing|little/i, header);
  },
};

test('the guided tour', async (t) => {
  await t.test('every stop names a scenario and quotes only its measured texts', () => {
    assert.ok(STOPS.length >= 5 && STOPS.length <= 9);
    for (const stop of STOPS) {
      const sc = SCENARIOS.find((x) => x.id === stop.scenario);
      assert.ok(sc, stop.scenario);
      const measured = `${sc.title} ${sc.watch} ${sc.sentence}`;
      for (const c of stop.claims) {
        assert.ok(stop.text.includes(c), `${stop.title}: the text states "${c}"`);
        assert.ok(measured.includes(c), `${stop.title}: "${c}" is in ${sc.id}'s texts`);
      }
      // Every number with a decimal point in the text is one of its claims.
      for (const num of stop.text.match(/\d+\.\d+/g) || []) assert.ok(stop.claims.some((c) => c.includes(num)), `${stop.title}: ${num} is claimed`);
      // Where a panel sits depends on the window (the cost-per-batch chart moves to the sidebar at
      // 1200 px and wider): a stop points at its outlined target, never at a corner of the page.
      assert.doesNotMatch(stop.text, /\b(top|bottom) (right|left)\b/i, `${stop.title}: no fixed place on the page`);
    }
  });

  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('walks all stops; Explore from here keeps the state', async () => {
    const { page, errors } = await openPage(context, 'paused=1');
    assert.equal(await page.textContent('#btn-tour'), 'Show me');
    await page.click('#btn-tour');
    for (let i = 0; i < STOPS.length; i++) {
      const stop = STOPS[i];
      await page.waitForFunction((i) => { const t = window.mpopi.tour(); return t.index === i && t.arrived; }, i, { timeout: 120000, polling: 100 });
      const st = await status(page);
      assert.equal(st.a.steps, stop.step, `stop ${i + 1}: A at step ${stop.step}`);
      assert.equal(st.b.steps, stop.step, `stop ${i + 1}: B at step ${stop.step}`);
      assert.equal(st.playing, false);
      assert.ok(!st.a.running && !st.b.running, 'both paused');
      assert.equal(await page.evaluate(() => window.mpopi.scenario()), stop.scenario);
      assert.equal(st.multiples, stop.view.multiples);
      const tr = await tour(page);
      assert.deepEqual(tr.targets, stop.targets);
      // Each target is outlined by a visible ring around it (the rings follow their targets
      // frame by frame, so give a panel's late text a few frames to settle).
      await page.waitForFunction(() => [...document.querySelectorAll('.tour-ring')].every((r) => { const b = r.getBoundingClientRect(); const e = document.querySelector(r.dataset.target).getBoundingClientRect(); return b.left <= e.left && b.right >= e.right && b.top <= e.top && b.bottom >= e.bottom; }), null, { timeout: 3000, polling: 'raf' }).catch(() => {});
      const rings = await page.$$eval('.tour-ring', (rs) => rs.map((r) => { const b = r.getBoundingClientRect(); const el = document.querySelector(r.dataset.target).getBoundingClientRect(); return { w: b.width, h: b.height, inside: b.left <= el.left && b.right >= el.right && b.top <= el.top && b.bottom >= el.bottom, hidden: r.hidden }; }));
      assert.equal(rings.length, stop.targets.length);
      for (const r of rings) assert.ok(r.w > 10 && r.h > 10 && r.inside && !r.hidden, JSON.stringify(r));
      assert.equal(await page.textContent('#tour-text'), stop.text);
      assert.match(await page.textContent('#tour-status'), new RegExp(`Paused at control step ${stop.step}\\.`));
      // The card covers none of the targets.
      const overlap = await page.evaluate(() => {
        const c = document.querySelector('#tour-card').getBoundingClientRect();
        return [...document.querySelectorAll('.tour-ring')].some((r) => { const b = r.getBoundingClientRect(); return c.left < b.right - 4 && c.right > b.left + 4 && c.top < b.bottom - 4 && c.bottom > b.top + 4; });
      });
      assert.equal(overlap, false, `stop ${i + 1}: the card does not cover the outline`);
      await frames(page);
      await page.screenshot({ path: path.join(ARTIFACTS, `tour-stop-${i + 1}.png`) });
      // What the stop says of its picture holds for what it shows.
      assert.ok(PICTURE_CHECKS[stop.title], `stop ${i + 1} (“${stop.title}”) has a check of its picture`);
      await PICTURE_CHECKS[stop.title](page);

      if (i === 2) {
        // Leave the tour here: nothing about the race changes.
        const before = { st: await status(page), url: page.url() };
        await page.click('#tour-explore');
        await page.waitForTimeout(1500);
        const after = { st: await status(page), url: page.url() };
        assert.equal(await page.isHidden('#tour-card'), true);
        assert.equal(await page.locator('.tour-ring').count(), 0);
        assert.equal(after.url, before.url);
        for (const id of ['a', 'b']) {
          assert.equal(after.st[id].steps, before.st[id].steps);
          assert.equal(after.st[id].digest, before.st[id].digest);
          assert.equal(after.st[id].running, false);
        }
        assert.equal(after.st.playing, false);
        assert.equal(after.st.multiples, before.st.multiples, 'the small multiples stay');
        assert.equal(await page.textContent('#btn-tour'), `Resume tour (3/${STOPS.length})`);
        // Resume: back at the same stop, without re-running.
        await page.click('#btn-tour');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.active && t.index === 2 && t.arrived; }, null, { timeout: 30000 });
        assert.equal((await status(page)).b.digest, before.st.b.digest);
      }
      if (i === 1) {
        // Back and forth between two stops of the same run.
        await page.click('#tour-back');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.index === 0 && t.arrived; }, null, { timeout: 60000 });
        await page.click('#tour-next');
        await page.waitForFunction(() => { const t = window.mpopi.tour(); return t.index === 1 && t.arrived; }, null, { timeout: 60000 });
      }
      await page.click('#tour-next');
    }
    const tr = await tour(page);
    assert.equal(tr.active, false);
    assert.equal(tr.started, false);
    assert.equal(await page.textContent('#btn-tour'), 'Show me');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('on a laptop (1024×640) every outlined target is shown, the Numbers tab’s chart included', async () => {
    const { page, errors } = await openPage(context, 'paused=1', { viewport: { width: 1024, height: 640 } });
    await page.click('#tab-explain');
    await page.click('#btn-tour');
    for (let i = 0; i < STOPS.length; i++) {
      await page.waitForFunction((i) => { const t = window.mpopi.tour(); return t.index === i && t.arrived; }, i, { timeout: 120000, polling: 100 });
      await frames(page, 3);
      const rings = await page.$$eval('.tour-ring', (rs) => rs.map((r) => { const b = r.getBoundingClientRect(); const el = document.querySelector(r.dataset.target); const e = el.getBoundingClientRect(); return { target: r.dataset.target, shown: el.getClientRects().length > 0, w: b.width, h: b.height, inside: b.left <= e.left && b.right >= e.right && b.top <= e.top && b.bottom >= e.bottom }; }));
      for (const r of rings) assert.ok(r.shown && r.w > 10 && r.h > 10 && r.inside, `stop ${i + 1}: ${JSON.stringify(r)}`);
      if (STOPS[i].targets.some((sel) => sel.includes('data-chart'))) {
        assert.equal(await page.getAttribute('#tab-numbers', 'aria-selected'), 'true', 'the chart’s stop shows the Numbers tab');
        await page.screenshot({ path: path.join(ARTIFACTS, `tour-stop-${i + 1}-1024x640.png`) });
      }
      await page.click('#tour-next');
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
});
