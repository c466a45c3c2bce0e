// @ts-check
// The page's URL parameters (www/link.js): every parameter of the table round-trips through a
// link, and a link's unknown or refused parameters are named and fall back to their defaults,
// so a link with nothing else opens the opening race.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { isDeepStrictEqual } from 'node:util';
import './load-core.mjs';
import { readLink, linkOf, props, linkedProps, livePage, defaultPage, SPEEDS } from '../../www/link.js';
import { offeredWorlds } from '../../www/worlds.js';
import { openingScenario, scenarioForm, defaultForm, sideDefaults, formParams, SCENARIOS, sameForm } from '../../www/form.js';

/** @typedef {import('../../www/form.js').Form} Form */
/** @typedef {import('../../www/link.js').Prop} Prop */
/** @typedef {import('../../www/link.js').PageParams} PageParams */

const opening = () => scenarioForm(openingScenario());

/** A car-racing form with every field away from its default. @returns {Form} */
function everyField() {
  const form = defaultForm('car-racing', 3);
  Object.assign(form, { seed: '77', max_steps: '900', lock: false, budget: 'time', budget_ms: '35', disturb: '40:kick:3,60:set:b.lambda=50' });
  form.a = { ...sideDefaults('car-racing', 'pmc', 3), samples: '90', ais_iterations: '4' };
  form.b = { ...sideDefaults('car-racing', 'cma', 3), samples: '70', ais_iterations: '6' };
  form.a.horizon = '33'; form.a.lambda = '12.5'; form.a.lambda_ais = '3'; form.a.alpha = '0.5'; form.a.std0 = '0.4'; form.a.std1 = '0.2';
  form.a.elite_fraction = '0.35'; form.a.cov_estimator = 'lw'; form.a.cma_sigma = '0.7';
  form.b.horizon = '40'; form.b.lambda = '20'; form.b.lambda_ais = '5'; form.b.alpha = '0.8'; form.b.cov_estimator = 'oas';
  form.b.elite_fraction = '0.3'; form.b.cma_sigma = '0.8'; form.b.std0 = '0.25'; form.b.std1 = '0.15';
  return form;
}

/** Links that between them set every parameter Copy link carries away from its default (the
 *  test below checks that against link.js's table, so a new linked parameter fails it until a
 *  link here sets it): every race and planner field of car racing, the 2-D lesson's world and
 *  its dragged rocks, a scenario (with another seed), and the page's paused step and its views.
 *  @returns {{ form: Form, page: Partial<PageParams> }[]} */
const SAMPLES = () => [
  { form: everyField(), page: { paused: true, steps: 40, inspect: 'lens', lens_from: 'own', lens_axes: [[0, 0], [10, 0]] } },
  { form: { ...defaultForm('valley'), rocks: '4.19,0.74/5,3/7.5,3' }, page: { paused: true, steps: 7, inspect: 'covariance', lens_from: 'b', cores: 3 } },
  { form: { ...scenarioForm(SCENARIOS[1]), seed: '9' }, page: { scenario: SCENARIOS[1].id } },
];

/** What a link says of prop `p`: its value of the page, or how the race it reads writes `p`.
 *  @param {Prop} p @param {string} query */
function said(p, query) {
  const link = readLink(query);
  return p.scope === 'page' ? link.page[p.name] : p.write(link.form);
}

/** What a sample gives prop `p` (a page parameter it leaves out: the default). @param {Prop} p @param {ReturnType<typeof SAMPLES>[number]} s */
function given(p, s) {
  if (p.scope !== 'page') return p.write(s.form);
  return p.name in s.page ? s.page[p.name] : p.default;
}

/** `query` without parameter `name`. @param {string} query @param {string} name */
function without(query, name) {
  const q = new URLSearchParams(query);
  q.delete(name);
  return q.toString();
}

test('a form round-trips through its link: every race and planner field', () => {
  const form = everyField();
  const link = readLink(linkOf(form));
  assert.deepEqual(link.ignored, []);
  assert.equal(link.refused, null, link.rejected.join('; '));
  assert.ok(sameForm(link.form, form), `${JSON.stringify(link.form)}\n${JSON.stringify(form)}`);
  assert.equal(linkOf(link.form), linkOf(form));
  // Every parameter Copy link carries is in this link (budget_ms and max_steps only when set;
  // the page's own only where they are not their default: a paused step and its view).
  const q = new URLSearchParams(linkOf(form, { scenario: SCENARIOS[1].id, paused: true, steps: 40, inspect: 'lens', lens_from: 'own', lens_axes: [[0, 0], [10, 0]], cores: 4 }));
  // (rocks belong to the 2-D lesson: the next test.)
  for (const p of linkedProps()) if (p.name !== 'rocks') assert.ok(q.has(p.name), `the link carries ${p.name}`);
  assert.equal(q.get('lens_axes'), '0:0,10:0');
});

test('every parameter Copy link carries (link.js’s table), away from its default, survives linkOf → readLink', () => {
  const samples = SAMPLES();
  for (const s of samples) {
    const link = readLink(linkOf(s.form, s.page));
    assert.deepEqual(link.ignored, []);
    assert.equal(link.refused, null, link.rejected.join('; '));
  }
  const linked = linkedProps();
  assert.ok(linked.some((p) => p.scope === 'page') && linked.some((p) => p.scope === 'race') && linked.some((p) => p.scope === 'planner'));
  for (const p of linked) {
    // Away from its default: the link without it says otherwise.
    const away = samples.filter((x) => !isDeepStrictEqual(said(p, without(linkOf(x.form, x.page), p.name)), given(p, x)));
    assert.ok(away.length, `no link of SAMPLES sets ${p.name} away from its default: add it to one`);
    for (const s of away) {
      const query = linkOf(s.form, s.page);
      assert.ok(new URLSearchParams(query).has(p.name), `the link carries ${p.name}=${JSON.stringify(given(p, s))}`);
      assert.deepEqual(said(p, query), given(p, s), `${p.name} comes back as it was`);
    }
  }
});

test('Copy link’s page parameters are each read from the live page (livePage): a paused step and its view round-trip', () => {
  /** @type {import('../../www/link.js').LiveView} */
  const view = { scenario: 'lesson-2d', playing: false, step: 12, inspect: 'lens', lensFrom: 'own', lensAxes: [[0, 0], [3, 1]], cores: 2 };
  const page = livePage(view);
  assert.deepEqual(Object.keys(page), linkedProps().filter((p) => p.scope === 'page').map((p) => p.name), 'every linked page parameter, none other');
  assert.deepEqual(page, { scenario: 'lesson-2d', paused: true, steps: 12, inspect: 'lens', lens_from: 'own', lens_axes: [[0, 0], [3, 1]], cores: 2 });
  assert.deepEqual(readLink(linkOf(scenarioForm(SCENARIOS[1]), page)).page, { ...defaultPage(), ...page });
  // Playing, or not started: no paused step in the link.
  for (const v of [{ ...view, playing: true }, { ...view, step: 0 }]) {
    const q = new URLSearchParams(linkOf(opening(), livePage(v)));
    assert.equal(q.has('paused') || q.has('steps'), false, JSON.stringify(v));
  }
});

test('the 2-D lesson’s dragged rocks round-trip through the link; another world refuses them, named', () => {
  const form = { ...defaultForm('valley'), rocks: '4.19,0.74/5,3/7.5,3' };
  const q = new URLSearchParams(linkOf(form));
  assert.equal(q.get('rocks'), '4.19,0.74/5,3/7.5,3');
  const link = readLink(linkOf(form));
  assert.equal(link.refused, null, link.rejected.join('; '));
  assert.equal(link.form.rocks, '4.19,0.74/5,3/7.5,3');
  assert.equal(new URLSearchParams(linkOf(defaultForm('valley'))).get('rocks'), null, 'where the lesson has them: no field');
  const car = readLink('env=car-racing&rocks=1,1/2,2/3,3');
  assert.deepEqual(car.ignored, ['rocks=1,1/2,2/3,3 (Car racing has no rocks)']);
  const bad = readLink('env=valley&rocks=1,1/2');
  assert.ok([...bad.rejected, ...bad.ignored].some((r) => /rocks/.test(r) && /three rock centres/.test(r)), JSON.stringify(bad));
});

test('every planner field of the core\'s params() is a URL parameter of both sides', () => {
  const names = new Set(props().map((p) => p.name));
  for (const side of ['a', 'b']) for (const p of formParams()) assert.ok(names.has(`${side}.${p.name}`), `${side}.${p.name}`);
});

test('the page\'s own parameters round-trip, and are not in Copy link unless declared so', () => {
  /** @type {Partial<import('../../www/link.js').PageParams>} */
  const page = { scenario: 'car1-starved', tab: 'settings', exp: 7, exp_seed: '40', paused: true, steps: 12, speed: 0.5, view: 'closeup' };
  const link = readLink(linkOf(opening(), page));
  assert.deepEqual(link.ignored, []);
  assert.deepEqual(link.page, { ...defaultPage(), ...page });
  for (const s of SPEEDS) assert.equal(readLink(linkOf(opening(), { speed: s.value })).page.speed, s.value);
  const carried = linkedProps().filter((p) => p.scope === 'page').map((p) => p.name);
  assert.deepEqual(carried, ['scenario', 'paused', 'steps', 'inspect', 'cores', 'lens_from', 'lens_axes']);
  // A paused step's view opens by link: ?…&paused=1&steps=40&inspect=lens.
  const lens = readLink('scenario=cars4-750&paused=1&steps=40&inspect=lens&lens_axes=0:0,10:0');
  assert.deepEqual(lens.ignored, []);
  assert.equal(lens.page.inspect, 'lens');
  assert.deepEqual(lens.page.lens_axes, [[0, 0], [10, 0]]);
  assert.equal(lens.page.lens_from, 'a', 'by default the lens plans both methods from A’s state');
  assert.equal(readLink('inspect=lens&lens_from=b').page.lens_from, 'b');
  for (const bad of ['inspect=zoom', 'lens_axes=0:0,0:0', 'lens_axes=1', 'lens_from=c', 'cores=0', 'cores=17', 'cores=two']) assert.equal(readLink(bad).ignored.length, 1, bad);
  assert.equal(readLink('cores=3').page.cores, 3);
});

test('?speed=11 is named and the opening race runs at the default speed', () => {
  const link = readLink('speed=11');
  assert.equal(link.ignored.length, 1);
  assert.match(link.ignored[0], /^speed=11 \(not one of 0\.25, 0\.5, 1, 2, 4, max\)$/);
  assert.equal(link.page.speed, 1);
  assert.ok(sameForm(link.form, opening()));
});

test('?env=pong is named and the opening race runs, not another one', () => {
  const link = readLink('env=pong');
  const offered = offeredWorlds().map((w) => w.name);
  assert.ok(offered.length >= 6 && offered.includes('cart-pole'), offered.join());
  assert.equal(link.ignored.join(), `env=pong (not one of ${offered.join(', ')})`);
  assert.ok(sameForm(link.form, opening()), 'the opening race');
  assert.equal(link.refused, null);
  // Nothing else in the link: any unknown or refused parameter alone gives the opening race.
  for (const q of ['bogus=1', 'view=zoom', 'paused=2', 'tab=nope', 'scenario=nope', 'lock=yes']) {
    const l = readLink(q);
    assert.equal(l.ignored.length, 1, q);
    assert.ok(l.ignored[0].startsWith(q), `${q}: ${l.ignored[0]}`);
    assert.ok(sameForm(l.form, opening()), q);
  }
  assert.deepEqual(readLink('env=valley').ignored, [], 'the 2-D lesson opens by link');
  assert.equal(readLink('env=valley').form.env, 'valley');
});

test('fields a world has not are named; the rest applies', () => {
  const link = readLink('env=mountain-car&cars=3&max_steps=50&b.samples=30');
  assert.equal(link.form.env, 'mountain-car');
  assert.equal(link.form.b.samples, '30');
  assert.match(link.ignored.join(' | '), /cars=3 \(MountainCar has no cars\)/);
  assert.match(link.ignored.join(' | '), /max_steps=50 \(MountainCar's episodes have a fixed length/);
});

test('race fields without env or scenario apply to car racing\'s default race', () => {
  const link = readLink('cars=4&b.samples=300');
  assert.equal(link.form.env, 'car-racing');
  assert.equal(link.form.cars, '4');
  assert.equal(link.form.b.samples, '300');
  assert.equal(link.form.a.samples, '1125');
  const on = readLink('scenario=car1-starved&b.samples=60');
  assert.equal(on.form.a.samples, '150');
  assert.equal(on.form.b.method, 'cma');
  assert.equal(on.form.b.samples, '60');
});

test('a race the core refuses is named field by field, and the opening race runs', () => {
  const link = readLink('cars=2&b.samples=0&a.lambda=-1');
  assert.ok(link.refused, 'refused');
  assert.equal(link.refused.b.samples, '0', 'the Settings form keeps the link\'s values');
  assert.equal(link.rejected.length, 2);
  assert.match(link.rejected[0], /^b\.samples=0: invalid samples/);
  assert.match(link.rejected[1], /^a\.lambda=-1: invalid lambda/);
  assert.ok(sameForm(link.form, opening()));
  assert.equal(link.fallback && link.fallback.id, openingScenario().id);
});

test('a new method takes its own reference defaults before the link\'s other fields', () => {
  const link = readLink('env=car-racing&b.method=cma&b.samples=40');
  assert.equal(link.form.b.method, 'cma');
  assert.equal(link.form.b.cma_sigma, sideDefaults('car-racing', 'cma', 1).cma_sigma);
  assert.equal(link.form.b.samples, '40');
});

test('a link that names a scenario keeps it when a field is refused: only that field is dropped (issue 29 §6.1)', () => {
  const link = readLink('scenario=lesson-2d&a.samples=0');
  assert.match(link.rejected.join(), /^a\.samples=0: /);
  assert.equal(link.fallback && link.fallback.id, 'lesson-2d');
  assert.equal(link.form.env, 'valley');
  assert.equal(link.form.a.samples, '200', 'the scenario’s own K, not the bad one');
  // Without a scenario the opening race runs, as before.
  assert.notEqual(readLink('env=valley&a.samples=0').fallback?.id, 'lesson-2d');
});
