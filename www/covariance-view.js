// @ts-check
// The joint covariance across time: while paused, each side's proposal of the shown batch as its
// correlation matrix (mT × mT, from the core's factor of Σ′: Controller.correlation), channels
// grouped (each channel's T steps together: car 1's steering at t = 0 … T − 1, then its pedal, …),
// beside the same side's every batch as thumbnails. MPPI's Σ is the constant diagonal; an
// off-diagonal block that lights up means the proposal moves a channel now together with later
// steps (a manoeuvre, not independent noise per step).
import { THEME, FONT, fitText, fitPhrases, wrapWords, eachSidePanel } from './draw-common.js';

/** @typedef {import('./protocol.js').CovarianceImage} CovarianceImage */
/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').Surface} Surface */

/** A correlation's colour on the scale ±`range` as [r, g, b]: blue for −range, the panel for 0,
 *  red for +range (beyond it: the end colour). @param {number} r @param {number} [range] */
function correlationRgb(r, range = 1) {
  const t = Math.max(-1, Math.min(1, r / range));
  const base = [22, 27, 34];
  const end = t >= 0 ? [229, 83, 75] : [78, 148, 230];
  const k = Math.abs(t);
  return base.map((b, i) => Math.round(b + (end[i] - b) * k));
}

/** The same colour as CSS. @param {number} r @param {number} [range] */
export function correlationColour(r, range = 1) {
  return `rgb(${correlationRgb(r, range).join(',')})`;
}

/** The colour scale of a set of images: the smallest of ±0.05, 0.1, 0.2, 0.5, 1 that holds the
 *  99th percentile of their off-diagonal |r| (the diagonal is 1), so a proposal that stays nearly
 *  diagonal still shows its structure, with the scale in the key. @param {CovarianceImage[]} images */
export function correlationRange(images) {
  const v = [];
  for (const im of images) {
    for (let i = 0; i < im.size; i++) for (let j = 0; j < im.size; j++) if (i !== j) v.push(Math.abs(im.image[i * im.size + j]));
  }
  v.sort((a, b) => a - b);
  const p99 = v.length ? v[Math.floor(0.99 * (v.length - 1))] : 0;
  const max = v.length ? v[v.length - 1] : 0;
  return { range: [0.05, 0.1, 0.2, 0.5, 1].find((r) => p99 <= r) ?? 1, max };
}

/** What a side's correlation images show, in words computed from them: the largest |r| off the
 *  diagonal over its batches and what that means here (issue 29 §3: a caption true of the data;
 *  the spread chart's line says how σ changed). @param {number} max @param {number} batches
 *  @param {number} horizon */
export function correlationMeaning(max, batches, horizon) {
  const r = `largest |r| off the diagonal ${max.toFixed(2)}`;
  // With one time step the only correlations are between the channels of that step.
  const across = horizon === 1 ? 'between the channels' : 'across time';
  if (batches === 1) return `MPPI: Σ is fixed, the same every step, ${r}: no correlation ${across}.`;
  // Where a real correlation is to be seen: the CE lesson's ellipse tilts (|r| near 1).
  if (max < 0.1) return `${r}: the refits add almost no correlation ${across}${horizon > 1 ? ' (a real one: the CE lesson’s ellipse)' : ''}.`;
  if (max < 0.3) return `${r}: weak correlations ${across}.`;
  if (horizon === 1) return `${r}: the channels move together: the cloud is a tilted ellipse.`;
  return `${r}: lit off the diagonal: controls at different times move together (a manoeuvre).`;
}

/** The two captions of a side's images as the view draws them (the shown batch `shown`):
 *  { correlation, spread }. `max`: the images' largest |r| off the diagonal, when the caller
 *  has it already (correlationRange sorts every pixel). @param {CovarianceImage[]} images
 *  @param {number} shown @param {number} [max] */
export function covarianceCaptions(images, shown, max = correlationRange(images).max) {
  return { correlation: correlationMeaning(max, images.length, images[0].horizon), spread: spreadMeaning(images, shown) };
}

/** A channel's kind, its name without the car: "car 2 steering" → "steering". @param {string} name */
const kindOf = (name) => name.replace(/^car \d+ /, '');

/**
 * What the spread chart draws of one batch: per channel kind (steering, pedal, …; averaged over
 * the cars, or over every channel when there are more than three kinds) σ / σ_prior at each time
 * step, and that ratio averaged over the channels at the first and the last step.
 * @param {CovarianceImage} im
 * @returns {{ kinds: string[], ratio: number[][], first: number, last: number }}
 */
export function spreadRatios(im) {
  const T = im.horizon, m = im.channels.length;
  const names = im.channels.map(kindOf);
  let kinds = [...new Set(names)];
  if (kinds.length > 3) kinds = [`mean over the ${m} channels`];
  const ratio = kinds.map((k) => {
    const chans = names.map((_, c) => c).filter((c) => kinds.length === 1 || names[c] === k);
    return Array.from({ length: T }, (_, t) => chans.reduce((sum, c) => sum + im.spread[c * T + t] / im.prior[c], 0) / chans.length);
  });
  const at = (/** @type {number} */ t) => im.channels.reduce((sum, _, c) => sum + im.spread[c * T + t] / im.prior[c], 0) / m;
  return { kinds, ratio, first: at(0), last: at(T - 1) };
}

/** A batch's σ / σ_prior averaged over every element. @param {CovarianceImage} im */
export function meanSpread(im) {
  return im.spread.reduce((sum, x, k) => sum + x / im.prior[Math.floor(k / im.horizon)], 0) / im.spread.length;
}

/** Whether a batch's σ is the prior's at every element. @param {CovarianceImage} im */
const isPrior = (im) => im.spread.every((x, k) => Math.abs(x / im.prior[Math.floor(k / im.horizon)] - 1) < 1e-9);

/** Where the proposal's spread changed, in words computed from it. @param {CovarianceImage[]} images @param {number} shown */
export function spreadMeaning(images, shown) {
  const r = spreadRatios(images[shown]);
  if (images.length === 1) return 'σ is the prior’s at every step: MPPI never refits.';
  if (images.every(isPrior)) {
    return 'σ stays the prior’s in every batch: this method moves only the mean.';
  }
  const T = images[shown].horizon;
  if (T === 1) return `ℓ = ${shown}: σ is ${r.first.toFixed(2)} of the prior’s (mean over channels).`;
  return `ℓ = ${shown}: σ is ${r.first.toFixed(2)} of the prior’s at t = 0 and ${r.last.toFixed(2)} at t = ${T - 1} (mean over channels).`;
}

/** The kinds' line colours (steering, pedal, …). */
const KIND_COLOURS = ['#e6edf3', '#e3b341', '#56d364'];

/**
 * The spread chart in (x, y, w, h): σ / σ_prior over the horizon for the shown batch, one line
 * per channel kind, the other batches' mean faint, the prior dashed at 1.
 * @param {CanvasRenderingContext2D} ctx @param {CovarianceImage[]} images @param {number} shown
 * @param {number} x @param {number} y @param {number} w @param {number} h @param {string} colour
 */
function drawSpread(ctx, images, shown, x, y, w, h, colour) {
  const all = images.map(spreadRatios);
  const top = Math.max(1.2, ...all.flatMap((r) => r.ratio.flat())) * 1.05;
  const T = images[shown].horizon;
  const left = 30, foot = 12;
  const X = (/** @type {number} */ t) => x + left + (T > 1 ? (t / (T - 1)) * (w - left - 4) : (w - left - 4) / 2);
  const Y = (/** @type {number} */ v) => y + 14 + (1 - v / top) * (h - 14 - foot);
  ctx.font = `10px ${FONT}`;
  // The title, then the key: each kind's colour, the prior dashed.
  const kinds = all[shown].kinds;
  const colourOf = (/** @type {number} */ k) => (kinds.length === 1 ? colour : KIND_COLOURS[k]);
  ctx.fillStyle = THEME.muted;
  const cars = images[shown].channels.length > kinds.length && kinds.length > 1;
  const title = fitText(ctx, cars ? 'σ ÷ prior’s σ, cars averaged:' : 'σ ÷ prior’s σ:', w);
  ctx.fillText(title, x, y + 9);
  let kx = x + ctx.measureText(title).width + 6;
  /** @type {[number, string][]} */
  const key = [...kinds.entries(), [-1, 'prior']];
  for (const [k, label] of key) {
    if (kx + 16 + ctx.measureText(label).width > x + w) break;
    ctx.strokeStyle = k < 0 ? THEME.muted : colourOf(k); ctx.lineWidth = 2;
    ctx.setLineDash(k < 0 ? [4, 3] : []);
    ctx.beginPath(); ctx.moveTo(kx, y + 6); ctx.lineTo(kx + 12, y + 6); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = THEME.muted;
    ctx.fillText(label, kx + 15, y + 9);
    kx += 15 + ctx.measureText(label).width + 8;
  }
  ctx.strokeStyle = 'rgba(230,237,243,0.25)'; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(x + left, Y(0)); ctx.lineTo(x + w - 4, Y(0)); ctx.moveTo(x + left, Y(0)); ctx.lineTo(x + left, Y(top)); ctx.stroke();
  ctx.textAlign = 'right';
  ctx.fillText('0', x + left - 3, Y(0) + 3);
  ctx.fillText('1', x + left - 3, Y(1) + 3);
  ctx.textAlign = 'left';
  if (T > 1) {
    ctx.fillText('t = 0', x + left, y + h);
    ctx.textAlign = 'right';
    ctx.fillText(`t = ${T - 1}`, x + w - 4, y + h);
  } else {
    ctx.textAlign = 'center';
    ctx.fillText('t = 0 (one step)', X(0), y + h);
  }
  ctx.textAlign = 'left';
  // The prior: σ / σ_prior = 1 at every step.
  ctx.setLineDash([4, 3]); ctx.strokeStyle = THEME.muted;
  ctx.beginPath(); ctx.moveTo(x + left, Y(1)); ctx.lineTo(x + w - 4, Y(1)); ctx.stroke();
  ctx.setLineDash([]);
  // One time step (the 2-D lesson) is one point per line, drawn as a dot.
  const line = (/** @type {number[]} */ v) => {
    ctx.beginPath();
    if (v.length === 1) { ctx.arc(X(0), Y(v[0]), 3, 0, 2 * Math.PI); ctx.fillStyle = ctx.strokeStyle; ctx.fill(); return; }
    v.forEach((r, t) => (t ? ctx.lineTo(X(t), Y(r)) : ctx.moveTo(X(t), Y(r))));
    ctx.stroke();
  };
  // The other batches, faint (the mean over the kinds).
  ctx.strokeStyle = colour; ctx.globalAlpha = 0.35; ctx.lineWidth = 1;
  all.forEach((r, k) => { if (k !== shown) line(r.ratio[0].map((_, t) => r.ratio.reduce((sum, v) => sum + v[t], 0) / r.ratio.length)); });
  ctx.globalAlpha = 1; ctx.lineWidth = 2;
  kinds.forEach((_, k) => { ctx.strokeStyle = colourOf(k); line(all[shown].ratio[k]); });
}

/** @type {WeakMap<Float32Array, { canvas: HTMLCanvasElement, range: number }>} one canvas per image and scale */
const cache = new WeakMap();

/** @param {CovarianceImage} im @param {number} range */
function imageCanvas(im, range) {
  const hit = cache.get(im.image);
  if (hit && hit.range === range) return hit.canvas;
  const c = document.createElement('canvas');
  c.width = im.size; c.height = im.size;
  const g = /** @type {CanvasRenderingContext2D} */ (c.getContext('2d'));
  const data = g.createImageData(im.size, im.size);
  for (let k = 0; k < im.size * im.size; k++) {
    data.data.set(correlationRgb(im.image[k], range), 4 * k);
    data.data[4 * k + 3] = 255;
  }
  g.putImageData(data, 0, 0);
  cache.set(im.image, { canvas: c, range });
  return c;
}

/** One image at (x, y), `px` a side, on the scale ±`range`, with its channels' blocks marked and named.
 *  @param {CanvasRenderingContext2D} ctx @param {CovarianceImage} im @param {number} x @param {number} y @param {number} px
 *  @param {boolean} named @param {number} range */
function drawImage(ctx, im, x, y, px, named, range) {
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(imageCanvas(im, range), x, y, px, px);
  ctx.imageSmoothingEnabled = true;
  const m = im.channels.length;
  ctx.strokeStyle = 'rgba(230,237,243,0.16)';
  ctx.lineWidth = 1;
  for (let c = 1; c < m; c++) {
    const at = (c * px) / m;
    ctx.beginPath(); ctx.moveTo(x + at, y); ctx.lineTo(x + at, y + px); ctx.moveTo(x, y + at); ctx.lineTo(x + px, y + at); ctx.stroke();
  }
  ctx.strokeRect(x, y, px, px);
  if (!named) return;
  ctx.font = `10px ${FONT}`;
  ctx.fillStyle = THEME.muted;
  ctx.textAlign = 'right';
  const every = Math.max(1, Math.ceil((11 * m) / px));
  for (let c = 0; c < m; c += every) ctx.fillText(fitText(ctx, im.channels[c], 86), x - 4, y + ((c + 0.5) * px) / m + 3);
  ctx.textAlign = 'left';
}

/**
 * Both sides' correlation images of the paused step (`scene.covariance`): the shown batch large,
 * every batch as a thumbnail under it, a colour key and one caption.
 * @param {Surface} r @param {Scene} scene
 */
export function drawCovarianceScene(r, scene) {
  const ctx = r.ctx;
  eachSidePanel(r, scene, (side, x0, y0, W, H) => {
    const images = scene.covariance ? scene.covariance[/** @type {'a'|'b'} */ (side.id)] : null;
    if (!images || !images.length) {
      ctx.font = `12px ${FONT}`;
      ctx.fillStyle = THEME.muted;
      ctx.fillText('reading the proposal’s covariance…', x0 + 8, y0 + 40);
      return;
    }
    const shown = Math.min(scene.scrub ?? images.length - 1, images.length - 1);
    const { range, max } = correlationRange(images);
    // The spread chart goes beside the image in a wide panel, else under it (the thumbnails
    // only where the panel is tall enough for all three).
    const wide = W >= 1.5 * H;
    const chartH = wide ? 0 : Math.max(60, Math.min(120, 0.27 * H));
    const below = 30 + 16 + 46 + (wide ? 0 : chartH + 36);
    let thumbs = images.length > 1 ? Math.min(56, (W - 100) / images.length - 6) : 0;
    if (H - below - thumbs - 22 < 100) thumbs = 0;
    const px = Math.max(40, Math.min(W - 104 - (wide ? 196 : 0), H - below - (thumbs ? thumbs + 22 : 0)));
    const ix = x0 + 96, iy = y0 + 30;
    drawImage(ctx, images[shown], ix, iy, px, true, range);
    ctx.font = `11px ${FONT}`;
    ctx.fillStyle = THEME.text;
    const what = images.length === 1 ? 'fixed: Σ never adapts' : `batch ℓ = ${shown} of ${images.length}`;
    ctx.fillText(fitPhrases(ctx, `corr(Σ′), ${what} · T = ${images[shown].horizon} per channel`, wide ? px + 88 : W - 16, false), x0 + 8, iy + px + 16);
    if (thumbs) {
      images.forEach((im, k) => {
        const tx = ix + k * (thumbs + 6), ty = iy + px + 24;
        drawImage(ctx, im, tx, ty, thumbs, false, range);
        if (k === shown) { ctx.strokeStyle = side.color; ctx.lineWidth = 2; ctx.strokeRect(tx - 2, ty - 2, thumbs + 4, thumbs + 4); }
        ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
        ctx.fillText(`ℓ ${k}`, tx, ty + thumbs + 11);
      });
    }
    // Where the proposal changes: each batch's σ per time step and channel against the prior's.
    const sx = wide ? ix + px + 16 : x0 + 8;
    const sy = wide ? iy : iy + px + 24 + (thumbs ? thumbs + 22 : 0);
    const sw = wide ? x0 + W - 8 - sx : W - 16;
    const sh = wide ? px - 26 : chartH;
    drawSpread(ctx, images, shown, sx, sy, sw, sh, side.color);
    ctx.font = `10px ${FONT}`;
    ctx.fillStyle = THEME.text;
    const captions = covarianceCaptions(images, shown, max);
    wrapWords(ctx, captions.spread, [sw, sw]).forEach((line, i) => ctx.fillText(line, sx, sy + sh + 13 + 11 * i));
    // Key and caption.
    const ky = y0 + H - 46;
    for (let k = 0; k <= 40; k++) { ctx.fillStyle = correlationColour((-1 + k / 20) * range, range); ctx.fillRect(x0 + 8 + k * 3, ky, 3, 8); }
    ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
    ctx.fillText(`−${range}`, x0 + 8, ky + 19);
    ctx.fillText('0', x0 + 66, ky + 19);
    ctx.fillText(`+${range}`, x0 + 114, ky + 19);
    // The caption, computed from the images: two lines beside the key, two more under it,
    // clear of the Enlarge button at the canvas's corner.
    const last = side.id === scene.sides.filter((x) => !x.twinOf).slice(-1)[0].id;
    const low = W - 16 - (last ? 80 : 0);
    const spots = [{ x: x0 + 146, y: ky + 8, w: W - 154 }, { x: x0 + 146, y: ky + 20, w: W - 154 }, { x: x0 + 8, y: ky + 32, w: low }, { x: x0 + 8, y: ky + 43, w: low }];
    const lines = wrapWords(ctx, captions.correlation, spots.map((p) => p.w));
    lines.forEach((line, i) => ctx.fillText(line, spots[i].x, spots[i].y));
  });
}
