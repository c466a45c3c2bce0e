// @ts-check
// Small canvas charts: live line charts of per-step metrics, the weight histogram and the ESS
// per AIS iteration of the inspector.
import { THEME, RDYLGN, FONT } from './draw-common.js';
import { fmt } from './format.js';

/** @typedef {import('./protocol.js').Iteration} Iteration */

// CSS sizes of the chart canvases, kept by a ResizeObserver (reading layout on every draw
// would force a reflow after each DOM update).
/** @type {WeakMap<Element, { width: number, height: number }>} */
const sizes = new WeakMap();
/** @type {() => void} */
let resized = () => {};
/** The observer, made at the first chart drawn (so the module loads where there is no DOM). @type {ResizeObserver|null} */
let observer = null;
/** @param {Element} canvas */
function observe(canvas) {
  observer ??= new ResizeObserver((entries) => {
    for (const e of entries) sizes.set(e.target, { width: e.contentRect.width, height: e.contentRect.height });
    resized();
  });
  observer.observe(canvas);
}

/** Calls `fn` whenever a chart's canvas changes size (e.g. a hidden tab is shown), so the page
 *  redraws the charts at their new size even while paused. @param {() => void} fn */
export function onChartResize(fn) {
  resized = fn;
}

/** The canvas sized to its CSS box (at the device's pixel ratio) and its context in CSS px.
 *  @param {HTMLCanvasElement} canvas */
export function fit(canvas) {
  let r = sizes.get(canvas);
  if (!r) {
    observe(canvas);
    const b = canvas.getBoundingClientRect();
    r = { width: b.width, height: b.height };
    sizes.set(canvas, r);
  }
  const dpr = Math.min(2, window.devicePixelRatio || 1);
  const w = Math.max(40, Math.round(r.width)), h = Math.max(30, Math.round(r.height));
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d');
  if (!ctx) throw new Error('this browser gives the canvas no 2-D context');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

/** A y range that ignores rare huge outliers (e.g. a −1e6 off-track step): values beyond the
 *  range are drawn clipped at the edge with a marker. @param {number[]} all @returns {[number, number, boolean]} */
function robustRange(all) {
  const v = all.filter(Number.isFinite).sort((a, b) => a - b);
  if (!v.length) return [0, 1, false];
  const q = (/** @type {number} */ p) => v[Math.min(v.length - 1, Math.max(0, Math.floor(p * (v.length - 1))))];
  let lo = v[0], hi = v[v.length - 1];
  const q1 = q(0.05), q3 = q(0.95), span = Math.max(1e-9, q3 - q1);
  let clipped = false;
  if (lo < q1 - 6 * span) { lo = q1 - 0.5 * span; clipped = true; }
  if (hi > q3 + 6 * span) { hi = q3 + 0.5 * span; clipped = true; }
  if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
  const pad = (hi - lo) * 0.08;
  return [lo - pad, hi + pad, clipped];
}

/** A line of a chart (`dash`: drawn dashed). @typedef {{ xs: number[], ys: number[], color: string, dash?: boolean }} Series */
/** A step marked on the charts: dashed (a side's planner setting changed) or solid (a push).
 *  @typedef {{ step: number, color: string, solid?: boolean }} ChartMark */
/** Line chart of several series against the step index, with marks at some steps.
 *  @param {HTMLCanvasElement} canvas
 *  @param {{ series: Series[], xMax: number, zero?: boolean, marks?: ChartMark[] }} chart */
export function lineChart(canvas, { series, xMax, zero = false, marks = [] }) {
  const { ctx, w, h } = fit(canvas);
  ctx.clearRect(0, 0, w, h);
  const left = 44, right = 8, top = 6, bottom = 16;
  const pw = w - left - right, ph = h - top - bottom;
  const ys = [];
  for (const s of series) for (const y of s.ys) ys.push(y);
  let [lo, hi, clipped] = robustRange(ys);
  if (zero && ys.every((y) => !(y < 0))) lo = 0;
  const xm = Math.max(10, xMax || 0);
  const X = (/** @type {number} */ i) => left + (i / xm) * pw;
  const Y = (/** @type {number} */ y) => top + (1 - (y - lo) / (hi - lo)) * ph;
  // Axes and grid.
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 1;
  ctx.font = `10px ${FONT}`; ctx.fillStyle = THEME.muted;
  // Three grid lines with their values; a short plot keeps the lowest and highest labelled only.
  for (let k = 0; k <= 2; k++) {
    const y = lo + ((hi - lo) * k) / 2;
    const py = Math.round(Y(y)) + 0.5;
    ctx.beginPath(); ctx.moveTo(left, py); ctx.lineTo(w - right, py); ctx.stroke();
    ctx.textAlign = 'right';
    if (k !== 1 || ph >= 36) ctx.fillText(fmt(y, Math.abs(hi - lo) < 5 ? 2 : 1), left - 4, py + 3);
  }
  ctx.textAlign = 'left';
  ctx.fillText('0', left, h - 4);
  ctx.textAlign = 'right';
  ctx.fillText(`${xm} steps`, w - right, h - 4);
  ctx.textAlign = 'left';
  // Steps where a side's planner settings changed mid-race (dashed, in that side's colour) and
  // pushes (solid: both sides at once).
  for (const m of marks) {
    const px = Math.round(X(m.step)) + 0.5;
    ctx.strokeStyle = m.color; ctx.setLineDash(m.solid ? [] : [3, 3]); ctx.lineWidth = m.solid ? 1.5 : 1;
    ctx.beginPath(); ctx.moveTo(px, top); ctx.lineTo(px, top + ph); ctx.stroke(); ctx.setLineDash([]);
  }
  // Series (decimated to about one point per pixel).
  for (const s of series) {
    const n = s.ys.length;
    if (!n) continue;
    const stride = Math.max(1, Math.floor(n / pw));
    ctx.strokeStyle = s.color; ctx.lineWidth = 1.6;
    ctx.setLineDash(s.dash ? [4, 3] : []);
    ctx.beginPath();
    let started = false;
    for (let i = 0; i < n; i += stride) {
      const y = s.ys[i];
      if (!Number.isFinite(y)) { started = false; continue; }
      const py = Math.max(top, Math.min(top + ph, Y(y)));
      if (!started) { ctx.moveTo(X(s.xs[i]), py); started = true; } else ctx.lineTo(X(s.xs[i]), py);
    }
    ctx.stroke();
    ctx.setLineDash([]);
    if (clipped) {
      ctx.fillStyle = s.color;
      for (let i = 0; i < n; i++) {
        const y = s.ys[i];
        if (y < lo || y > hi) {
          const py = y < lo ? top + ph - 3 : top + 3;
          ctx.beginPath(); ctx.moveTo(X(s.xs[i]), py + (y < lo ? 3 : -3)); ctx.lineTo(X(s.xs[i]) - 3, py); ctx.lineTo(X(s.xs[i]) + 3, py); ctx.fill();
        }
      }
    }
  }
}

/** Histogram of log10(weight): bins [<1e-6], [1e-6,1e-5), …, [0.1, 1]; bar height = share of K. */
export const HIST_EDGES = [-6, -5, -4, -3, -2, -1];
/** @param {HTMLCanvasElement} canvas @param {Float32Array|null} weights @param {string} color */
export function histogram(canvas, weights, color) {
  const { ctx, w, h } = fit(canvas);
  ctx.clearRect(0, 0, w, h);
  const nb = HIST_EDGES.length + 1;
  const counts = new Array(nb).fill(0);
  let k = 0;
  if (weights) {
    k = weights.length;
    for (const wt of weights) {
      const l = wt > 0 ? Math.log10(wt) : -Infinity;
      let b = 0;
      while (b < HIST_EDGES.length && l >= HIST_EDGES[b]) b++;
      counts[b]++;
    }
  }
  const left = 4, right = 4, top = 12, bottom = 14;
  const pw = w - left - right, ph = h - top - bottom;
  const bw = pw / nb;
  ctx.font = `9px ${FONT}`;
  /** Where each count was written: [x0, y0, x1, y1], so the 1/K label keeps clear of them. @type {number[][]} */
  const taken = [];
  for (let b = 0; b < nb; b++) {
    const frac = k ? counts[b] / k : 0;
    const bh = frac * ph;
    ctx.fillStyle = RDYLGN[Math.round((b / (nb - 1)) * (RDYLGN.length - 1))];
    ctx.globalAlpha = 0.9;
    ctx.fillRect(left + b * bw + 1, top + ph - bh, bw - 2, Math.max(bh, counts[b] ? 1 : 0));
    ctx.globalAlpha = 1;
    if (counts[b]) {
      ctx.fillStyle = THEME.text; ctx.textAlign = 'center';
      const cx = left + (b + 0.5) * bw, cy = Math.max(9, top + ph - bh - 2), cw = ctx.measureText(String(counts[b])).width;
      ctx.fillText(String(counts[b]), cx, cy);
      taken.push([cx - cw / 2 - 1, cy - 9, cx + cw / 2 + 1, cy + 2]);
    }
  }
  // Edge labels under the bin boundaries (bin 0 holds everything below 1e-6).
  ctx.fillStyle = THEME.muted; ctx.textAlign = 'center';
  /** @type {[string, number][]} */ ([['1e-6', 1], ['1e-4', 3], ['0.01', 5], ['1', 7]]).forEach(([t, b]) => {
    ctx.textAlign = b === 7 ? 'right' : 'center';
    ctx.fillText(t, left + b * bw, h - 3);
  });
  // Where a uniform weight 1/K falls.
  if (k > 0) {
    const l = Math.log10(1 / k);
    let b = 0;
    while (b < HIST_EDGES.length && l >= HIST_EDGES[b]) b++;
    const lowEdge = b === 0 ? -7 : HIST_EDGES[b - 1], highEdge = b < HIST_EDGES.length ? HIST_EDGES[b] : 0;
    const x = left + (b + (l - lowEdge) / (highEdge - lowEdge)) * bw;
    ctx.strokeStyle = color; ctx.setLineDash([3, 2]); ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x, top - 2); ctx.lineTo(x, top + ph); ctx.stroke(); ctx.setLineDash([]);
    // Beside the line on the panel colour, at the first height (half-way down, then higher or
    // lower) where it covers none of the bar counts.
    const right = x > w - 40;
    ctx.font = `9px ${FONT}`;
    const tw = ctx.measureText('1/K').width;
    const lx0 = right ? x - tw - 5 : x + 2, lx1 = lx0 + tw + 4;
    const clear = (/** @type {number} */ y) => taken.every(([a, b0, c, d]) => c < lx0 || a > lx1 || d < y - 9 || b0 > y + 3);
    const ly = [top + ph / 2, top + ph / 4, top + (3 * ph) / 4, top + 8, top + ph].find(clear) ?? top + ph / 2;
    ctx.fillStyle = THEME.panel;
    ctx.fillRect(right ? x - tw - 5 : x + 2, ly - 9, tw + 4, 12);
    ctx.fillStyle = color; ctx.textAlign = right ? 'right' : 'left';
    ctx.fillText('1/K', x + (right ? -3 : 3), ly);
  }
  ctx.textAlign = 'left';
}

/** The largest ESS/K over every iteration of the given inspections: the one scale both sides'
 *  ESS bars share (at least 2 %, so ESS ≈ 1 still shows as a sliver). @param {...(Iteration[]|null)} lists */
export function essScale(...lists) {
  let max = 0.02;
  for (const its of lists) for (const it of its || []) if (it.samples > 0) max = Math.max(max, it.ess / it.samples);
  return Math.min(1, max);
}

/** ESS of every AIS iteration of a step as a fraction of its K, on the shared scale `scale` (the
 *  bar height of ESS/K = scale); the shown iteration is highlighted.
 *  @param {HTMLCanvasElement} canvas @param {Iteration[]|null} iterations @param {number} shown @param {string} color */
export function essBars(canvas, iterations, shown, color, scale = 1) {
  const { ctx, w, h } = fit(canvas);
  ctx.clearRect(0, 0, w, h);
  if (!iterations || !iterations.length) {
    ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
    ctx.fillText('pause to compare', 4, h / 2);
    return;
  }
  const top = 22, bottom = 14, left = 4, right = 4;
  const pw = w - left - right, ph = h - top - bottom;
  const n = iterations.length, bw = pw / n;
  ctx.font = `9px ${FONT}`;
  ctx.fillStyle = THEME.muted; ctx.textAlign = 'left';
  ctx.fillText(`0–${fmtShare(scale)} of K, both sides`, left, 9);
  ctx.textAlign = 'center';
  iterations.forEach((it, i) => {
    const share = it.samples > 0 ? it.ess / it.samples : 0;
    const bh = Math.max(1, (share / scale) * ph);
    ctx.fillStyle = color;
    ctx.globalAlpha = i === shown ? 1 : 0.35;
    ctx.fillRect(left + i * bw + 1, top + ph - bh, Math.max(1, bw - 2), bh);
    ctx.globalAlpha = 1;
    ctx.fillStyle = i === shown ? THEME.text : THEME.muted;
    if (bw > 34 || i === shown) {
      // Centred on its bar, but kept inside the canvas (the last bar's label would run off it).
      const label = `${fmt(it.ess, 1)}/${it.samples}`, half = ctx.measureText(label).width / 2;
      ctx.fillText(label, Math.max(half + 1, Math.min(w - half - 1, left + (i + 0.5) * bw)), Math.max(19, top + ph - bh - 2));
    }
    if (bw > 10 || i === shown) ctx.fillText(`ℓ${i}`, left + (i + 0.5) * bw, h - 3);
  });
  ctx.textAlign = 'left';
}

/** @param {number} x */
function fmtShare(x) {
  return x >= 0.1 ? `${Math.round(100 * x)} %` : `${(100 * x).toFixed(1)} %`;
}
