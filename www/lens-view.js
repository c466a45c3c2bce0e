// @ts-check
// The lens: one paused control step seen on a plane of the mT-dimensional space of control
// sequences (src/lens.rs through Controller.lens). Each side gets a panel: the cost landscape of
// the plane as a heatmap (a grid of sequences rolled out from the paused state by the core, with
// the planner's own rollout), every batch's samples as dots (the shown batch coloured by weight
// rank, the others faint), each batch's proposal N(U′, Σ′) projected onto the plane as its 1σ and
// 2σ ellipses, the mean's path from ℓ = 0 to the last batch, and the plan. The 2-D lesson
// (plane-view.js) draws the same layers on its map; this module holds them.
import { THEME, RDYLGN, rankBucket, FONT, fitText, keyStrip, drawKeyStrip, eachSidePanel } from './draw-common.js';

/** @typedef {import('./protocol.js').Lens} Lens */
/** @typedef {import('./protocol.js').LensBatch} LensBatch */
/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Surface} Surface */
/** Plane coordinates (a, b) → CSS px. @typedef {{ X: (a: number) => number, Y: (b: number) => number, s: number }} PlaneView */

/** The landscape's colours, from the cheapest (bright: the valley floor, the good plans) to the
 *  dearest (dark, near the page's background), so the cheap region reads as a lit band. */
const LANDSCAPE = ['#f7efcf', '#e9d58f', '#c2bd66', '#86a35d', '#54805f', '#355b5b', '#243d49', '#1b2632'];

/** A cost's colour on a log scale from `lo` (brightest) to `hi` (darkest). @param {number} c @param {number} lo @param {number} hi */
function landscapeColour(c, lo, hi) {
  if (!Number.isFinite(c)) return LANDSCAPE[LANDSCAPE.length - 1];
  const t = Math.log1p(Math.max(0, c - lo)) / Math.log1p(Math.max(1e-9, hi - lo));
  return LANDSCAPE[Math.max(0, Math.min(LANDSCAPE.length - 1, Math.round(t * (LANDSCAPE.length - 1))))];
}

/** The range the heatmap's colours span: the cheapest cell to the `q`-quantile (a collision's or
 *  a rock's penalty would otherwise flatten the rest). @param {ArrayLike<number>} costs */
export function costRange(costs, q = 0.9) {
  const v = Array.from(costs).filter(Number.isFinite).sort((x, y) => x - y);
  if (!v.length) return { lo: 0, hi: 1 };
  return { lo: v[0], hi: Math.max(v[0] + 1e-9, v[Math.floor(q * (v.length - 1))]) };
}

/** Strokes `path` in `colour` over a dark halo, so it reads on bright and dark cells alike.
 *  @param {CanvasRenderingContext2D} ctx @param {Path2D} path @param {string} colour @param {number} width */
function haloStroke(ctx, path, colour, width) {
  ctx.strokeStyle = 'rgba(13,17,23,0.85)';
  ctx.lineWidth = width + 2.5;
  ctx.stroke(path);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.stroke(path);
}

/** The grid of a lens as filled cells (row-major by b then a, points at cell centres).
 *  @param {CanvasRenderingContext2D} ctx @param {Lens['grid']} grid @param {PlaneView} v @param {{ lo: number, hi: number }} range */
export function drawGrid(ctx, grid, v, range) {
  const n = grid.cells;
  const da = (grid.a1 - grid.a0) / (n - 1), db = (grid.b1 - grid.b0) / (n - 1);
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = grid.a0 + i * da, b = grid.b0 + j * db;
      const x0 = v.X(a - da / 2), x1 = v.X(a + da / 2), y0 = v.Y(b + db / 2), y1 = v.Y(b - db / 2);
      ctx.fillStyle = landscapeColour(grid.costs[j * n + i], range.lo, range.hi);
      ctx.fillRect(Math.floor(x0), Math.floor(y0), Math.ceil(x1 - x0) + 1, Math.ceil(y1 - y0) + 1);
    }
  }
}

/** The k·σ ellipse of a 2 × 2 covariance (aa, ab, bb) about `mean`, as a path in CSS px.
 *  @param {PlaneView} v @param {ArrayLike<number>} mean @param {ArrayLike<number>} cov @param {number} k */
function ellipsePath(v, mean, cov, k) {
  const [aa, ab, bb] = [cov[0], cov[1], cov[2]];
  const tr = aa + bb, det = aa * bb - ab * ab;
  const disc = Math.sqrt(Math.max(0, (tr * tr) / 4 - det));
  const l1 = Math.max(0, tr / 2 + disc), l2 = Math.max(0, tr / 2 - disc);
  // The major axis: the eigenvector of l1.
  const angle = Math.abs(ab) > 1e-15 ? Math.atan2(l1 - aa, ab) : (aa >= bb ? 0 : Math.PI / 2);
  const p = new Path2D();
  for (let i = 0; i <= 48; i++) {
    const t = (i / 48) * 2 * Math.PI;
    const x = k * Math.sqrt(l1) * Math.cos(t), y = k * Math.sqrt(l2) * Math.sin(t);
    const a = mean[0] + x * Math.cos(angle) - y * Math.sin(angle);
    const b = mean[1] + x * Math.sin(angle) + y * Math.cos(angle);
    if (i === 0) p.moveTo(v.X(a), v.Y(b)); else p.lineTo(v.X(a), v.Y(b));
  }
  p.closePath();
  return p;
}

/** The samples' weight ranks from their costs (0 = the cheapest … 1 = the dearest; a
 *  non-finite cost is the dearest). @param {ArrayLike<number>} costs */
function ranks(costs) {
  const k = costs.length;
  const key = (/** @type {number} */ i) => (Number.isFinite(costs[i]) ? costs[i] : Infinity);
  const order = Array.from({ length: k }, (_, i) => i).sort((x, y) => key(x) - key(y) || x - y);
  const out = new Float64Array(k);
  order.forEach((i, r) => { out[i] = k > 1 ? r / (k - 1) : 0; });
  return out;
}

/**
 * The batches of `lens` up to the shown one on view `v`: the earlier batches' dots in grey, the
 * ellipses (1σ, 2σ) of each, the mean's path, the shown batch's dots by weight rank
 * (those the AIS step chose ringed) and, with the last batch, the plan. `shown`: the batch index
 * (later batches are not drawn: the slider walks through the step).
 * @param {CanvasRenderingContext2D} ctx @param {Lens} lens @param {PlaneView} v @param {number} shown @param {string} colour
 */
export function drawBatches(ctx, lens, v, shown, colour) {
  const its = lens.iterations;
  const last = Math.min(shown, its.length - 1);
  // The batches before the shown one: small grey dots.
  its.forEach((it, i) => {
    if (i >= last) return;
    ctx.fillStyle = 'rgba(120,130,142,0.75)';
    for (let k = 0; k < it.points.length / 2; k++) {
      ctx.beginPath();
      ctx.arc(v.X(it.points[2 * k]), v.Y(it.points[2 * k + 1]), 1.6, 0, 2 * Math.PI);
      ctx.fill();
    }
  });
  // Ellipses: earlier batches thin and faint, the shown one bold; 2σ dashed.
  for (let i = 0; i <= last; i++) {
    const it = its[i];
    if (!Number.isFinite(it.cov[0])) continue;
    const bold = i === last;
    ctx.globalAlpha = bold ? 1 : 0.6;
    haloStroke(ctx, ellipsePath(v, it.mean, it.cov, 1), colour, bold ? 2.2 : 1.1);
    ctx.setLineDash([5, 4]);
    haloStroke(ctx, ellipsePath(v, it.mean, it.cov, 2), colour, bold ? 1.4 : 0.8);
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }
  // The mean's path across the batches, up to the shown one.
  const upTo = its.slice(0, last + 1);
  const path = new Path2D();
  upTo.forEach((it, i) => (i ? path.lineTo(v.X(it.mean[0]), v.Y(it.mean[1])) : path.moveTo(v.X(it.mean[0]), v.Y(it.mean[1]))));
  haloStroke(ctx, path, THEME.text, 1.6);
  upTo.forEach((it, i) => {
    ctx.beginPath();
    ctx.arc(v.X(it.mean[0]), v.Y(it.mean[1]), i === last ? 4.5 : 3, 0, 2 * Math.PI);
    ctx.fillStyle = i === 0 ? THEME.bg : colour;
    ctx.fill();
    ctx.strokeStyle = THEME.text;
    ctx.lineWidth = 1.2;
    ctx.stroke();
  });
  // The shown batch: every sample by weight rank, the best on top; chosen ones ringed.
  const it = its[last];
  const r = ranks(it.costs);
  const order = Array.from({ length: it.costs.length }, (_, k) => k).sort((x, y) => r[y] - r[x]);
  const radius = it.costs.length > 100 ? 2.6 : 3.4;
  for (const k of order) {
    const x = v.X(it.points[2 * k]), y = v.Y(it.points[2 * k + 1]);
    ctx.beginPath();
    ctx.arc(x, y, radius, 0, 2 * Math.PI);
    ctx.fillStyle = RDYLGN[rankBucket(r[k])];
    ctx.fill();
    ctx.strokeStyle = 'rgba(13,17,23,0.9)';
    ctx.lineWidth = 1;
    ctx.stroke();
    if (it.chosen[k] > 0) {
      ctx.beginPath();
      ctx.arc(x, y, 6, 0, 2 * Math.PI);
      ctx.strokeStyle = THEME.text;
      ctx.lineWidth = 1.2;
      ctx.stroke();
    }
  }
  // The plan (the last batch's weighted mean), with the last batch.
  if (last === its.length - 1) drawStar(ctx, v.X(lens.plan[0]), v.Y(lens.plan[1]), colour);
}

/** A five-pointed star (the plan) at (x, y). @param {CanvasRenderingContext2D} ctx @param {number} x @param {number} y @param {string} colour */
function drawStar(ctx, x, y, colour) {
  ctx.beginPath();
  for (let i = 0; i < 10; i++) {
    const rr = i % 2 ? 3.5 : 8.5, t = -Math.PI / 2 + (i * Math.PI) / 5;
    if (i) ctx.lineTo(x + rr * Math.cos(t), y + rr * Math.sin(t)); else ctx.moveTo(x + rr * Math.cos(t), y + rr * Math.sin(t));
  }
  ctx.closePath();
  ctx.fillStyle = colour;
  ctx.fill();
  ctx.strokeStyle = THEME.bg;
  ctx.lineWidth = 1.5;
  ctx.stroke();
}

/** What the marks of a batch mean (the lens's and the lesson's key). */
export const KEY = '○ means (ℓ = 0 hollow) · 1σ, 2σ dashed · ★ plan · ◌ chosen · grey: other batches';


/**
 * The lens of every side of `scene` (paused, `scene.lenses`): one panel each, side by side, with
 * its axes' names and the heatmap's scale. Sides whose lens has not arrived say so.
 * @param {Surface} r @param {Scene} scene
 */
export function drawLensScene(r, scene) {
  const ctx = r.ctx;
  eachSidePanel(r, scene, (side, x0, y0, W, H) => {
    const lens = scene.lenses ? scene.lenses[/** @type {'a'|'b'} */ (side.id)] : null;
    if (!lens) {
      ctx.font = `12px ${FONT}`;
      ctx.fillStyle = THEME.muted;
      ctx.fillText(fitText(ctx, 'rolling out the plane’s grid of sequences…', W - 16), x0 + 8, y0 + 40);
      return;
    }
    // The strip under the map: what the colours and marks are, wrapped (never dropped).
    const from = scene.oneState ? scene.oneState.toUpperCase() : null;
    const where = from ? `from ${from}’s state · one scale for both` : 'from here';
    const range = costRange(lens.grid.costs);
    const strip = keyStrip(ctx, `heatmap: rollout cost S ${where} · < 0: a net reward · bright ${fmtCost(range.lo)} … dark ${fmtCost(range.hi)}+ (log) · dots: the proposal’s draws (rollouts clamp them) · ${KEY}`, W - 16, 6);
    const top = y0 + 52, bottom = y0 + H - strip.height - 2;
    const g = lens.grid;
    // The cells are centred on the grid's points, so the heatmap reaches half a cell past them.
    const ea = (g.a1 - g.a0) / (g.cells - 1) / 2, eb = (g.b1 - g.b0) / (g.cells - 1) / 2;
    const s = Math.min((W - 16) / (g.a1 - g.a0 + 2 * ea), (bottom - top) / (g.b1 - g.b0 + 2 * eb));
    const cx = x0 + W / 2, cy = (top + bottom) / 2, ma = (g.a0 + g.a1) / 2, mb = (g.b0 + g.b1) / 2;
    /** @type {PlaneView} */
    const v = { s, X: (a) => cx + (a - ma) * s, Y: (b) => cy - (b - mb) * s };
    drawGrid(ctx, g, v, range);
    ctx.save();
    ctx.beginPath();
    ctx.rect(v.X(g.a0 - ea), v.Y(g.b1 + eb), (g.a1 - g.a0 + 2 * ea) * s, (g.b1 - g.b0 + 2 * eb) * s);
    ctx.clip();
    drawBatches(ctx, lens, v, scene.scrub ?? lens.iterations.length - 1, side.color);
    ctx.restore();
    ctx.font = `11px ${FONT}`;
    ctx.fillStyle = THEME.text;
    const names = lens.names || (from ? ['e₁: from A’s plan to B’s plan', 'e₂: both last batches’ widest spread']
      : ['e₁: where the proposal’s mean moved', 'e₂: the chosen samples’ widest spread']);
    ctx.fillText(fitText(ctx, `→ ${names[0]}`, W - 16), x0 + 8, y0 + 32);
    ctx.fillText(fitText(ctx, `↑ ${names[1]}`, W - 16), x0 + 8, y0 + 45);
    drawKeyStrip(ctx, strip, x0, y0, W, H);
  });
}

/** A cost in a few digits. @param {number} c */
export function fmtCost(c) {
  const a = Math.abs(c);
  return a >= 1e5 ? c.toExponential(1) : a >= 100 ? c.toFixed(0) : c.toFixed(1);
}
