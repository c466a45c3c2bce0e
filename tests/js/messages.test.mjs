// @ts-check
// What the page says when settings are refused or legal but degenerate (issue 23 §6.1, §6.5,
// §6.7): a refusal names the side and the field before the core's message; a link's refused
// field shows the core's message whole (every bad disturb entry), with only the page's own echo
// of a long value, and a long value the core repeats, cut; λ far above a batch's cost spread is
// warned about in words (the weights are nearly uniform: the plan is the plain mean of the
// batch); the schedule's pushes are found for the charts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import './load-core.mjs';
import { validate } from '../../www/core.js';
import { defaultForm, validateForm, invalidParts, warnings, pushSteps, configOf } from '../../www/form.js';
import { readLink } from '../../www/link.js';
import { echoCut } from '../../www/format.js';

test('a refused setting names its side and its field before the core’s message', () => {
  const form = defaultForm('car-racing', 1);
  form.b.samples = '0';
  assert.deepEqual(invalidParts(form), ['B’s samples per batch K: invalid samples: got 0, expected a whole number ≥ 1 (sampled sequences per batch)']);
  form.b.samples = '100';
  form.a.std0 = 'x';
  assert.match(invalidParts(form)[0], /^A’s steering noise σ₁: invalid action_std/);
  form.a.std0 = '0.2';
  form.seed = 'abc';
  // A race field is refused for both sides' configs: said once, without a side.
  assert.deepEqual(invalidParts(form), ['the Seed field: invalid seed: got "abc", expected a whole number from 0 to 18446744073709551615']);
  const lock = { side: /** @type {'a'} */ ('a'), row: 'samples', message: 'A: the equal-budget lock would give B K = 0' };
  form.seed = '1';
  assert.deepEqual(invalidParts(form, validateForm(form), lock), [lock.message]);
});

test('a link’s refused fields: the core’s message whole, long values cut', () => {
  const bad = ['5:kick:x', '6:kick:y', '7:foo:1', '8:kick:z', '9:kick:w', '10:kick:v', 'a'.repeat(5000)].join(',');
  const link = readLink(`disturb=${bad}`);
  const core = validate({ ...configOf(defaultForm('car-racing', 4), 'a'), cars: 4, disturb: bad });
  assert.ok(core && link.refused);
  // The core names the first five bad entries (and counts the rest); the page shows all of it.
  assert.match(core.message, /7 bad entries: "5:kick:x".*"9:kick:w".*and 2 more/);
  assert.equal(link.rejected.length, 1);
  assert.ok(link.rejected[0].endsWith(`: ${core.message}`), link.rejected[0]);
  assert.match(link.rejected[0], /^disturb=5:kick:x,6:kick:y,7:foo:1,8:kick:z,9:kic… \(5054 characters\): /);
  // A 5000-character λ: the page's echo is cut at 40, the core's copy of it at 60.
  const long = readLink(`b.lambda=${'x'.repeat(5000)}`);
  assert.equal(long.rejected.length, 1);
  assert.match(long.rejected[0], /^b\.lambda=x{40}… \(5000 characters\): invalid lambda: got "x{60}…", expected a number$/);
  assert.ok(long.rejected[0].length < 200, `${long.rejected[0].length} characters`);
  assert.equal(echoCut('got "short", expected'), 'got "short", expected');
});

test('λ far above the batch’s cost spread is warned about: nearly uniform weights, the plain mean', () => {
  const form = defaultForm('car-racing', 1);
  form.b.lambda = '1e9';
  const [w] = warnings(form);
  assert.equal(w.side, 'b');
  assert.equal(w.row, 'lambda');
  assert.match(w.message, /^B: λ = 1e9 is legal but degenerate: it is far above the cost spread \(max S − min S\) of a batch/);
  assert.match(w.message, /weights are nearly uniform: every sample counts the same, and the plan is the plain mean of the batch/);
  // With the race's latest batch measured: against its spread (here 2000: λ = 1e9 is 500 000 times it).
  assert.match(warnings(form, { b: 2000 })[0].message, /500\.0k times the cost spread of B’s latest batch \(max S − min S ≈ 2000\)/);
  // λ = 1e4 is far above a spread of 50, not of 10 000; unmeasured it is not flagged.
  form.b.lambda = '1e4';
  assert.equal(warnings(form, { b: 50 }).length, 1);
  assert.equal(warnings(form, { b: 10000 }).length, 0);
  assert.equal(warnings(form).length, 0);
  // A link with λ = 1e9 is legal (it runs) and the page warns about it (main.js shows warnings(link.form)).
  const link = readLink('b.lambda=1e9');
  assert.equal(link.refused, null);
  assert.equal(warnings(link.form).length, 1);
});

test('the schedule’s pushes, for the charts', () => {
  assert.deepEqual(pushSteps('120:kick:3, 40:kick:-2,60:set:b.lambda=50,40:kick:1,7:nominal:1/2'), [40, 120]);
  assert.deepEqual(pushSteps(''), []);
});
