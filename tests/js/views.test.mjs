// @ts-check
// The inspector views' pure parts: the lesson's click → hop, the heatmap's colour range, the
// covariance view's colour scale (what the key prints).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { hopAt } from '../../www/plane-view.js';
import { costRange } from '../../www/lens-view.js';
import { correlationRange, correlationColour, correlationMeaning, spreadRatios, meanSpread, spreadMeaning } from '../../www/covariance-view.js';

test('a click on a lesson panel is the hop from the point its step started at', () => {
  const s = 50, from = /** @type {[number, number]} */ ([3, 2]);
  const v = { s, X: (/** @type {number} */ x) => 300 + (x - from[0]) * s, Y: (/** @type {number} */ y) => 200 - (y - from[1]) * s };
  const panels = [{ id: 'a', x: 0, y: 0, w: 600, h: 400, v, from, key: [] }];
  const hit = hopAt(panels, 300 + 1.2 * s, 200 - 0.8 * s, 2);
  assert.ok(hit);
  assert.equal(hit.id, 'a');
  assert.ok(Math.abs(hit.hop[0] - 1.2) < 1e-12 && Math.abs(hit.hop[1] - 0.8) < 1e-12, String(hit.hop));
  assert.equal(hopAt(panels, 300, 10, 2), null, 'the label strip is not the landscape');
  assert.equal(hopAt(panels, 700, 200, 2), null, 'outside every panel');
  assert.equal(hopAt(panels, 300 + 2.3 * s, 200, 2), null, 'outside the square of reachable hops (issue 29 §6.3)');
});

test('the heatmap spans the cheapest cell to a quantile, so a penalty does not flatten it', () => {
  const costs = [...Array.from({ length: 99 }, (_, i) => 10 + i), 1e6];
  assert.deepEqual(costRange(costs), { lo: 10, hi: 99 });
  assert.deepEqual(costRange(costs, 0.5), { lo: 10, hi: 59 });
  assert.deepEqual(costRange([NaN, Infinity]), { lo: 0, hi: 1 });
});

test('the covariance view scales its colours to the off-diagonal correlations it shows', () => {
  /** @param {number} r @returns {import('../../www/protocol.js').CovarianceImage} */
  const image = (r) => ({ image: Float32Array.from([1, r, r, 1]), size: 2, channels: ['x'], horizon: 2, spread: Float64Array.from([1, 1]), prior: [1] });
  assert.equal(correlationRange([image(0.03)]).range, 0.05, 'a nearly diagonal Σ′ gets ±0.05');
  assert.equal(correlationRange([image(-0.3)]).range, 0.5);
  assert.equal(correlationRange([image(0.99)]).range, 1, 'a collapsed proposal: ±1');
  assert.ok(Math.abs(correlationRange([image(0.03)]).max - 0.03) < 1e-6);
  assert.equal(correlationColour(0), 'rgb(22,27,34)', 'zero is the panel');
  assert.equal(correlationColour(0.05, 0.05), correlationColour(1, 1), 'the scale’s end is the full colour');
});

test('a label of phrases drops whole phrases before it cuts a word', async () => {
  const { fitPhrases } = await import('../../www/draw-common.js');
  const ctx = /** @type {CanvasRenderingContext2D} */ (/** @type {unknown} */ ({ measureText: (/** @type {string} */ t) => ({ width: t.length * 6 }) }));
  const label = 'one batch (ℓ = 0) · final batch → plan · ESS 16.8 of 200';
  assert.equal(fitPhrases(ctx, label, 1000, true), label, 'whole when it fits');
  assert.equal(fitPhrases(ctx, label, 36 * 6, true), 'one batch (ℓ = 0) · ESS 16.8 of 200', 'the figure kept');
  assert.equal(fitPhrases(ctx, label, 36 * 6, false), 'one batch (ℓ = 0)', 'a key keeps its first phrases');
  assert.equal(fitPhrases(ctx, label, 10 * 6, true), 'ESS 16.8 …', 'the last phrase left, and only then cut');
});

test('two panels sit side by side on a landscape canvas and one above the other on a phone', async () => {
  const { panelBoxes } = await import('../../www/draw-common.js');
  const wide = panelBoxes(/** @type {any} */ ({ w: 600, h: 300 }), 2);
  assert.deepEqual(wide.map((b) => [b.x0, b.y0]), [[8, 8], [304, 8]]);
  assert.ok(wide.every((b) => b.W === 288 && b.H === 284));
  const tall = panelBoxes(/** @type {any} */ ({ w: 374, h: 520 }), 2);
  assert.deepEqual(tall.map((b) => [b.x0, b.y0]), [[8, 8], [8, 264]]);
  assert.ok(tall.every((b) => b.W === 358 && b.H === 248));
  assert.equal(panelBoxes(/** @type {any} */ ({ w: 374, h: 520 }), 1)[0].W, 358, 'one panel takes the canvas');
});

test('the covariance caption is computed from the images: it promises a manoeuvre only where |r| is large (issue 29 §3)', () => {
  assert.match(correlationMeaning(0, 1, 50), /^MPPI: Σ is fixed/);
  assert.equal(correlationMeaning(0.054, 5, 50), 'largest |r| off the diagonal 0.05: the refits add almost no correlation across time (a real one: the CE lesson’s ellipse).');
  assert.doesNotMatch(correlationMeaning(0.2, 5, 50), /manoeuvre/);
  assert.match(correlationMeaning(0.62, 5, 50), /move together \(a manoeuvre\)/);
  assert.equal(correlationMeaning(1, 5, 1), 'largest |r| off the diagonal 1.00: the channels move together: the cloud is a tilted ellipse.', 'one time step: no time to correlate across');
});

test('the spread chart reads σ per channel kind against the prior’s, cars averaged', () => {
  // Two cars × (steering, pedal), T = 2; channel-major: entry c·T + t.
  const im = { image: new Float32Array(16), size: 4, channels: ['car 1 steering', 'car 1 pedal', 'car 2 steering', 'car 2 pedal'], horizon: 2,
    spread: Float64Array.from([0.5, 1, 2, 2, 0.25, 0.5, 2, 6]), prior: [1, 2, 0.5, 2] };
  const r = spreadRatios(im);
  assert.deepEqual(r.kinds, ['steering', 'pedal']);
  assert.deepEqual(r.ratio, [[0.5, 1], [1, 2]]);
  assert.equal(r.first, (0.5 + 1 + 0.5 + 1) / 4);
  assert.equal(meanSpread(im), 9 / 8);
  const prior = { ...im, spread: Float64Array.from([1, 1, 2, 2, 0.5, 0.5, 2, 2]) };
  assert.match(spreadMeaning([prior], 0), /MPPI never refits/);
  assert.match(spreadMeaning([prior, prior], 1), /moves only the mean/);
  assert.equal(spreadMeaning([prior, im], 1), 'ℓ = 1: σ is 0.75 of the prior’s at t = 0 and 1.50 at t = 1 (mean over channels).');
});
