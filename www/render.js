// @ts-check
// Drawing of the scene canvas: the track (or the MountainCar hill), every controller's sampled
// trajectories coloured by weight rank (RdYlGn, red = low weight, green = high, as the paper's
// Fig. 1), the proposal mean, the bold planned trajectory, the cars and a HUD. Which drawing a
// scene gets follows its world's view (core.js worlds()): 'track', 'hill', 'plane' (plane-view.js),
// 'cart-pole' (cart-pole-view.js) or 'robot' (mujoco-view.js, loaded on the first such scene); a view the page cannot draw yet shows its HUD
// and says so.
import { INFO_STRIDE } from './protocol.js';
import { THEME, RDYLGN, rankBucket, FONT, MONO, fitText, drawRamp, drawPanelLabel } from './draw-common.js';
import { chosenNoun } from './texts.js';
import { drawLensScene } from './lens-view.js';
import { drawCovarianceScene } from './covariance-view.js';
import { drawPlaneScene } from './plane-view.js';
import { drawCartPoleScene } from './cart-pole-view.js';

/** The live HUD line at its widest for steps under 10 s, under 100k rollouts/s and an ESS under
 *  10k (fmt's widest forms there): the HUD is sized for it, so its text holds still and uncut. */
const HUD_TEMPLATE = '0000 ms/step · 00.0k rollouts/s · ESS 00.0';

/** Where a car's number may go, around the car (px from its centre), in order of preference. */
const LABEL_SPOTS = [[8, -8], [8, 12], [-16, -8], [-16, 12], [8, -20], [-16, -20], [8, 24], [-16, 24]];

/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Multiples} Multiples */
/** @typedef {import('./draw-common.js').HudRect} HudRect */
/** @typedef {import('./step-facts.js').DrawnView} DrawnView */
/** A world → CSS px map of the track (`s` px per metre). @typedef {{ s: number, X: (x: number) => number, Y: (y: number) => number, ox: number, oy: number, minx: number, maxy: number }} TrackView */
/** One HUD line. @typedef {{ side?: string, color: string, bold?: boolean, mono?: boolean, text: string }} HudLine */
/** @typedef {[number, number]} Point */

/** @param {Point[]} pts */
function polygonArea(pts) {
  let a = 0;
  for (let i = 0, j = pts.length - 1; i < pts.length; j = i++) a += (pts[j][0] + pts[i][0]) * (pts[j][1] - pts[i][1]);
  return Math.abs(a / 2);
}

export class SceneRenderer {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = context2d(canvas);
    this.dpr = 1;
    this.w = 0;
    this.h = 0;
    /** @type {{ centre: Point[], outer: Point[], inner: Point[], half: number, bbox: { minx: number, maxx: number, miny: number, maxy: number }, start: [Point, Point], paths?: { outer: Path2D, inner: Path2D, centre: Path2D } } | null} */
    this.track = null;
    /** @type {(HTMLCanvasElement & { key?: string }) | null} */
    this.trackLayer = null;
    /** @type {Record<string, { x: number, y: number, s: number, moving: boolean }>} */
    this.cams = {};
    /** @type {{ width: number, height: number } | null} CSS size, kept by a ResizeObserver */
    this.css = null;
    /** A pixel ratio that overrides the screen's while exporting (exportPng), else null. @type {number|null} */
    this.fixedDpr = null;
    /** @type {Record<string, HudRect>} Where each side's HUD was last drawn (CSS px in the canvas);
     *  `full`: its lines were drawn without shortening; `room`: the widest live line would be too.
     *  Read by the page's layout test. */
    this.hud = {};
    /** @type {Record<string, DrawnView>} Where each side's futures were last drawn, for picking a sample. */
    this.views = {};
    /** @type {{ side: string, x: number, y: number, w: number, h: number }[]} Where the cars were last
     *  drawn (CSS px boxes), for the layout test: nothing may cover them. */
    this.carBoxes = [];
    /** @type {number[][]} Where this frame's car numbers went (text baseline-left, CSS px). */
    this.labelBoxes = [];
    /** @type {import('./mujoco-view.js').RobotBox[]} Where the robots and their clouds were last
     *  drawn (CSS px in the canvas), for the MuJoCo tests: inside their lanes, clear of the strips. */
    this.robotBoxes = [];
    /** @type {typeof import('./mujoco-view.js') | null} */
    this.mujocoView = null;
    /** @type {import('./plane-view.js').Valley | null} the 2-D lesson's valley (setValley) */
    this.valley = null;
    /** @type {import('./plane-view.js').PlanePanel[]} where the lesson's panels were last drawn, for clicks */
    this.planePanels = [];
    /** @type {import('./cart-pole-view.js').CartPoleGeometry | null} CartPole's limits (setCartPole) */
    this.cartPole = null;
    /** @type {import('./cart-pole-view.js').PolePanel[]} where CartPole's futures strips were last drawn, for the tests */
    this.polePanels = [];
    /** @type {Promise<void> | null} */
    this.mujocoLoading = null;
    new ResizeObserver((entries) => {
      for (const e of entries) this.css = { width: e.contentRect.width, height: e.contentRect.height };
    }).observe(canvas);
  }

  /** The 2-D lesson's valley: its geometry (valley_geometry). @param {import('./plane-view.js').Valley} valley */
  setValley(valley) { this.valley = valley; }

  /** CartPole's limits and pole (cart_pole_geometry). @param {import('./cart-pole-view.js').CartPoleGeometry} g */
  setCartPole(g) { this.cartPole = g; }

  /** Track geometry from track_geometry(): [n, centre…, left…, right…, half-width]. @param {Float32Array} geom */
  setTrack(geom) {
    const n = geom[0];
    /** @param {number} k */
    const line = (k) => {
      /** @type {Point[]} */
      const out = [];
      for (let i = 0; i < n; i++) out.push([geom[1 + 2 * (k * n + i)], geom[2 + 2 * (k * n + i)]]);
      return out;
    };
    const centre = line(0), left = line(1), right = line(2);
    const [outer, inner] = polygonArea(left) > polygonArea(right) ? [left, right] : [right, left];
    let minx = Infinity, maxx = -Infinity, miny = Infinity, maxy = -Infinity;
    for (const [x, y] of outer) { minx = Math.min(minx, x); maxx = Math.max(maxx, x); miny = Math.min(miny, y); maxy = Math.max(maxy, y); }
    // Start/finish: the centre point nearest the origin, across the track.
    let best = 0;
    centre.forEach(([x, y], i) => { if (x * x + y * y < centre[best][0] ** 2 + centre[best][1] ** 2) best = i; });
    this.track = { centre, outer, inner, half: geom[1 + 6 * n], bbox: { minx, maxx, miny, maxy }, start: [left[best], right[best]] };
    this.trackLayer = null;
  }

  resize() {
    const r = this.css || this.canvas.getBoundingClientRect();
    const dpr = this.fixedDpr ?? Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(200, Math.round(r.width)), h = Math.max(200, Math.round(r.height));
    if (w !== this.w || h !== this.h || dpr !== this.dpr) {
      this.w = w; this.h = h; this.dpr = dpr;
      this.canvas.width = Math.round(w * dpr);
      this.canvas.height = Math.round(h * dpr);
      this.trackLayer = null;
      return true;
    }
    return false;
  }

  /** Draws `scene` laid out for a `width` × `height` screen into an image of that many pixels
   *  (a projector's, whatever the canvas's size here) and hands it to `done` as a PNG; the
   *  canvas is drawn at its own size again at the next frame. @param {Scene} scene
   *  @param {number} width @param {number} height @param {(blob: Blob|null) => void} done */
  exportPng(scene, width, height, done) {
    const keep = this.css;
    this.css = { width, height };
    this.fixedDpr = 1;
    this.draw(scene);
    // toBlob copies the bitmap now, so the canvas can go back to its own size at once.
    this.canvas.toBlob(done, 'image/png');
    this.css = keep;
    this.fixedDpr = null;
  }

  // --- transforms ---------------------------------------------------------------------------

  /** The track, which setTrack gave before any drawing. */
  get trackOf() {
    if (!this.track) throw new Error('setTrack first');
    return this.track;
  }

  /** World → CSS px for the whole-track view. @param {number} x0 @param {number} y0 @param {number} w @param {number} h @returns {TrackView} */
  trackView(x0, y0, w, h) {
    const { minx, maxx, miny, maxy } = this.trackOf.bbox;
    const m = 6;
    const s = Math.min(w / (maxx - minx + 2 * m), h / (maxy - miny + 2 * m));
    const ox = x0 + (w - (maxx - minx) * s) / 2, oy = y0 + (h - (maxy - miny) * s) / 2;
    return { s, X: (x) => ox + (x - minx) * s, Y: (y) => oy + (maxy - y) * s, ox, oy, minx, maxy };
  }

  /** @param {TrackView} v */
  setWorld(v) {
    const d = this.dpr;
    this.ctx.setTransform(v.s * d, 0, 0, -v.s * d, (v.ox - v.minx * v.s) * d, (v.oy + v.maxy * v.s) * d);
  }

  setScreen() { this.ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0); }

  // --- top level ------------------------------------------------------------------------------

  /** Draws `scene`; true while a camera still moves (draw again). @param {Scene} scene */
  draw(scene) {
    this.resize();
    this.hud = {};
    this.views = {};
    this.carBoxes = [];
    this.labelBoxes = [];
    const ctx = this.ctx;
    this.setScreen();
    ctx.fillStyle = THEME.bg;
    ctx.fillRect(0, 0, this.w, this.h);
    this.planePanels = [];
    // While paused the inspector may show the step through the lens or its covariance instead.
    if (scene.inspect === 'lens') { drawLensScene(this, scene); return false; }
    if (scene.inspect === 'covariance') { drawCovarianceScene(this, scene); return false; }
    switch (scene.world.view) {
      case 'plane': drawPlaneScene(this, scene); break;
      case 'cart-pole': drawCartPoleScene(this, scene); break;
      case 'robot': return this.drawMujoco(scene);
      case 'hill':
        if (scene.multiples) this.drawMultiples(scene.multiples, scene);
        else this.drawMountain(scene);
        break;
      case 'track':
        if (scene.multiples) this.drawMultiples(scene.multiples, scene);
        else if (scene.camera === 'closeup') this.drawCloseups(scene);
        else this.drawTrackView(scene);
        break;
      default: this.drawNoView(scene);
    }
    let animating = false;
    for (const id in this.cams) if (this.cams[id].moving) animating = true;
    return animating;
  }

  /** MuJoCo robots: mujoco-view.js, loaded on the first such scene (the car page never fetches
   *  it). Returns true (draw again) until it is there. @param {Scene} scene */
  drawMujoco(scene) {
    this.robotBoxes = this.mujocoView ? this.mujocoView.drawMujocoScene(this, scene) : [];
    if (this.mujocoView) return false;
    if (!this.mujocoLoading) this.mujocoLoading = import('./mujoco-view.js').then((m) => { this.mujocoView = m; });
    return true;
  }

  /** A world whose view the page has no drawing for: its HUD, and a line that says so. @param {Scene} scene */
  drawNoView(scene) {
    const ctx = this.ctx;
    ctx.fillStyle = THEME.muted; ctx.font = `12px ${FONT}`;
    ctx.fillText(fitText(ctx, `${scene.world.label}: the page has no drawing of its '${scene.world.view}' view yet`, this.w - 28), 14, this.h - 16);
    this.drawHud(scene, 14, 14, Math.min(420, this.w - 28), 0, true);
  }

  // --- car racing -----------------------------------------------------------------------------

  /** @param {Point[]} pts */
  pathOf(pts) {
    const p = new Path2D();
    pts.forEach(([x, y], i) => (i ? p.lineTo(x, y) : p.moveTo(x, y)));
    p.closePath();
    return p;
  }

  /** @param {TrackView} v */
  drawTrackSurface(v) {
    const ctx = this.ctx, t = this.trackOf;
    if (!t.paths) t.paths = { outer: this.pathOf(t.outer), inner: this.pathOf(t.inner), centre: this.pathOf(t.centre) };
    this.setWorld(v);
    ctx.fillStyle = THEME.grass;
    const { minx, maxx, miny, maxy } = t.bbox;
    ctx.fillRect(minx - 400, miny - 400, maxx - minx + 800, maxy - miny + 800);
    ctx.fillStyle = THEME.asphalt;
    ctx.fill(t.paths.outer);
    ctx.fillStyle = THEME.grass;
    ctx.fill(t.paths.inner);
    ctx.lineWidth = 1.6 / v.s;
    ctx.strokeStyle = THEME.edge;
    ctx.stroke(t.paths.outer);
    ctx.stroke(t.paths.inner);
    ctx.setLineDash([6 / v.s, 8 / v.s]);
    ctx.lineWidth = 1 / v.s;
    ctx.strokeStyle = THEME.centre;
    ctx.stroke(t.paths.centre);
    ctx.setLineDash([]);
    // Start/finish line, checkered.
    const [[ax, ay], [bx, by]] = t.start;
    const segs = 10;
    ctx.lineWidth = 2.2 / v.s;
    for (let i = 0; i < segs; i++) {
      ctx.strokeStyle = i % 2 ? '#f0f0f0' : '#111';
      ctx.beginPath();
      ctx.moveTo(ax + ((bx - ax) * i) / segs, ay + ((by - ay) * i) / segs);
      ctx.lineTo(ax + ((bx - ax) * (i + 1)) / segs, ay + ((by - ay) * (i + 1)) / segs);
      ctx.stroke();
    }
    this.setScreen();
  }

  /** Where the track and the HUD go: the HUD in the infield when it fits there, else beside or
   *  below the track when that costs the track little scale (small laptop, phone), else the
   *  infield with a smaller font. Depends only on the canvas size and the static HUD lines, so
   *  the track does not move while the numbers change.
   *  @param {Scene} scene @returns {{ v: TrackView, hud: { x: number, y: number, w: number, h: number, centre?: boolean } }} */
  trackLayout(scene) {
    const lines = this.hudLines(scene);
    const need = this.hudNeed(lines);
    const hudH = this.hudHeight(lines, 1);
    const W = this.w, H = this.h, gap = 14;
    const full = this.trackView(0, 0, W, H);
    const { minx, maxx, miny, maxy } = this.trackOf.bbox;
    const inW = (228 - 30) * full.s, inH = (134 - 40) * full.s;
    const infield = () => {
      const x0 = full.X(30), y0 = full.Y(-40);
      return { v: full, hud: { x: x0, y: y0, w: inW, h: inH, centre: true } };
    };
    if (inW >= need && inH >= hudH) return infield();
    const m = 6;
    const sSide = Math.min((W - need - 2 * gap) / (maxx - minx + 2 * m), H / (maxy - miny + 2 * m));
    const sBelow = Math.min(W / (maxx - minx + 2 * m), (H - hudH - gap) / (maxy - miny + 2 * m));
    if (Math.max(sSide, sBelow) < 0.85 * full.s) return infield();
    if (sSide >= sBelow) {
      const tw = (maxx - minx + 2 * m) * sSide, ox = Math.max(0, (W - tw - 2 * gap - need) / 2);
      return { v: this.trackView(ox, 0, tw, H), hud: { x: ox + tw + gap, y: (H - hudH) / 2, w: need, h: hudH } };
    }
    const th = (maxy - miny + 2 * m) * sBelow, oy = Math.max(0, (H - th - gap - hudH) / 2);
    const bw = Math.min(420, W - 16);
    return { v: this.trackView(0, oy, W, th), hud: { x: (W - bw) / 2, y: oy + th + gap, w: bw, h: hudH } };
  }

  /** @param {Scene} scene */
  drawTrackView(scene) {
    const { v, hud } = this.trackLayout(scene);
    // The static track is cached in an offscreen layer (redrawn when the layout moves it).
    const key = `${v.s.toFixed(4)},${v.ox.toFixed(1)},${v.oy.toFixed(1)}`;
    if (this.trackLayer && this.trackLayer.key !== key) this.trackLayer = null;
    if (!this.trackLayer) {
      /** @type {HTMLCanvasElement & { key?: string }} */
      const layer = document.createElement('canvas');
      layer.width = this.canvas.width; layer.height = this.canvas.height;
      const saved = this.ctx;
      this.ctx = context2d(layer);
      this.setScreen();
      this.ctx.fillStyle = THEME.bg;
      this.ctx.fillRect(0, 0, this.w, this.h);
      this.drawTrackSurface(v);
      this.ctx = saved;
      this.trackLayer = layer;
      layer.key = key;
    }
    const ctx = this.ctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.trackLayer, 0, 0);
    this.setWorld(v);
    for (const side of scene.sides) if (side.showSamples) this.drawSamplesCar(side, v.s);
    for (const side of scene.sides) this.drawPlanCar(side, v.s);
    for (const side of scene.sides) this.drawPick(side, v.s);
    this.setScreen();
    for (const side of scene.sides) { this.drawCars(side, v); this.views[side.id] = carsView(v, side); }
    // HUD: in the infield (world box x 30…228, y −134…−40), centred, or where trackLayout put it.
    this.drawHud(scene, hud.x, hud.y, hud.w, hud.h, !hud.centre);
  }

  /** Camera of a close-up panel: frames the team's cars and their plan (smoothed).
   *  @param {SceneSide} side @param {number} pw @param {number} ph */
  camera(side, pw, ph) {
    const st = side.state, L = side.info.car_state_len, cars = side.info.cars;
    if (!st || st.length < L) return null;
    let minx = Infinity, maxx = -Infinity, miny = Infinity, maxy = -Infinity;
    /** @param {number} x @param {number} y */
    const add = (x, y) => { minx = Math.min(minx, x); maxx = Math.max(maxx, x); miny = Math.min(miny, y); maxy = Math.max(maxy, y); };
    for (let c = 0; c < cars; c++) add(st[c * L], st[c * L + 1]);
    const p = side.planned;
    if (p) for (let i = 0; i + 1 < p.length; i += 2) add(p[i], p[i + 1]);
    // The sampled cloud spreads beyond the plan: leave room around it.
    const spanX = Math.max(70, (maxx - minx) * 1.45 + 24), spanY = Math.max(70, (maxy - miny) * 1.45 + 24);
    const s = Math.min(pw / spanX, (ph - 84) / spanY);
    const cx = (minx + maxx) / 2, cy = (miny + maxy) / 2;
    let cam = this.cams[side.id];
    if (!cam || side.snapCamera) cam = this.cams[side.id] = { x: cx, y: cy, s, moving: false };
    const k = Math.hypot(cx - cam.x, cy - cam.y) > 80 ? 1 : 0.18;
    cam.x += k * (cx - cam.x); cam.y += k * (cy - cam.y); cam.s += k * (s - cam.s);
    cam.moving = Math.hypot(cx - cam.x, cy - cam.y) * cam.s > 0.5 || Math.abs(s - cam.s) / s > 0.01;
    return cam;
  }

  /** @param {Scene} scene */
  drawCloseups(scene) {
    const ctx = this.ctx;
    const n = scene.sides.length;
    // Side by side; stacked on a portrait canvas (phone), so each panel stays wide enough.
    const stacked = n > 1 && this.h > this.w * 1.1;
    const pw = stacked ? this.w : this.w / n, ph = stacked ? this.h / n : this.h;
    // One scale for every panel, so the clouds compare at the same zoom.
    const cams = scene.sides.map((side) => this.camera(side, pw, ph));
    const common = Math.min(...cams.map((c) => (c ? c.s : Infinity)));
    scene.sides.forEach((side, i) => {
      const x0 = stacked ? 0 : i * pw, y0 = stacked ? i * ph : 0;
      const cam = cams[i];
      if (!cam) return;
      const s = common;
      const { minx, maxy } = this.trackOf.bbox;
      // Centre of the panel (below the 40 px label, above the 44 px strip) on the camera.
      const v = worldView(s, minx, maxy, x0 + pw / 2 - (cam.x - minx) * s, y0 + 40 + (ph - 84) / 2 - (maxy - cam.y) * s);
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, y0, pw, ph); ctx.clip();
      this.drawTrackSurface(v);
      this.setWorld(v);
      if (side.showSamples) this.drawSamplesCar(side, s);
      this.drawPlanCar(side, s);
      this.drawPick(side, s);
      this.setScreen();
      this.drawCars(side, v);
      this.views[side.id] = carsView(v, side);
      ctx.restore();
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, y0, pw, ph); ctx.clip();
      this.hud[side.id] = drawPanelLabel(ctx, side, x0, y0, pw, ph, scene);
      ctx.restore();
      // Scale bar.
      const meters = s * 50 > pw * 0.4 ? 20 : s * 100 > pw * 0.4 ? 50 : 100;
      ctx.strokeStyle = THEME.muted; ctx.lineWidth = 2;
      const bx = x0 + pw - 14 - meters * s, by = y0 + 56;
      ctx.beginPath(); ctx.moveTo(bx, by); ctx.lineTo(bx + meters * s, by); ctx.stroke();
      ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`; ctx.textAlign = 'right';
      ctx.fillText(`${meters} m`, x0 + pw - 14, by + 12);
      ctx.textAlign = 'left';
    });
    ctx.strokeStyle = THEME.line; ctx.lineWidth = 2;
    for (let i = 1; i < n; i++) {
      ctx.beginPath();
      if (stacked) { ctx.moveTo(0, i * ph); ctx.lineTo(this.w, i * ph); } else { ctx.moveTo(i * pw, 0); ctx.lineTo(i * pw, ph); }
      ctx.stroke();
    }
  }

  /** Sampled trajectories of one side (world transform set), bucketed by colour. @param {SceneSide} side @param {number} s */
  drawSamplesCar(side, s) {
    const it = side.iteration;
    if (!it || !it.traces || it.kept === 0) return;
    const ctx = this.ctx;
    const tl = side.info.trace_len, cars = side.info.cars;
    const per = it.traces.length / it.kept, T = per / tl;
    // `faint` (small multiples): every panel draws its unselected samples alike, final batch too.
    const highlight = side.inspecting && ((!it.final && it.selected > 0) || side.faint);
    /** @type {number[][]} */
    const groups = [];
    for (let j = 0; j < it.kept; j++) {
      const rank = it.info[j * INFO_STRIDE], sel = it.info[j * INFO_STRIDE + 2];
      const g = rankBucket(rank) * 2 + (highlight && sel > 0 ? 1 : 0);
      (groups[g] ||= []).push(j);
    }
    ctx.lineCap = 'butt';
    ctx.lineJoin = 'miter';
    const band = side.band ? this.bandOutline(side) : null;
    if (band) this.drawBand(band, side.color, s, false);
    // Points closer than 1.5 px to the last one drawn are skipped (the line moves by less than a
    // pixel): on the whole track that halves the path calls, in a close-up it drops none.
    const min2 = (1.5 / s) * (1.5 / s);
    for (const pass of [0, 1]) {
      for (let b = 0; b < RDYLGN.length; b++) {
        const list = groups[b * 2 + pass];
        if (!list) continue;
        ctx.strokeStyle = RDYLGN[b];
        const dim = side.pick != null ? 0.4 : 1; // one sample picked: the others step back
        if (!highlight) { ctx.globalAlpha = 0.55 * dim; ctx.lineWidth = 1 / s; }
        else if (pass) { ctx.globalAlpha = 0.95 * dim; ctx.lineWidth = 1.7 / s; }
        else { ctx.globalAlpha = 0.22 * dim; ctx.lineWidth = 0.8 / s; }
        ctx.beginPath();
        for (const j of list) {
          const o = j * per;
          for (let c = 0; c < cars; c++) this.thinLine(it.traces, o + 2 * c, tl, T, min2);
        }
        ctx.stroke();
      }
    }
    ctx.globalAlpha = 1;
    // The band's edges go over the samples, so the spread reads even under a dense cloud.
    if (band) this.drawBand(band, side.color, s, true);
    // The previous batch's proposal mean (dashed grey): how far the mean moved.
    if (side.prevMean && side.prevMean.length >= tl) {
      ctx.setLineDash([2 / s, 3 / s]);
      ctx.lineWidth = 1.4 / s;
      ctx.strokeStyle = '#9aa4ae';
      this.polylines(side.prevMean, tl, cars);
      ctx.setLineDash([]);
    }
    // Proposal mean U′ of this batch (dashed).
    if (it.mean && it.mean.length >= tl && side.inspecting) {
      ctx.setLineDash([4 / s, 3 / s]);
      ctx.lineWidth = 1.6 / s;
      ctx.strokeStyle = '#ffffff';
      this.polylines(it.mean, tl, cars);
      ctx.setLineDash([]);
    }
  }

  /** One polyline of T points (x at arr[at + t·tl], y next to it), skipping every point within
   *  √min2 (world units) of the last point drawn; the last point is always drawn.
   *  @param {Float32Array} arr @param {number} at @param {number} tl @param {number} T @param {number} min2 */
  thinLine(arr, at, tl, T, min2) {
    const ctx = this.ctx;
    let px = arr[at], py = arr[at + 1];
    ctx.moveTo(px, py);
    for (let t = 1; t < T; t++) {
      const x = arr[at + t * tl], y = arr[at + t * tl + 1];
      const dx = x - px, dy = y - py;
      if (dx * dx + dy * dy >= min2 || t === T - 1) { ctx.lineTo(x, y); px = x; py = y; }
    }
  }

  /** @param {Float32Array} arr @param {number} tl @param {number} cars */
  polylines(arr, tl, cars) {
    const ctx = this.ctx, T = arr.length / tl;
    ctx.beginPath();
    for (let c = 0; c < cars; c++) {
      ctx.moveTo(arr[2 * c], arr[2 * c + 1]);
      for (let t = 1; t < T; t++) ctx.lineTo(arr[t * tl + 2 * c], arr[t * tl + 2 * c + 1]);
    }
    ctx.stroke();
  }

  /** The ±1σ band of a batch around its proposal mean: per car the closed outline of a strip of
   *  half-width side.band[t·cars + c] (m) along the mean trace (world coordinates).
   *  @param {SceneSide} side @returns {{ left: Point[], right: Point[] }[] | null} */
  bandOutline(side) {
    const it = side.iteration, tl = side.info.trace_len, cars = side.info.cars, band = side.band;
    if (!it || !band) return null;
    const m = it.mean, T = m.length / tl;
    if (T < 2) return null;
    const outlines = [];
    for (let c = 0; c < cars; c++) {
      /** @type {Point[]} */
      const left = [];
      /** @type {Point[]} */
      const right = [];
      for (let t = 0; t < T; t++) {
        const a = Math.max(0, t - 1), b = Math.min(T - 1, t + 1);
        let nx = -(m[b * tl + 2 * c + 1] - m[a * tl + 2 * c + 1]), ny = m[b * tl + 2 * c] - m[a * tl + 2 * c];
        const len = Math.hypot(nx, ny) || 1;
        nx /= len; ny /= len;
        const r = band[t * cars + c], x = m[t * tl + 2 * c], y = m[t * tl + 2 * c + 1];
        left.push([x + r * nx, y + r * ny]); right.push([x - r * nx, y - r * ny]);
      }
      outlines.push({ left, right });
    }
    return outlines;
  }

  /** Draws a band outline: `edges` false fills it in `color` under the samples; true strokes its
   *  two edges dashed over them.
   *  @param {{ left: Point[], right: Point[] }[]} outlines @param {string} color @param {number} s @param {boolean} edges */
  drawBand(outlines, color, s, edges) {
    const ctx = this.ctx;
    ctx.save();
    ctx.fillStyle = color; ctx.strokeStyle = color;
    for (const { left, right } of outlines) {
      ctx.beginPath();
      if (edges) {
        ctx.globalAlpha = 0.9; ctx.lineWidth = 1.3 / s; ctx.setLineDash([5 / s, 3 / s]);
        for (const edge of [left, right]) edge.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
        ctx.stroke();
      } else {
        ctx.globalAlpha = 0.3;
        left.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
        for (let i = right.length - 1; i >= 0; i--) ctx.lineTo(right[i][0], right[i][1]);
        ctx.closePath();
        ctx.fill();
      }
    }
    ctx.restore();
  }

  /** The picked sample (or the plan) drawn on top: white halo, then the side's colour. @param {SceneSide} side @param {number} s */
  drawPick(side, s) {
    if (side.pick == null) return;
    const tl = side.info.trace_len, cars = side.info.cars, ctx = this.ctx;
    let arr = null, at = 0, T = 0;
    if (side.pick === 'plan') { arr = side.planned; T = arr.length / tl; }
    else if (side.iteration && side.iteration.kept > side.pick) {
      arr = side.iteration.traces; at = side.pick * (arr.length / side.iteration.kept); T = arr.length / side.iteration.kept / tl;
    }
    if (!arr || !arr.length) return;
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    for (const [color, width] of /** @type {[string, number][]} */ ([['#000000', 9], ['#ffffff', 6], [side.pick === 'plan' ? side.color : '#ff4fd8', 3]])) {
      ctx.strokeStyle = color; ctx.lineWidth = width / s;
      ctx.beginPath();
      for (let c = 0; c < cars; c++) {
        ctx.moveTo(arr[at + 2 * c], arr[at + 2 * c + 1]);
        for (let t = 1; t < T; t++) ctx.lineTo(arr[at + t * tl + 2 * c], arr[at + t * tl + 2 * c + 1]);
      }
      ctx.stroke();
    }
  }

  /** @param {SceneSide} side @param {number} s */
  drawPlanCar(side, s) {
    const p = side.planned;
    if (!p || !p.length) return;
    const ctx = this.ctx, tl = side.info.trace_len, cars = side.info.cars;
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    ctx.strokeStyle = 'rgba(0,0,0,0.75)';
    ctx.lineWidth = 5.5 / s;
    this.polylines(p, tl, cars);
    ctx.strokeStyle = side.color;
    ctx.lineWidth = 3 / s;
    this.polylines(p, tl, cars);
  }

  /** @param {SceneSide} side @param {TrackView} v */
  drawCars(side, v) {
    const st = side.state, L = side.info.car_state_len;
    if (!st) return;
    const ctx = this.ctx;
    for (let c = 0; c < side.info.cars; c++) {
      const x = v.X(st[c * L]), y = v.Y(st[c * L + 1]), psi = st[c * L + 2];
      const len = Math.max(14, 2.76 * v.s * 1.4), wid = len * 0.62;
      this.carBoxes.push({ side: side.id, x: x - len / 2, y: y - len / 2, w: len, h: len });
      ctx.save();
      ctx.translate(x, y);
      ctx.rotate(-psi);
      ctx.beginPath();
      ctx.moveTo(len * 0.6, 0);
      ctx.lineTo(-len * 0.4, wid / 2);
      ctx.lineTo(-len * 0.25, 0);
      ctx.lineTo(-len * 0.4, -wid / 2);
      ctx.closePath();
      ctx.fillStyle = side.color;
      ctx.strokeStyle = '#0b0e12';
      ctx.lineWidth = 2;
      ctx.stroke();
      ctx.fill();
      ctx.restore();
      if (side.info.cars > 1 && v.s > 1.5) {
        ctx.fillStyle = THEME.text;
        ctx.font = `600 10px ${FONT}`;
        // Cars close together (the start grid) would stack their numbers: each takes the first
        // place around its car that no number drawn this frame holds.
        const at = LABEL_SPOTS.map(([dx, dy]) => [x + dx, y + dy]).find(([lx, ly]) => this.labelBoxes.every((b) => lx + 8 < b[0] || lx > b[0] + 8 || ly < b[1] - 10 || ly - 10 > b[1])) ?? [x + 8, y - 8];
        this.labelBoxes.push(at);
        ctx.fillText(String(c + 1), at[0], at[1]);
      }
    }
  }

  // --- small multiples: every AIS iteration of one side --------------------------------------

  /** Every batch of one side's inspected step in a grid of panels, as the paper's Fig. 1: one
   *  viewport for all panels (the union of every batch's samples), samples coloured by weight
   *  rank, the elites / resampled samples bold, the proposal mean dashed white, the plan bold in
   *  the final panel; the track's panels (x, y of every car) or the hill's (x over the horizon).
   *  @param {Multiples} m @param {Scene} scene */
  drawMultiples(m, scene) {
    const ctx = this.ctx;
    const side = m.side, its = m.iterations, n = its.length;
    const onTrack = scene.world.view === 'track';
    const W = this.w, H = this.h, head = 40, gap = 6;
    // The key: the rank ramp and what each line style means, on one line or (narrow) two; bold
    // is what the method's AIS step chose.
    const chosen = chosenNoun(side.info.method);
    const bold = chosen ? `bold: ${chosen} · ` : '';
    const legend = onTrack ? `${bold}white dashed: mean U′ · grey: ℓ − 1’s · band: ±1σ` : `${bold}dashed: proposal mean U′ · outlined: slider’s ℓ`;
    ctx.font = `10px ${FONT}`;
    const legendBelow = ctx.measureText(legend).width > W - 270;
    const foot = legendBelow ? 40 : 26;
    // World box of everything drawn (track: x, y of every car; hill: x over t).
    let minx = Infinity, maxx = -Infinity, miny = Infinity, maxy = -Infinity;
    /** @param {number} x @param {number} y */
    const add = (x, y) => { if (Number.isFinite(x) && Number.isFinite(y)) { minx = Math.min(minx, x); maxx = Math.max(maxx, x); miny = Math.min(miny, y); maxy = Math.max(maxy, y); } };
    if (onTrack) {
      for (const it of its) {
        for (let i = 0; i + 1 < it.traces.length; i += 2) add(it.traces[i], it.traces[i + 1]);
        for (let i = 0; i + 1 < it.mean.length; i += 2) add(it.mean[i], it.mean[i + 1]);
      }
      const st = side.state, L = side.info.car_state_len;
      for (let c = 0; st && c < side.info.cars; c++) add(st[c * L], st[c * L + 1]);
      const pad = Math.max(6, 0.06 * Math.max(maxx - minx, maxy - miny));
      minx -= pad; maxx += pad; miny -= pad; maxy += pad;
    } else {
      minx = -1.2; maxx = 0.6; miny = 0; maxy = Math.max(1, side.info.horizon - 1);
    }
    const spanX = Math.max(1e-6, maxx - minx), spanY = Math.max(1e-6, maxy - miny);
    // Each panel's label: ℓ, then its facts (ESS, elites, the band's spread, the mean's move).
    const labels = its.map((it, i) => {
      const parts = [`ESS ${it.ess.toFixed(1)}`];
      if (it.selected > 0 && !it.final && chosen) parts.push(`${it.selected} ${chosen}`);
      const ch = m.changes && m.changes[i];
      if (ch) parts.push(`±1σ ${ch.band.toFixed(1)} m`);
      if (ch && ch.move != null) parts.push(`moved ${ch.move.toFixed(2)} m`);
      return parts;
    });
    // The grid (columns × rows) that gives the panels the largest common scale, for a label of
    // `label` px.
    const gw = W - 2 * gap, gh = H - head - foot - gap;
    /** @param {number} label */
    const grid = (label) => {
      let best = { cols: 1, rows: n, pw: gw, ph: gh, s: -Infinity };
      for (let cols = 1; cols <= n; cols++) {
        const rows = Math.ceil(n / cols);
        const pw = (gw - (cols - 1) * gap) / cols, ph = (gh - (rows - 1) * gap) / rows;
        const s = onTrack ? Math.min(pw / spanX, (ph - label) / spanY) : Math.min(pw, ph - label);
        if (s > best.s) best = { cols, rows, pw, ph, s };
      }
      return best;
    };
    // The facts packed into as many lines as the panel's width needs (never cut mid-fact).
    ctx.font = `10.5px ${FONT}`;
    /** @param {number} width */
    const pack = (width) => labels.map((parts) => parts.reduce((/** @type {string[]} */ lines, p) => {
      const last = lines[lines.length - 1];
      if (last && ctx.measureText(`${last} · ${p}`).width <= width) lines[lines.length - 1] = `${last} · ${p}`;
      else lines.push(p);
      return lines;
    }, []));
    const height = (/** @type {string[][]} */ packed) => 19 + 13 * Math.max(1, ...packed.map((l) => l.length));
    let best = grid(32), packed = pack(best.pw - 12);
    const LABEL = height(packed);
    if (LABEL > 32) { best = grid(LABEL); packed = pack(best.pw - 12); }
    const { cols, pw, ph } = best;
    its.forEach((it, i) => {
      const x0 = gap + (i % cols) * (pw + gap), y0 = head + Math.floor(i / cols) * (ph + gap);
      /** @type {SceneSide} */
      const panelSide = { ...side, iteration: it, inspecting: true, faint: true, pick: null,
        band: m.bands ? m.bands[i] : null, prevMean: onTrack && i > 0 ? its[i - 1].mean : null };
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, y0, pw, ph); ctx.clip();
      ctx.fillStyle = THEME.panel; ctx.fillRect(x0, y0, pw, ph);
      if (onTrack) {
        const s = best.s;
        const v = worldView(s, minx, maxy, x0 + (pw - spanX * s) / 2, y0 + LABEL + (ph - LABEL - spanY * s) / 2);
        this.drawTrackSurface(v);
        this.setWorld(v);
        this.drawSamplesCar(panelSide, s);
        if (it.final) this.drawPlanCar(side, s);
        this.setScreen();
        this.drawCars(side, v);
      } else {
        const X = (/** @type {number} */ x) => x0 + 8 + ((x + 1.2) / 1.8) * (pw - 16);
        const TY = (/** @type {number} */ t) => y0 + LABEL + 6 + (t / maxy) * (ph - LABEL - 14);
        const per = it.kept ? it.traces.length / it.kept : 0;
        const highlight = true; // unselected samples faint in every panel, as for the cars
        ctx.setLineDash([4, 4]); ctx.strokeStyle = THEME.good; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(X(0.45), y0 + LABEL + 2); ctx.lineTo(X(0.45), y0 + ph - 6); ctx.stroke(); ctx.setLineDash([]);
        for (const pass of [0, 1]) {
          for (let j = 0; j < it.kept; j++) {
            const sel = it.info[j * INFO_STRIDE + 2] > 0;
            if ((pass === 1) !== (highlight && sel)) continue;
            ctx.strokeStyle = RDYLGN[rankBucket(it.info[j * INFO_STRIDE])];
            ctx.globalAlpha = highlight ? (sel ? 0.95 : 0.22) : 0.6;
            ctx.lineWidth = highlight && sel ? 1.8 : 1;
            ctx.beginPath();
            for (let t = 0; t < per; t++) (t ? ctx.lineTo(X(it.traces[j * per + t]), TY(t)) : ctx.moveTo(X(it.traces[j * per]), TY(0)));
            ctx.stroke();
          }
        }
        ctx.globalAlpha = 1;
        /** @param {Float32Array} arr @param {number} w @param {string} c @param {number[]} dash */
        const line = (arr, w, c, dash) => {
          ctx.setLineDash(dash); ctx.strokeStyle = c; ctx.lineWidth = w; ctx.beginPath();
          for (let t = 0; t < arr.length; t++) (t ? ctx.lineTo(X(arr[t]), TY(t)) : ctx.moveTo(X(arr[0]), TY(0)));
          ctx.stroke(); ctx.setLineDash([]);
        };
        if (it.mean && it.mean.length) line(it.mean, 1.5, '#fff', [4, 3]);
        if (it.final && side.planned) { line(side.planned, 5, 'rgba(0,0,0,0.7)', []); line(side.planned, 3, side.color, []); }
      }
      // Panel label.
      ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      ctx.fillStyle = 'rgba(13,17,23,0.82)';
      ctx.fillRect(x0, y0, pw, LABEL);
      ctx.font = `700 12px ${FONT}`; ctx.fillStyle = side.color;
      ctx.fillText(fitText(ctx, `ℓ = ${i}${it.final ? ' → plan' : ''}`, pw - 12), x0 + 6, y0 + 13);
      ctx.font = `10.5px ${FONT}`; ctx.fillStyle = THEME.text;
      packed[i].slice(0, Math.round((LABEL - 19) / 13)).forEach((line, k) => ctx.fillText(fitText(ctx, line, pw - 12), x0 + 6, y0 + 27 + 13 * k));
      ctx.restore();
      ctx.strokeStyle = i === m.shown ? THEME.text : THEME.line;
      ctx.lineWidth = i === m.shown ? 2 : 1;
      ctx.strokeRect(x0 + 0.5, y0 + 0.5, pw - 1, ph - 1);
    });
    // Title and key.
    ctx.fillStyle = side.color; ctx.font = `700 13px ${FONT}`;
    const title = `${side.name}  ·  K ${side.info.samples} × L ${side.info.ais_iterations}`;
    ctx.fillText(fitText(ctx, title, W - 20), 10, 17);
    ctx.fillStyle = THEME.text; ctx.font = `11px ${FONT}`;
    const sub = `every AIS batch of control step ${m.step}, ${n === 1 ? 'one batch' : `all ${n} in one viewport`}${onTrack ? '' : ' (x over the horizon t ↓)'}`;
    ctx.fillText(fitText(ctx, sub, W - 20), 10, 33);
    const fy = H - foot + 8;
    drawRamp(ctx, 10, fy, Math.min(240, W - 20));
    ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`;
    if (legendBelow) ctx.fillText(fitText(ctx, legend, W - 20), 10, fy + 24);
    else { ctx.textAlign = 'right'; ctx.fillText(legend, W - 10, fy + 8); ctx.textAlign = 'left'; }
  }

  // --- MountainCar ----------------------------------------------------------------------------

  /** @param {Scene} scene */
  drawMountain(scene) {
    const ctx = this.ctx;
    const W = this.w, H = this.h;
    const pad = 14;
    // The HUD sits over the sky at the top left; on a narrow canvas it takes the full width, so
    // the hill moves down below it.
    const hudLines = this.hudLines(scene);
    const hudW = Math.min(360, W - 2 * pad - 12), narrow = W * 0.5 < Math.min(hudW, this.hudNeed(hudLines));
    const off = narrow ? this.hudHeight(hudLines, 1) + 4 : 0;
    const hillH = off + Math.round((H - off) * 0.42);
    const X = (/** @type {number} */ x) => pad + ((x + 1.2) / 1.8) * (W - 2 * pad);
    const hy0 = off + 30, hy1 = hillH - 10;
    const Y = (/** @type {number} */ h) => hy1 - ((h + 1.05) / 2.1) * (hy1 - hy0);
    // Hill.
    ctx.beginPath();
    ctx.moveTo(X(-1.2), hy1 + 8);
    for (let i = 0; i <= 180; i++) { const x = -1.2 + (1.8 * i) / 180; ctx.lineTo(X(x), Y(Math.sin(3 * x))); }
    ctx.lineTo(X(0.6), hy1 + 8);
    ctx.closePath();
    ctx.fillStyle = '#1c2430';
    ctx.fill();
    ctx.strokeStyle = THEME.edge; ctx.lineWidth = 2;
    ctx.beginPath();
    for (let i = 0; i <= 180; i++) { const x = -1.2 + (1.8 * i) / 180; i ? ctx.lineTo(X(x), Y(Math.sin(3 * x))) : ctx.moveTo(X(x), Y(Math.sin(3 * x))); }
    ctx.stroke();
    // Goal flag at x = 0.45.
    const gx = X(0.45), gy = Y(Math.sin(1.35));
    ctx.strokeStyle = THEME.text; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(gx, gy); ctx.lineTo(gx, gy - 26); ctx.stroke();
    ctx.fillStyle = THEME.good;
    ctx.beginPath(); ctx.moveTo(gx, gy - 26); ctx.lineTo(gx + 14, gy - 21); ctx.lineTo(gx, gy - 16); ctx.closePath(); ctx.fill();
    ctx.fillStyle = THEME.muted; ctx.font = `11px ${FONT}`;
    ctx.fillText('goal x ≥ 0.45', gx - 30, gy + 16);
    // Planned futures as dots on the hill, then the cars.
    scene.sides.forEach((side, i) => {
      const p = side.planned;
      if (p) {
        ctx.fillStyle = side.color;
        for (let t = 0; t < p.length; t++) {
          ctx.globalAlpha = 0.25 + (0.6 * (p.length - t)) / p.length;
          ctx.beginPath(); ctx.arc(X(p[t]), Y(Math.sin(3 * p[t])) - 10 - 6 * i, 2.2, 0, 2 * Math.PI); ctx.fill();
        }
        ctx.globalAlpha = 1;
      }
      const st = side.state;
      if (!st) return;
      const x = X(st[0]), y = Y(st[2]);
      ctx.beginPath();
      ctx.arc(x, y - 9, i === 0 ? 9 : 5.5, 0, 2 * Math.PI);
      ctx.fillStyle = side.color;
      ctx.strokeStyle = '#0b0e12'; ctx.lineWidth = 2;
      ctx.stroke(); ctx.fill();
    });
    // Futures: x over the horizon, one panel per side, aligned with the hill's x axis.
    const top = hillH + 6, n = scene.sides.length;
    const panelH = (H - top - 6) / n;
    scene.sides.forEach((side, i) => {
      const y0 = top + i * panelH, y1 = y0 + panelH - 8;
      ctx.fillStyle = THEME.panel;
      ctx.fillRect(pad, y0, W - 2 * pad, panelH - 8);
      ctx.strokeStyle = THEME.line; ctx.lineWidth = 1;
      ctx.strokeRect(pad + 0.5, y0 + 0.5, W - 2 * pad - 1, panelH - 9);
      ctx.setLineDash([4, 4]); ctx.strokeStyle = THEME.good;
      ctx.beginPath(); ctx.moveTo(gx, y0 + 18); ctx.lineTo(gx, y1); ctx.stroke(); ctx.setLineDash([]);
      const T = side.info.horizon;
      const TY = (/** @type {number} */ t) => y0 + 22 + (t / Math.max(1, T - 1)) * (y1 - y0 - 28);
      const it = side.iteration;
      if (it && side.showSamples && it.kept > 0) {
        const per = it.traces.length / it.kept;
        const highlight = side.inspecting && !it.final && it.selected > 0;
        for (let j = 0; j < it.kept; j++) {
          const rank = it.info[j * INFO_STRIDE], sel = it.info[j * INFO_STRIDE + 2];
          ctx.strokeStyle = RDYLGN[rankBucket(rank)];
          ctx.globalAlpha = highlight ? (sel > 0 ? 0.95 : 0.22) : 0.6;
          ctx.lineWidth = highlight && sel > 0 ? 1.8 : 1;
          ctx.beginPath();
          for (let t = 0; t < per; t++) (t ? ctx.lineTo(X(it.traces[j * per + t]), TY(t)) : ctx.moveTo(X(it.traces[j * per]), TY(0)));
          ctx.stroke();
        }
        ctx.globalAlpha = 1;
        const pick = side.pick;
        if (typeof pick === 'number' && pick < it.kept) {
          // The picked sample on top: dark halo, then magenta.
          for (const [w, c] of /** @type {[number, string][]} */ ([[6, '#000'], [3, '#ff4fd8']])) {
            ctx.strokeStyle = c; ctx.lineWidth = w;
            ctx.beginPath();
            for (let t = 0; t < per; t++) (t ? ctx.lineTo(X(it.traces[pick * per + t]), TY(t)) : ctx.moveTo(X(it.traces[pick * per]), TY(0)));
            ctx.stroke();
          }
        }
        if (side.inspecting && it.mean) {
          ctx.setLineDash([4, 3]); ctx.strokeStyle = '#fff'; ctx.lineWidth = 1.5;
          ctx.beginPath();
          for (let t = 0; t < it.mean.length; t++) (t ? ctx.lineTo(X(it.mean[t]), TY(t)) : ctx.moveTo(X(it.mean[0]), TY(0)));
          ctx.stroke(); ctx.setLineDash([]);
        }
      }
      // Screen position of x at future step t in this strip, for picking a sample.
      this.views[side.id] = { P: (arr, at, t) => [X(arr[at + t]), TY(t)] };
      const p = side.planned;
      if (p && p.length) {
        for (const [w, c] of /** @type {[number, string][]} */ (side.pick === 'plan' ? [[8, '#fff'], [5, 'rgba(0,0,0,0.7)'], [3, side.color]] : [[5, 'rgba(0,0,0,0.7)'], [3, side.color]])) {
          ctx.strokeStyle = c; ctx.lineWidth = w;
          ctx.beginPath();
          for (let t = 0; t < p.length; t++) (t ? ctx.lineTo(X(p[t]), TY(t)) : ctx.moveTo(X(p[0]), TY(0)));
          ctx.stroke();
        }
      }
      ctx.fillStyle = side.color; ctx.font = `600 12px ${FONT}`;
      const title = `${side.name} — futures x(t), t = 1…${T} ↓`;
      ctx.fillText(title, pad + 8, y0 + 14);
      const used = ctx.measureText(title).width;
      ctx.fillStyle = THEME.muted; ctx.font = `11px ${FONT}`;
      ctx.textAlign = 'right';
      ctx.fillText(fitText(ctx, side.iterLabel || '', W - 2 * pad - used - 30), W - pad - 8, y0 + 14);
      ctx.textAlign = 'left';
    });
    this.drawHud(scene, pad + 6, 6, narrow ? hudW : Math.min(360, W * 0.5), 0, true);
  }

  // --- text -----------------------------------------------------------------------------------

  /** The HUD's lines: per side its name and its live line, then the time and the thinning note.
   *  @param {Scene} scene */
  hudLines(scene) {
    /** @type {HudLine[]} */
    const lines = [];
    for (const side of scene.sides) {
      lines.push({ side: side.id, color: side.color, bold: true, text: side.name + (side.detail ? `  ·  ${side.detail}` : '') });
      lines.push({ side: side.id, color: side.error ? THEME.bad : side.busy ? THEME.busy : THEME.text, mono: true, text: side.error ? side.error : side.hudLine });
    }
    lines.push({ color: THEME.muted, text: scene.footLine || '' });
    if (scene.thinNote) lines.push({ color: THEME.muted, text: scene.thinNote });
    return lines;
  }

  /** @param {HudLine} line */
  hudFont(line, k = 1) {
    const px = (/** @type {number} */ n) => `${(n * k).toFixed(2)}px`;
    return line.bold ? `700 ${px(12)} ${FONT}` : line.mono ? `${px(11)} ${MONO}` : `${px(11)} ${FONT}`;
  }

  /** @param {HudLine[]} lines @param {number} k */
  hudHeight(lines, k) { return lines.length * 16 * k + 30; }

  /** The HUD's widest side line at full font size, in px: `template` counts each live line as
   *  HUD_TEMPLATE, `drawn` also as its text now. One pass of measurements. @param {HudLine[]} lines */
  hudWidest(lines) {
    const ctx = this.ctx;
    let template = 0, drawn = 0;
    for (const l of lines) {
      if (!l.side) continue;
      ctx.font = this.hudFont(l);
      const w = ctx.measureText(l.mono ? HUD_TEMPLATE : l.text).width;
      template = Math.max(template, w);
      drawn = Math.max(drawn, w, l.mono ? ctx.measureText(l.text || '').width : 0);
    }
    return { template, drawn };
  }

  /** Width the HUD needs to show every side's lines unshortened (the live lines as their template,
   *  so it does not change with the numbers), between 240 and 420 px. @param {HudLine[]} lines */
  hudNeed(lines) {
    return Math.max(240, Math.min(420, Math.ceil(this.hudWidest(lines).template) + 22));
  }

  /** The HUD box at (x, y), at most w wide; centred in the w × h box unless `compact`. Fonts shrink
   *  (to 70 %) before text is shortened, sized for the live lines' template so that the text
   *  neither jitters nor gets cut as the numbers change. Records each side's rectangle in `this.hud`.
   *  @param {Scene} scene @param {number} x @param {number} y @param {number} w @param {number} h */
  drawHud(scene, x, y, w, h, compact = false) {
    const ctx = this.ctx;
    const lines = this.hudLines(scene);
    const padX = 10;
    const bw = Math.min(w, 420);
    const { template, drawn } = this.hudWidest(lines);
    const k = Math.max(0.7, Math.min(1, (bw - 2 * padX) / Math.max(1, drawn)));
    const room = template * k <= bw - 2 * padX + 0.5;
    const lh = 16 * k;
    const boxH = this.hudHeight(lines, k);
    const by = compact ? y : y + Math.max(0, (h - boxH) / 2);
    const bx = compact ? x : x + Math.max(0, (w - bw) / 2);
    ctx.fillStyle = 'rgba(13,17,23,0.84)';
    ctx.strokeStyle = THEME.line;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.roundRect(bx, by, bw, boxH, 8);
    ctx.fill(); ctx.stroke();
    lines.forEach((l, i) => {
      ctx.font = this.hudFont(l, k);
      ctx.fillStyle = l.color;
      let text = l.text || '';
      while (text.length > 4 && ctx.measureText(text).width > bw - 2 * padX) text = text.slice(0, -2);
      if (text !== (l.text || '')) text = text.slice(0, -1) + '…';
      ctx.fillText(text, bx + padX, by + 16 * k + i * lh);
      if (l.side) {
        const r = this.hud[l.side] ||= { x: bx, y: by + 4 * k + i * lh, w: bw, h: 0, full: true, room };
        r.h = by + 4 * k + (i + 1) * lh - r.y;
        if (text !== (l.text || '')) r.full = false;
      }
    });
    drawRamp(ctx, bx + padX, by + boxH - 19, bw - 2 * padX);
  }
}

/** A canvas's 2-D context (every canvas of the page has one). @param {HTMLCanvasElement} canvas */
function context2d(canvas) {
  const ctx = canvas.getContext('2d');
  if (!ctx) throw new Error('this browser gives the canvas no 2-D context');
  return ctx;
}

/** The world → CSS px map of a panel at scale `s` whose world corner (minx, maxy) sits at (ox, oy)
 *  offset as trackView's. @param {number} s @param {number} minx @param {number} maxy @param {number} ox @param {number} oy @returns {TrackView} */
function worldView(s, minx, maxy, ox, oy) {
  return { s, minx, maxy, ox, oy, X: (x) => ox + (x - minx) * s, Y: (y) => oy + (maxy - y) * s };
}

/** Where `side`'s futures are drawn on the track map `v`, for picking a sample: at future step t,
 *  each car's x, y (a trace's step holds trace_len numbers, x, y per car first).
 *  @param {TrackView} v @param {SceneSide} side @returns {DrawnView} */
function carsView(v, side) {
  const tl = side.info.trace_len, cars = side.info.cars;
  return {
    P: (arr, at, t) => {
      const p = [];
      for (let c = 0; c < cars; c++) p.push(v.X(arr[at + t * tl + 2 * c]), v.Y(arr[at + t * tl + 2 * c + 1]));
      return p;
    },
  };
}
