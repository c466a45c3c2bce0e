// @ts-check
// The view of the MuJoCo robots (HalfCheetah, Ant): one lane per side, stacked, at one common
// scale. Each lane draws the ground, the robot from MuJoCo's geom poses (the worker runs
// mj_kinematics on the frame's qpos: `frame.bodies`, ngeom × 12 = position, then the row-major
// rotation) with every capsule and sphere at the radius the model gives it, each sampled future's
// torso path as the car's cloud (coloured by weight rank red → green, the plan bold) and the
// torso's trail of the last two seconds. The camera is orthographic: HalfCheetah, a planar robot, is
// seen from the side; Ant, which walks in the plane, from 50° above (+x to the right, +y away
// from the viewer), so that its path in the plane and its four legs read. It fits the robot, its
// cloud and its trail into the lane between the label strips (nothing is drawn over them), and
// zooms in again only when the content has shrunk well below the lane (no flicker while racing).
// SceneRenderer.draw (render.js) loads this module on the first scene of a world whose view is
// 'robot'.
import { THEME, RDYLGN, rankBucket, FONT, MONO, fitText, fitPhrases, drawRamp } from './draw-common.js';
import { INFO_STRIDE } from './protocol.js';
import { chosenNoun } from './texts.js';

/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Multiples} Multiples */
/** @typedef {import('./draw-common.js').Surface} Surface */
/** @typedef {import('./draw-common.js').HudRect} HudRect */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./protocol.js').Geoms} Geoms */
/** A rectangle in CSS px. @typedef {{ x: number, y: number, w: number, h: number }} Rect */
/** A bounding box in view coordinates (m). @typedef {{ x0: number, x1: number, y0: number, y1: number }} Box */
/**
 * An orthographic camera: `el` radians above the horizon, looking along +y; `side` when el = 0.
 * View coordinates: X = x, Y = y·sin(el) + z·cos(el); depth D = z·sin(el) − y·cos(el) (larger:
 * nearer the viewer).
 * @typedef {{ el: number, side: boolean, label: string }} Camera
 */
/**
 * One geom as drawn: a disc (sphere) or a tube (capsule, cylinder) between two points, in view
 * coordinates, with its radius, depth, colour and whether it touches the ground.
 * `gx, gy`: its ends on the floor (its shadow); `touch1, touch2`: whether each end touches it.
 * @typedef {{ tube: boolean, X1: number, Y1: number, X2: number, Y2: number, r: number, D: number,
 *   rgb: number[], gx1: number, gy1: number, gx2: number, gy2: number, touch1: boolean, touch2: boolean }} Shape
 */
/** View coordinates → CSS px of one lane or panel. @typedef {{ s: number, px: (X: number) => number, py: (Y: number) => number, content: Rect }} Lane */
/**
 * Where a lane or panel was drawn, for the tests (window.mpopi.robots()): its rectangle, the
 * part between its label strips, and the boxes of the robot's bodies and of its drawn cloud.
 * @typedef {{ side: string, panel: number|null, lane: Rect, content: Rect, robot: Rect|null, cloud: Rect|null }} RobotBox
 */

const GEOM = { PLANE: 0, SPHERE: 2, CAPSULE: 3, ELLIPSOID: 4, CYLINDER: 5, BOX: 6 };
/** How each robot is seen (others: from 50° above). */
const CAMERAS = /** @type {Record<string, number>} */ ({ 'half-cheetah': 0, ant: 50 });
const HEAD = 34;         // px of a lane's top label strip (two lines)
const LINE = 20;         // px of one line of its bottom strip (the HUD line, the weight-rank key)
const WIDE = 500;        // px: a lane at least this wide has the HUD line and the key on one line
const RAMP = 150;        // px of the weight-rank key
const PAD = 4;           // px between the strips and what the camera fits
const SIDE_PAD = 10;     // px at a lane's left and right edges
const LABELS = 14;       // px at the bottom for the distance labels
const MIN_W = 2.5;       // m: a lane shows at least this much ground across
const MIN_H = 0.5;       // m: and this much height
const CONTACT = 0.02;    // m: a body end this close to the floor touches it (a planted foot)
const TRAIL_S = 2;       // s of the torso's trail drawn
const ZOOM_IN = 1.3;     // zoom in only when the content would fit this many times larger
const SKY = '#161b22';
const EARTH = '#2b2419';
const GRID = '#3a3a2c';
const TICK = '#8b949e';

/** @param {string} env @returns {Camera} */
function cameraOf(env) {
  const deg = CAMERAS[env] ?? 50;
  return { el: (deg * Math.PI) / 180, side: deg === 0, label: deg === 0 ? 'seen from the side' : `seen from ${deg}° above` };
}

/** @param {Camera} cam @param {number} y @param {number} z */
const viewY = (cam, y, z) => y * Math.sin(cam.el) + z * Math.cos(cam.el);
/** @param {Camera} cam @param {number} y @param {number} z */
const depth = (cam, y, z) => z * Math.sin(cam.el) - y * Math.cos(cam.el);

/** @param {Box} b @param {number} X @param {number} Y @param {number} [r] */
function grow(b, X, Y, r = 0) {
  if (!Number.isFinite(X) || !Number.isFinite(Y)) return;
  b.x0 = Math.min(b.x0, X - r); b.x1 = Math.max(b.x1, X + r);
  b.y0 = Math.min(b.y0, Y - r); b.y1 = Math.max(b.y1, Y + r);
}
/** @returns {Box} */
const emptyBox = () => ({ x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity });
/** @param {Box} b */
const isEmpty = (b) => !(b.x1 >= b.x0 && b.y1 >= b.y0);

/** The robot's geoms as drawn by `cam`, farthest first: a capsule or cylinder is the stroke of
 *  its axis (± half-length along the geom's z) with round ends of its radius, exactly its
 *  orthographic outline; a sphere (and, approximately, an ellipsoid or box) a disc.
 *  @param {{ info: { geoms?: Geoms }, bodies?: Float32Array }} side @param {Camera} cam @returns {Shape[]} */
export function robotShapes(side, cam) {
  const g = side.info.geoms, b = side.bodies;
  if (!g || !b || b.length < 12 * g.ngeom) return [];
  /** @type {Shape[]} */
  const out = [];
  let dmin = Infinity, dmax = -Infinity;
  for (let i = 0; i < g.ngeom; i++) {
    const type = g.type[i];
    if (type === GEOM.PLANE) continue;
    const o = 12 * i, x = b[o], y = b[o + 1], z = b[o + 2];
    const tube = type === GEOM.CAPSULE || type === GEOM.CYLINDER;
    const size = [g.size[3 * i], g.size[3 * i + 1], g.size[3 * i + 2]];
    const r = tube || type === GEOM.SPHERE ? size[0] : Math.max(...size);
    const hl = tube ? size[1] : 0;
    // The geom's local z axis is the third column of its row-major rotation.
    const ax = b[o + 3 + 2] * hl, ay = b[o + 3 + 5] * hl, az = b[o + 3 + 8] * hl;
    const D = depth(cam, y, z);
    dmin = Math.min(dmin, D); dmax = Math.max(dmax, D);
    const back = g.back ? g.back[i] === 1 : false;
    const rgb = [0, 1, 2].map((c) => g.rgba[4 * i + c]).map((v) => (back ? v * 0.68 : v));
    out.push({
      tube, r, D, rgb,
      X1: x - ax, Y1: viewY(cam, y - ay, z - az), X2: x + ax, Y2: viewY(cam, y + ay, z + az),
      gx1: x - ax, gy1: viewY(cam, y - ay, 0), gx2: x + ax, gy2: viewY(cam, y + ay, 0),
      touch1: z - az - r < CONTACT, touch2: z + az - r < CONTACT,
    });
  }
  // Near bodies bright, far ones dimmer (Ant's legs on the far side of its torso).
  const span = dmax - dmin;
  for (const s of out) {
    const f = span > 0.05 ? 0.62 + (0.38 * (s.D - dmin)) / span : 1;
    s.rgb = s.rgb.map((v) => v * f);
  }
  out.sort((p, q) => p.D - q.D);
  return out;
}

/** The torso's position: the first geom of the root body (HalfCheetah's torso capsule, Ant's
 *  sphere), else qpos. @param {SceneSide} side @returns {[number, number, number]} */
function torsoOf(side) {
  const g = side.info.geoms, b = side.bodies;
  if (g && b && g.limb) {
    for (let i = 0; i < g.ngeom; i++) if (g.type[i] !== GEOM.PLANE && g.limb[i] < 0) return [b[12 * i], b[12 * i + 1], b[12 * i + 2]];
  }
  return [side.state && side.state.length ? side.state[0] : 0, 0, 0];
}

// --- the torso's trail ---------------------------------------------------------------------

/** Per race side: the torso positions of the frames drawn so far (x, y, z each), reset when the
 *  side gets a new controller. @type {Map<string, { info: object, last: Float32Array|undefined, pts: number[] }>} */
const trails = new Map();

/** The trail of a side's torso, extended by its latest frame. @param {SceneSide} side */
function trailOf(side) {
  if (side.twinOf) return trails.get(side.twinOf)?.pts ?? []; // the comparison's copy: its side's trail
  let t = trails.get(side.id);
  if (!t || t.info !== side.info) { t = { info: side.info, last: undefined, pts: [] }; trails.set(side.id, t); }
  if (side.bodies && side.bodies !== t.last) {
    t.last = side.bodies;
    const p = torsoOf(side);
    const n = t.pts.length;
    // A jump back (a new episode in the same controller) starts the trail again.
    if (n && p[0] < t.pts[n - 3] - 1) t.pts = [];
    t.pts.push(...p);
    const keep = 3 * Math.ceil(TRAIL_S / Math.max(0.01, side.info.control_period_s));
    if (t.pts.length > keep) t.pts = t.pts.slice(t.pts.length - keep);
  }
  return t.pts;
}

// --- fitting the camera --------------------------------------------------------------------

/** The lane's parts: its label strips and the rectangle between them the camera fills.
 *  @param {Rect} lane @param {number} head @param {number} foot */
function contentOf(lane, head, foot) {
  return { x: lane.x, y: lane.y + head, w: lane.w, h: Math.max(20, lane.h - head - foot) };
}

/** The box (view coordinates) of what a lane must show: the robot (and, seen from above, its
 *  shadow), the shown batches' clouds, the plan, the proposal mean, and the ground under the
 *  torso (the trail behind it may leave the lane). @param {SceneSide} side @param {Camera} cam @param {Iteration[]} its the batches drawn */
function contentBox(side, cam, its) {
  const box = emptyBox();
  for (const s of robotShapes(side, cam)) {
    grow(box, s.X1, s.Y1, s.r); grow(box, s.X2, s.Y2, s.r);
    if (!cam.side) { grow(box, s.gx1, s.gy1, s.r); grow(box, s.gx2, s.gy2, s.r); }
  }
  const tl = side.info.trace_len;
  /** @param {ArrayLike<number>|null|undefined} a */
  const addPath = (a) => { if (a) for (let k = 0; k + 2 < a.length; k += tl) grow(box, a[k], viewY(cam, a[k + 1], a[k + 2])); };
  for (const it of its) addPath(it.traces), addPath(it.mean);
  addPath(side.planned);
  const [tx] = torsoOf(side);
  if (cam.side) grow(box, tx, 0); // the ground under the robot
  if (isEmpty(box)) grow(box, tx, 0, 1);
  return box;
}

/** The part of a lane's content the camera fills: all but a margin, and the strip at the bottom
 *  that holds the distance labels. @param {Rect} content */
function fitArea(content) { return { w: content.w - 2 * SIDE_PAD, h: content.h - 2 * PAD - LABELS }; }

/** px per metre that fits `box` into `fit` (w, h in px). @param {Box} box @param {{ w: number, h: number }} fit */
function fitScale(box, fit) {
  return Math.min(fit.w / Math.max(MIN_W, box.x1 - box.x0), fit.h / Math.max(MIN_H, box.y1 - box.y0));
}

/** The scale of a group of lanes, kept from one frame to the next: it shrinks at once when the
 *  content needs it, and grows only when the content would fit ZOOM_IN times larger (so a
 *  racing robot's lanes do not pulse with every new cloud). @type {Map<string, number>} */
const scales = new Map();
/** @param {string} key @param {number} target @param {boolean} snap */
function keptScale(key, target, snap) {
  const now = scales.get(key);
  const s = snap || now == null || target < now || target > ZOOM_IN * now ? target : now;
  scales.set(key, s);
  return s;
}

/** The world → px map of a lane at scale `s`: the torso a third of the way across when the
 *  content allows, else as near to it as keeps the content whole; seen from the side the
 *  ground sits at the bottom (the distance labels under it), from above the content centred.
 *  @param {Rect} content @param {Box} box @param {number} s @param {number} torsoX @param {Camera} cam @returns {Lane} */
function laneMap(content, box, s, torsoX, cam) {
  const { w: fw, h: fh } = fitArea(content);
  const hw = fw / (2 * s), hh = fh / (2 * s);
  const clamp = (/** @type {number} */ v, /** @type {number} */ lo, /** @type {number} */ hi) => (lo > hi ? (lo + hi) / 2 : Math.max(lo, Math.min(hi, v)));
  const cx = clamp(torsoX + hw / 3, box.x1 - hw, box.x0 + hw);
  const cy = cam.side ? clamp(box.y0 + hh, box.y1 - hh, box.y0 + hh) : clamp((box.y0 + box.y1) / 2, box.y1 - hh, box.y0 + hh);
  const ox = content.x + SIDE_PAD + fw / 2, oy = content.y + PAD + fh / 2;
  return { s, px: (X) => ox + (X - cx) * s, py: (Y) => oy - (Y - cy) * s, content };
}

// --- drawing -------------------------------------------------------------------------------

/** Distance between labelled ground marks (m) at `s` px per metre. @param {number} s */
const markStep = (s) => (s >= 45 ? 1 : s >= 22 ? 2 : 5);

/** The ground: seen from the side a line with marks every half metre (labelled in whole metres),
 *  earth below; from above a grid on the floor, labelled along the lane's bottom.
 *  @param {CanvasRenderingContext2D} ctx @param {Rect} lane @param {Lane} v @param {Camera} cam */
function drawGround(ctx, lane, v, cam) {
  const step = markStep(v.s);
  const X0 = (lane.x - v.px(0)) / v.s, X1 = (lane.x + lane.w - v.px(0)) / v.s; // visible x range (m)
  ctx.font = `10px ${FONT}`;
  ctx.textAlign = 'center';
  /** A distance label centred at X, unless it would cross the lane's edge. @param {string} text @param {number} X @param {number} y */
  const label = (text, X, y) => {
    const half = ctx.measureText(text).width / 2;
    if (X - half < lane.x + 2 || X + half > lane.x + lane.w - 2) return;
    ctx.fillStyle = TICK;
    ctx.fillText(text, X, y);
  };
  if (cam.side) {
    const G = v.py(0);
    ctx.fillStyle = SKY; ctx.fillRect(lane.x, lane.y, lane.w, G - lane.y);
    ctx.fillStyle = EARTH; ctx.fillRect(lane.x, G, lane.w, lane.y + lane.h - G);
    ctx.strokeStyle = '#c9b38a'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(lane.x, G); ctx.lineTo(lane.x + lane.w, G); ctx.stroke();
    for (let x = Math.floor(X0 * 2) / 2; x <= X1; x += 0.5) {
      const X = v.px(x), whole = Math.abs(x / step - Math.round(x / step)) < 1e-9;
      ctx.strokeStyle = TICK; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(X, G); ctx.lineTo(X, G + (whole ? 6 : 3)); ctx.stroke();
      if (whole) label(`${Math.round(x)} m`, X, G + 15);
    }
  } else {
    ctx.fillStyle = EARTH; ctx.fillRect(lane.x, lane.y, lane.w, lane.h);
    const sin = Math.sin(cam.el);
    const Y0 = (v.py(0) - (lane.y + lane.h)) / (v.s * sin), Y1 = (v.py(0) - lane.y) / (v.s * sin); // visible y range
    const fine = step / 2;
    ctx.lineWidth = 1;
    for (let x = Math.floor(X0 / fine) * fine; x <= X1; x += fine) {
      const X = v.px(x);
      ctx.strokeStyle = Math.abs(x / step - Math.round(x / step)) < 1e-9 ? '#4a4a36' : GRID;
      ctx.beginPath(); ctx.moveTo(X, lane.y); ctx.lineTo(X, lane.y + lane.h); ctx.stroke();
    }
    for (let y = Math.floor(Y0 / fine) * fine; y <= Y1; y += fine) {
      const Y = v.py(y * sin);
      ctx.strokeStyle = Math.abs(y) < 1e-9 ? '#6b6244' : Math.abs(y / step - Math.round(y / step)) < 1e-9 ? '#4a4a36' : GRID;
      ctx.beginPath(); ctx.moveTo(lane.x, Y); ctx.lineTo(lane.x + lane.w, Y); ctx.stroke();
    }
    ctx.fillStyle = TICK;
    const by = v.content.y + v.content.h - PAD - 2;
    for (let x = Math.ceil(X0 / step) * step; x <= X1; x += step) label(`x ${Math.round(x)} m`, v.px(x), by);
  }
  ctx.textAlign = 'left';
}

/** @param {number[]} rgb @param {number} [lift] */
const css = (rgb, lift = 0) => `rgb(${rgb.map((c) => Math.round(255 * Math.min(1, c + (1 - c) * lift))).join(',')})`;

/** The robot: every geom farthest first, each outlined dark, filled in the model's colour (the
 *  limbs attached behind the torso darker, far bodies dimmer) with a highlight along its top;
 *  seen from above, their shadows on the floor first. Returns the bodies' box in px.
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Lane} v @param {Camera} cam @returns {Rect|null} */
function drawBodies(ctx, side, v, cam) {
  const shapes = robotShapes(side, cam);
  if (!shapes.length) return null;
  ctx.lineCap = 'round';
  if (!cam.side) {
    ctx.strokeStyle = ctx.fillStyle = 'rgba(0,0,0,0.38)';
    for (const s of shapes) {
      ctx.lineWidth = 2 * s.r * v.s;
      ctx.beginPath();
      if (s.tube) { ctx.moveTo(v.px(s.gx1), v.py(s.gy1)); ctx.lineTo(v.px(s.gx2), v.py(s.gy2)); ctx.stroke(); }
      else { ctx.ellipse(v.px(s.gx1), v.py(s.gy1), s.r * v.s, s.r * v.s * Math.sin(cam.el), 0, 0, 2 * Math.PI); ctx.fill(); }
    }
  }
  // Where a foot is planted, a light mark on the floor under it.
  ctx.fillStyle = 'rgba(242,228,190,0.8)';
  for (const s of shapes) {
    for (const [touch, gx, gy] of /** @type {[boolean, number, number][]} */ ([[s.touch1, s.gx1, s.gy1], [s.touch2 && s.tube, s.gx2, s.gy2]])) {
      if (!touch) continue;
      ctx.beginPath();
      ctx.ellipse(v.px(gx), v.py(gy), 1.4 * s.r * v.s + 2, Math.max(2, 1.4 * s.r * v.s * Math.sin(cam.el) + 1), 0, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  const box = emptyBox();
  for (const s of shapes) {
    const x1 = v.px(s.X1), y1 = v.py(s.Y1), x2 = v.px(s.X2), y2 = v.py(s.Y2), R = s.r * v.s;
    grow(box, x1, y1, R); grow(box, x2, y2, R);
    // The highlight sits on the side of the body that faces up the screen (the light).
    const len = Math.hypot(x2 - x1, y2 - y1);
    let nx = len > 1e-6 ? -(y2 - y1) / len : 0, ny = len > 1e-6 ? (x2 - x1) / len : -1;
    if (ny > 0) { nx = -nx; ny = -ny; }
    for (const [colour, width, off] of /** @type {[string, number, number][]} */ ([['#0b0e12', 2 * R + 3, 0], [css(s.rgb), 2 * R, 0], [css(s.rgb, 0.45), 0.7 * R, 0.4 * R]])) {
      ctx.strokeStyle = ctx.fillStyle = colour;
      ctx.lineWidth = Math.max(1, width);
      ctx.beginPath();
      if (s.tube) { ctx.moveTo(x1 + nx * off, y1 + ny * off); ctx.lineTo(x2 + nx * off, y2 + ny * off); ctx.stroke(); }
      else { ctx.arc(x1 - 0.3 * off, y1 - off, Math.max(0.5, width / 2), 0, 2 * Math.PI); ctx.fill(); }
    }
  }
  ctx.lineCap = 'butt';
  return { x: box.x0, y: box.y0, w: box.x1 - box.x0, h: box.y1 - box.y0 };
}

/** @param {CanvasRenderingContext2D} ctx @param {ArrayLike<number>} arr @param {number} at @param {number} T @param {number} tl @param {Lane} v @param {Camera} cam */
function pathTo(ctx, arr, at, T, tl, v, cam) {
  for (let t = 0; t < T; t++) {
    const k = at + t * tl;
    const X = v.px(arr[k]), Y = v.py(viewY(cam, arr[k + 1], arr[k + 2]));
    if (t) ctx.lineTo(X, Y); else ctx.moveTo(X, Y);
  }
}

/** One batch's torso paths, bucketed by weight rank (what the AIS step chose bold while
 *  inspecting), and the proposal mean dashed. Returns the cloud's box in px.
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Iteration|null} it @param {Lane} v @param {Camera} cam @param {boolean} faint @returns {Rect|null} */
function drawCloud(ctx, side, it, v, cam, faint) {
  if (!it || !it.traces || it.kept === 0) return null;
  const tl = side.info.trace_len, per = it.traces.length / it.kept, T = per / tl;
  const highlight = faint || (side.inspecting && !it.final && it.selected > 0);
  /** @type {number[][]} */
  const groups = [];
  for (let j = 0; j < it.kept; j++) {
    const g = rankBucket(it.info[j * INFO_STRIDE]) * 2 + (highlight && it.info[j * INFO_STRIDE + 2] > 0 ? 1 : 0);
    (groups[g] ||= []).push(j);
  }
  ctx.lineJoin = 'round';
  for (const pass of [0, 1]) {
    for (let c = 0; c < RDYLGN.length; c++) {
      const list = groups[c * 2 + pass];
      if (!list) continue;
      ctx.strokeStyle = RDYLGN[c];
      ctx.globalAlpha = !highlight ? 0.6 : pass ? 0.95 : 0.3;
      ctx.lineWidth = !highlight ? 1.1 : pass ? 1.7 : 0.9;
      ctx.beginPath();
      for (const j of list) pathTo(ctx, it.traces, j * per, T, tl, v, cam);
      ctx.stroke();
    }
  }
  ctx.globalAlpha = 1;
  if (side.inspecting && it.mean && it.mean.length >= tl) {
    ctx.setLineDash([4, 3]); ctx.lineWidth = 1.6; ctx.strokeStyle = '#ffffff';
    ctx.beginPath(); pathTo(ctx, it.mean, 0, it.mean.length / tl, tl, v, cam); ctx.stroke();
    ctx.setLineDash([]);
  }
  const box = emptyBox();
  for (let k = 0; k + 2 < it.traces.length; k += tl) grow(box, v.px(it.traces[k]), v.py(viewY(cam, it.traces[k + 1], it.traces[k + 2])));
  return isEmpty(box) ? null : { x: box.x0, y: box.y0, w: box.x1 - box.x0, h: box.y1 - box.y0 };
}

/** The plan, bold in the side's colour (thinner in the small multiples, so the final batch's
 *  cloud shows around it). @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Lane} v @param {Camera} cam */
function drawPlan(ctx, side, v, cam, thin = false) {
  const p = side.planned, tl = side.info.trace_len;
  if (!p || !p.length) return;
  ctx.lineCap = 'round'; ctx.lineJoin = 'round';
  for (const [colour, width] of /** @type {[string, number][]} */ ([['rgba(0,0,0,0.8)', thin ? 3.2 : 4.5], [side.color, thin ? 1.6 : 2.5]])) {
    ctx.strokeStyle = colour; ctx.lineWidth = width;
    ctx.beginPath(); pathTo(ctx, p, 0, p.length / tl, tl, v, cam); ctx.stroke();
  }
  ctx.lineCap = 'butt';
}

/** The torso's trail of the last TRAIL_S seconds, fading out (seen from above: on the floor).
 *  @param {CanvasRenderingContext2D} ctx @param {number[]} trail @param {string} colour @param {Lane} v @param {Camera} cam */
function drawTrail(ctx, trail, colour, v, cam) {
  const n = trail.length / 3;
  if (n < 2) return;
  ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.lineCap = 'round';
  for (let i = 1; i < n; i++) {
    ctx.globalAlpha = 0.12 + (0.5 * i) / n;
    ctx.beginPath();
    ctx.moveTo(v.px(trail[3 * i - 3]), v.py(viewY(cam, trail[3 * i - 2], cam.side ? trail[3 * i - 1] : 0)));
    ctx.lineTo(v.px(trail[3 * i]), v.py(viewY(cam, trail[3 * i + 1], cam.side ? trail[3 * i + 2] : 0)));
    ctx.stroke();
  }
  ctx.globalAlpha = 1; ctx.lineCap = 'butt';
}

/** The mode badge: a live plan in this tab, or a replay of a native run; the longest of its
 *  wordings that fits `room` px. @param {SceneSide} side @param {CanvasRenderingContext2D} ctx @param {number} room */
function badgeOf(side, ctx, room) {
  const replay = side.info.replay;
  const texts = replay
    ? [`REPLAY of a native run (MuJoCo ${replay.mujoco}), seed ${replay.seed}`, `REPLAY · MuJoCo ${replay.mujoco} · seed ${replay.seed}`, 'REPLAY']
    : ['LIVE: planned in this tab (MuJoCo 3.3.8 wasm)', 'LIVE · MuJoCo 3.3.8 wasm', 'LIVE'];
  ctx.font = `600 11px ${FONT}`;
  const text = texts.find((t) => ctx.measureText(t).width + 14 <= room) ?? texts[texts.length - 1];
  return { text, w: ctx.measureText(text).width + 14, colour: replay ? 'rgba(210,153,34,0.92)' : 'rgba(46,160,67,0.92)' };
}

/** A lane's top strip: name and budget, the batch line, the mode badge and the torso's x (on
 *  the strip, never on the robot or its cloud). @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Rect} lane */
function drawHead(ctx, side, lane) {
  const { x, y, w } = lane;
  ctx.fillStyle = 'rgba(13,17,23,0.92)';
  ctx.fillRect(x, y, w, HEAD);
  const badge = badgeOf(side, ctx, Math.max(60, w * 0.46));
  ctx.fillStyle = badge.colour;
  ctx.fillRect(x + w - badge.w - 8, y + 3, badge.w, 15);
  ctx.fillStyle = '#0d1117';
  ctx.fillText(badge.text, x + w - badge.w - 1, y + 14);
  ctx.fillStyle = side.color;
  ctx.font = `700 13px ${FONT}`;
  ctx.fillText(fitPhrases(ctx, `${side.name}  ${side.detail || ''}`, w - badge.w - 30, false), x + 10, y + 15);
  ctx.font = `11px ${FONT}`;
  const [tx] = torsoOf(side);
  const right = `torso x = ${tx.toFixed(2)} m`;
  const rw = ctx.measureText(right).width;
  ctx.fillStyle = THEME.muted; ctx.textAlign = 'right';
  ctx.fillText(right, x + w - 8, y + 29);
  ctx.textAlign = 'left';
  ctx.fillStyle = THEME.text;
  ctx.fillText(fitPhrases(ctx, side.iterLabel || '', w - rw - 30, true), x + 10, y + 29);
}

/** The height of a lane's bottom strip: one line, or in a narrow lane two when the weight-rank
 *  key (not for a replay: it draws no samples) does not fit beside the HUD line.
 *  @param {SceneSide} side @param {number} w */
function footOf(side, w) { return side.info.replay || w >= WIDE ? LINE : 2 * LINE - 4; }

/** A lane's bottom strip: the HUD line, the weight-rank key (live only), how the robot is seen
 *  (where there is room) and the frame rate on the last lane. @param {CanvasRenderingContext2D} ctx
 *  @param {SceneSide} side @param {Rect} lane @param {number} foot @param {Scene} scene @param {Camera} cam @returns {HudRect} */
function drawFoot(ctx, side, lane, foot, scene, cam) {
  const { x, y, w, h } = lane;
  const top = y + h - foot;
  ctx.fillStyle = 'rgba(13,17,23,0.92)';
  ctx.fillRect(x, top, w, foot);
  const last = scene.fps != null && side.id === scene.sides[scene.sides.length - 1].id;
  const ramp = !side.info.replay;
  const oneLine = foot === LINE;
  // On one line the HUD line leaves room for the key (and the frame rate) at the right.
  const room = w - 20 - (oneLine && ramp ? RAMP + 12 : 0) - (last ? 46 : 0);
  ctx.fillStyle = side.busy ? THEME.busy : THEME.text;
  ctx.font = `11px ${MONO}`;
  const hud = side.hudLine || '';
  // Narrow lanes (a phone) drop whole phrases from the end (a replay's digest first) before any
  // phrase is cut.
  const shown = fitPhrases(ctx, hud, room, false);
  ctx.fillText(shown, x + 10, top + 14);
  // How to read the robot, where the line leaves room for it.
  const key = `${cam.label} · back legs darker`;
  const used = ctx.measureText(shown).width;
  ctx.font = `10px ${FONT}`;
  const kw = ctx.measureText(key).width;
  if (used + kw + 30 <= room) { ctx.fillStyle = THEME.muted; ctx.fillText(key, x + 10 + room - kw, top + 14); }
  if (ramp) drawRamp(ctx, oneLine ? x + w - RAMP - 10 - (last ? 46 : 0) : x + 10, oneLine ? top + 6 : top + LINE, Math.min(RAMP, w - 20));
  if (last) {
    ctx.fillStyle = THEME.muted; ctx.textAlign = 'right'; ctx.font = `10px ${FONT}`;
    ctx.fillText(`${scene.fps.toFixed(0)} fps`, x + w - 10, y + h - 6);
    ctx.textAlign = 'left';
  }
  // Whole: no phrase cut (a phrase dropped on a narrow lane still leaves every shown one whole);
  // the text drawn, for the tests.
  return { x, y, w, h, full: !shown.endsWith('…'), text: shown };
}

/** Draws a MuJoCo scene (scene.multiples: every AIS iteration of one side in a grid); returns
 *  where each lane's robot and cloud went (the renderer keeps them for the tests).
 *  @param {Surface} r @param {Scene} scene @returns {RobotBox[]} */
export function drawMujocoScene(r, scene) {
  const ctx = r.ctx;
  r.setScreen();
  if (scene.multiples) return drawMultiples(r, scene.multiples, scene);
  const n = Math.max(1, scene.sides.length);
  const ph = r.h / n;
  const cam = cameraOf(scene.world.name);
  const lanes = scene.sides.map((side, i) => {
    const lane = { x: 0, y: i * ph, w: r.w, h: ph };
    const foot = footOf(side, lane.w);
    const content = contentOf(lane, HEAD, foot);
    const trail = trailOf(side);
    const its = side.showSamples && side.iteration ? [side.iteration] : [];
    const box = contentBox(side, cam, its);
    return { side, lane, foot, content, trail, box, target: fitScale(box, fitArea(content)) };
  });
  // One scale for both lanes, so that A's and B's clouds compare.
  const s = keptScale(`lanes:${scene.world.name}:${n}:${r.w}x${r.h}`, Math.min(...lanes.map((l) => l.target)), scene.sides.some((x) => x.snapCamera));
  /** @type {RobotBox[]} */
  const boxes = [];
  for (const { side, lane, foot, content, trail, box } of lanes) {
    const v = laneMap(content, box, s, torsoOf(side)[0], cam);
    ctx.save();
    ctx.beginPath(); ctx.rect(lane.x, lane.y, lane.w, lane.h); ctx.clip();
    drawGround(ctx, lane, v, cam);
    drawTrail(ctx, trail, side.color, v, cam);
    const cloud = side.showSamples ? drawCloud(ctx, side, side.iteration, v, cam, false) : null;
    drawPlan(ctx, side, v, cam);
    const robot = drawBodies(ctx, side, v, cam);
    drawHead(ctx, side, lane);
    r.hud[side.id] = drawFoot(ctx, side, lane, foot, scene, cam);
    ctx.restore();
    boxes.push({ side: side.id, panel: null, lane, content, robot, cloud });
  }
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 2;
  for (let i = 1; i < n; i++) { ctx.beginPath(); ctx.moveTo(0, i * ph); ctx.lineTo(r.w, i * ph); ctx.stroke(); }
  return boxes;
}

/** The paper's Fig. 1 for a robot: one panel per AIS batch of the inspected step, one camera
 *  that fits the robot and every batch's cloud, so the batches compare at one scale.
 *  @param {Surface} r @param {Multiples} m @param {Scene} scene @returns {RobotBox[]} */
function drawMultiples(r, m, scene) {
  const ctx = r.ctx, its = m.iterations, n = its.length, side = m.side;
  const cam = cameraOf(scene.world.name);
  const title = 44, gap = 6, head = 34;
  const cols = Math.ceil(Math.sqrt(n * r.w / Math.max(1, r.h) / 2)) || 1;
  const rows = Math.ceil(n / cols);
  const pw = (r.w - (cols + 1) * gap) / cols, ph = (r.h - title - (rows + 1) * gap) / rows;
  // Bold: what the method's AIS step chose.
  const chosen = chosenNoun(side.info.method);
  ctx.fillStyle = side.color;
  ctx.font = `700 13px ${FONT}`;
  ctx.fillText(fitText(ctx, `${side.name}: every AIS batch of step ${m.step}, one camera`, r.w - 20), 10, 18);
  ctx.fillStyle = THEME.muted;
  ctx.font = `11px ${FONT}`;
  const bold = chosen ? `, ${chosen} bold` : '';
  const keys = [`torso paths by weight rank (red low → green high)${bold}, proposal mean dashed, the plan in the final batch · ${cam.label}`,
    `torso paths by weight rank${bold}, proposal mean dashed, the plan in the final batch`, `by weight rank${bold}, mean dashed, plan in the final batch`];
  ctx.fillText(fitText(ctx, keys.find((k) => ctx.measureText(k).width <= r.w - 20) ?? keys[keys.length - 1], r.w - 20), 10, 36);
  const panel0 = { x: 0, y: 0, w: pw, h: ph };
  const content0 = contentOf(panel0, head, 0);
  const fit = fitArea(content0);
  const trail = trailOf(side);
  const box = contentBox(side, cam, its);
  const s = keptScale(`multiples:${scene.world.name}:${n}:${r.w}x${r.h}`, fitScale(box, fit), side.snapCamera);
  /** @type {RobotBox[]} */
  const boxes = [];
  its.forEach((it, i) => {
    const lane = { x: gap + (i % cols) * (pw + gap), y: title + gap + Math.floor(i / cols) * (ph + gap), w: pw, h: ph };
    const content = contentOf(lane, head, 0);
    const v = laneMap(content, box, s, torsoOf(side)[0], cam);
    const panel = { ...side, iteration: it, inspecting: true };
    ctx.save();
    ctx.beginPath(); ctx.rect(lane.x, lane.y, lane.w, lane.h); ctx.clip();
    drawGround(ctx, lane, v, cam);
    drawTrail(ctx, trail, side.color, v, cam);
    const cloud = drawCloud(ctx, panel, it, v, cam, true);
    if (it.final) drawPlan(ctx, side, v, cam, true);
    const robot = drawBodies(ctx, side, v, cam);
    ctx.fillStyle = 'rgba(13,17,23,0.92)';
    ctx.fillRect(lane.x, lane.y, pw, head);
    ctx.fillStyle = side.color;
    ctx.font = `700 12px ${FONT}`;
    ctx.fillText(fitText(ctx, `ℓ = ${i}${it.final ? ' · final batch → plan' : ''}`, pw - 16), lane.x + 8, lane.y + 14);
    ctx.fillStyle = THEME.text;
    ctx.font = `11px ${FONT}`;
    ctx.fillText(fitText(ctx, `ESS ${it.ess.toFixed(1)} of ${it.samples}${it.selected && chosen ? ` · ${it.selected} ${chosen}` : ''}`, pw - 16), lane.x + 8, lane.y + 28);
    if (i === m.shown) { ctx.strokeStyle = side.color; ctx.lineWidth = 3; ctx.strokeRect(lane.x + 1.5, lane.y + 1.5, pw - 3, ph - 3); }
    ctx.restore();
    boxes.push({ side: side.id, panel: i, lane, content, robot, cloud });
  });
  return boxes;
}
