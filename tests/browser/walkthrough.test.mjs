// The walkthrough's fixes (issue 17): the equal-budget lock refuses a bad value without touching
// either side; a legal but degenerate λ is warned about; a bad link falls back to the page's own
// default race and names every rejected field, long values cut; nothing covers the cars (banners,
// the HUD, the tour card) at 1280×720, 1024×640 and 390×844; the end of an episode says so and
// Play runs it again; one seed prints no interval; the tour's words follow the layout.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ARTIFACTS, openBrowser, openPage, status, waitStatus, frames } from './helpers.mjs';
import { SCENARIOS, DEFAULT_SCENARIO } from '../../www/scenarios.js';
import { STOPS } from '../../www/tour.js';

const SIZES = [[1280, 720], [1024, 640], [390, 844]];
const HOME = SCENARIOS.find((s) => s.id === DEFAULT_SCENARIO);

test('the equal-budget lock refuses a bad value and changes nothing', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=car-racing&cars=1&paused=1');
  await page.click('#tab-settings');
  const aK = () => page.inputValue('[data-side="a"][data-key="samples"]');
  const before = await aK();
  for (const [key, value, why] of [['ais_iterations', '1e9', /ais_iterations/], ['samples', '1e9', /samples/], ['ais_iterations', '270', /lock would give A K = 101250/]]) {
    await page.fill(`[data-side="b"][data-key="${key}"]`, value);
    assert.equal(await aK(), before, `B ${key} = ${value} leaves A's K alone`);
    const msg = await page.textContent('.err.on');
    assert.match(msg, why);
    assert.doesNotMatch(msg, /150000000000|4000000000/);
    await page.fill(`[data-side="b"][data-key="${key}"]`, key === 'samples' ? '375' : '3');
    assert.equal(await aK(), before);
  }
  // A good value keeps the budget: B's own K follows its new L (1125 / 2 → 563), and A's K
  // follows B to the same K·L (1126, the nearest a K × 2 reaches).
  await page.fill('[data-side="b"][data-key="ais_iterations"]', '2');
  assert.deepEqual([await aK(), await page.inputValue('[data-side="b"][data-key="samples"]')], ['1126', '563']);
  assert.deepEqual(errors, []);
});

test('λ = 1e9 is legal but warned about', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=car-racing&cars=1&paused=1');
  await page.click('#tab-settings');
  await page.fill('[data-side="a"][data-key="lambda"]', '1e9');
  const warn = await page.textContent('[data-err="planner.lambda"]');
  assert.match(warn, /legal but degenerate/);
  assert.ok(await page.locator('[data-err="planner.lambda"].warn').count() === 1);
  await page.fill('[data-side="a"][data-key="lambda"]', '10');
  assert.equal((await page.textContent('[data-err="planner.lambda"]')).trim(), '');
  assert.deepEqual(errors, []);
});

test('a bad link runs the page’s default race and names every rejected field', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const long = 'x'.repeat(5000);
  const { page, errors } = await openPage(context, `a.samples=0&b.lambda=${long}&paused=1`);
  const st = await waitStatus(page, (s) => s.a.method && s.b.method);
  assert.equal(await page.evaluate(() => window.mpopi.scenario()), DEFAULT_SCENARIO);
  assert.equal(st.a.samples, HOME.a.samples);
  const text = await page.textContent('#banner');
  assert.match(text, /a\.samples=0: invalid samples/);
  assert.match(text, /b\.lambda=x{40}… \(5000 characters\)/);
  assert.match(text, new RegExp(`default race instead \\(${HOME.title.replace(/[()×]/g, '.')}\\)`));
  assert.ok(text.length < 800, `the banner is ${text.length} characters`);
  assert.deepEqual(errors.filter((e) => !/Failed to load resource/.test(e)), []);
});

test('nothing covers the cars at three sizes', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const overlaps = (a, b) => a.x < b.x + b.w && a.x + a.w > b.x && a.y < b.y + b.h && a.y + a.h > b.y;
  for (const [width, height] of SIZES) {
    const { page, errors } = await openPage(context, 'speed=2', { viewport: { width, height } });
    await waitStatus(page, (s) => s.a.steps >= 8, null, 60000);
    await page.click('#btn-push');
    await frames(page, 3);
    const cars = await page.evaluate(() => window.mpopi.cars());
    assert.equal(cars.length, 2 * HOME.cars);
    const boxes = await page.evaluate(() => {
      const out = [];
      const r = document.querySelector('#scene').getBoundingClientRect();
      for (const sel of ['#banner', '#tour-card']) {
        const e = document.querySelector(sel);
        if (e && !e.hidden) { const b = e.getBoundingClientRect(); out.push({ what: sel, x: b.left, y: b.top, w: b.width, h: b.height }); }
      }
      for (const [id, h] of Object.entries(window.mpopi.hud())) out.push({ what: `hud ${id}`, x: h.x + r.left, y: h.y + r.top, w: h.w, h: h.h });
      return out;
    });
    assert.ok(boxes.some((b) => b.what === '#banner'), 'the Push banner is shown');
    for (const c of cars) for (const b of boxes) assert.ok(!overlaps(c, b), `${width}×${height}: ${b.what} covers a car of ${c.side}`);
    await page.screenshot({ path: path.join(ARTIFACTS, `cars-uncovered-${width}x${height}.png`) });
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('the end of an episode says so; Play runs it again; one seed prints no interval', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'env=mountain-car&seed=2&speed=max');
  await waitStatus(page, (s) => s.a.done && s.b.done && !s.playing, null, 60000);
  assert.equal(await page.textContent('#btn-play'), 'Run again');
  const st = await status(page);
  assert.match(st.a.hud, /^(goal: \d+ steps to goal|out of time: 200 steps)$/);
  await page.selectOption('#sel-speed', '1');
  await page.click('#btn-play');
  await waitStatus(page, (s) => s.playing && s.a.steps > 0 && s.a.steps < 30, null, 30000);
  await page.click('#btn-play');

  await page.click('#tab-experiment');
  await page.fill('#exp-n', '1');
  await page.click('#exp-run');
  await page.waitForFunction(() => { const e = window.mpopi.experiment(); return e && e.n === 1 && !e.running && e.total > 0 && e.done === e.total; }, null, { timeout: 60000 });
  const table = await page.textContent('#exp-summary');
  assert.match(table, /one seed: no interval/);
  assert.doesNotMatch(table, /\[[\d.]+, [\d.]+\]/);
  // One count everywhere: the CSV has steps to goal, not the action count beside it.
  const [head, row] = (await page.evaluate(() => window.mpopi.experiment().csv)).trim().split('\n').map((l) => l.split(','));
  assert.ok(head.includes('steps_to_goal') && !head.includes('steps'), head.join(','));
  assert.match(row[head.indexOf('steps_to_goal')], /^\d+$/);
  assert.deepEqual(errors, []);
});

test('the tour’s words follow the layout on a phone', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'paused=1', { viewport: { width: 390, height: 844 } });
  await page.click('#btn-tour');
  const text = await page.textContent('#tour-text');
  assert.doesNotMatch(text, /\b(Left|right):/);
  // The stop that outlines the cost-per-batch chart: it is in view and the card does not cover it.
  const at = STOPS.findIndex((x) => x.targets.includes('.batch-chart'));
  for (let index = 1; index <= at; index++) {
    await page.click('#tour-next');
    await page.waitForFunction((i) => window.mpopi.tour().arrived && window.mpopi.tour().index === i, index, { timeout: 60000 });
  }
  await frames(page, 3);
  assert.deepEqual(await page.evaluate(() => window.mpopi.tour().targets), ['.batch-chart']);
  const [chart, card] = await page.evaluate(() => ['.batch-chart', '#tour-card'].map((s) => { const r = /** @type {Element} */ (document.querySelector(s)).getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; }));
  const overlaps = (/** @type {typeof card} */ p, /** @type {typeof card} */ q) => p.x < q.x + q.w && p.x + p.w > q.x && p.y < q.y + q.h && p.y + p.h > q.y;
  assert.ok(!overlaps(chart, card), 'the card does not cover the outlined chart');
  assert.ok(chart.y >= 0 && chart.y + chart.h <= 844, 'the cost-per-batch chart is in view');
  await page.screenshot({ path: path.join(ARTIFACTS, 'tour-stop3-390x844.png') });
  assert.deepEqual(errors, []);
});
