// @ts-check
// The joint covariance across time: while paused, each side's proposal of the shown batch as its
// correlation matrix (mT × mT, from the core's factor of Σ′: Controller.correlation), channels
// grouped (each channel's T steps together: car 1's steering at t = 0 … T − 1, then its pedal, …),
// beside the same side's every batch as thumbnails. MPPI's Σ is the constant diagonal; an
// off-diagonal block that lights up means the proposal moves a channel now together with later
// steps (a manoeuvre, not independent noise per step).
import { THEME, FONT, fitText, fitPhrases, eachSidePanel } from './draw-common.js';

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
 *  diagonal over its batches and what that means here (issue 29 §3: a caption true of the data).
 *  @param {number} max @param {number} batches @param {number} range */
export function correlationMeaning(max, batches, range) {
  const r = `largest |r| off the diagonal ${max.toFixed(2)}`;
  if (batches === 1) return `MPPI: Σ is fixed and the same for every step, ${r}: no correlation across time.`;
  if (max < 0.1) return `${r}: the refits narrow and move the cloud but add almost no correlation across time (the colours are stretched to ±${range} to show what there is).`;
  if (max < 0.3) return `${r}: weak correlations across time; the refits mostly narrow and move the cloud.`;
  return `${r}: lit off the diagonal, controls at different times move together (a manoeuvre), not as noise per step.`;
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
    const thumbs = images.length > 1 ? Math.min(56, (W - 100) / images.length - 6) : 0;
    const px = Math.max(40, Math.min(W - 104, H - 104 - (thumbs ? thumbs + 22 : 0)));
    const ix = x0 + 96, iy = y0 + 30;
    drawImage(ctx, images[shown], ix, iy, px, true, range);
    ctx.font = `11px ${FONT}`;
    ctx.fillStyle = THEME.text;
    const what = images.length === 1 ? 'fixed: Σ never adapts' : `batch ℓ = ${shown} of ${images.length}`;
    ctx.fillText(fitPhrases(ctx, `corr(Σ′), ${what} · T = ${images[shown].horizon} per channel`, W - 16, false), x0 + 8, iy + px + 16);
    if (thumbs) {
      images.forEach((im, k) => {
        const tx = ix + k * (thumbs + 6), ty = iy + px + 24;
        drawImage(ctx, im, tx, ty, thumbs, false, range);
        if (k === shown) { ctx.strokeStyle = side.color; ctx.lineWidth = 2; ctx.strokeRect(tx - 2, ty - 2, thumbs + 4, thumbs + 4); }
        ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
        ctx.fillText(`ℓ ${k}`, tx, ty + thumbs + 11);
      });
    }
    // Key and caption.
    const ky = y0 + H - 42;
    for (let k = 0; k <= 40; k++) { ctx.fillStyle = correlationColour((-1 + k / 20) * range, range); ctx.fillRect(x0 + 8 + k * 3, ky, 3, 8); }
    ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
    ctx.fillText(`−${range}`, x0 + 8, ky + 19);
    ctx.fillText('0', x0 + 66, ky + 19);
    ctx.fillText(`+${range}`, x0 + 114, ky + 19);
    ctx.fillText(fitText(ctx, `max |r| off diagonal ${max.toFixed(3)}`, W - 152), x0 + 146, ky + 8);
    // The caption, computed from the images, wrapped to two lines.
    const words = correlationMeaning(max, images.length, range).split(' ');
    const lines = [''];
    for (const word of words) {
      const next = lines[lines.length - 1] ? `${lines[lines.length - 1]} ${word}` : word;
      if (ctx.measureText(next).width <= W - 16 || !lines[lines.length - 1]) lines[lines.length - 1] = next;
      else if (lines.length < 2) lines.push(word);
      else { lines[1] = fitText(ctx, `${lines[1]} ${word}…`, W - 16); break; }
    }
    lines.forEach((line, i) => ctx.fillText(line, x0 + 8, ky + 31 + 11 * i));
  });
}
