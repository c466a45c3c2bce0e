// @ts-check
// The page's URL parameters (www/link.js) in the page: a bad value (?speed=11) or an unknown
// world (?env=pong) is named in the note and the page opens its opening race, not another one;
// every parameter Copy link carries round-trips through the copied link; a world the page has no
// view of yet draws its HUD and a note instead of crashing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, waitStatus } from './helpers.mjs';
import { SCENARIOS, DEFAULT_SCENARIO } from '../../www/scenarios.js';

/** @typedef {import('playwright-core').Page} Page */

const OPENING = /** @type {import('../../www/form.js').Scenario} */ (SCENARIOS.find((x) => x.id === DEFAULT_SCENARIO));

/** The banner's text, or null when it is hidden. @param {Page} page */
const banner = (page) => page.evaluate(() => {
  const b = /** @type {HTMLElement} */ (document.querySelector('#banner'));
  return b.hidden ? null : (b.querySelector('.banner-text')?.textContent ?? '');
});

/** What the page's settings form shows: every input and select by its side and key. @param {Page} page */
const formShown = (page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#settings [data-key]')]
  .map((e) => [`${e instanceof HTMLElement && e.dataset.side ? `${e.dataset.side}.` : ''}${e instanceof HTMLElement ? e.dataset.key : ''}`,
    e instanceof HTMLInputElement && e.type === 'checkbox' ? String(e.checked) : e instanceof HTMLInputElement || e instanceof HTMLSelectElement ? e.value : e.textContent])));

test('a bad link names the bad field and opens the opening race', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  for (const [query, named] of /** @type {[string, RegExp][]} */ ([['speed=11', /speed=11 \(not one of 0\.25, 0\.5, 1, 2, 4, max\)/], ['env=pong', /env=pong \(not one of car-racing, mountain-car, cart-pole, half-cheetah, ant, valley\)/]])) {
    await t.test(`?${query}`, async () => {
      const { page, errors } = await openPage(context, `${query}&paused=1`);
      await waitStatus(page, (s) => s.a.steps === 0 && s.b.samples != null);
      const text = await banner(page);
      assert.ok(text && /Ignored in this link/.test(text), `a note: ${text}`);
      assert.match(/** @type {string} */ (text), named);
      assert.equal(await page.evaluate(() => window.mpopi.scenario()), OPENING.id, 'the opening race');
      const st = await page.evaluate(() => window.mpopi.status());
      assert.equal(st.env, OPENING.env);
      assert.equal(st.a.samples, OPENING.a.samples);
      assert.equal(st.b.samples, OPENING.b.samples);
      assert.equal(await page.inputValue('#f-cars'), String(OPENING.cars));
      assert.equal(await page.inputValue('#sel-speed'), '1', 'the default speed');
      assert.deepEqual(errors, []);
      await page.close();
    });
  }
});

test('every parameter Copy link carries round-trips through the copied link', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  // Every race field and every planner field of both sides away from its default (the page's
  // own parameters are not carried: speed, view, tab, steps and paused are how this tab shows it).
  const query = [
    'env=car-racing', 'cars=3', 'seed=41', 'max_steps=900',
    'a.method=pmc', 'a.samples=90', 'a.ais_iterations=4', 'a.horizon=33', 'a.lambda=12.5', 'a.lambda_ais=3', 'a.alpha=0.5', 'a.action_std=0.4,0.2',
    'b.method=cma', 'b.samples=70', 'b.ais_iterations=6', 'b.horizon=40', 'b.lambda=20', 'b.elite_fraction=0.3', 'b.cma_sigma=0.8', 'b.action_std=0.25,0.15',
    'lock=0', 'budget=time', 'budget_ms=35', 'disturb=40:kick:3,60:set:b.lambda=50',
  ].join('&');
  const first = await openPage(context, `${query}&speed=2&view=closeup&tab=settings&paused=1`);
  await waitStatus(first.page, (s) => s.a.method === 'pmc' && s.b.method === 'cma');
  assert.equal(await banner(first.page), null, 'every field applied');
  await first.page.evaluate(() => {
    // The clipboard of a headless browser: keep what Copy link writes.
    Object.defineProperty(navigator, 'clipboard', { value: { writeText: async (/** @type {string} */ text) => { /** @type {any} */ (window).copied = text; } } });
  });
  await first.page.click('#btn-link');
  await first.page.waitForFunction(() => /** @type {any} */ (window).copied);
  const copied = new URL(await first.page.evaluate(() => /** @type {any} */ (window).copied));
  const shown = await formShown(first.page);
  const sent = new URLSearchParams(query);
  for (const [k, v] of sent) assert.equal(copied.searchParams.get(k), v, `the copied link carries ${k}=${v}`);
  for (const k of ['speed', 'view', 'tab', 'paused', 'steps']) assert.equal(copied.searchParams.has(k), false, `${k} is not carried`);
  await first.page.close();

  const again = await openPage(context, copied.search.slice(1));
  await waitStatus(again.page, (s) => s.a.method === 'pmc' && s.b.method === 'cma');
  assert.equal(await banner(again.page), null);
  assert.equal(new URL(again.page.url()).search, copied.search, 'the copied link, read and written again, is the same link');
  assert.deepEqual(await formShown(again.page), shown, 'the same settings');
  assert.deepEqual(again.errors, []);
  await again.page.close();
});

test('a world the page has no view of yet draws its HUD and says so, not a crash', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  const { page, errors } = await openPage(context, 'paused=1');
  const drawn = await page.evaluate(async () => {
    const at = (/** @type {string} */ path) => import(new URL(path, location.href).href);
    const { SceneRenderer } = await at('./render.js');
    const { world } = await at('./core.js');
    const canvas = document.createElement('canvas');
    canvas.style.width = '600px'; canvas.style.height = '400px';
    document.body.append(canvas);
    const r = new SceneRenderer(canvas);
    // A registered world whose view has no drawing yet: the valley's record under a new view name.
    const w = { ...world('valley'), view: 'pendulum' };
    const scene = { world: w, camera: 'track', sides: [], fps: 60, footLine: 'foot', thinNote: null, multiples: null };
    r.draw(scene);
    const { data } = /** @type {CanvasRenderingContext2D} */ (canvas.getContext('2d')).getImageData(0, 0, canvas.width, canvas.height);
    let lit = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i] > 100) lit++;
    canvas.remove();
    return { view: w.view, lit };
  });
  assert.equal(drawn.view, 'pendulum');
  assert.ok(drawn.lit > 50, 'its note and HUD are drawn');
  assert.deepEqual(errors, []);
});
