// @ts-check
// What the page says in words (www/texts.js, www/format.js): numbers, and how each method names
// the samples its AIS step chose — CE's and CMA-ES's elites, PMC's resampled set, μ-AIS's and
// μΣ-AIS's weighted samples (the core's methods()[i].chosen), never "elites" for the others.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { wasm } from './load-core.mjs';
import { methods, worlds } from '../../www/core.js';
import { iterationText, chosenNoun, budgetOf } from '../../www/texts.js';
import { sampleFacts, termHelp } from '../../www/step-facts.js';
import { fmt, cut, sentence } from '../../www/format.js';

/** @typedef {import('../../www/protocol.js').Iteration} Iteration */
/** @typedef {import('../../www/protocol.js').ControllerInfo} ControllerInfo */

/** @param {string} method @returns {ControllerInfo} */
const infoOf = (method) => /** @type {ControllerInfo} */ ({ method, label: method, samples: 100, ais_iterations: 5, time_budget_ms: null, env: 'car-racing', cars: 1, trace_len: 2 });
/** @param {Partial<Iteration>} over @returns {Iteration} */
const batch = (over) => ({
  index: 1, count: 5, final: false, samples: 100, kept: 1, thinned: false, ess: 7.25, minCost: 0, selected: 12, selectedTotal: 20, elites: 20,
  sample: new Uint32Array([4]), traces: new Float32Array(2), info: new Float32Array([0, 0.1, 2, 5]), weights: new Float32Array(100),
  mean: new Float32Array(2), terms: new Float64Array([1, 0]), cost: new Float64Array([5]), ...over,
});

/** A controller of world `env` (with `cars` cars, car racing). @param {string} env @param {number} [cars] */
const controller = (env, cars) => new wasm.Controller({ env, ...(cars ? { cars } : {}), seed: '1', planner: { method: 'ce', samples: 10, ais_iterations: 2, horizon: 3 } });

test('the sample card says what each cost term means from the core\'s words (info.term_help)', () => {
  for (const w of worlds().filter((x) => !x.needs_mujoco)) {
    const info = controller(w.name).info();
    assert.deepEqual(Object.keys(info.term_help), info.cost_terms, w.name);
    for (const n of info.cost_terms) assert.equal(termHelp(info, n), info.term_help[n][1], `${w.name} ${n}`);
  }
  const race = controller('car-racing', 2).info();
  assert.equal(termHelp(race, 'off track'), 'every step, each car 15 m or more from the centre line costs 1 000 000');
  assert.equal(race.term_help.collision[0], '11 000 per pair of cars within 4 m');
  assert.equal(termHelp(race, 'no such term'), null);
});

test('fmt and the text helpers', () => {
  assert.equal(fmt(null), '—');
  assert.equal(fmt(NaN), '—');
  assert.equal(fmt(3.14159, 2), '3.14');
  assert.equal(fmt(123.4), '123');
  assert.equal(fmt(12345), '12.3k');
  assert.equal(fmt(2.5e6), '2.50M');
  assert.equal(cut('abcdef', 3), 'abc… (6 characters)');
  assert.equal(sentence('control steps planned ahead'), 'Control steps planned ahead.');
  assert.equal(budgetOf(infoOf('ce')), 'K 100 × L 5');
});

test('each method names what its AIS step chose as the core says', () => {
  const want = { mppi: null, mu: 'weighted', 'mu-sigma': 'weighted', pmc: 'resampled', ce: 'elites', cma: 'elites' };
  for (const m of methods()) assert.equal(chosenNoun(m.name), /** @type {Record<string, string|null>} */ (want)[m.name], m.name);
  const shown = { it: batch({}), index: 1, count: 5 };
  assert.match(iterationText(infoOf('mu'), shown), /· 12 weighted \(w > 0\)$/);
  assert.match(iterationText(infoOf('mu-sigma'), shown), /· 12 weighted \(w > 0\)$/);
  assert.match(iterationText(infoOf('pmc'), shown), /· 12 distinct resampled$/);
  assert.match(iterationText(infoOf('ce'), shown), /· 12 elites$/);
  for (const m of ['mu', 'mu-sigma', 'pmc']) assert.doesNotMatch(iterationText(infoOf(m), shown), /elite/, m);
  // Only the elites' costs agreeing stops CE and CMA-ES early.
  const early = { it: batch({ final: true, index: 2, count: 3 }), index: 2, count: 3 };
  assert.match(iterationText(infoOf('cma'), early), /stopped early after 3 of 5 batches \(300 of 500 rollouts\): its 12 best samples cost the same to within 0\.01/);
  assert.doesNotMatch(iterationText(infoOf('pmc'), early), /elite/);
});

test('the sample card names a sample\'s part in the AIS step by the method\'s choice', () => {
  /** @param {string} method */
  const role = (method) => {
    const s = /** @type {import('../../www/draw-common.js').SceneSide} */ (/** @type {unknown} */ ({ name: 'B', info: infoOf(method), iteration: batch({}) }));
    return sampleFacts(s, { side: 'b', j: 0 }, ['speed bonus'], null).lines[1];
  };
  assert.equal(role('ce'), 'elite (best 20 of 100): CE refits the next proposal to it');
  assert.equal(role('cma'), 'elite (best 20 of 100): CMA-ES refits the next proposal to it');
  assert.equal(role('pmc'), 'resampled 2× by PMC: the next proposal is built from it');
  assert.equal(role('mu'), 'used by the AIS update (weight > 0)');
});

test('the sample card: what every term means, the drawn samples ] steps through, a weight of 0 in words (issue 23 §6.4)', () => {
  // A 4-car sample whose biggest positive term is the pair distance (as in the 4-car race).
  const names = ['speed bonus', 'centre distance', 'drift β', 'off track', 'pair distance', 'collision'];
  const help = controller('car-racing', 4).info().term_help;
  const info = /** @type {ControllerInfo} */ (/** @type {unknown} */ ({ ...infoOf('ce'), cars: 4, horizon: 50, settings: { lambda: 10 }, term_help: help }));
  /** @param {Partial<Iteration>} over */
  const side = (over) => /** @type {import('../../www/draw-common.js').SceneSide} */ (/** @type {unknown} */ ({ name: 'B', info, iteration: batch(over) }));
  const four = sampleFacts(side({ terms: new Float64Array([-1200, 300, 0, 0, 2005, 0, 0]) }), { side: 'b', j: 0 }, names, null);
  assert.equal(four.notes.length, 1);
  assert.match(four.notes[0], /pair distance = the distances between every pair of cars, which pulls the pack together/);
  assert.match(four.notes[0], /summed over the plan’s 50 steps/);
  assert.doesNotMatch(four.notes[0], /drift β|collision/, 'only the terms the sample has');
  // Thinned: 200 of 750 drawn, so ] moves about 3.8 ranks at a time, and the card says so.
  const thin = sampleFacts(side({ samples: 750, kept: 200, thinned: true }), { side: 'b', j: 0 }, names, null);
  assert.ok(thin.lines.some((l) => /200 of 750 samples are drawn, evenly by rank .* so \] and \[ step about 3\.8 ranks at a time/.test(l)), thin.lines.join(' | '));
  assert.ok(!sampleFacts(side({}), { side: 'b', j: 0 }, names, null).lines.some((l) => /drawn/.test(l)), 'unthinned: no such line');
  // A final-batch sample of weight 0: plain words, no "underflow".
  const zero = sampleFacts(side({ final: true, index: 4, info: new Float32Array([1, 0, 0, 905]), cost: new Float64Array([905]), minCost: 5 }), { side: 'b', j: 0 }, names, null);
  const text = zero.lines.join(' ');
  assert.doesNotMatch(text, /underflow/);
  assert.match(text, /weight w = 0 /);
  assert.match(zero.lines[1], /^final batch, but it does not move the plan: its weight is exactly 0, because it costs 900 more than the best sample and at λ = 10 its weight e\^\(−90\) is too small for the computer to hold$/);
  assert.match(sampleFacts(side({ final: true, index: 4 }), { side: 'b', j: 0 }, names, null).lines[1], /^final batch: it moves the plan with weight w = 0\.100/);
});
