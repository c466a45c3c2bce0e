// @ts-check
// The settings form's model (www/form.js) against the core: every offered world's default race
// is a config the core accepts, one σ per action channel; the CLI command's flags are the
// core's params() flags of exactly the parameters each method uses.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import './load-core.mjs';
import { methods, params, validate, world } from '../../www/core.js';
import { offeredWorlds } from '../../www/worlds.js';
import { defaultForm, configOf, cliCommand, assignments, cloneForm, sideDefaults, formNoise, effective, switchMethod, SCENARIOS, scenarioForm, validateForm, lockOrRefuse } from '../../www/form.js';

test('every offered world\'s default race and every scenario are configs the core accepts', () => {
  for (const w of offeredWorlds()) {
    const form = defaultForm(w.name, 2);
    for (const side of /** @type {const} */ (['a', 'b'])) {
      const config = configOf(form, side, { race: true });
      assert.equal(validate(config), null, `${w.name} ${side}`);
      const perCar = w.cars ? Number(form.cars) : 1;
      assert.equal(/** @type {unknown[]} */ (config.planner.action_std).length, w.channels.length * perCar, `${w.name}: one σ per channel`);
      assert.equal('cars' in config, !!w.cars, w.name);
    }
  }
  for (const sc of SCENARIOS) {
    const errors = validateForm(scenarioForm(sc));
    assert.deepEqual(errors, { a: null, b: null }, sc.id);
  }
});

test('the noise fields: a pair per car for car racing, one σ elsewhere', () => {
  assert.deepEqual(formNoise(world('car-racing')), ['std0', 'std1']);
  assert.deepEqual(formNoise(world('mountain-car')), ['std0']);
  assert.deepEqual(formNoise(world('half-cheetah')), ['std0']);
});

test('the CLI command carries the core\'s flag of every parameter the method uses, and no other', () => {
  for (const m of methods()) {
    const form = defaultForm('car-racing', 2);
    form.b = sideDefaults('car-racing', m.name, 2);
    const cmd = cliCommand(form, 'b', 30);
    for (const p of params()) {
      if (p.name === 'max_rollouts') continue;
      const has = cmd.includes(` ${p.flag} `);
      assert.equal(has, p.name === 'method' || m.params.includes(p.name), `${m.name}: ${p.flag} in ${cmd}`);
    }
    assert.match(cmd, /^mpopi run --env car-racing --cars 2 --planner /);
    assert.match(cmd, /--max-steps 30 --json$/);
  }
  const mc = defaultForm('mountain-car', 1);
  assert.doesNotMatch(cliCommand(mc, 'a', 30), /--cars|--max-steps/, 'MountainCar: no cars, a fixed episode');
});

test('mid-race changes: the method first, then each changed field, the noise as σ₁/σ₂', () => {
  const from = defaultForm('car-racing', 1);
  const to = cloneForm(from);
  to.b.lambda = '50'; to.b.std1 = '0.3';
  assert.deepEqual(assignments(from, to, 'b'), ['lambda=50', `action_std=${to.b.std0}/0.3`]);
  switchMethod(to, 'a', 'cma');
  assert.equal(to.a.ais_iterations, '3', 'leaving MPPI splits the budget into 3 batches');
  assert.equal(effective(to.a), 1125);
  assert.equal(assignments(from, to, 'a')[0], 'method=cma');
});

test('the equal-budget lock keeps the budget when L changes: the edited side\'s own K follows', () => {
  const form = scenarioForm(/** @type {any} */ (SCENARIOS.find((x) => x.id === 'lesson-2d')));
  assert.equal(effective(form.a), 200);
  form.b.ais_iterations = '2';
  assert.equal(lockOrRefuse(form, 'b', 'ais_iterations'), null);
  assert.deepEqual([form.a.samples, form.b.samples, effective(form.b)], ['200', '100', 200]);
  // Not a divisor: B's K rounds (67 × 3 = 201) and A follows to the same budget.
  form.b.ais_iterations = '3';
  assert.equal(lockOrRefuse(form, 'b', 'ais_iterations'), null);
  assert.deepEqual([form.a.samples, form.b.samples], ['201', '67']);
  // A change of K still sets the other side's K.
  form.b.samples = '50';
  assert.equal(lockOrRefuse(form, 'b', 'samples'), null);
  assert.deepEqual([form.a.samples, effective(form.b)], ['150', 150]);
});
