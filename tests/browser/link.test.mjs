// Links that leave fields out: without `env` (and without `scenario`) the fields still apply, to
// car racing's defaults (the 1-car race at 1125), and fields the page cannot apply are named in
// a visible notice instead of vanishing. A link with `scenario=ID` applies its fields on top of
// that preset.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openBrowser, openPage, waitStatus } from './helpers.mjs';

const banner = (page) => page.evaluate(() => { const b = document.querySelector('#banner'); return b.hidden ? null : b.querySelector('.banner-text').textContent; });

test('links without env, and fields a link cannot apply', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);

  await t.test('?cars=4&b.samples=300 applies both, on car racing', async () => {
    const { page, errors } = await openPage(context, 'cars=4&b.samples=300&paused=1');
    const st = await waitStatus(page, (s) => s.a.steps === 0 && s.b.samples != null);
    assert.equal(st.env, 'car-racing');
    assert.equal(st.b.samples, 300);
    assert.equal(st.a.samples, 1125, 'the other side keeps car racing\u2019s defaults');
    const url = new URL(page.url()).searchParams;
    assert.equal(url.get('env'), 'car-racing');
    assert.equal(url.get('cars'), '4');
    assert.equal(url.get('b.samples'), '300');
    assert.equal(await page.inputValue('#f-cars'), '4');
    assert.equal(await banner(page), null, 'nothing was ignored, so no notice');
    await page.click('#btn-step');
    await waitStatus(page, (s) => s.a.steps === 1 && s.b.steps === 1, null, 30000);
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('?scenario=car1-starved&b.samples=60 applies the field on top of the preset', async () => {
    const { page, errors } = await openPage(context, 'scenario=car1-starved&b.samples=60&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.a.method, 'mppi');
    assert.equal(st.a.samples, 150);
    assert.equal(st.b.method, 'cma');
    assert.equal(st.b.samples, 60);
    assert.equal(await page.evaluate(() => window.mpopi.scenario()), null, 'edited: no longer the preset');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('unknown fields are named in a notice; the rest applies', async () => {
    const { page, errors } = await openPage(context, 'b.samples=200&seed=9&bogus=1&a.nope=2&view=zoom&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.b.samples, 200);
    assert.equal(new URL(page.url()).searchParams.get('seed'), '9');
    assert.equal(await page.isVisible('#banner'), true);
    const text = await banner(page);
    assert.match(text, /Ignored/);
    for (const f of ['bogus=1', 'a.nope=2', 'view=zoom']) assert.ok(text.includes(f), `notice names ${f}: ${text}`);
    assert.ok(!text.includes('b.samples') && !text.includes('seed'), 'applied fields are not listed');
    await page.click('#banner .banner-close');
    assert.equal(await page.isVisible('#banner'), false, 'the notice can be dismissed');
    assert.deepEqual(errors, []);
    await page.close();
  });

  await t.test('an unknown env and MountainCar-less fields are named too', async () => {
    const { page } = await openPage(context, 'env=moon&b.samples=250&scenario=nope&paused=1');
    const st = await waitStatus(page, (s) => s.b.samples != null);
    assert.equal(st.env, 'car-racing');
    assert.equal(st.b.samples, 250);
    assert.match(await banner(page), /env=moon/);
    assert.match(await banner(page), /scenario=nope/);
    await page.close();
    const mc = await openPage(context, 'env=mountain-car&cars=3&max_steps=50&paused=1');
    const st2 = await waitStatus(mc.page, (s) => s.b.samples != null);
    assert.equal(st2.env, 'mountain-car');
    const text = await banner(mc.page);
    assert.match(text, /cars=3/);
    assert.match(text, /max_steps=50/);
    await mc.page.close();
  });
});

/** Links that between them set every parameter Copy link carries away from its default (checked
 *  in the page against link.js's table, so a new linked parameter fails here until a link sets
 *  it): every race and planner field of car racing, the 2-D lesson's world and dragged rocks, a
 *  scenario with another seed, and a paused step with each view of it. */
const SAMPLES = [
  [
    'env=car-racing', 'cars=3', 'seed=41', 'max_steps=900',
    'a.method=pmc', 'a.samples=90', 'a.ais_iterations=4', 'a.horizon=33', 'a.lambda=12.5', 'a.lambda_ais=3', 'a.alpha=0.5', 'a.action_std=0.4,0.2',
    'a.elite_fraction=0.35', 'a.cov_estimator=lw', 'a.cma_sigma=0.7',
    'b.method=cma', 'b.samples=70', 'b.ais_iterations=6', 'b.horizon=40', 'b.lambda=20', 'b.lambda_ais=5', 'b.alpha=0.8', 'b.action_std=0.25,0.15',
    'b.elite_fraction=0.3', 'b.cov_estimator=oas', 'b.cma_sigma=0.8',
    'lock=0', 'budget=time', 'budget_ms=35', 'disturb=40:kick:3,60:set:b.lambda=50',
    'paused=1', 'steps=3', 'inspect=lens', 'lens_from=own', 'lens_axes=0:0,10:0',
  ].join('&'),
  'env=valley&rocks=4.19,0.74/5,3/7.5,3&paused=1&steps=2&inspect=covariance&lens_from=b&cores=3',
  'scenario=car1-starved&seed=9&paused=1&steps=2',
];

/** Opens `query`, waits for the paused step it names, presses Copy link and returns the link it
 *  copied, with what the page shows of the step. @param {import('playwright-core').BrowserContext} context @param {string} query */
async function openAndCopy(context, query) {
  const { page, errors } = await openPage(context, query);
  const steps = Number(new URLSearchParams(query).get('steps'));
  await waitStatus(page, (s, n) => !s.playing && s.a.steps === n && s.b.steps === n, steps, 60000);
  await page.waitForFunction((n) => new URL(location.href).searchParams.get('steps') === String(n), steps);
  assert.equal(await banner(page), null, `nothing of ${query} was ignored or refused`);
  await page.evaluate(() => {
    // The clipboard of a headless browser: keep what Copy link writes.
    Object.defineProperty(navigator, 'clipboard', { value: { writeText: async (/** @type {string} */ text) => { /** @type {any} */ (window).copied = text; } } });
  });
  await page.click('#btn-link');
  await page.waitForFunction(() => /** @type {any} */ (window).copied);
  const copied = new URL(await page.evaluate(() => /** @type {any} */ (window).copied)).search.slice(1);
  const shown = await page.evaluate(() => {
    const v = window.mpopi.views();
    return { scenario: window.mpopi.scenario(), inspect: v.inspect, lensAxes: v.lensAxes, lensFrom: v.lensFrom, env: window.mpopi.status().env };
  });
  // Each linked parameter as the opened link gives it, as that link without it gives it (its
  // default), and as the copied link gives it: read by the page's own link.js.
  const said = await page.evaluate(async ({ query, copied }) => {
    const { linkedProps, readLink } = await import(new URL('./link.js', location.href).href);
    /** @param {any} p @param {string} q */
    const say = (p, q) => { const l = readLink(q); return p.scope === 'page' ? l.page[p.name] : p.write(l.form); };
    /** @param {string} q @param {string} name */
    const without = (q, name) => { const u = new URLSearchParams(q); u.delete(name); return u.toString(); };
    return linkedProps().map((/** @type {any} */ p) => ({ name: p.name, given: say(p, query), dropped: say(p, without(query, p.name)), copied: say(p, copied) }));
  }, { query, copied });
  assert.deepEqual(errors, []);
  await page.close();
  return { copied, shown, said };
}

test('every parameter Copy link carries (link.js’s table), away from its default, survives Copy link → open', async (t) => {
  const { context, close } = await openBrowser();
  t.after(close);
  /** @type {Set<string>} */
  const away = new Set();
  /** @type {string[]} */
  let linked = [];
  for (const query of SAMPLES) {
    await t.test(`?${query.length > 60 ? `${query.slice(0, 60)}…` : query}`, async () => {
      const first = await openAndCopy(context, query);
      linked = first.said.map((x) => x.name);
      for (const x of first.said) if (JSON.stringify(x.given) !== JSON.stringify(x.dropped)) away.add(x.name);
      for (const x of first.said) assert.deepEqual(x.copied, x.given, `Copy link carries ${x.name} as the link gave it`);
      // The copied link opens the same step, the same views of it, and copies the same link.
      const again = await openAndCopy(context, first.copied);
      assert.equal(again.copied, first.copied, 'the copied link, opened and copied again, is the same link');
      assert.deepEqual(again.shown, first.shown, 'the same race and views of its step');
      assert.deepEqual(again.said.map((x) => x.copied), first.said.map((x) => x.copied));
    });
  }
  assert.ok(linked.length > 0);
  for (const name of linked) assert.ok(away.has(name), `no link of SAMPLES sets ${name} away from its default: add it to one`);
});
