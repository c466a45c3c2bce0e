// @ts-check
// The animation loop: draws the scene and the inspector when something changed (invalidate()),
// and the summary table, charts and CLI text a few times a second; measures the frame rate.
import { app, redraw, invalidate, sides, $as, paceOf } from './page-state.js';
import { SceneRenderer } from './render.js';
import { sceneOf } from './scene.js';
import { drawInspector, updateScrubber } from './inspector.js';
import { drawSummary, drawCharts, drawBatches, drawLessonLambda } from './summary.js';
import { updateCli } from './settings-panel.js';
import { planningText } from './texts.js';

/** @typedef {import('./page-state.js').Side} Side */
/** @typedef {import('./protocol.js').FrameBody} FrameBody */

export const renderer = new SceneRenderer($as('#scene', HTMLCanvasElement));

/** Whether to hold a redraw for a moment: while racing, each side delivers one frame per
 *  control period, at its own phase; waiting until every running side has a frame not yet drawn
 *  (for at most one period at the chosen speed, so never at "max") draws both new states at once
 *  instead of in two frames: half the painting, which with four cars costs the workers CPU they
 *  need. Nothing waits on a slow or stopped side for longer than that period. */
let holdSince = /** @type {number|null} */ (null);
/** @type {Map<Side, FrameBody|null>} */
const drawnFrames = new Map();
/** @param {number} now */
function awaitingPartner(now) {
  const live = sides().filter((s) => s.running && !s.done && s.frame);
  const fresh = live.filter((s) => drawnFrames.get(s) !== s.frame).length;
  const pace = Math.max(...live.map(paceOf), 0);
  const holdMs = Number.isFinite(app.speed) ? Math.min(100, (1000 * pace) / app.speed) : 0;
  if (live.length < 2 || fresh === 0 || fresh === live.length || holdMs < 20) { holdSince = null; return false; }
  if (holdSince == null) holdSince = now;
  if (now - holdSince < holdMs) return true;
  holdSince = null;
  return false;
}

function noteDrawnFrames() {
  for (const s of sides()) drawnFrames.set(s, s.frame);
}

let fpsCount = 0, fpsT0 = performance.now(), lastCharts = 0, busyKey = '';
/** @param {number} t */
function loop(t) {
  fpsCount++;
  if (t - fpsT0 >= 1000) {
    app.fps = (fpsCount * 1000) / (t - fpsT0);
    fpsCount = 0; fpsT0 = t;
    invalidate();
  }
  if (renderer.resize()) invalidate({ charts: true });
  // A slow step's clock in the HUD ticks in tenths of a second.
  const busy = sides().map(planningText).join('|');
  if (busy !== busyKey) { busyKey = busy; invalidate(); }
  const d0 = performance.now();
  let drew = false;
  if (redraw.scene && renderer.track && !awaitingPartner(t)) {
    drew = true;
    redraw.scene = false;
    noteDrawnFrames();
    const moving = renderer.draw(sceneOf());
    if (moving) invalidate();
    drawInspector();
    updateScrubber();
    // The table reads the frames the scene just drew (it only rewrites cells that changed), so
    // it never shows an older step than the canvas.
    drawSummary();
  }
  // Charts go with a scene redraw (one canvas commit for both), or on their own when the scene
  // has not been redrawn for a while.
  if (redraw.charts && t - lastCharts > 120 && (drew || t - lastCharts > 300)) {
    redraw.charts = false;
    lastCharts = t;
    drawSummary();
    drawBatches();
    drawLessonLambda();
    drawCharts();
    updateCli();
  }
  const spent = performance.now() - d0;
  if (spent > 0.05) app.drawMs = app.drawMs == null ? spent : 0.9 * app.drawMs + 0.1 * spent;
  requestAnimationFrame(loop);
}

/** Starts the loop. */
export function animate() { requestAnimationFrame(loop); }
