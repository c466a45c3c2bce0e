// @ts-check
// CartPole (world `cart-pole`, view 'cart-pole'): one panel per side. Above, the rail with its
// ±2.4 m limits, the cart and its pole, and where the pole's tip goes in every sampled future
// (dots by weight rank, the plan's bold); below, each sampled future's pole angle θ over the
// horizon against the ±12° at which the episode ends. The core's trace of a future is (cart x,
// pole angle θ) per step (src/env/cart_pole.rs); the tip is drawn from them here.
import { THEME, RDYLGN, rankBucket, FONT, MONO, fitText, panelBoxes } from './draw-common.js';
import { INFO_STRIDE } from './protocol.js';

/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Surface} Surface */

/** CartPole's limits and pole as the core gives them (cart_pole_geometry, src/env/cart_pole.rs).
 *  @typedef {{ rail_limit: number, pole_length: number, angle_limit_deg: number }} CartPoleGeometry */

/** Where a panel's futures strip was drawn, for the page's tests: its box and its angle scale.
 *  @typedef {{ id: string, x: number, y: number, w: number, h: number, futures: number, span: number, limitsShown: boolean }} PolePanel */

/** @typedef {Surface & { polePanels: PolePanel[], cartPole: CartPoleGeometry|null, views: Record<string, import('./step-facts.js').DrawnView> }} PoleSurface */

/**
 * Both sides, each in its own panel with its live line, and the foot line under them.
 * @param {PoleSurface} r @param {Scene} scene
 */
export function drawCartPoleScene(r, scene) {
  r.polePanels = [];
  const g = r.cartPole;
  if (!g) return;
  const sides = scene.sides.filter((s) => !s.twinOf);
  const foot = 18;
  const boxes = panelBoxes({ ...r, h: r.h - foot }, sides.length);
  sides.forEach((side, i) => drawPanel(r, g, side, boxes[i].x0, boxes[i].y0, boxes[i].W, boxes[i].H));
  const ctx = r.ctx;
  ctx.fillStyle = THEME.muted; ctx.font = `11px ${FONT}`;
  ctx.fillText(fitText(ctx, [scene.footLine, scene.thinNote].filter(Boolean).join(' · '), r.w - 16), 8, r.h - 6);
}

/** The tip (x, height) of a pole of length `l` at cart x and angle θ.
 *  @param {number} l @param {number} x @param {number} theta */
function tip(l, x, theta) { return [x + l * Math.sin(theta), l * Math.cos(theta)]; }

/** @param {PoleSurface} r @param {CartPoleGeometry} g @param {SceneSide} side
 *  @param {number} x0 @param {number} y0 @param {number} W @param {number} H */
function drawPanel(r, g, side, x0, y0, W, H) {
  const ctx = r.ctx;
  ctx.fillStyle = THEME.panel;
  ctx.fillRect(x0, y0, W, H);
  ctx.font = `700 13px ${FONT}`;
  ctx.fillStyle = side.color;
  ctx.fillText(fitText(ctx, `${side.name}  ${side.detail}`, W - 16), x0 + 8, y0 + 17);
  ctx.font = `10px ${MONO}`;
  ctx.fillStyle = side.error ? THEME.bad : side.busy ? THEME.busy : THEME.muted;
  ctx.fillText(fitText(ctx, side.error || side.hudLine, W - 16), x0 + 8, y0 + 33);
  const st = side.state;
  const x = st ? st[0] : 0, theta = st ? st[2] : 0;
  ctx.fillStyle = THEME.text; ctx.font = `11px ${FONT}`;
  ctx.fillText(fitText(ctx, `x ${x.toFixed(2)} m · θ ${((theta * 180) / Math.PI).toFixed(1)}°`, W - 16), x0 + 8, y0 + 49);
  const head = 56, sceneH = Math.round((H - head) * 0.5), stripY = y0 + head + sceneH + 4, stripH = y0 + H - stripY - 6;
  // Close up: 2.8 m of rail around the cart (the limits drawn where they come into view), and
  // under it the whole rail with the cart's place on it.
  const s = Math.min((W - 16) / 2.8, (sceneH - 34) / (g.pole_length + 0.2));
  const miniY = y0 + head + sceneH - 8, railY = miniY - 16;
  const reach = (W / 2 - 8) / s, centre = Math.max(-g.rail_limit - 0.3 + reach, Math.min(g.rail_limit + 0.3 - reach, x));
  const cx = x0 + W / 2;
  const X = (/** @type {number} */ v) => cx + (v - (reach >= g.rail_limit + 0.3 ? 0 : centre)) * s;
  const Y = (/** @type {number} */ h) => railY - 12 - h * s;
  ctx.save();
  ctx.beginPath(); ctx.rect(x0, y0 + head - 4, W, sceneH); ctx.clip();
  ctx.strokeStyle = THEME.edge; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(X(-g.rail_limit - 0.3), railY); ctx.lineTo(X(g.rail_limit + 0.3), railY); ctx.stroke();
  // Half-metre marks, so the cart's drift shows against the rail.
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 1;
  for (let m = -g.rail_limit; m <= g.rail_limit + 1e-9; m += 0.5) { ctx.beginPath(); ctx.moveTo(X(m), railY + 1); ctx.lineTo(X(m), railY + 5); ctx.stroke(); }
  ctx.strokeStyle = THEME.bad; ctx.lineWidth = 2;
  for (const e of [-g.rail_limit, g.rail_limit]) { ctx.beginPath(); ctx.moveTo(X(e), railY + 4); ctx.lineTo(X(e), railY - 24); ctx.stroke(); }
  // The ±12° wedge the pole must stay in, from the hinge.
  const hinge = [X(x), Y(0)];
  ctx.strokeStyle = 'rgba(255,107,107,0.45)'; ctx.lineWidth = 1; ctx.setLineDash([4, 4]);
  for (const sign of [-1, 1]) {
    const [tx, ty] = tip(g.pole_length, x, (sign * g.angle_limit_deg * Math.PI) / 180);
    ctx.beginPath(); ctx.moveTo(hinge[0], hinge[1]); ctx.lineTo(X(tx), Y(ty)); ctx.stroke();
  }
  ctx.setLineDash([]);
  const it = side.iteration, T = side.info.horizon;
  const per = it && it.kept > 0 ? it.traces.length / it.kept : 0;
  // Where each sampled future takes the pole's tip, worst first (the traces are ordered worst → best).
  if (it && side.showSamples && per > 0) {
    ctx.globalAlpha = 0.75;
    for (let j = 0; j < it.kept; j++) {
      ctx.fillStyle = RDYLGN[rankBucket(it.info[j * INFO_STRIDE])];
      for (let t = 0; t < per; t += 2) {
        const [tx, ty] = tip(g.pole_length, it.traces[j * per + t], it.traces[j * per + t + 1]);
        ctx.fillRect(X(tx) - 1, Y(ty) - 1, 2, 2);
      }
    }
    ctx.globalAlpha = 1;
  }
  const plan = side.planned;
  if (plan && plan.length >= 2) {
    ctx.fillStyle = '#fff';
    for (let t = 0; t < plan.length; t += 2) {
      const [tx, ty] = tip(g.pole_length, plan[t], plan[t + 1]);
      ctx.beginPath(); ctx.arc(X(tx), Y(ty), 2.2, 0, 2 * Math.PI); ctx.fill();
    }
  }
  // The cart and its pole.
  ctx.fillStyle = side.color; ctx.strokeStyle = '#0b0e12'; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.roundRect(X(x) - 0.2 * s, railY - 12, 0.4 * s, 12, 3); ctx.fill(); ctx.stroke();
  const [px, py] = tip(g.pole_length, x, theta);
  ctx.strokeStyle = '#e8d9b5'; ctx.lineWidth = Math.max(3, 0.04 * s); ctx.lineCap = 'round';
  ctx.beginPath(); ctx.moveTo(hinge[0], hinge[1]); ctx.lineTo(X(px), Y(py)); ctx.stroke();
  ctx.lineCap = 'butt';
  ctx.restore();
  // The whole rail, −2.4 … 2.4 m, with the cart's place.
  const mx0 = x0 + 40, mx1 = x0 + W - 40, MX = (/** @type {number} */ v) => mx0 + ((v + g.rail_limit) / (2 * g.rail_limit)) * (mx1 - mx0);
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 3;
  ctx.beginPath(); ctx.moveTo(mx0, miniY); ctx.lineTo(mx1, miniY); ctx.stroke();
  ctx.fillStyle = THEME.bad; ctx.fillRect(mx0 - 1, miniY - 5, 2, 10); ctx.fillRect(mx1 - 1, miniY - 5, 2, 10);
  ctx.fillStyle = side.color; ctx.beginPath(); ctx.arc(MX(Math.max(-g.rail_limit, Math.min(g.rail_limit, x))), miniY, 4, 0, 2 * Math.PI); ctx.fill();
  ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
  ctx.textAlign = 'right'; ctx.fillText(`−${g.rail_limit} m`, mx0 - 4, miniY + 4);
  ctx.textAlign = 'left'; ctx.fillText(`${g.rail_limit} m`, mx1 + 4, miniY + 4);
  drawStrip(r, g, side, x0 + 8, stripY, W - 16, stripH, T, per);
}

/** The futures strip: θ(t) of every kept sample over the horizon, by weight rank, the plan bold,
 *  the proposal mean dashed while paused, and the ±12° limits.
 *  @param {PoleSurface} r @param {CartPoleGeometry} g @param {SceneSide} side
 *  @param {number} x0 @param {number} y0 @param {number} W @param {number} H @param {number} T @param {number} per */
function drawStrip(r, g, side, x0, y0, W, H, T, per) {
  const ctx = r.ctx, it = side.iteration;
  ctx.fillStyle = THEME.bg; ctx.fillRect(x0, y0, W, H);
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 1; ctx.strokeRect(x0 + 0.5, y0 + 0.5, W - 1, H - 1);
  const top = y0 + 20, bottom = y0 + H - 18, mid = (top + bottom) / 2;
  // The scale fits the futures drawn (at least ±2°), up to the limits at 80 % of the half-height.
  let widest = 0;
  /** @param {ArrayLike<number>} arr */
  const widen = (arr) => { for (let i = 1; i < arr.length; i += 2) widest = Math.max(widest, Math.abs(arr[i])); };
  if (it && side.showSamples && per > 0) widen(it.traces);
  if (side.planned) widen(side.planned);
  const span = Math.min(g.angle_limit_deg / 0.8, Math.max(2, 1.15 * (widest * 180) / Math.PI));
  const degPerPx = (2 * span) / Math.max(1, bottom - top);
  const TX = (/** @type {number} */ t) => x0 + 6 + (t / Math.max(1, T - 1)) * (W - 12);
  const AY = (/** @type {number} */ rad) => mid - Math.max(-span, Math.min(span, (rad * 180) / Math.PI)) / degPerPx;
  const limitsShown = span >= g.angle_limit_deg - 1e-6;
  if (limitsShown) {
    ctx.setLineDash([4, 4]); ctx.strokeStyle = THEME.bad;
    for (const d of [-g.angle_limit_deg, g.angle_limit_deg]) {
      const y = AY((d * Math.PI) / 180);
      ctx.beginPath(); ctx.moveTo(x0 + 2, y); ctx.lineTo(x0 + W - 2, y); ctx.stroke();
    }
    ctx.setLineDash([]);
  }
  ctx.strokeStyle = THEME.line; ctx.beginPath(); ctx.moveTo(x0 + 2, mid); ctx.lineTo(x0 + W - 2, mid); ctx.stroke();
  /** θ over the horizon of the (x, θ) pairs arr[at … at + n). @param {ArrayLike<number>} arr @param {number} at @param {number} n */
  const line = (arr, at, n) => {
    ctx.beginPath();
    for (let t = 0; 2 * t + 1 < n; t++) (t ? ctx.lineTo(TX(t), AY(arr[at + 2 * t + 1])) : ctx.moveTo(TX(0), AY(arr[at + 1])));
    ctx.stroke();
  };
  let futures = 0;
  if (it && side.showSamples && per > 0) {
    const highlight = side.inspecting && !it.final && it.selected > 0;
    for (let j = 0; j < it.kept; j++) {
      const sel = it.info[j * INFO_STRIDE + 2];
      ctx.strokeStyle = RDYLGN[rankBucket(it.info[j * INFO_STRIDE])];
      ctx.globalAlpha = highlight ? (sel > 0 ? 0.95 : 0.22) : 0.6;
      ctx.lineWidth = highlight && sel > 0 ? 1.8 : 1;
      line(it.traces, j * per, per);
      futures++;
    }
    ctx.globalAlpha = 1;
    if (side.inspecting && it.mean && it.mean.length >= 2) {
      ctx.setLineDash([4, 3]); ctx.strokeStyle = '#fff'; ctx.lineWidth = 1.5;
      line(it.mean, 0, it.mean.length);
      ctx.setLineDash([]);
    }
  }
  const pick = side.pick;
  if (it && typeof pick === 'number' && pick < it.kept && per > 0) {
    // The picked sample on top: dark halo, then magenta.
    for (const [w, c] of /** @type {[number, string][]} */ ([[6, '#000'], [3, '#ff4fd8']])) { ctx.strokeStyle = c; ctx.lineWidth = w; line(it.traces, pick * per, per); }
  }
  // Where future step t of a trace is drawn, for picking a sample.
  r.views[side.id] = { P: (arr, at, t) => [TX(t), AY(arr[at + 2 * t + 1])] };
  const plan = side.planned;
  if (plan && plan.length >= 2) {
    for (const [w, c] of /** @type {[number, string][]} */ (side.pick === 'plan' ? [[8, '#fff'], [5, 'rgba(0,0,0,0.7)'], [3, side.color]] : [[5, 'rgba(0,0,0,0.7)'], [3, side.color]])) {
      ctx.strokeStyle = c; ctx.lineWidth = w;
      line(plan, 0, plan.length);
    }
  }
  ctx.fillStyle = side.color; ctx.font = `600 12px ${FONT}`;
  const title = `θ(t) of each future, t = 1…${T} →`;
  ctx.fillText(fitText(ctx, title, W - 12), x0 + 6, y0 + 14);
  ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`; ctx.textAlign = 'right';
  const limit = Math.round(g.angle_limit_deg);
  const scale = limitsShown ? `scale ±${span.toFixed(0)}° · dashed: ±${limit}°, the episode ends` : `scale ±${span.toFixed(1)}° · the ±${limit}° limits lie beyond`;
  ctx.fillText(fitText(ctx, scale, W - 12), x0 + W - 6, y0 + H - 6);
  ctx.textAlign = 'left';
  r.polePanels.push({ id: side.id, x: x0, y: y0, w: W, h: H, futures, span, limitsShown });
}
