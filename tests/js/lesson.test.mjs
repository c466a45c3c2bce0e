// @ts-check
// The 2-D lesson's fair test (issue 32): the λ control's measured curve is the committed λ test
// (its points at the lesson's λ equal the scenario's own 1000-seed figures, which are other runs
// of the same seeds), the ESS note says one sample makes the plan only where it does, and the scenario
// bar knows a click's start point and the λ control's change from other custom settings.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import './load-core.mjs';
import { SCENARIOS, LESSON_LAMBDA } from '../../www/scenarios.js';
import { scenarioForm, nearScenario, cloneForm } from '../../www/form.js';
import { lambdaRow, lambdaIndex, essMeaning, sharedLambda, lambdaText, LAMBDAS } from '../../www/lambda-control.js';
import { essNote, ONE_SAMPLE_SHARE, lambdaOutcome } from '../../www/step-facts.js';

/** @param {string} id */
const scenario = (id) => /** @type {import('../../www/form.js').Scenario} */ (SCENARIOS.find((x) => x.id === id));

test('the λ chart draws the committed λ test, and at the lesson’s λ it equals the scenario’s measured cost', () => {
  assert.ok(LESSON_LAMBDA && LESSON_LAMBDA.n === 1000 && LAMBDAS.length >= 6);
  for (const id of ['lesson-2d', 'lesson-2d-ce']) {
    const sc = /** @type {any} */ (scenario(id));
    const form = scenarioForm(sc);
    const lambda = sharedLambda(form.a, form.b);
    assert.ok(lambda != null && lambdaIndex(lambda) >= 0, `${id}: both sides at one λ of the grid`);
    for (const side of /** @type {const} */ (['a', 'b'])) {
      const row = lambdaRow(form[side]);
      assert.ok(row, `${id} ${side}: measured by the λ test`);
      const [mean, lo, hi] = row.cost[lambdaIndex(/** @type {number} */ (lambda))];
      const [m, l, h] = sc.numbers.cost[side];
      // The same 1000 seeds and settings: the same trials (digests checked when they were made).
      assert.ok(Math.abs(mean - m) < 1e-3 && Math.abs(lo - l) < 1e-3 && Math.abs(hi - h) < 1e-3, `${id} ${side}: ${[mean, lo, hi]} vs ${[m, l, h]}`);
    }
  }
  // A configuration the test did not run has no row, and the text says so.
  const form = scenarioForm(scenario('lesson-2d'));
  form.a.samples = '150';
  assert.equal(lambdaRow(form.a), null);
  assert.match(lambdaText([{ id: 'a', color: '', form: form.a, ess: null, samples: null }], 1), /settings not in the λ test/);
});

test('the ESS note says one sample makes the plan only when the others’ weights are negligible', () => {
  /** @param {number[]} w */
  const it = (w) => {
    const s = w.reduce((a, b) => a + b, 0), n = w.map((x) => x / s);
    return /** @type {any} */ ({ ess: 1 / n.reduce((a, x) => a + x * x, 0), samples: w.length, weights: Float32Array.from(n) });
  };
  const close = it([1, 0.25, 0, 0]);
  assert.ok(close.ess < 1.5, `${close.ess}`);
  assert.match(/** @type {string} */ (essNote(close, 1)), /e\^\(−1\.4\) ≈ 3e-1 of the best one's weight, so the best 2 samples make the plan\.$/, 'ESS 1.47 with the runner-up at a quarter of the best one’s weight: two samples make the plan');
  const lone = it([1, ONE_SAMPLE_SHARE / 2, 0, 0]);
  assert.match(/** @type {string} */ (essNote(lone, 1)), /one sample makes the plan/);
  assert.equal(essMeaning(1.1, 200), 'one sample makes the plan');
  assert.equal(essMeaning(150, 200), 'most samples share the weight, bad ones too');
  assert.equal(essMeaning(6.6, 40), 'about 7 samples share the weight');
});

test('a click’s start point and the λ control are told apart from other custom settings', () => {
  const base = scenarioForm(scenario('lesson-2d'));
  assert.equal(nearScenario(base), null, 'the scenario itself is not "near" it');
  const clicked = cloneForm(base);
  clicked.disturb = '2:nominal:1.2/0.8';
  assert.deepEqual(nearScenario(clicked)?.sc.id, 'lesson-2d');
  assert.equal(nearScenario(clicked)?.nominal, true);
  const tempered = cloneForm(base);
  tempered.a.lambda = tempered.b.lambda = '0.3';
  assert.deepEqual([nearScenario(tempered)?.sc.id, nearScenario(tempered)?.lambda, nearScenario(tempered)?.nominal], ['lesson-2d', '0.3', false]);
  const other = cloneForm(clicked);
  other.a.samples = '150';
  assert.equal(nearScenario(other), null, 'another K is custom');
});

test('a λ changed mid-race is judged by the run: reward, speed and ESS before and after (issue 29 §4)', () => {
  const steps = Array.from({ length: 20 }, (_, i) => i + 1);
  // Steps 1–10 at the old λ, 11–20 at the new one: ESS up, reward and speed down.
  const h = { steps, cols: { reward: steps.map((s) => (s <= 10 ? 20 : 5)), speed: steps.map((s) => (s <= 10 ? 12 : 6)), ess: steps.map((s) => (s <= 10 ? 1 : 300)) } };
  assert.equal(lambdaOutcome({ steps: steps.slice(0, 13), cols: h.cols }, 10, '2000', 'A'), null, 'not before 5 steps at the new λ');
  assert.equal(lambdaOutcome(h, 10, '2000', 'A'),
    'A at λ = 2000 since step 11, over 10 steps against the 10 before: reward per step 5.0 (before: 20.0), speed 6.0 (before: 12.0), ESS 300 (before: 1.0): it drove worse, with more samples sharing the weight.');
});
