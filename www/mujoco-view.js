// @ts-check
// The side view of the MuJoCo robots (HalfCheetah, Ant): one lane per side, stacked, at one
// common scale. Each lane draws the ground (ticks every 0.5 m), the robot's bodies from MuJoCo's
// geom poses (the worker runs mj_kinematics on the frame's qpos: `frame.bodies`, ngeom × 12 =
// position, then the row-major rotation), each sampled future's torso path as the car's cloud
// (coloured by weight rank red → green, the plan bold) and a camera that follows the torso.
// SceneRenderer.draw (render.js) loads this module on the first scene of a world whose view is
// 'robot'.
import { THEME, RDYLGN, rankBucket, FONT, fitText, drawPanelLabel } from './draw-common.js';
import { INFO_STRIDE } from './protocol.js';
import { chosenNoun } from './texts.js';

/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Multiples} Multiples */
/** @typedef {import('./draw-common.js').Surface} Surface */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** A lane's world → screen map. @typedef {{ s: number, X: (x: number) => number, Y: (z: number) => number, ground: number, x0: number, y0: number, w: number, h: number, cx: number }} Lane */

const GEOM = { PLANE: 0, SPHERE: 2, CAPSULE: 3, ELLIPSOID: 4, CYLINDER: 5, BOX: 6 };
const VIEW_METRES = 4.5; // world width of a lane
const LEAD = 0.32;     // the torso sits this far across a lane (the futures run ahead of it)
const GROUND = '#3b3226';
const TICK = '#8b949e';

const VIEW_HEIGHT = 1.05; // least world height a lane shows above the ground (m)

/** A lane's world → screen map: camera at world x `cx`, `s` px per metre, `top` and `bottom`
 *  px taken by the lane's labels; `cz` m raises the camera (the ground moves down by as much).
 *  @param {number} x0 @param {number} y0 @param {number} w @param {number} h @param {number} cx @param {number} s
 *  @returns {Lane} */
function laneView(x0, y0, w, h, cx, s, top = 40, bottom = 44, cz = 0) {
  const ground = y0 + top + (h - top - bottom) * 0.78 + cz * s;
  const left = x0 + w * LEAD - cx * s;
  return { s, X: (x) => left + x * s, Y: (z) => ground - z * s, ground, x0, y0, w, h, cx };
}

/** How far the camera rises so the robot's highest point (from its geom poses) stays in view
 *  with 0.1 m to spare, in a lane showing `visible` m above the ground (a jump or a flip).
 *  @param {{ info: { geoms?: import('./protocol.js').Geoms }, bodies?: Float32Array }} side @param {number} visible */
export function cameraRise(side, visible) {
  const g = side.info.geoms, b = side.bodies;
  if (!g || !b || b.length < 12 * g.ngeom) return 0;
  let top = 0;
  for (let i = 0; i < g.ngeom; i++) {
    if (g.type[i] === GEOM.PLANE) continue;
    const reach = g.type[i] === GEOM.CAPSULE || g.type[i] === GEOM.CYLINDER ? Math.abs(b[12 * i + 3 + 8] * g.size[3 * i + 1]) : 0;
    top = Math.max(top, b[12 * i + 2] + reach + g.size[3 * i]);
  }
  return Math.max(0, top - (visible - 0.1));
}

/** The torso's x (qpos[0] of both robots: HalfCheetah's rootx slide, Ant's free joint). @param {SceneSide} side */
function torsoX(side) {
  return side.state && side.state.length ? side.state[0] : 0;
}

/** @param {CanvasRenderingContext2D} ctx @param {Lane} v */
function drawGround(ctx, v) {
  ctx.fillStyle = '#161b22';
  ctx.fillRect(v.x0, v.y0, v.w, v.ground - v.y0);
  ctx.fillStyle = GROUND;
  ctx.fillRect(v.x0, v.ground, v.w, v.y0 + v.h - v.ground);
  ctx.strokeStyle = '#c9b38a';
  ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(v.x0, v.ground); ctx.lineTo(v.x0 + v.w, v.ground); ctx.stroke();
  const first = Math.floor((v.cx - VIEW_METRES) * 2) / 2, last = v.cx + VIEW_METRES;
  ctx.font = `10px ${FONT}`;
  ctx.textAlign = 'center';
  for (let x = first; x <= last; x += 0.5) {
    const X = v.X(x);
    if (X < v.x0 - 20 || X > v.x0 + v.w + 20) continue;
    const whole = Math.abs(x - Math.round(x)) < 1e-9;
    ctx.strokeStyle = TICK;
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X, v.ground); ctx.lineTo(X, v.ground + (whole ? 9 : 5)); ctx.stroke();
    if (whole) { ctx.fillStyle = TICK; ctx.fillText(`${Math.round(x)} m`, X, v.ground + 20); }
  }
  ctx.textAlign = 'left';
}

/** The robot's geoms projected on the x–z plane (farthest from the camera, at larger y, first).
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Lane} v */
function drawBodies(ctx, side, v) {
  const g = side.info.geoms, b = side.bodies;
  if (!g || !b || b.length < 12 * g.ngeom) return;
  const order = [];
  for (let i = 0; i < g.ngeom; i++) if (g.type[i] !== GEOM.PLANE) order.push(i);
  order.sort((i, j) => b[12 * j + 1] - b[12 * i + 1]);
  ctx.lineCap = 'round';
  for (const pass of [0, 1]) {
    for (const i of order) {
      const o = 12 * i, x = b[o], z = b[o + 2];
      const r = g.size[3 * i];
      const rgb = `rgb(${[0, 1, 2].map((c) => Math.round(255 * g.rgba[4 * i + c])).join(',')})`;
      // A dark outline first, then the body in the model's colour.
      ctx.strokeStyle = pass ? rgb : '#0b0e12';
      ctx.fillStyle = pass ? rgb : '#0b0e12';
      const grow = pass ? 0 : 1.5;
      if (g.type[i] === GEOM.CAPSULE || g.type[i] === GEOM.CYLINDER) {
        const hl = g.size[3 * i + 1];
        const ax = b[o + 3 + 2] * hl, az = b[o + 3 + 8] * hl; // the geom's local z axis, scaled
        ctx.lineWidth = 2 * r * v.s + grow * 2;
        ctx.beginPath(); ctx.moveTo(v.X(x - ax), v.Y(z - az)); ctx.lineTo(v.X(x + ax), v.Y(z + az)); ctx.stroke();
      } else {
        ctx.beginPath(); ctx.arc(v.X(x), v.Y(z), r * v.s + grow, 0, 2 * Math.PI); ctx.fill();
      }
    }
  }
  ctx.lineCap = 'butt';
}

/** Torso paths (x, z of a T × trace_len trace) of one batch, bucketed by weight rank.
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Iteration|null} it @param {Lane} v @param {boolean} faint */
function drawCloud(ctx, side, it, v, faint) {
  if (!it || !it.traces || it.kept === 0) return;
  const tl = side.info.trace_len, per = it.traces.length / it.kept, T = per / tl;
  const highlight = faint || (side.inspecting && !it.final && it.selected > 0);
  /** @type {number[][]} */
  const groups = [];
  for (let j = 0; j < it.kept; j++) {
    const g = rankBucket(it.info[j * INFO_STRIDE]) * 2 + (highlight && it.info[j * INFO_STRIDE + 2] > 0 ? 1 : 0);
    (groups[g] ||= []).push(j);
  }
  for (const pass of [0, 1]) {
    for (let c = 0; c < RDYLGN.length; c++) {
      const list = groups[c * 2 + pass];
      if (!list) continue;
      ctx.strokeStyle = RDYLGN[c];
      ctx.globalAlpha = !highlight ? 0.55 : pass ? 0.95 : 0.22;
      ctx.lineWidth = !highlight ? 1 : pass ? 1.7 : 0.8;
      ctx.beginPath();
      for (const j of list) {
        const o = j * per;
        for (let t = 0; t < T; t++) {
          const X = v.X(it.traces[o + t * tl]), Y = v.Y(it.traces[o + t * tl + 2]);
          if (t) ctx.lineTo(X, Y); else ctx.moveTo(X, Y);
        }
      }
      ctx.stroke();
    }
  }
  ctx.globalAlpha = 1;
  if (side.inspecting && it.mean && it.mean.length >= tl) {
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1.6;
    ctx.strokeStyle = '#ffffff';
    path(ctx, it.mean, tl, v);
    ctx.stroke();
    ctx.setLineDash([]);
  }
}

/** @param {CanvasRenderingContext2D} ctx @param {Float32Array} arr @param {number} tl @param {Lane} v */
function path(ctx, arr, tl, v) {
  ctx.beginPath();
  for (let t = 0; t < arr.length / tl; t++) {
    const X = v.X(arr[t * tl]), Y = v.Y(arr[t * tl + 2]);
    if (t) ctx.lineTo(X, Y); else ctx.moveTo(X, Y);
  }
}

/** @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Lane} v */
function drawPlan(ctx, side, v) {
  const p = side.planned;
  if (!p || !p.length) return;
  ctx.lineCap = 'round'; ctx.lineJoin = 'round';
  ctx.strokeStyle = 'rgba(0,0,0,0.8)'; ctx.lineWidth = 4.5;
  path(ctx, p, side.info.trace_len, v); ctx.stroke();
  ctx.strokeStyle = side.color; ctx.lineWidth = 2.5;
  path(ctx, p, side.info.trace_len, v); ctx.stroke();
  ctx.lineCap = 'butt';
}

/** The mode tag in a lane's corner: a live plan in this tab, or a replay of a native run.
 *  @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {Lane} v */
function drawMode(ctx, side, v) {
  const replay = side.info.replay;
  const text = replay ? `REPLAY of a native run (MuJoCo ${replay.mujoco}), seed ${replay.seed}` : 'LIVE: planned in this tab (MuJoCo 3.3.8 wasm)';
  ctx.font = `600 11px ${FONT}`;
  const w = ctx.measureText(text).width + 14;
  const x = v.x0 + v.w - w - 8, y = v.y0 + 48;
  ctx.fillStyle = replay ? 'rgba(210,153,34,0.9)' : 'rgba(46,160,67,0.9)';
  ctx.fillRect(x, y, w, 18);
  ctx.fillStyle = '#0d1117';
  ctx.fillText(text, x + 7, y + 13);
  ctx.fillStyle = THEME.text;
  ctx.font = `11px ${FONT}`;
  ctx.fillText(`x = ${torsoX(side).toFixed(2)} m`, v.x0 + 10, v.y0 + 60);
}

/** Draws a MuJoCo scene (scene.multiples: every AIS iteration of one side in a grid). @param {Surface} r @param {Scene} scene */
export function drawMujocoScene(r, scene) {
  const ctx = r.ctx;
  r.setScreen();
  if (scene.multiples) { drawMultiples(r, scene.multiples); return; }
  const n = Math.max(1, scene.sides.length);
  const ph = r.h / n;
  const s = Math.min(r.w / VIEW_METRES, (0.78 * (ph - 84)) / VIEW_HEIGHT);
  scene.sides.forEach((side, i) => {
    const x0 = 0, y0 = i * ph;
    const v = laneView(x0, y0, r.w, ph, torsoX(side), s, 40, 44, cameraRise(side, (0.78 * (ph - 84)) / s));
    ctx.save();
    ctx.beginPath(); ctx.rect(x0, y0, r.w, ph); ctx.clip();
    drawGround(ctx, v);
    if (side.showSamples) drawCloud(ctx, side, side.iteration, v, false);
    drawPlan(ctx, side, v);
    drawBodies(ctx, side, v);
    r.hud[side.id] = drawPanelLabel(ctx, side, x0, y0, r.w, ph, scene);
    drawMode(ctx, side, v);
    ctx.restore();
  });
  ctx.strokeStyle = THEME.line; ctx.lineWidth = 2;
  for (let i = 1; i < n; i++) { ctx.beginPath(); ctx.moveTo(0, i * ph); ctx.lineTo(r.w, i * ph); ctx.stroke(); }
}

/** The paper's Fig. 1 for a robot: one panel per AIS batch of the inspected step, one camera.
 *  @param {Surface} r @param {Multiples} m */
function drawMultiples(r, m) {
  const ctx = r.ctx, its = m.iterations, n = its.length, side = m.side;
  const head = 40, gap = 6;
  const cols = Math.ceil(Math.sqrt(n * r.w / Math.max(1, r.h) / 2)) || 1;
  const rows = Math.ceil(n / cols);
  const pw = (r.w - (cols + 1) * gap) / cols, ph = (r.h - head - (rows + 1) * gap) / rows;
  const s = Math.min(pw / VIEW_METRES, (0.78 * (ph - 24 - 14)) / VIEW_HEIGHT);
  // Bold: what the method's AIS step chose.
  const chosen = chosenNoun(side.info.method);
  ctx.fillStyle = THEME.text;
  ctx.font = `700 13px ${FONT}`;
  ctx.fillText(fitText(ctx, `${side.name}: every AIS batch of step ${m.step} (samples by weight rank, ${chosen ? `${chosen} bold, ` : ''}proposal mean dashed)`, r.w - 20), 10, 24);
  its.forEach((it, i) => {
    const x0 = gap + (i % cols) * (pw + gap), y0 = head + gap + Math.floor(i / cols) * (ph + gap);
    const v = laneView(x0, y0, pw, ph, torsoX(side), s, 24, 14, cameraRise(side, (0.78 * (ph - 38)) / s));
    const panel = { ...side, iteration: it, inspecting: true };
    ctx.save();
    ctx.beginPath(); ctx.rect(x0, y0, pw, ph); ctx.clip();
    drawGround(ctx, v);
    drawCloud(ctx, panel, it, v, true);
    if (it.final) drawPlan(ctx, side, v);
    drawBodies(ctx, side, v);
    ctx.fillStyle = 'rgba(13,17,23,0.82)';
    ctx.fillRect(x0, y0, pw, 22);
    ctx.fillStyle = side.color;
    ctx.font = `700 12px ${FONT}`;
    ctx.fillText(fitText(ctx, `ℓ = ${i}${it.final ? ' · final batch → plan' : ''} · ESS ${it.ess.toFixed(1)} of ${it.samples}${it.selected && chosen ? ` · ${it.selected} ${chosen}` : ''}`, pw - 16), x0 + 8, y0 + 15);
    if (i === m.shown) { ctx.strokeStyle = side.color; ctx.lineWidth = 3; ctx.strokeRect(x0 + 1.5, y0 + 1.5, pw - 3, ph - 3); }
    ctx.restore();
  });
}
