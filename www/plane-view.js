// @ts-check
// The 2-D lesson (world `valley`, view 'plane'): a point hops along a winding valley around rocks
// to a flag, and its whole plan is one hop, two numbers, so every sampled plan is a dot on the
// map. One panel per side, side by side: the valley's cost landscape (dark: cheap), the exact
// cost of every hop the box reaches (rolled out by the core), the point's path, and the shown
// step through the lens of its two channels (lens-view.js): each batch's samples as dots by
// weight rank, each proposal as its 1σ and 2σ ellipses, the mean's path and the plan. A click on
// a panel places the nominal plan U (the hop both proposals start from) for the shown step.
import { THEME, FONT, fitText, fitPhrases, keyStrip, drawKeyStrip, panelBoxes } from './draw-common.js';
import { costRange, drawGrid, drawBatches, KEY, fmtCost } from './lens-view.js';

/** @typedef {import('./protocol.js').Lens} Lens */
/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Surface} Surface */
/** @typedef {import('./lens-view.js').PlaneView} PlaneView */
/**
 * The valley as the core describes it (valley_geometry).
 * @typedef {{ map: Float64Array, start: Float64Array, goal: Float64Array, goal_radius: number, radius: number,
 *   half_width: number, rock_radius: number, reach: number, bends: Float64Array[], rocks: Float64Array[] }} ValleyGeometry
 * @typedef {{ geometry: ValleyGeometry }} Valley
 */
/** Where a lesson panel was drawn, for clicks: its box, its map → px, the hop's start, and the lines of its key as drawn. @typedef {{ id: string, x: number, y: number, w: number, h: number, v: PlaneView, from: [number, number], key: string[] }} PlanePanel */

/**
 * Both sides of the lesson, each on its own panel centred on the point its shown step hopped from.
 * @param {Surface & { valley: Valley|null, planePanels: PlanePanel[] }} r @param {Scene} scene
 */
export function drawPlaneScene(r, scene) {
  r.planePanels = [];
  const valley = r.valley;
  if (!valley) return;
  const boxes = panelBoxes(r, scene.sides.length);
  scene.sides.forEach((side, i) => drawPanel(r, valley, scene, side, boxes[i].x0, boxes[i].y0, boxes[i].W, boxes[i].H));
}

/** @param {Surface & { planePanels: PlanePanel[] }} r @param {Valley} valley @param {Scene} scene @param {SceneSide} side
 *  @param {number} x0 @param {number} y0 @param {number} W @param {number} H */
function drawPanel(r, valley, scene, side, x0, y0, W, H) {
  const ctx = r.ctx, g = valley.geometry;
  const lens = scene.lenses ? scene.lenses[/** @type {'a'|'b'} */ (side.twinOf ?? side.id)] : null;
  const now = /** @type {[number, number]} */ ([side.state[0], side.state[1]]);
  const from = /** @type {[number, number]} */ (lens ? [lens.from[0], lens.from[1]] : now);
  // The strip under the map: the heatmap's scale, the box and the key, wrapped (never dropped),
  // then the weight-rank ramp.
  const range = lens ? costRange(lens.grid.costs, 0.75) : { lo: 0, hi: 1 };
  const strip = keyStrip(ctx, lens ? `a hop’s cost (its rollout): bright ${fmtCost(range.lo)} … dark ${fmtCost(range.hi)}+ · box: every hop within ±${g.reach} m · a sample beyond it hops to its edge · ${KEY}`
    : side.hudLine, W - 16, 5);
  const top = y0 + 40, bottom = y0 + H - strip.height - 2;
  const span = 2 * g.reach + 0.6;
  const s = Math.min((W - 12) / span, (bottom - top) / span);
  const cx = x0 + W / 2, cy = (top + bottom) / 2;
  /** @type {PlaneView} */
  const v = { s, X: (x) => cx + (x - from[0]) * s, Y: (y) => cy - (y - from[1]) * s };
  ctx.save();
  ctx.beginPath();
  ctx.rect(x0, y0, W, H);
  ctx.clip();
  ctx.fillStyle = THEME.bg;
  ctx.fillRect(x0, y0, W, H);
  drawFloor(ctx, g, v);
  // The exact cost of every hop the box reaches (landing + the hop's effort), from the core,
  // bright where it is cheap.
  /** @type {PlaneView} */
  const hop = { s, X: (a) => v.X(from[0] + a), Y: (b) => v.Y(from[1] + b) };
  if (lens) drawGrid(ctx, lens.grid, hop, range);
  ctx.strokeStyle = 'rgba(230,237,243,0.55)';
  ctx.lineWidth = 1;
  ctx.strokeRect(hop.X(-g.reach), hop.Y(g.reach), 2 * g.reach * s, 2 * g.reach * s);
  drawValley(ctx, g, v, scene.rocks || rockCentres(null, g));
  drawPath(ctx, side, g, v);
  if (lens) drawBatches(ctx, lens, hop, scene.scrub ?? lens.iterations.length - 1, side.color);
  // The point now (after the shown step's hop).
  ctx.beginPath();
  ctx.arc(v.X(now[0]), v.Y(now[1]), 5.5, 0, 2 * Math.PI);
  ctx.fillStyle = side.color;
  ctx.fill();
  ctx.strokeStyle = THEME.text;
  ctx.lineWidth = 1.5;
  ctx.stroke();
  ctx.restore();
  // Labels: who, which batch; at the bottom what the colours and shapes mean.
  ctx.fillStyle = 'rgba(13,17,23,0.85)';
  ctx.fillRect(x0, y0, W, 38);
  ctx.font = `700 13px ${FONT}`;
  ctx.fillStyle = side.color;
  ctx.fillText(fitText(ctx, `${side.name}  ${side.detail}`, W - 16), x0 + 8, y0 + 16);
  ctx.font = `11px ${FONT}`;
  ctx.fillStyle = THEME.text;
  ctx.fillText(fitPhrases(ctx, side.iterLabel, W - 16, true), x0 + 8, y0 + 31);
  ctx.fillStyle = 'rgba(13,17,23,0.85)';
  ctx.fillRect(x0, y0 + H - strip.height, W, strip.height);
  drawKeyStrip(ctx, strip, x0, y0, W, H);
  r.planePanels.push({ id: side.id, x: x0, y: y0, w: W, h: H, v, from, key: strip.lines });
}

/** The valley floor outside the hop's box: a faint band as wide as the floor.
 *  @param {CanvasRenderingContext2D} ctx @param {ValleyGeometry} g @param {PlaneView} v */
function drawFloor(ctx, g, v) {
  ctx.strokeStyle = 'rgba(194,189,102,0.22)';
  ctx.lineWidth = 2 * g.half_width * v.s;
  for (const b of g.bends) {
    bendArc(ctx, g, v, b);
    ctx.stroke();
  }
}

/** A new path: the centre line of bend `b` of the floor, from angle π to 0 above (b[2] = 1) or
 *  below its centre. @param {CanvasRenderingContext2D} ctx @param {ValleyGeometry} g @param {PlaneView} v
 *  @param {Float64Array} b */
function bendArc(ctx, g, v, b) {
  ctx.beginPath();
  if (b[2]) ctx.arc(v.X(b[0]), v.Y(b[1]), g.radius * v.s, Math.PI, 2 * Math.PI);
  else ctx.arc(v.X(b[0]), v.Y(b[1]), g.radius * v.s, Math.PI, 0, true);
}

/** The rocks of layout `text` (x,y/x,y/x,y, as the core reads it), or where the lesson places
 *  them when it is null or not three pairs. @param {string|null} text @param {ValleyGeometry} g
 *  @returns {[number, number][]} */
export function rockCentres(text, g) {
  const pairs = (text || '').split('/').map((p) => p.split(',').map(Number));
  if (pairs.length === g.rocks.length && pairs.every((p) => p.length === 2 && p.every(Number.isFinite))) return pairs.map(([x, y]) => [x, y]);
  return g.rocks.map((r) => [r[0], r[1]]);
}

/** A rock layout as the link and the CLI's --rocks write it (to the centimetre).
 *  @param {[number, number][]} rocks */
export function rocksText(rocks) {
  return rocks.map(([x, y]) => `${Math.round(100 * x) / 100},${Math.round(100 * y) / 100}`).join('/');
}

/** The rock under (x, y) (canvas px) on a lesson panel, and the panel, or null.
 *  @param {PlanePanel[]} panels @param {number} x @param {number} y @param {[number, number][]} rocks @param {number} radius */
export function rockAt(panels, x, y, rocks, radius) {
  for (const p of panels) {
    if (!(x >= p.x && x <= p.x + p.w && y >= p.y && y <= p.y + p.h)) continue;
    const index = rocks.findIndex(([rx, ry]) => Math.hypot(x - p.v.X(rx), y - p.v.Y(ry)) <= radius * p.v.s);
    return index >= 0 ? { index, panel: p } : null;
  }
  return null;
}

/** The map point (m) under canvas px (x, y) of a panel, kept on the map.
 *  @param {PlanePanel} p @param {number} x @param {number} y @param {ValleyGeometry} g @returns {[number, number]} */
export function mapPoint(p, x, y, g) {
  const clamp = (/** @type {number} */ t, /** @type {number} */ hi) => Math.max(0, Math.min(hi, t));
  return [clamp(p.from[0] + (x - p.v.X(p.from[0])) / p.v.s, g.map[0]), clamp(p.from[1] - (y - p.v.Y(p.from[1])) / p.v.s, g.map[1])];
}

/** The valley floor's centre line, its width, the rocks, the start and the flag.
 *  @param {CanvasRenderingContext2D} ctx @param {ValleyGeometry} g @param {PlaneView} v @param {[number, number][]} rocks */
function drawValley(ctx, g, v, rocks) {
  for (const b of g.bends) {
    bendArc(ctx, g, v, b);
    ctx.setLineDash([4, 5]);
    ctx.strokeStyle = 'rgba(230,237,243,0.7)';
    ctx.lineWidth = 1;
    ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const [x, y] of rocks) {
    ctx.beginPath();
    ctx.arc(v.X(x), v.Y(y), g.rock_radius * v.s, 0, 2 * Math.PI);
    ctx.fillStyle = '#4a3f35';
    ctx.fill();
    ctx.strokeStyle = '#8b7b68';
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }
  // The flag.
  const [gx, gy] = [v.X(g.goal[0]), v.Y(g.goal[1])];
  ctx.beginPath();
  ctx.arc(gx, gy, g.goal_radius * v.s, 0, 2 * Math.PI);
  ctx.strokeStyle = THEME.good;
  ctx.lineWidth = 1.5;
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(gx, gy); ctx.lineTo(gx, gy - 22); ctx.lineTo(gx + 13, gy - 17); ctx.lineTo(gx, gy - 12);
  ctx.fillStyle = THEME.good;
  ctx.fill();
  ctx.strokeStyle = THEME.text;
  ctx.stroke();
}

/** The point's path so far: the start, then its position after every hop (the side's history).
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {ValleyGeometry} g @param {PlaneView} v */
function drawPath(ctx, side, g, v) {
  const xs = side.path ? side.path.x : [], ys = side.path ? side.path.y : [];
  ctx.strokeStyle = side.color;
  ctx.lineWidth = 2;
  ctx.globalAlpha = 0.85;
  ctx.beginPath();
  ctx.moveTo(v.X(g.start[0]), v.Y(g.start[1]));
  for (let i = 0; i < xs.length; i++) ctx.lineTo(v.X(xs[i]), v.Y(ys[i]));
  ctx.stroke();
  ctx.globalAlpha = 1;
  for (let i = 0; i < xs.length; i++) {
    ctx.beginPath();
    ctx.arc(v.X(xs[i]), v.Y(ys[i]), 2.5, 0, 2 * Math.PI);
    ctx.fillStyle = side.color;
    ctx.fill();
  }
}

/** The panel and hop (metres from the point the shown step hopped from) under a click, or null.
 *  Outside the box of hops the world allows (±`reach` m, the square drawn) a click places nothing.
 *  @param {PlanePanel[]} panels @param {number} x @param {number} y @param {number} [reach] @returns {{ id: string, hop: [number, number] }|null} */
export function hopAt(panels, x, y, reach = Infinity) {
  for (const p of panels) {
    if (!(x >= p.x && x <= p.x + p.w && y >= p.y && y <= p.y + p.h)) continue;
    const hop = /** @type {[number, number]} */ ([(x - p.v.X(p.from[0])) / p.v.s, -(y - p.v.Y(p.from[1])) / p.v.s]);
    // Only a hop inside the box of reachable hops (the square drawn) places U.
    return Math.abs(hop[0]) <= reach && Math.abs(hop[1]) <= reach ? { id: p.id, hop } : null;
  }
  return null;
}
