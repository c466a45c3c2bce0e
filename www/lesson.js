// @ts-check
// The 2-D lesson's own controls (world valley, drawn by plane-view.js): a click on the landscape
// places the nominal plan U both proposals of the shown step start from (a schedule entry
// STEP:nominal:X/Y of the run), a rock dragged to a new place rebuilds both runs on the new
// landscape, "Rocks back" restores the measured layout, ×2 samples takes MPPI off the equal
// budget and back, and the λ control sets both sides' λ. Each re-plans the step shown at once
// (transport.js's replanShown), and the link and the CLI command carry what it changed.
import { app, $, $as, invalidate, sides } from './page-state.js';
import { SIDES, cloneForm, effective } from './form.js';
import { hopAt, rockAt, mapPoint, rocksText, rockCentres } from './plane-view.js';
import { writeSettings, settingsRoot } from './settings-panel.js';
import { renderer } from './animation.js';
import { LAMBDAS } from './lambda-control.js';
import { applyForm, replanShown } from './transport.js';

/** The 2-D lesson: starts both proposals of the shown step at `hop` (the nominal plan U, metres
 *  of hop) and plans that step again, a schedule entry STEP:nominal:X/Y of the run (link, CSV,
 *  CLI); both sides replay to it at once. @param {[number, number]} hop */
export function placeNominal(hop) {
  const at = Math.max(0, Math.min(...sides().map((s) => (s.frame ? s.frame.step : 0))) - 1);
  const round = (/** @type {number} */ v) => String(Math.round(v * 100) / 100);
  const entry = `${at}:nominal:${round(hop[0])}/${round(hop[1])}`;
  const keep = String(app.applied.disturb ?? '').split(',').map((e) => e.trim())
    .filter((e) => e && !new RegExp(`^${at}\\s*:\\s*nominal\\s*:`).test(e));
  const disturb = [...keep, entry].join(',');
  const form = { ...cloneForm(app.applied), disturb };
  app.form = { ...cloneForm(app.form), disturb };
  writeSettings(settingsRoot(), app.form);
  applyForm(form, { until: at + 1, speed: Infinity });
  // No banner (it would push the landscape down under the pointer): the scenario bar says that
  // the start point is the learner's, and the link, the CSV and the CLI command carry it.
}


/** Whether the last rock drag ended with the press that a click event now follows. */
let dragged = false;

/** Takes a click (or tap) on the scene canvas when it is the lesson's: the click that ends a
 *  rock's drag places nothing; one on the landscape places the nominal plan. False when the
 *  click is not the lesson's (a sample to pick). @param {MouseEvent} e */
export function lessonClick(e) {
  if (dragged) { dragged = false; return true; }
  const scene = app.lastScene;
  if (!scene || scene.world.view !== 'plane' || scene.inspect) return false;
  const r = renderer.canvas.getBoundingClientRect();
  const hit = hopAt(renderer.planePanels, e.clientX - r.left, e.clientY - r.top, app.valley ? app.valley.geometry.reach : 2);
  if (hit) placeNominal(hit.hop);
  return !!hit;
}

/** Hooks the lesson's rock drag to the scene canvas and its buttons and λ control to the page. */
export function wireLesson() {
  const canvas = renderer.canvas;
  // A rock dragged to a new place changes the world: both runs are rebuilt on the new landscape
  // and run to the step shown (the layout goes into the link and the CLI command). A press that
  // does not move is a click.
  /** @type {{ index: number, panel: import('./plane-view.js').PlanePanel, x: number, y: number, moved: boolean }|null} */
  let drag = null;
  /** The lesson's rock under a pointer at (clientX, clientY), and its panel, or null.
   *  @param {number} clientX @param {number} clientY */
  const rockUnder = (clientX, clientY) => {
    const scene = app.lastScene, g = app.valley ? app.valley.geometry : null;
    if (!scene || scene.world.view !== 'plane' || scene.inspect || !scene.rocks || !g) return null;
    const r = canvas.getBoundingClientRect();
    return rockAt(renderer.planePanels, clientX - r.left, clientY - r.top, scene.rocks, g.rock_radius);
  };
  canvas.addEventListener('pointerdown', (e) => {
    const hit = rockUnder(e.clientX, e.clientY);
    if (!hit) return;
    drag = { ...hit, x: e.clientX, y: e.clientY, moved: false };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    const g = app.valley ? app.valley.geometry : null;
    if (!drag || !g) return;
    if (!drag.moved && Math.hypot(e.clientX - drag.x, e.clientY - drag.y) < 4) return;
    drag.moved = true;
    const r = canvas.getBoundingClientRect();
    app.rockDrag = { index: drag.index, at: mapPoint(drag.panel, e.clientX - r.left, e.clientY - r.top, g) };
    invalidate();
  });
  const endDrag = () => {
    if (drag && drag.moved && app.rockDrag && app.lastScene && app.lastScene.rocks && app.valley) {
      const text = rocksText(app.lastScene.rocks);
      // Dragged back where the lesson has them: the measured layout again.
      if (text === rocksText(rockCentres(null, app.valley.geometry))) delete app.form.rocks;
      else app.form.rocks = text;
      dragged = true;
      replanShown();
    }
    drag = null;
    app.rockDrag = null;
    invalidate();
  };
  // On a touch screen a finger on a rock drags the rock, not the page.
  canvas.addEventListener('touchstart', (e) => {
    const t = e.touches[0];
    if (t && rockUnder(t.clientX, t.clientY)) e.preventDefault();
  }, { passive: false });
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  $('#btn-rocks').onclick = () => { delete app.form.rocks; replanShown(); };
  // The lesson's experiment: MPPI with twice the samples (off the equal budget), and back.
  $('#btn-double').onclick = () => {
    const k = Number(app.applied.a.samples), kb = effective(app.applied.b) ?? k;
    // Doubled: back to B's budget with the lock on again; else twice the samples, lock off.
    app.form.lock = k > kb;
    app.form.a.samples = String(k > kb ? kb : 2 * k);
    writeSettings(settingsRoot(), app.form);
    replanShown();
  };
  // Both sides' λ, re-planned at the step shown (as a Settings change).
  const range = $as('#lambda-range', HTMLInputElement);
  range.oninput = () => { $('#lambda-value').textContent = `= ${LAMBDAS[Number(range.value)]}`; };
  range.onchange = () => {
    const lambda = String(LAMBDAS[Number(range.value)]);
    for (const id of SIDES) app.form[id].lambda = lambda;
    writeSettings(settingsRoot(), app.form);
    replanShown();
  };
}
