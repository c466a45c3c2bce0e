// @ts-check
// The page's wiring: loads the core, reads the link (link.js), builds the panels and hooks
// every control to its module (the 2-D lesson's own in lesson.js). The page owns no simulation
// state: one module worker per side (transport.js) runs each controller, and the animation loop
// (animation.js) draws their latest frames.
import init, * as wasm from './pkg/mpopi.js';
import { app, $, $as, invalidate, sides, poolSize } from './page-state.js';
import { installCore } from './core.js';
import { checkPresentations, presentation } from './worlds.js';
import { readLink, linkOf, SPEEDS, VIEWS, INSPECT_VIEWS, speedText } from './link.js';
import { SIDES, SCENARIOS, cloneForm, configOf, experimentCommand, scenarioForm, warnings } from './form.js';
import { cut, errorText } from './format.js';
import { showBanner, hideBanner } from './banner.js';
import { LAPTOP, placeBatchChart, selectTab } from './tabs.js';
import { buildSettings, onFormChange, showForm, showFormErrors, writeSettings, settingsRoot, updatePending } from './settings-panel.js';
import { buildScenarioMenu } from './scenarios-panel.js';
import { movePick, clearPick, toggleCompare, setMultiples, updateLensAxes, setInspect } from './inspector.js';
import { inspecting, sceneOf } from './scene.js';
import { hitTest } from './step-facts.js';
import { renderer, animate } from './animation.js';
import { download, fileStem, csvText } from './export.js';
import { hook } from './test-hook.js';
import { onChartResize } from './charts.js';
import { Experiment } from './experiment.js';
import { Tour } from './tour.js';
import {
  play, pause, step, reset, applyForm, replanShown, openScenario, openSeed, newSeed, setSpeed, setCap, updateTransport,
} from './transport.js';
import { push, changeLive } from './live-changes.js';
import { updateUrl } from './address-bar.js';
import { wireLesson, lessonClick } from './lesson.js';

/** @typedef {import('./link.js').TabName} TabName */

window.mpopi = hook;

/** A select's options from a table. @param {HTMLSelectElement} sel @param {{ value: string, text: string }[]} options @param {string} value */
function fillSelect(sel, options, value) {
  sel.innerHTML = '';
  for (const o of options) sel.append(new Option(o.text, o.value));
  sel.value = value;
}

/** What the tour needs to know of the race, and what it may do to it. @type {import('./tour.js').TourHooks} */
const tourHooks = {
  scenarios: SCENARIOS,
  /** Shows the tab that holds `el` (a stop outlining a chart on a laptop shows the Numbers). */
  reveal(el) { if (el.closest('.metrics')) selectTab('numbers'); },
  at(sc) {
    return {
      same: !!(app.scenario && app.scenario.id === sc.id && app.applied.seed === String(sc.seed)),
      steps: sides().map((s) => (s.frame ? s.frame.step : 0)),
      stopped: !app.playing && sides().every((s) => s.ready && !s.running),
      inspected: sides().every((s) => s.frame && s.frame.step > 0 && s.inspection && s.inspection.step === s.frame.step && s.inspection.iterations.length > 0),
    };
  },
  open(sc, stepTo) {
    app.form = scenarioForm(sc);
    showForm(app.form);
    applyForm(app.form, { until: stepTo, speed: Infinity });
  },
  runTo(stepTo) { play(stepTo, Infinity); },
  view({ multiples = '', inspect = '' } = {}) {
    app.scrub = null;
    setMultiples(multiples);
    if (app.inspect !== inspect) { setInspect(inspect); $as('#sel-inspect', HTMLSelectElement).value = inspect; updateLensAxes(); }
  },
};

async function main() {
  await init();
  installCore(wasm);
  checkPresentations();
  $('#version').textContent = `v${wasm.version()}`;
  renderer.setTrack(wasm.track_geometry());
  // The 2-D lesson's valley, drawn from the core's geometry.
  app.valley = { geometry: /** @type {import('./plane-view.js').ValleyGeometry} */ (wasm.valley_geometry()) };
  renderer.setValley(app.valley);
  renderer.setCartPole(/** @type {import('./cart-pole-view.js').CartPoleGeometry} */ (wasm.cart_pole_geometry()));

  const link = readLink(location.search);
  // On a laptop the side column opens on the race's numbers; leaving that layout while they are
  // shown brings the explanation back (the metrics then have their own column).
  selectTab(link.page.tab ?? (LAPTOP.matches ? 'numbers' : 'explain'));
  placeBatchChart();
  LAPTOP.addEventListener('change', () => { if (!LAPTOP.matches && app.tab === 'numbers') selectTab('explain'); });
  // In the 2-D lesson a valid change of the settings re-plans at once, at the step shown.
  buildSettings(settingsRoot(), (kind, side, key, value) => {
    onFormChange(kind, side, key, value);
    if (app.form.env === app.applied.env && presentation(app.applied.env).immediate) replanShown();
  });
  buildScenarioMenu((sc) => openScenario(sc));
  app.speed = link.page.speed;
  fillSelect($as('#sel-speed', HTMLSelectElement), SPEEDS.map((x) => ({ value: speedText(x.value), text: x.text })), speedText(app.speed));
  app.view = link.page.view;
  fillSelect($as('#sel-view', HTMLSelectElement), [...VIEWS], app.view);
  app.inspect = link.page.inspect;
  app.lensAxes = link.page.lens_axes;
  app.lensFrom = link.page.lens_from;
  app.cores = link.page.cores;
  // Workers per side: the page's own setting (the link's cores), applied when a race starts.
  const coresSel = $as('#f-cores', HTMLSelectElement);
  coresSel.value = app.cores == null ? 'auto' : String(app.cores);
  coresSel.onchange = () => { app.cores = coresSel.value === 'auto' ? null : Number(coresSel.value); updateUrl(); updatePending(); };
  $as('#sel-lens-from', HTMLSelectElement).value = app.lensFrom;
  fillSelect($as('#sel-inspect', HTMLSelectElement), [...INSPECT_VIEWS], app.inspect);

  app.applied = cloneForm(link.form);
  if (link.refused) {
    // The link's own settings, with the core's messages, to fix and apply.
    app.form = cloneForm(link.refused);
    showForm(app.form);
  } else {
    app.form = cloneForm(link.form);
    writeSettings(settingsRoot(), app.form);
    showFormErrors(); // a legal but degenerate value is warned about beside its field at once
  }
  const steps = link.page.steps;
  app.playing = !link.page.paused;
  applyForm(app.applied, { until: steps });
  if (link.page.paused && steps == null) { app.playing = false; updateTransport(); }
  const notes = [];
  if (link.refused) {
    const instead = link.fallback && link.page.scenario === link.fallback.id
      ? `Running ${link.fallback.title} without ${link.rejected.length === 1 ? 'it' : 'them'}`
      : `Running the page’s default race instead (${link.fallback ? link.fallback.title : ''})`;
    notes.push(`This link’s settings are invalid: ${link.rejected.join('\n')}\n${instead}; fix the fields in Settings and press Apply & reset.`);
  }
  if (link.ignored.length) notes.push(`Ignored in this link: ${link.ignored.map((x) => cut(x, 120)).join(', ')}.`);
  // A legal but degenerate setting (λ = 1e9) runs, and says what it does.
  if (!link.refused) notes.push(...warnings(link.form).map((w) => w.message));
  if (notes.length) showBanner(notes.join('\n'), false, { info: !link.refused });

  app.experiment = new Experiment({
    seeds: $as('#exp-n', HTMLInputElement), first: $as('#exp-seed', HTMLInputElement), run: $as('#exp-run', HTMLButtonElement),
    error: $('#exp-error'), progress: $as('#exp-progress', HTMLProgressElement), status: $('#exp-status'), summary: $('#exp-summary'),
    plot: $as('#exp-plot', HTMLCanvasElement), rows: $('#exp-rows'), rowsHead: $('#exp-rows-head'), rowsNote: $('#exp-rows-note'),
    csv: $as('#exp-csv', HTMLButtonElement), link: $as('#exp-link', HTMLButtonElement), linkNote: $('#exp-link-note'),
    linkOut: $as('#exp-link-out', HTMLAnchorElement), cli: $('#exp-cli'),
  }, {
    form: () => app.applied,
    configOf: (form, side) => configOf(form, side),
    command: experimentCommand,
    link: (form, n, seed) => linkOf(form, { tab: 'experiment', exp: n, exp_seed: seed, paused: true }),
    workers: () => 2 * poolSize(),
    onStart: () => { if (app.playing) pause(); },
    openSeed,
  });
  if (link.page.exp != null) {
    $as('#exp-n', HTMLInputElement).value = String(link.page.exp);
    if (link.page.exp_seed != null) $as('#exp-seed', HTMLInputElement).value = link.page.exp_seed;
    selectTab('experiment');
    app.experiment.start();
  }

  $('#banner .banner-close').onclick = () => hideBanner();
  $('#btn-play').onclick = () => (app.playing ? pause() : play());
  $('#btn-step').onclick = step;
  $('#btn-reset').onclick = reset;
  $('#btn-push').onclick = push;
  $as('#sel-speed', HTMLSelectElement).onchange = (e) => setSpeed(Number(selected(e) === 'max' ? Infinity : selected(e)));
  $as('#sel-view', HTMLSelectElement).onchange = (e) => {
    app.view = VIEWS.find((x) => x.value === selected(e))?.value ?? 'auto';
    for (const s of sides()) s.snapCamera = true;
    invalidate();
  };
  $as('#sel-cap', HTMLSelectElement).onchange = (e) => setCap(Number(selected(e)));
  for (const id of SIDES) $as(`#show-${id}`, HTMLInputElement).onchange = (e) => { app.show[id] = e.target instanceof HTMLInputElement && e.target.checked; invalidate(); };
  $as('#scrub', HTMLInputElement).oninput = (e) => { app.scrub = Number(selected(e)); invalidate(); };
  // ▶ ℓ: the paused step's batches one after another, from the unadapted ℓ = 0 to the plan's.
  $('#btn-scrub-play').onclick = () => {
    const scrub = $as('#scrub', HTMLInputElement), last = Number(scrub.max);
    let l = 0;
    const show = () => {
      if (!inspecting()) return;
      app.scrub = l;
      invalidate();
      if (++l <= last) setTimeout(show, SCRUB_MS);
    };
    show();
  };
  $as('#sel-multiples', HTMLSelectElement).onchange = (e) => setMultiples(selected(e));
  $as('#sel-inspect', HTMLSelectElement).onchange = (e) => { setInspect(/** @type {import('./link.js').InspectView} */ (selected(e))); updateLensAxes(); updateUrl(); };
  $as('#sel-lens-from', HTMLSelectElement).onchange = (e) => {
    const v = selected(e);
    app.lensFrom = v === 'b' || v === 'own' ? v : 'a';
    setInspect('lens');
    updateLensAxes();
    updateUrl();
  };
  $as('#sel-lens-axes', HTMLSelectElement).onchange = (e) => {
    const v = selected(e);
    setInspect('lens', v ? /** @type {[number, number][]} */ (v.split(',').map((x) => x.split(':').map(Number))) : null);
    updateUrl();
  };
  $('#btn-seed').onclick = () => newSeed(wasm.random_seed);
  app.tour = new Tour({
    button: $as('#btn-tour', HTMLButtonElement), card: $('#tour-card'), count: $('#tour-count'), title: $('#tour-title'), text: $('#tour-text'),
    status: $('#tour-status'), back: $as('#tour-back', HTMLButtonElement), next: $as('#tour-next', HTMLButtonElement),
    explore: $as('#tour-explore', HTMLButtonElement), rings: $('#tour-rings'),
  }, tourHooks);
  for (const t of document.querySelectorAll('.tabs button')) {
    if (t instanceof HTMLElement) t.onclick = () => selectTab(/** @type {TabName} */ (t.dataset.tab));
  }
  $('#btn-link').onclick = async () => {
    const url = location.href;
    try { await navigator.clipboard.writeText(url); showBanner('Link copied: opening it reproduces this run step for step.', true, { info: true }); }
    catch { showBanner(`Copy this link: ${url}`, true, { info: true }); }
  };
  // A projector's 1920 × 1080, laid out for that size, whatever the window.
  $('#btn-png').onclick = () => {
    renderer.exportPng(sceneOf(), PNG_SIZE[0], PNG_SIZE[1], (b) => b && download(`${fileStem()}.png`, b));
    invalidate({ charts: true });
  };
  $('#btn-csv').onclick = () => download(`${fileStem()}.csv`, new Blob([csvText()], { type: 'text/csv' }));
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof Element && e.target.closest('input, select, textarea')) return;
    if (e.key === ' ') { e.preventDefault(); if (app.playing) pause(); else play(); }
    else if (e.key === 'ArrowRight') { e.preventDefault(); step(); }
    else if (e.key === ']' || e.key === '[') { e.preventDefault(); movePick(e.key === ']' ? 1 : -1); }
    else if (e.key === 'Escape' && document.querySelector('.batch-chart.enlarged')) batchChart.click();
    else if (e.key === 'Escape' && document.body.classList.contains('focus-view')) $('#btn-enlarge').click();
    else if (e.key === 'Escape' && app.pick) clearPick();
  });
  // Point at (or tap) a sample or a plan while paused: the sample card shows its cost terms.
  /** @param {MouseEvent} e @param {boolean} sticky */
  const pickAt = (e, sticky) => {
    if (!inspecting() || !app.lastScene) return;
    const r = renderer.canvas.getBoundingClientRect();
    const hit = hitTest(app.lastScene.sides, renderer.views, e.clientX - r.left, e.clientY - r.top);
    if (hit && (!app.pick || hit.side !== app.pick.side || hit.j !== app.pick.j)) { app.pick = hit; invalidate(); }
    else if (!hit && sticky && app.pick) { app.pick = null; invalidate(); }
  };
  renderer.canvas.addEventListener('pointermove', (e) => { if (e.pointerType === 'mouse') pickAt(e, false); });
  wireLesson();
  renderer.canvas.addEventListener('click', (e) => { if (!lessonClick(e)) pickAt(e, true); });
  $('#sample-better').onclick = () => movePick(-1);
  $('#sample-worse').onclick = () => movePick(1);
  $('#sample-close').onclick = clearPick;
  for (const b of document.querySelectorAll('.btn-compare')) {
    if (b instanceof HTMLElement) b.onclick = () => toggleCompare(b.dataset.side === 'b' ? 'b' : 'a');
  }
  for (const b of document.querySelectorAll('.btn-lambda')) {
    if (b instanceof HTMLElement) b.onclick = () => changeLive({ [b.dataset.side === 'b' ? 'b' : 'a']: { lambda: b.dataset.lambda ?? '' } });
  }
  $('#btn-live').onclick = () => changeLive(null);
  // The cost-per-batch chart enlarges on a click, for a class (Esc or a click closes it).
  const batchChart = /** @type {HTMLElement} */ (document.querySelector('.batch-chart'));
  batchChart.onclick = () => { batchChart.classList.toggle('enlarged'); invalidate({ charts: true }); };
  // Enlarge: the view over the whole window, so each lens panel gets a class's room.
  $('#btn-enlarge').onclick = () => {
    const on = document.body.classList.toggle('focus-view');
    $('#btn-enlarge').textContent = on ? 'Back' : 'Enlarge';
    invalidate({ charts: true });
  };
  window.addEventListener('resize', () => invalidate({ charts: true }));
  onChartResize(() => invalidate({ charts: true }));
  updatePending();
  animate();
}

/** How long ▶ ℓ shows each batch of a step. */
const SCRUB_MS = 700;

/** The PNG export's size: a projector's, laid out for it (the canvas here may be 600 px wide). */
const PNG_SIZE = [1920, 1080];

/** The value of the input or select an event came from. @param {Event} e */
function selected(e) {
  const t = e.target;
  return t instanceof HTMLInputElement || t instanceof HTMLSelectElement ? t.value : '';
}

main().catch((e) => {
  app.bootError = errorText(e);
  console.error(e);
  showBanner(`The page could not start: ${app.bootError}`);
});
