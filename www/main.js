// The page: owns no simulation state. It starts one module worker per controller, sends them
// control messages (protocol.js), keeps the per-step metrics they report, and draws the latest
// frame in a requestAnimationFrame loop.
import init, * as wasm from './pkg/mpopi.js';
import { ToWorker, FromWorker, DEFAULT_TRACE_CAP, CONTROL_PERIOD_S, statIndex } from './protocol.js';
import { SceneRenderer, THEME } from './render.js';
import { lineChart, histogram, essBars, essScale, fmt, onChartResize } from './charts.js';
import * as ui from './ui.js';
import { SCENARIOS as MEASURED, DEFAULT_SCENARIO } from './scenarios.js';
import { MUJOCO_SCENARIOS } from './scenarios-mujoco.js';
import { Experiment } from './experiment.js';
import { Tour } from './tour.js';
import { hitTest, nextPick, sampleFacts, spread, adaptation, essNote, largerLambda } from './inspect.js';

const SCENARIOS = [...MEASURED, ...MUJOCO_SCENARIOS];
const LEAD = 2; // lockstep: a controller may run this many steps ahead of the other
const SLOW_STEP_S = 0.5; // a side planning one step for longer than this says so in its HUD
const PUSH_VALUE = 3; // the Push button's kick: per car 3 m/s sideways and 0.9 rad/s of yaw; HalfCheetah 3 m/s back, Ant sideways (see src/disturb.rs)

const $ = (sel) => document.querySelector(sel);

const app = {
  form: null,      // the settings being edited
  applied: null,   // the settings the running controllers were built from
  sides: {},
  playing: false,  // the user's intent: play or pause
  speed: 1,
  view: 'auto',
  cap: DEFAULT_TRACE_CAP,
  scrub: null,     // shown AIS iteration while inspecting (null: the final one)
  multiples: '',   // '' or the side ('a'|'b') whose AIS iterations are drawn side by side while inspecting
  fps: 0,
  dirty: true,
  chartsDirty: true,
  tab: 'explain', // the side column's tab (on a laptop 'numbers' shows the metrics there)
  show: { a: true, b: true },
  bootError: null,
  scenario: null,  // the preset the applied settings match (any seed), or null
  experiment: null,
  tour: null,
  pick: null,      // the inspected sample while paused: { side, j } (j: index among the kept, or 'plan')
  compare: null,   // the one-state comparison: the side whose step the other method re-plans, or null
  lockNote: null,  // the equal-budget lock's refusal, shown beside the field
};

function newHistory() { return { cols: {}, ms: [], digest: [], steps: [] }; }

function makeSide(id) {
  return {
    id, color: THEME[id], worker: null, epoch: 0, info: null, S: null, frame: null,
    history: newHistory(), inspection: null, error: null, fatal: false, running: false, done: false,
    msEma: null, ready: false, snapCamera: true, times: [],
    planning: null, // { step, since }: the step being planned and when it was asked for (performance.now())
  };
}

for (const id of ui.SIDES) app.sides[id] = makeSide(id);

// --- workers ---------------------------------------------------------------------------------

function spawn(side) {
  const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  w.onmessage = (e) => onWorkerMessage(side, e.data);
  w.onerror = (e) => {
    side.error = `worker failed to start: ${e.message || 'unknown error'}`;
    side.fatal = true;
    showBanner(`${side.id.toUpperCase()}: ${side.error}`);
    app.dirty = true;
  };
  return w;
}

function post(side, msg) { if (side.worker) side.worker.postMessage(msg); }

/** RUN/PAUSE/STEP carry a sequence number; STATE replies to older commands are ignored. */
function command(side, msg) { side.seq = (side.seq || 0) + 1; post(side, { ...msg, seq: side.seq }); }

function activeSides() { return Object.values(app.sides).filter((s) => s.ready && !s.done && !s.fatal); }

function limit() {
  const act = activeSides();
  // A side still loading (a MuJoCo worker takes seconds) holds the other at its first steps.
  const loading = Object.values(app.sides).filter((s) => s.worker && !s.ready && !s.fatal && !s.error);
  if (act.length + loading.length < 2) return Infinity;
  return Math.min(...act.map((s) => (s.frame ? s.frame.step : 0)), ...loading.map(() => 0)) + LEAD;
}

let lastLimit = null;
function updateLimit() {
  if (!app.playing) return;
  const l = limit();
  if (l === lastLimit) return;
  lastLimit = l;
  for (const s of Object.values(app.sides)) post(s, { type: ToWorker.LIMIT, limit: l });
}

function onWorkerMessage(side, msg) {
  if (msg.epoch !== side.epoch) return; // from a replaced controller
  switch (msg.type) {
    case FromWorker.READY:
      side.info = msg.info;
      side.S = statIndex(msg.info.stat_names);
      side.ready = true;
      side.error = null;
      updateSummaryHead();
      break;
    case FromWorker.FRAME: {
      side.frame = msg;
      const S = side.S;
      side.done = msg.stats[S.done] === 1;
      if (msg.step > 0) {
        const h = side.history;
        h.steps.push(msg.step);
        for (const name of side.info.stat_names) (h.cols[name] ||= []).push(msg.stats[S[name]]);
        h.ms.push(msg.msPerStep);
        h.digest.push(msg.digest);
        side.msEma = side.msEma == null ? msg.msPerStep : 0.85 * side.msEma + 0.15 * msg.msPerStep;
        side.times.push(performance.now());
        if (side.times.length > 60) side.times.shift();
      }
      if (side.inspection && side.inspection.step !== msg.step) side.inspection = null;
      if (side.replan && side.replan.step !== msg.step) side.replan = null;
      if (side.planning && msg.step >= side.planning.step) side.planning = null;
      app.dirty = true;
      app.chartsDirty = true;
      updateLimit();
      break;
    }
    case FromWorker.STATE:
      if (msg.seq !== side.seq) break;
      side.running = msg.running;
      side.done = msg.done;
      // Stopped without taking the step the page was timing (e.g. the episode was over).
      if (!msg.running && side.planning && msg.steps < side.planning.step) side.planning = null;
      if (!msg.running) onSideStopped();
      break;
    case FromWorker.PLANNING:
      // STEP already started the clock when it was sent; RUN steps start it here.
      if (!side.planning || side.planning.step !== msg.step) side.planning = { step: msg.step, since: performance.now() };
      break;
    case FromWorker.INSPECTION:
      if (side.frame && msg.step === side.frame.step) side.inspection = msg;
      app.dirty = true;
      updateScrubber();
      break;
    case FromWorker.REPLANNED:
      if (side.frame && msg.step === side.frame.step) side.replan = msg.result;
      app.dirty = true;
      break;
    case FromWorker.INFO:
      side.info = msg.info;
      updateSummaryHead();
      app.dirty = true;
      break;
    case FromWorker.ERROR:
      if (side.fatal) break; // keep the panic message
      side.error = msg.message;
      if (msg.scope === 'change') showBanner(`${side.id.toUpperCase()}: the change was refused: ${msg.message}`, true);
      if (msg.fatal) {
        side.fatal = true;
        side.running = false;
        side.planning = null;
        showBanner(`${side.id.toUpperCase()} · ${side.info ? side.info.label : 'controller'}: ${msg.message}\nThe other controller keeps running. Press Reset to restart.`);
      } else if (!side.ready) {
        showBanner(`${side.id.toUpperCase()}: ${msg.message}`);
      }
      app.dirty = true;
      updateLimit();
      break;
    default:
      break;
  }
}

/** A worker stopped (pause, step, `until`, episode over): when both did, bring them to the same
 *  control step (a paused side may be up to LEAD steps behind), then look inside that step. */
function onSideStopped() {
  const sides = Object.values(app.sides);
  if (app.playing && sides.every((s) => !s.running)) {
    app.playing = false;
    updateTransport();
  }
  if (!app.playing && !alignSteps()) requestInspection();
}

/** While paused: runs every live side that is behind up to the step of the one ahead (as fast as
 *  it goes); true while one has to catch up. */
function alignSteps() {
  const live = Object.values(app.sides).filter((s) => s.ready && !s.fatal && !s.done && s.frame);
  if (live.some((s) => s.running)) return true;
  const ahead = Math.max(...Object.values(app.sides).filter((s) => s.ready && !s.fatal && s.frame).map((s) => s.frame.step));
  const behind = live.filter((s) => s.frame.step < ahead);
  for (const s of behind) command(s, { type: ToWorker.RUN, speed: Infinity, limit: Infinity, until: ahead });
  return behind.length > 0;
}

/** Control steps per second of wall time over the last second or so, for the side that is
 *  slowest (what the race reaches), as a multiple of real time; null when not measured. */
function reachedSpeed() {
  const now = performance.now();
  let worst = null;
  for (const s of Object.values(app.sides)) {
    if (!s.running || s.done || s.times.length < 3) continue;
    const recent = s.times.filter((t) => now - t < 2000);
    if (recent.length < 3) return 0;
    const period = (s.info && s.info.control_period_s) || CONTROL_PERIOD_S;
    const rate = ((recent.length - 1) * 1000) / (recent[recent.length - 1] - recent[0]) / (1 / period);
    worst = worst == null ? rate : Math.min(worst, rate);
  }
  return worst;
}

function requestInspection() {
  for (const s of Object.values(app.sides)) {
    if (!s.ready || s.fatal || !s.frame || s.frame.step === 0) continue;
    if (s.inspection && s.inspection.step === s.frame.step) continue;
    post(s, { type: ToWorker.INSPECT, cap: app.cap });
  }
}

// --- transport -------------------------------------------------------------------------------

/** Whether every side's episode is over (nothing left to play). */
function allDone() {
  const sides = Object.values(app.sides);
  return sides.every((s) => s.ready && s.frame) && sides.every((s) => s.done || s.fatal);
}

/** Plays both sides (to `until` steps, then pauses) at `speed` (default: the Speed menu's). Once
 *  both episodes are over, Play runs the race again from the start. */
function play(until = Infinity, speed = app.speed) {
  if (allDone() && until === Infinity) { applyForm(app.applied, { until: Infinity, speed }); return; }
  hideBanner(true);
  app.playing = true;
  app.scrub = null;
  lastLimit = null;
  for (const s of Object.values(app.sides)) {
    s.inspection = null;
    if (s.fatal) continue;
    command(s, { type: ToWorker.RUN, speed, limit: limit(), until });
  }
  lastLimit = limit();
  updateTransport();
  app.dirty = true;
}

function pause() {
  app.playing = false;
  for (const s of Object.values(app.sides)) command(s, { type: ToWorker.PAUSE });
  updateTransport();
}

function step() {
  app.playing = false;
  app.scrub = null;
  const now = performance.now();
  for (const s of Object.values(app.sides)) {
    if (s.fatal) continue;
    if (s.ready && s.frame && !s.done) s.planning = { step: s.frame.step + 1, since: now };
    command(s, { type: ToWorker.STEP });
  }
  updateTransport();
}

/** Builds both controllers from `form` (already valid). Keeps playing if it was playing. */
function applyForm(form, { until = null, speed = app.speed } = {}) {
  app.applied = ui.cloneForm(form);
  app.current = null;
  app.scenario = ui.matchScenario(wasm, SCENARIOS, app.applied, { anySeed: true });
  updateScenario();
  updateUrl();
  if (app.experiment) app.experiment.describe();
  const wasPlaying = app.playing || until != null;
  app.playing = false;
  app.scrub = null;
  hideBanner();
  for (const id of ui.SIDES) {
    const side = app.sides[id];
    side.epoch += 1;
    Object.assign(side, { info: null, S: null, frame: null, history: newHistory(), inspection: null, error: null, running: false, done: false, msEma: null, ready: false, snapCamera: true, planning: null, times: [], replan: null });
    if (side.fatal || !side.worker) {
      if (side.worker) side.worker.terminate();
      side.worker = spawn(side);
      side.fatal = false;
    }
    post(side, { type: ToWorker.INIT, id, epoch: side.epoch, config: ui.configOf(app.applied, id, { race: true }) });
    post(side, { type: ToWorker.SET, cap: app.cap });
  }
  if (wasPlaying) play(until ?? Infinity, speed);
  updateTransport();
  updatePending();
  updateCli();
  app.dirty = true;
  app.chartsDirty = true;
}

/** Planner settings changed mid-race, from the next control step on, without a reset: `edits`
 *  ({ a?: { field: text }, b?: … }, form keys) or, when null, every planner field where the
 *  Settings form differs from the race. Each becomes a schedule entry STEP:set:SIDE.FIELD=VALUE
 *  of the run (link, CSV, CLI), so the run still replays to the bit. */
function changeLive(edits) {
  const act = Object.values(app.sides).filter((s) => s.ready && !s.fatal && !s.done);
  if (!act.length) return;
  const next = ui.cloneForm(app.current || app.applied);
  if (edits) {
    for (const [id, fields] of Object.entries(edits)) Object.assign(next[id], fields);
  } else {
    const envKeys = ['env', 'cars', 'seed', 'max_steps', 'budget', 'budget_ms'];
    const moved = envKeys.filter((k) => String(app.form[k]) !== String(app.applied[k]));
    if (moved.length) { showBanner(`Only planner settings change mid-race; ${moved.join(', ')} need Apply & reset.`, true); return; }
    for (const id of ui.SIDES) next[id] = { ...app.form[id] };
  }
  const errors = ui.validateForm(wasm, next);
  if (errors.a || errors.b) { ui.showErrors($('#settings'), errors); showBanner(`Not changed: ${(errors.a || errors.b).message}`, true); return; }
  if (!edits && app.lockNote) { showBanner(`Not changed: ${app.lockNote.message}`, true); return; }
  const at = Math.max(...act.map((s) => (s.frame ? s.frame.step : 0))) + (app.playing ? LEAD + 2 : 0);
  const entries = [];
  for (const id of ui.SIDES) {
    const list = ui.assignments(app.current || app.applied, next, id);
    if (!list.length) continue;
    post(app.sides[id], { type: ToWorker.CHANGE, step: at, assignment: list.join(',') });
    entries.push(...list.map((x) => `${at}:set:${id}.${x}`));
  }
  if (!entries.length) return;
  const disturb = [String(app.applied.disturb ?? '').trim(), ...entries].filter(Boolean).join(',');
  // The run keeps its start settings (the link replays from them) and gains the changes; the
  // form shows the settings now in force.
  app.applied = { ...app.applied, disturb };
  app.current = { ...next, disturb };
  app.form = { ...ui.cloneForm(app.form), ...ui.cloneForm(next), disturb };
  ui.writeSettings($('#settings'), app.form);
  app.scenario = ui.matchScenario(wasm, SCENARIOS, app.applied, { anySeed: true });
  updateScenario();
  updateUrl();
  updateCli();
  updatePending();
  showBanner(`From step ${at}: ${entries.join(', ')} (no reset; in the link, the CSV and the CLI command).`, true);
  $('#banner').classList.add('info');
  app.chartsDirty = true;
}

/** The same push for both sides: a kick before the same control step (a few steps ahead while
 *  playing, so that neither side has planned it yet), kept in the run's schedule (URL, CSV, CLI). */
function push() {
  const act = Object.values(app.sides).filter((s) => s.ready && !s.fatal && !s.done);
  if (act.length === 0) return;
  const at = Math.max(...act.map((s) => (s.frame ? s.frame.step : 0))) + (app.playing ? LEAD + 2 : 0);
  const entry = `${at}:kick:${PUSH_VALUE}`;
  for (const f of [app.applied, app.form, app.current].filter(Boolean)) {
    const prev = String(f.disturb ?? '').trim();
    f.disturb = prev ? `${prev},${entry}` : entry;
  }
  for (const s of act) post(s, { type: ToWorker.DISTURB, step: at, value: PUSH_VALUE });
  ui.writeSettings($('#settings'), app.form);
  updateUrl();
  updateCli();
  updatePending();
  showBanner(`Push: both sides get the same kick before step ${at} (${entry}; in the link, the CSV and the CLI command).`, true);
  $('#banner').classList.add('info');
}

function reset() {
  const ok = showFormErrors();
  if (!ok) {
    selectTab('settings');
    showBanner('A setting is invalid (see the message next to it); the race keeps running with the previous settings.', true);
    return false;
  }
  applyForm(app.form);
  return true;
}

function updateTransport() {
  const over = !app.playing && allDone();
  $('#btn-play').textContent = app.playing ? 'Pause' : over ? 'Run again' : 'Play';
  $('#btn-play').title = over ? 'Both episodes are over: run the race again from the start (as Reset)' : 'Play / pause (space)';
}

function updateUrl() {
  const q = ui.formToQuery(app.applied, { scenario: app.scenario ? app.scenario.id : null });
  history.replaceState(null, '', `${location.pathname}?${q}`);
}

// --- settings --------------------------------------------------------------------------------

function onFormChange(kind, side, key, value) {
  const f = app.form;
  if (kind === 'env') {
    if (key === 'env') {
      const seed = f.seed, lock = f.lock;
      app.form = ui.defaultForm(wasm, value, 1);
      Object.assign(app.form, { seed, lock });
    } else if (key === 'lock') {
      f.lock = value;
      if (value) app.lockNote = ui.lockOrRefuse(wasm, f, 'a');
    } else {
      f[key] = value;
    }
  } else if (key === 'method') {
    ui.switchMethod(f, side, value);
    app.lockNote = ui.lockOrRefuse(wasm, f, side, 'method');
  } else {
    f[side][key] = value;
    if (key === 'samples' || key === 'ais_iterations') app.lockNote = ui.lockOrRefuse(wasm, f, side, key);
  }
  ui.writeSettings($('#settings'), app.form);
  showFormErrors();
  updatePending();
}

/** The core's messages beside the fields, the equal-budget lock's refusal and the warnings for
 *  legal but degenerate values. */
function showFormErrors() {
  const errors = ui.validateForm(wasm, app.form);
  const ok = ui.showErrors($('#settings'), errors);
  if (app.lockNote && app.form.lock && ui.effective(app.form.a) !== ui.effective(app.form.b)) ui.showNote($('#settings'), app.lockNote, 'err');
  else app.lockNote = null;
  for (const w of ui.warnings(app.form)) ui.showNote($('#settings'), w, 'warn');
  return ok && !app.lockNote;
}

function updatePending() {
  const a = ui.cloneForm(app.form), b = ui.cloneForm(app.current || app.applied || app.form);
  a.lock = b.lock = true;
  const pending = !ui.sameForm(a, b);
  $('#pending').hidden = !pending;
  $('#btn-reset').classList.toggle('attention', pending);
  $('#btn-reset').textContent = pending ? 'Apply & reset' : 'Reset';
}

function updateCli() {
  const steps = Math.max(1, ...Object.values(app.sides).map((s) => (s.frame ? s.frame.step : 0)));
  const when = app.applied.env !== 'mountain-car' ? `after ${steps} steps` : 'once the episode is over';
  let text = ui.SIDES.map((id) => `# ${id.toUpperCase()}, ${when}:\n${ui.cliCommand(app.applied, id, steps)}`).join('\n');
  if (app.applied.budget === 'time') text = `# Same-time budget: not reproducible to the bit; these commands replay the same-samples run.\n${text}`;
  if (app.applied.env === 'half-cheetah' || app.applied.env === 'ant') text = `# MuJoCo: the CLI (built with --features mujoco) runs MuJoCo 3.3.7 natively, the page 3.3.8 in wasm; the runs part within a few steps, so the digests differ (docs/mujoco-drift.md).\n${text}`;
  if ($('#cli').textContent !== text) $('#cli').textContent = text;
}

/** The laptop layout (761–1199 px), where the metrics are a tab ("Numbers") of the side column. */
const LAPTOP = window.matchMedia('(min-width: 761px) and (max-width: 1199px)');

function selectTab(name) {
  if (name === 'numbers' && !LAPTOP.matches) name = 'explain'; // elsewhere the metrics always show
  for (const t of document.querySelectorAll('.tabs button')) t.setAttribute('aria-selected', String(t.dataset.tab === name));
  for (const p of ['explain', 'settings', 'experiment']) $(`#pane-${p}`).hidden = name !== p;
  $('.layout').dataset.tab = name;
  app.tab = name;
  if (name === 'experiment' && app.experiment) { app.experiment.describe(); app.experiment.render(); }
}

// --- scenarios -------------------------------------------------------------------------------

const SIDE_NAME = { a: 'A (orange)', b: 'B (blue)' };

/** The header's claim, the scenario menu, its one-line verdict and the "This race" block. */
function updateScenario() {
  const sc = app.scenario;
  const sel = $('#sel-scenario');
  sel.value = sc ? sc.id : '';
  const custom = sel.querySelector('option[value=""]');
  custom.hidden = !!sc;
  $('#scenario-about').hidden = !sc;
  if (!sc) {
    $('#claim').textContent = 'Same budget: adapting the proposal often beats adding samples, not always (see Scenario).';
    $('#claim').title = $('#claim').textContent;
    $('#scenario-verdict').textContent = 'not measured: try the Experiment tab';
    return;
  }
  const n = sc.numbers.n;
  const label = (id) => (sc[id].method === 'mppi' ? `MPPI ${sc[id].samples}` : `${{ ce: 'CE', cma: 'CMA-ES', pmc: 'PMC', mu: 'μ-AIS', 'mu-sigma': 'μΣ-AIS' }[sc[id].method]} ${sc[id].samples}×${sc[id].ais_iterations}`);
  const adaptive = (id) => sc[id].method !== 'mppi';
  let claim;
  if (sc.claim) claim = sc.claim;
  else if (sc.strength === 'small') claim = `Same budget (n = ${n}): a near tie here; ${label(sc.verdict)} is ahead only slightly, on reward per step.`;
  else if (sc.verdict === 'tie') claim = `Same budget, measured here (n = ${n}): a tie.`;
  else if (sc.verdict === 'mixed') claim = `Measured here (n = ${n}): mixed.`;
  else if (adaptive(sc.verdict) && !adaptive(sc.verdict === 'a' ? 'b' : 'a')) claim = `Same budget (n = ${n}): here adapting the proposal beats adding samples.`;
  else if (!adaptive(sc.verdict)) claim = `Same budget: here adding samples beats adapting (n = ${n}).`;
  else claim = `Same method and budget: here ${label(sc.verdict)} wins (n = ${n}).`;
  $('#claim').textContent = claim;
  $('#claim').title = claim;
  const tag = sc.claim ? `<b>one seed</b>, not a measurement` : sc.strength === 'small' ? `<b>near tie</b>: <span class="c-${sc.verdict}">${label(sc.verdict)}</span> slightly ahead on reward/step only, n = ${n}`
    : sc.verdict === 'tie' ? `<b>tie</b> at n = ${n}` : sc.verdict === 'mixed' ? `<b>mixed</b> at n = ${n}`
    : `<b class="c-${sc.verdict}">${label(sc.verdict)}</b> better, n = ${n}`;
  $('#scenario-verdict').innerHTML = `${tag} · <a href="#" id="scenario-more">what was measured</a>`;
  $('#scenario-more').onclick = (e) => { e.preventDefault(); selectTab('explain'); $('#scenario-about').scrollIntoView({ block: 'start' }); };
  $('#scenario-watch').innerHTML = `<b>Watch:</b> ${sc.watch}`;
  $('#scenario-sentence').innerHTML = `<b>Measured:</b> ${sc.sentence}`;
  $('#scenario-seed').textContent = sc.seedNote + (app.applied.seed !== String(sc.seed) ? ` (This race uses seed ${app.applied.seed}.)` : '');
  $('#scenario-cli').textContent = `${sc.commands.join('\n')}\n# raw results: ${sc.files.join(', ')}`;
}

function buildScenarioMenu() {
  const sel = $('#sel-scenario');
  sel.innerHTML = '';
  for (const sc of SCENARIOS) sel.append(new Option(sc.title, sc.id));
  sel.append(new Option('Custom settings', ''));
  sel.onchange = () => {
    const sc = SCENARIOS.find((x) => x.id === sel.value);
    if (!sc) { updateScenario(); return; }
    openScenario(sc);
  };
}

function openScenario(sc, { play: start = true } = {}) {
  app.form = ui.scenarioForm(wasm, sc);
  ui.writeSettings($('#settings'), app.form);
  ui.showErrors($('#settings'), ui.validateForm(wasm, app.form));
  if (start) app.playing = true;
  applyForm(app.form);
}

/** Opens one seed of the experiment in the race (and plays it). */
function openSeed(seed) {
  if (app.experiment && app.experiment.running()) return;
  const form = ui.cloneForm(app.experiment && app.experiment.state ? app.experiment.state.form : app.applied);
  form.seed = String(seed);
  app.form = ui.cloneForm(form);
  ui.writeSettings($('#settings'), app.form);
  app.playing = true;
  applyForm(form);
  document.querySelector('.stage').scrollIntoView({ block: 'nearest' });
}

let bannerSticky = false;
function showBanner(text, transient = false) {
  const b = $('#banner');
  b.querySelector('.banner-text').textContent = text;
  b.hidden = false;
  bannerSticky = !transient;
  b.classList.toggle('info', false);
  if (transient) setTimeout(() => { if (!bannerSticky) b.hidden = true; }, 6000);
}
function hideBanner(onlyTransient = false) {
  if (onlyTransient && bannerSticky) return;
  $('#banner').hidden = true;
  bannerSticky = false;
}

// --- drawing ---------------------------------------------------------------------------------

const renderer = new SceneRenderer($('#scene'));

function inspecting() {
  return !app.playing && Object.values(app.sides).some((s) => s.inspection && s.inspection.iterations.length);
}

function shownIteration(side) {
  if (inspecting() && side.inspection && side.inspection.iterations.length) {
    const its = side.inspection.iterations;
    const i = app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1);
    return { it: its[i], index: i, count: its.length, from: 'inspection' };
  }
  const it = side.frame && side.frame.iteration;
  return it ? { it, index: it.index, count: it.count, from: 'frame' } : null;
}

function rolloutsPerSecond(side) {
  if (!side.frame || side.msEma == null || side.msEma <= 0) return null;
  const r = side.frame.stats[side.S.rollouts];
  return (r / side.msEma) * 1000;
}

/** "planning step N… t s" while a side has been planning one step for more than SLOW_STEP_S. */
function planningText(side) {
  if (!side.planning || side.fatal || side.done) return null;
  const t = (performance.now() - side.planning.since) / 1000;
  return t > SLOW_STEP_S ? `planning step ${side.planning.step}… ${t.toFixed(1)} s` : null;
}

function hudLineOf(side) {
  const st = side.frame.stats, S = side.S;
  const car = side.info.env === 'car-racing';
  if (side.done) {
    if (side.info.env !== 'mountain-car' && !car) return `over: ${st[S.steps]} steps, total reward ${fmt(st[S.total_reward], 1)}`;
    return endReason(st, S, car);
  }
  if (side.info.replay) return `replay · step ${st[S.steps]} of ${side.info.replay.steps} · native digest ${side.info.replay.digest}`;
  const kick = S.kick != null && st[S.kick] ? `pushed ${fmt(st[S.kick], 1)} · ` : '';
  if (kick && !planningText(side)) return `${kick}${fmt(side.msEma, 1)} ms/step · ESS ${fmt(st[S.ess])}`;
  if (app.applied && app.applied.budget === 'time') {
    return planningText(side) || `${fmt(side.msEma, 1)} ms/step · ${fmt(st[S.rollouts], 0)} rollouts/step · ESS ${fmt(st[S.ess])}`;
  }
  return planningText(side) || `${fmt(side.msEma, 1)} ms/step · ${fmt(rolloutsPerSecond(side), 0)} rollouts/s · ESS ${fmt(st[S.ess])}`;
}

/** Why an episode ended, in a few words (short enough for every HUD width). */
function endReason(st, S, car) {
  if (!car) return st[S.success] ? `goal: ${st[S.steps] - 1} steps to goal` : 'out of time: 200 steps';
  if (st[S.success]) return `over: ${st[S.laps]} laps, clean`;
  if (st[S.laps] >= 2) return `over: ${st[S.laps]} laps, ${st[S.viol_beta] + st[S.viol_track] + st[S.viol_collision]} violation steps`;
  if (st[S.viol_track] > 10) return 'over: off track > 1 s';
  if (st[S.viol_beta] > 50) return 'over: drifting > 5 s';
  return `over: step cap ${st[S.steps]}`;
}

function iterationText(side, shown) {
  if (!shown) return side.info && side.info.replay ? 'replay of a native run: nothing is planned in this tab' : 'no step yet';
  const it = shown.it;
  const parts = [shown.count === 1 ? 'one batch (ℓ = 0)' : `ℓ = ${shown.index} of ${shown.count} batches`];
  if (it.final) parts.push('final batch → plan');
  parts.push(`ESS ${fmt(it.ess)} of ${it.samples}`);
  if (it.final && it.selected > 0 && shown.count < side.info.ais_iterations) {
    parts.push(`stopped early: the ${it.selected} elite costs agreed`);
  } else if (it.selected > 0) {
    parts.push(side.info.method === 'pmc' ? `${it.selected} distinct resampled` : `${it.selected} elites`);
  }
  return parts.join(' · ');
}

function sceneOf() {
  const insp = inspecting();
  const sides = [];
  let thin = [];
  for (const id of ui.SIDES) {
    const side = app.sides[id];
    if (!side.info || !side.frame) continue;
    const shown = shownIteration(side);
    const it = shown ? shown.it : null;
    if (it && it.thinned) thin.push(`${it.kept}/${it.samples}`);
    const car = side.info.env === 'car-racing';
    const its = shown && shown.from === 'inspection' ? side.inspection.iterations : null;
    sides.push({
      band: its && car && it.kept > 1 ? spread(it, side.info) : null,
      prevMean: its && car && shown.index > 0 ? its[shown.index - 1].mean : null,
      pick: app.pick && app.pick.side === id && its ? app.pick.j : null,
      id, color: side.color, info: side.info, state: side.frame.state, planned: side.frame.planned, bodies: side.frame.bodies,
      iteration: it, inspecting: insp && shown && shown.from === 'inspection', showSamples: app.show[id],
      name: `${id.toUpperCase()} · ${side.info.label}`,
      detail: `${budgetOf(side.info)} · T ${side.info.horizon}`,
      hudLine: hudLineOf(side), busy: !side.done && planningText(side) != null,
      iterLabel: iterationText(side, shown),
      error: side.fatal ? `crashed: ${side.error}` : null,
      snapCamera: side.snapCamera,
    });
    side.snapCamera = false;
  }
  const a = app.sides.a;
  const t = a.frame && a.S ? a.frame.stats[a.S.time_s] : 0;
  const env = app.applied ? app.applied.env : 'car-racing';
  const reached = app.playing ? reachedSpeed() : null;
  const asked = app.speed === Infinity ? 'max' : `×${app.speed}`;
  // The speed actually reached (the slowest side sets it) beside the one asked for.
  const speed = reached == null ? asked : `${asked}, reached ×${reached < 0.95 * app.speed || app.speed === Infinity ? fmt(reached, 1) : app.speed}`;
  const over = allDone() ? ' · both episodes over: Run again or Reset' : '';
  const compared = compareSides(sides, insp);
  const scene = {
    env, view: compared ? 'closeup' : app.view === 'auto' ? (insp ? 'closeup' : 'track') : app.view, sides: compared || sides, fps: app.fps,
    footLine: `${env !== 'mountain-car' ? `t = ${fmt(t, env === 'car-racing' ? 1 : 2)} s` : `step ${t}`} · speed ${speed} · ${app.fps.toFixed(0)} fps${insp ? ' · paused: inspecting' : ''}${over}`,
    thinNote: thin.length ? `samples drawn ${thin.join(' · ')}, thinned by rank` : null,
    multiples: compared ? null : multiplesOf(sides, insp),
  };
  app.lastScene = scene;
  return scene;
}

/** The one-state comparison: side X's step as it ran, beside the same step re-planned by the
 *  other side's method from X's state and nominal plan (a copy in X's worker), or null. */
function compareSides(sides, insp) {
  const from = app.compare && app.sides[app.compare];
  const own = from && sides.find((x) => x.id === app.compare);
  if (!insp || !own || !from.replan || from.replan.step !== from.frame.step || !from.replan.iterations.length) return null;
  const other = app.compare === 'a' ? 'b' : 'a';
  const r = from.replan, its = r.iterations;
  const i = app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1);
  const it = its[i];
  const info = { ...from.info, method: r.method, label: r.label, samples: r.samples, ais_iterations: r.ais_iterations, horizon: r.horizon, settings: app.sides[other].info.settings };
  const shown = { it, index: i, count: its.length, from: 'inspection' };
  const id = `${app.compare}2`;
  const car = info.env === 'car-racing';
  const twin = {
    ...own, id, color: THEME[other], info, planned: r.planned, iteration: it, inspecting: true, showSamples: true,
    band: car && it.kept > 1 ? spread(it, info) : null,
    prevMean: car && i > 0 ? its[i - 1].mean : null,
    pick: app.pick && app.pick.side === id ? app.pick.j : null,
    name: `${other.toUpperCase()}’s ${r.label.replace('MPOPI ', '')} from ${app.compare.toUpperCase()}’s state`,
    detail: `K ${r.samples} × L ${r.ais_iterations} · T ${r.horizon} · a copy: the race is untouched`,
    hudLine: `step ${r.step}: same state, same plan U, same noise`,
    iterLabel: iterationText({ info }, shown), snapCamera: own.snapCamera,
  };
  return [{ ...own, name: `${own.name} (as it ran)` }, twin];
}

/** Every AIS iteration of the side chosen in "Iterations" (while inspecting), or null. */
function multiplesOf(sides, insp) {
  const side = app.multiples && app.sides[app.multiples];
  const scene = sides.find((x) => x.id === app.multiples);
  if (!insp || !side || !scene || !side.inspection || !side.inspection.iterations.length) return null;
  const its = side.inspection.iterations;
  const car = side.info.env === 'car-racing';
  return {
    side: scene, iterations: its, shown: app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1), step: side.inspection.step,
    bands: car ? its.map((it) => (it.kept > 1 ? spread(it, side.info) : null)) : null,
    changes: car ? its.map((_, i) => adaptation(its, i, side.info)) : null,
  };
}

/** What the inspector box of side `id` shows: the side itself or, in the one-state comparison,
 *  for the other side's box, its method re-planned from the compared side's state. */
function inspectorSource(id) {
  const from = app.compare && app.sides[app.compare];
  const twin = app.lastScene && app.lastScene.sides.find((x) => x.id.length > 1);
  if (!from || id === app.compare || !twin || !from.replan || !inspecting()) return app.sides[id];
  const its = from.replan.iterations;
  return { ...app.sides[id], info: twin.info, inspection: { step: from.replan.step, iterations: its }, frame: from.frame, title: twin.name };
}

function drawInspector() {
  const sources = Object.fromEntries(ui.SIDES.map((id) => [id, inspectorSource(id)]));
  for (const id of ui.SIDES) {
    const side = sources[id];
    const box = document.querySelector(`.insp[data-side="${id}"]`);
    const shown = side.info ? shownIteration(side) : null;
    box.querySelector('h4').textContent = side.title || (side.info ? `${id.toUpperCase()} · ${side.info.label} · ${budgetOf(side.info)}` : id.toUpperCase());
    histogram(box.querySelector('.hist'), shown ? shown.it.weights : null, side.color);
    const its = inspecting() && side.inspection ? side.inspection.iterations : null;
    const scale = essScale(...ui.SIDES.map((x) => (inspecting() && sources[x].inspection ? sources[x].inspection.iterations : null)));
    essBars(box.querySelector('.essbars'), its, shown ? shown.index : 0, side.color, scale);
    let text = side.info ? iterationText(side, shown) : '';
    if (shown && shown.it.thinned) text += ` · ${shown.it.kept} of ${shown.it.samples} trajectories drawn`;
    const change = its && shown ? adaptation(its, shown.index, side.info) : null;
    if (change) {
      text += ` · ±1σ band ${fmt(change.band, 1)} m${shown.index > 0 ? ` (ℓ = 0: ${fmt(change.band0, 1)} m)` : ''}`;
      if (change.move != null) text += ` · mean moved ${fmt(change.move, 2)} m since ℓ = ${shown.index - 1}`;
    }
    box.querySelector('.insp-text').textContent = text;
    const note = its && shown ? essNote(shown.it, side.info.settings.lambda) : null;
    const noteEl = box.querySelector('.ess-note');
    noteEl.hidden = !note;
    if (note && noteEl.firstChild.textContent !== note) noteEl.firstChild.textContent = note;
    if (note) {
      const btn = noteEl.querySelector('.btn-lambda'), v = String(largerLambda(shown.it, side.info.settings.lambda));
      if (btn.dataset.lambda !== v) { btn.dataset.lambda = v; btn.textContent = `Try λ = ${v} from the next step`; }
    }
    const cmp = document.querySelector(`.btn-compare[data-side="${id}"]`);
    const other = id === 'a' ? 'b' : 'a';
    cmp.disabled = !inspecting() || !side.inspection || !app.sides[other].info;
    cmp.textContent = app.compare === id ? 'Back to the race' : `What would ${other.toUpperCase()} do from ${id.toUpperCase()}’s state?`;
    cmp.classList.toggle('attention', app.compare === id);
  }
  drawSampleCard();
}

/** The sample card: the picked sample's (or the plan's) cost terms, weight, rank and role. */
function drawSampleCard() {
  const card = $('#sample-card');
  const scene = app.lastScene;
  const s = app.pick && scene && inspecting() ? scene.sides.find((x) => x.id === app.pick.side) : null;
  card.hidden = !inspecting();
  for (const id of ['#sample-better', '#sample-worse', '#sample-close']) $(id).hidden = !s;
  if (!s || (app.pick.j !== 'plan' && (!s.iteration || !s.iteration.terms || app.pick.j >= s.iteration.kept))) {
    app.card = null;
    const hint = '<p class="help">Point at (or tap) a sampled line or a plan to see its cost terms, weight and rank; <kbd>]</kbd> <kbd>[</kbd> step through the samples by rank, <kbd>Esc</kbd> closes.</p>';
    const body = card.querySelector('.sample-body');
    if (body.innerHTML !== hint) body.innerHTML = hint;
    return;
  }
  const owner = app.sides[s.id[0]];
  const planTerms = s.id.length > 1 ? owner.replan && owner.replan.planTerms : owner.inspection && owner.inspection.planTerms;
  const f = sampleFacts(s, app.pick, owner.info.cost_terms, planTerms);
  app.card = f;
  const colour = s.id.length > 1 ? (s.id[0] === 'a' ? 'b' : 'a') : s.id;
  const sign = (v) => (v > 0 ? `+${fmt(v, 1)}` : fmt(v, 1));
  const chips = f.terms.filter(([, v]) => v !== 0).map(([n, v]) => `<span class="term" data-term="${n}">${n} <b>${sign(v)}</b></span>`);
  const zero = f.terms.filter(([, v]) => v === 0).map(([n]) => n);
  const html = `<p><i class="swatch s-pick"></i><b class="c-${colour}">${f.title}</b> · ${f.lines.join(' · ')}</p>`
    + `<p class="terms">cost S = <b data-term="total">${fmt(f.total, 1)}</b> = ${chips.join(' ')}${zero.length ? ` <span class="help">(0: ${zero.join(', ')})</span>` : ''} <span class="help">cost = −reward</span></p>`;
  const body = card.querySelector('.sample-body');
  if (body.innerHTML !== html) body.innerHTML = html;
  card.hidden = false;
}

/** Moves the pick one sample by rank (dir +1: worse, −1: better) on the picked side, or starts
 *  on the first side's plan. */
function movePick(dir) {
  const scene = app.lastScene;
  if (!scene || !inspecting()) return;
  const s = (app.pick && scene.sides.find((x) => x.id === app.pick.side)) || scene.sides.find((x) => x.iteration && x.iteration.terms);
  if (!s) return;
  app.pick = nextPick(s, app.pick, dir);
  app.dirty = true;
  drawSampleCard(); // the card follows the key at once, not at the next frame
}

/** Re-plans side `id`'s paused step with the other side's settings (on a copy in its worker), or
 *  leaves the comparison. */
function toggleCompare(id) {
  if (app.compare === id) { app.compare = null; app.pick = null; app.dirty = true; return; }
  const side = app.sides[id], other = id === 'a' ? 'b' : 'a';
  app.compare = id;
  app.pick = null;
  side.replan = null;
  post(side, { type: ToWorker.REPLAN, planner: ui.configOf(app.applied, other).planner, cap: app.cap });
  app.dirty = true;
}

function updateScrubber() {
  const insp = inspecting();
  const counts = Object.values(app.sides).map((s) => (s.inspection ? s.inspection.iterations.length : 0));
  const max = Math.max(1, ...counts);
  const scrub = $('#scrub');
  scrub.disabled = !insp;
  scrub.max = String(max - 1);
  const value = app.scrub == null ? max - 1 : Math.min(app.scrub, max - 1);
  scrub.value = String(value);
  $('#scrub-label').textContent = insp ? `ℓ = ${value} (0–${max - 1})` : 'ℓ = —';
  $('#scrub-hint').textContent = !insp ? 'Pause or Step first'
    : max === 1 ? 'one batch: nothing adapts (MPPI, or L = 1)'
    : value === 0 ? 'ℓ = 0: the unadapted proposal N(U, Σ)'
    : value === max - 1 ? `ℓ = ${value}: the last batch, refitted ${value}×; it forms the plan`
    : `ℓ = ${value}: drawn from the proposal refitted ${value}×`;
}

/** "New seed": a fresh seed from the platform's randomness (drawn in the wasm core), into the
 *  seed field, then Reset, so the race, the link and the CLI command carry it. */
function newSeed() {
  let seed;
  try { seed = String(wasm.random_seed()); } catch (e) {
    showBanner(`No new seed: ${e && e.message ? e.message : e}`, true);
    return;
  }
  app.form.seed = seed;
  ui.writeSettings($('#settings'), app.form);
  reset();
}

/** What the tour needs to know of the race, and what it may do to it. */
const tourHooks = {
  scenarios: SCENARIOS,
  /** Shows the tab that holds `el` (a stop outlining a chart on a laptop shows the Numbers). */
  reveal(el) { if (el.closest('.metrics')) selectTab('numbers'); },
  at(sc) {
    const sides = Object.values(app.sides);
    return {
      same: !!(app.scenario && app.scenario.id === sc.id && app.applied.seed === String(sc.seed)),
      steps: sides.map((s) => (s.frame ? s.frame.step : 0)),
      stopped: !app.playing && sides.every((s) => s.ready && !s.running),
      inspected: sides.every((s) => s.frame && s.frame.step > 0 && s.inspection && s.inspection.step === s.frame.step && s.inspection.iterations.length > 0),
    };
  },
  open(sc, step) {
    app.form = ui.scenarioForm(wasm, sc);
    ui.writeSettings($('#settings'), app.form);
    ui.showErrors($('#settings'), ui.validateForm(wasm, app.form));
    applyForm(app.form, { until: step, speed: Infinity });
  },
  runTo(step) { play(step, Infinity); },
  view({ multiples = '' } = {}) { app.scrub = null; setMultiples(multiples); },
};

function setMultiples(value) {
  app.multiples = value === 'a' || value === 'b' ? value : '';
  $('#sel-multiples').value = app.multiples;
  app.dirty = true;
}

// --- summary table and charts ------------------------------------------------------------------

/** MountainCar's reward for reaching the goal (src/env/mountain_car.rs); the scenario is judged by
 *  reaching the goal and the steps to it, so rewards are shown without it. */
const MC_GOAL_BONUS = 100000;

const SUMMARY_ROWS = {
  'car-racing': [
    ['Budget K×L', budgetRow],
    ['Steps · time', (s, st, S) => `${st[S.steps]} · ${fmt(st[S.time_s], 1)} s`],
    ['Total reward', (s, st, S) => fmt(st[S.total_reward], 1)],
    ['Reward / step', (s, st, S) => fmt(st[S.steps] ? st[S.total_reward] / st[S.steps] : NaN, 2)],
    ['Laps', (s, st, S) => `${st[S.laps]}${Number.isFinite(st[S.progress_laps]) ? ` (${(100 * st[S.progress_laps]).toFixed(0)} %)` : ''}`],
    ['Lap times', (s, st, S) => lapTimes(st, S)],
    ['Speed · |β|', (s, st, S) => `${fmt(st[S.speed], 1)} m/s · ${fmt(st[S.beta_deg], 1)}°`],
    ['Violations β·trk·col', (s, st, S) => `${st[S.viol_beta]} / ${st[S.viol_track]} / ${st[S.viol_collision]}`],
    ['ESS (final)', (s, st, S) => `${fmt(st[S.ess], 1)} of ${s.info.time_budget_ms == null ? s.info.samples : st[S.rollouts] / st[S.iterations]}`],
    ['ms / step', (s) => fmt(s.msEma, 1)],
    ['Rollouts / s', (s) => fmt(rolloutsPerSecond(s), 0)],
    ['Digest', digestText, 'mono'],
  ],
  'half-cheetah': [
    ['Budget K×L', budgetRow],
    ['Steps · time', (s, st, S) => `${st[S.steps]} · ${fmt(st[S.time_s], 2)} s`],
    ['Total reward', (s, st, S) => fmt(st[S.total_reward], 1)],
    ['Reward / step', (s, st, S) => fmt(st[S.steps] ? st[S.total_reward] / st[S.steps] : NaN, 2)],
    ['Torso x', (s, st, S) => `${fmt(st[S.position], 2)} m`],
    ['Forward speed', (s, st, S) => `${fmt(st[S.speed], 2)} m/s`],
    ['Shown', (s) => (s.info.replay ? `native run, seed ${s.info.replay.seed}` : 'live')],
    ['ESS (final)', (s, st, S) => `${fmt(st[S.ess], 1)} of ${s.info.samples}`],
    ['ms / step', (s) => fmt(s.msEma, 1)],
    ['Digest', digestText, 'mono'],
  ],
  'mountain-car': [
 ['Budget K×L', budgetRow],
    ['Steps', (s, st, S) => `${st[S.steps]}`],
    ['Goal', (s, st, S) => (st[S.success] ? `${st[S.steps] - 1} steps to goal` : st[S.done] ? 'not reached' : '—')],
    ['Reward − goal', (s, st, S) => fmt(st[S.total_reward] - (st[S.success] ? MC_GOAL_BONUS : 0), 2)],
    ['x · v', (s, st, S) => `${fmt(st[S.position], 3)} · ${fmt(st[S.velocity], 4)}`],
    ['ESS (final)', (s, st, S) => `${fmt(st[S.ess], 1)} of ${s.info.time_budget_ms == null ? s.info.samples : st[S.rollouts] / st[S.iterations]}`],
    ['ms / step', (s) => fmt(s.msEma, 2)],
    ['Rollouts / s', (s) => fmt(rolloutsPerSecond(s), 0)],
    ['Digest', digestText, 'mono'],
  ],
};

/** What each row of the summary table means (its tooltip). */
const ROW_TIPS = {
  'Budget K×L': 'Samples per batch K × batches per step L = rollouts per control step',
  'Steps · time': 'Control steps taken and simulated time (0.1 s per step)',
  'Steps': 'Control steps taken (actions applied)',
  'Total reward': 'Sum of the rewards so far (reward = −cost)',
  'Reward / step': 'Total reward divided by steps: speed bonus minus distance from the centre line, minus penalties',
  'Laps': 'Laps counted at the start line; in brackets the slowest car’s share of a lap, by distance',
  'Lap times': 'Time of lap 1, then of lap 2',
  'Speed · |β|': 'Mean speed over the cars and the largest drift angle β',
  'Violations β·trk·col': 'Steps with some car drifting past |β| = 45° / some car off the track / two cars within 4 m',
  'ESS (final)': 'Effective sample size 1/Σw² of the final batch, of its K samples',
  'ms / step': 'Wall time to plan and take one control step (in this browser)',
  'Rollouts / s': 'Simulated futures per second of wall time',
  'Digest': 'Running FNV-1a hash of every action and reward: equal digests mean the same run to the bit (the CLI prints it too)',
  'x · v': 'MountainCar state: position x and velocity v',
  'Reward − goal': 'Total reward without the 100 000 for reaching the goal (which would swamp the −1 per step)',
  'Goal': 'Steps to the goal, counted as the reference does (actions before the one that reached it)',
};

/** K × L, or in a same-time race the batch cap and the milliseconds per step. */
function budgetOf(info) {
  if (info.time_budget_ms == null) return `K ${info.samples} × L ${info.ais_iterations}`;
  return `${info.ais_iterations > 1 ? `K ${info.samples} × L ≤ ${info.ais_iterations}` : `K ≤ ${info.samples}`} in ${info.time_budget_ms} ms`;
}

function budgetRow(s) {
  const i = s.info;
  return i.time_budget_ms == null ? `${i.samples}×${i.ais_iterations}=${i.effective_samples}` : `${i.time_budget_ms} ms/step`;
}

/** The digest, or a note that a same-time run is not reproducible to the bit. */
function digestText(s) {
  return app.applied && app.applied.budget === 'time' ? `${s.frame.digest} (time budget: not reproducible)` : s.frame.digest;
}

function lapTimes(st, S) {
  const l1 = st[S.lap1_time], l2 = st[S.lap2_time];
  if (!Number.isFinite(l1)) return '—';
  return Number.isFinite(l2) ? `${l1.toFixed(1)} s, ${(l2 - l1).toFixed(1)} s` : `${l1.toFixed(1)} s`;
}

function updateSummaryHead() {
  for (const id of ui.SIDES) {
    const s = app.sides[id];
    $(`#sum-${id}`).textContent = s.info ? `${id.toUpperCase()} · ${s.info.label.replace('MPOPI ', '')}` : id.toUpperCase();
  }
  // Which colour is which planner, above the race.
  const who = (id) => { const s = app.sides[id]; return s.info ? `${s.info.label.replace('MPOPI ', '')} ${budgetOf(s.info).replace('K ', '').replace(' × L ', '×')}` : '…'; };
  const short = (id) => (app.sides[id].info ? app.sides[id].info.label.replace('MPOPI ', '') : '…');
  $('#legend').innerHTML = ui.SIDES.map((id) => `<span class="c-${id}" title="${id.toUpperCase()} (this colour): ${who(id)}"><i class="swatch s-${id}"></i>${id.toUpperCase()} ${short(id)}</span>`).join(' ');
}

function drawSummary() {
  const env = app.applied ? app.applied.env : 'car-racing';
  const rows = SUMMARY_ROWS[env];
  const body = $('#summary tbody');
  if (body.dataset.env !== env) {
    body.innerHTML = rows.map(([label, , cls]) => `<tr title="${ROW_TIPS[label] || ''}"><td>${label}</td><td class="${cls || ''}"></td><td class="${cls || ''}"></td></tr>`).join('');
    body.dataset.env = env;
  }
  rows.forEach(([, f], r) => {
    ui.SIDES.forEach((id, c) => {
      const s = app.sides[id];
      const cell = body.rows[r].cells[c + 1];
      const text = s.info && s.frame ? f(s, s.frame.stats, s.S) : '—';
      if (cell.textContent !== text) cell.textContent = text;
    });
  });
}

SUMMARY_ROWS.ant = SUMMARY_ROWS['half-cheetah'];

const CHARTS = {
  'car-racing': [
    ['reward', 'Reward per step', ''],
    ['total_reward', 'Cumulative reward', ''],
    ['speed', 'Speed (m/s, mean over cars)', ''],
    ['beta_deg', '|β| drift angle (°, max over cars)', ''],
    ['ess', 'ESS as % of K (final batch)', 'share'],
  ],
  'half-cheetah': [
    ['reward', 'Reward per step', ''],
    ['total_reward', 'Cumulative reward', ''],
    ['speed', 'Forward speed (m/s)', ''],
    ['position', 'Torso x (m)', ''],
    ['ess', 'ESS as % of K (final batch)', 'share'],
  ],
  'mountain-car': [
    ['position', 'Position x (goal at 0.45)', ''],
    ['total_reward', 'Cumulative reward without the 100 000 goal bonus', 'bonus'],
    ['velocity', 'Velocity v', ''],
    ['ess', 'ESS as % of K (final batch)', 'share'],
  ],
};

CHARTS.ant = CHARTS['half-cheetah'];

function drawCharts() {
  const env = app.applied ? app.applied.env : 'car-racing';
  const defs = CHARTS[env];
  const root = $('#charts');
  if (root.dataset.env !== env) {
    root.innerHTML = defs.map(([k, title]) => `<div class="chart" data-chart="${k}"><h5><span>${title}</span><span class="vals"></span></h5><canvas></canvas></div>`).join('');
    root.dataset.env = env;
  }
  const xMax = Math.max(10, ...Object.values(app.sides).map((s) => s.history.steps.length));
  const bonus = Object.fromEntries(defs.map(([k, , how]) => [k, how === 'bonus']));
  const share = Object.fromEntries(defs.map(([k, , how]) => [k, how === 'share']));
  for (const [k] of defs) {
    const box = root.querySelector(`[data-chart="${k}"]`);
    const series = [];
    const vals = [];
    for (const id of ui.SIDES) {
      const s = app.sides[id];
      const raw = s.history.cols[k] || [];
      // MountainCar's goal bonus would flatten the curve: it is drawn without it.
      // ESS as a share of the batch's K: one scale for both sides, whatever their K.
      const ks = s.history.cols.rollouts && s.history.cols.iterations;
      const ys = bonus[k] ? raw.map((v) => (v > MC_GOAL_BONUS / 2 ? v - MC_GOAL_BONUS : v))
        : share[k] && ks ? raw.map((v, i) => (100 * v * s.history.cols.iterations[i]) / s.history.cols.rollouts[i]) : raw;
      series.push({ xs: s.history.steps, ys, color: s.color });
      vals.push(`<span class="c-${id}">${ys.length ? fmt(ys[ys.length - 1], k === 'velocity' ? 4 : k === 'position' ? 3 : 1) : '—'}</span>`);
    }
    const marks = app.applied ? ui.SIDES.flatMap((id) => ui.changeSteps(app.applied.disturb, id).map((step) => ({ step, color: app.sides[id].color }))) : [];
    lineChart(box.querySelector('canvas'), { series, xMax, zero: k === 'ess', marks });
    const v = vals.join(' · ');
    const el = box.querySelector('.vals');
    if (el.innerHTML !== v) el.innerHTML = v;
  }
}

// --- animation loop ----------------------------------------------------------------------------

/** Whether to hold a redraw for a moment: while racing, each side delivers one frame per
 *  control period, at its own phase; waiting until every running side has a frame not yet drawn
 *  (for at most one period at the chosen speed, so never at "max") draws both new states at once
 *  instead of in two frames: half the painting, which with four cars costs the workers CPU they
 *  need. Nothing waits on a slow or stopped side for longer than that period. */
let holdSince = null;
const drawnFrames = new Map();
function awaitingPartner(now) {
  const live = Object.values(app.sides).filter((s) => s.running && !s.done && s.frame);
  const fresh = live.filter((s) => drawnFrames.get(s) !== s.frame).length;
  const holdMs = Number.isFinite(app.speed) ? Math.min(100, (1000 * CONTROL_PERIOD_S) / app.speed) : 0;
  if (live.length < 2 || fresh === 0 || fresh === live.length || holdMs < 20) { holdSince = null; return false; }
  if (holdSince == null) holdSince = now;
  if (now - holdSince < holdMs) return true;
  holdSince = null;
  return false;
}

function noteDrawnFrames() {
  for (const s of Object.values(app.sides)) drawnFrames.set(s, s.frame);
}

let fpsCount = 0, fpsT0 = performance.now(), lastCharts = 0;
function loop(t) {
  fpsCount++;
  if (t - fpsT0 >= 1000) {
    app.fps = (fpsCount * 1000) / (t - fpsT0);
    fpsCount = 0; fpsT0 = t;
    app.dirty = true;
  }
  if (renderer.resize()) { app.dirty = true; app.chartsDirty = true; }
  // A slow step's clock in the HUD ticks in tenths of a second.
  const busy = Object.values(app.sides).map(planningText).join('|');
  if (busy !== app.busyKey) { app.busyKey = busy; app.dirty = true; }
  const d0 = performance.now();
  let drew = false;
  if (app.dirty && renderer.track && !awaitingPartner(t)) {
    drew = true;
    app.dirty = false;
    noteDrawnFrames();
    const moving = renderer.draw(sceneOf());
    if (moving) app.dirty = true;
    drawInspector();
    updateScrubber();
  }
  // Charts go with a scene redraw (one canvas commit for both), or on their own when the scene
  // has not been redrawn for a while.
  if (app.chartsDirty && t - lastCharts > 120 && (drew || t - lastCharts > 300)) {
    app.chartsDirty = false;
    lastCharts = t;
    drawSummary();
    drawCharts();
    updateCli();
  }
  const spent = performance.now() - d0;
  if (spent > 0.05) app.drawMs = app.drawMs == null ? spent : 0.9 * app.drawMs + 0.1 * spent;
  requestAnimationFrame(loop);
}

// --- export ------------------------------------------------------------------------------------

function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function fileStem() {
  const f = app.applied;
  const steps = Math.max(0, ...Object.values(app.sides).map((s) => (s.frame ? s.frame.step : 0)));
  return `mpopi-${f.env}${f.env === 'car-racing' ? `-${f.cars}car` : ''}-${f.a.method}-vs-${f.b.method}-seed${f.seed}-step${steps}`;
}

/** Per-step metrics of both controllers as CSV text. */
function csvText() {
  const names = (app.sides.a.info || app.sides.b.info || { stat_names: [] }).stat_names;
  const lines = [['controller', 'planner', ...names, 'ms_per_step', 'digest', 'set'].join(',')];
  for (const id of ui.SIDES) {
    const s = app.sides[id];
    if (!s.info) continue;
    const h = s.history;
    // The parameter changes of the run's schedule that took effect at each step (FIELD=VALUE;…).
    const changes = new Map();
    for (const e of ui.sideSchedule(app.applied ? app.applied.disturb : '', id).split(',')) {
      const m = /^(\d+):set:(.*)$/.exec(e.trim());
      if (m) changes.set(Number(m[1]), [...(changes.get(Number(m[1])) || []), m[2]]);
    }
    for (let i = 0; i < h.steps.length; i++) {
      const row = [id, s.info.method];
      for (const n of names) { const v = h.cols[n] ? h.cols[n][i] : NaN; row.push(Number.isFinite(v) ? String(v) : ''); }
      row.push(h.ms[i].toFixed(3), h.digest[i], (changes.get(h.steps[i] - 1) || []).join(';'));
      lines.push(row.join(','));
    }
  }
  return lines.join('\n') + '\n';
}

// --- test/status hook ----------------------------------------------------------------------------

function sideStatus(s) {
  const st = s.frame ? s.frame.stats : null;
  const S = s.S;
  return {
    id: s.id,
    method: s.info ? s.info.method : null,
    label: s.info ? s.info.label : null,
    samples: s.info ? s.info.samples : null,
    iterations: s.info ? s.info.ais_iterations : null,
    lambda: s.info ? s.info.settings.lambda : null,
    steps: s.frame ? s.frame.step : 0,
    totalReward: st ? st[S.total_reward] : 0,
    laps: st && S.laps != null && Number.isFinite(st[S.laps]) ? st[S.laps] : 0,
    lastError: s.error,
    digest: s.frame ? s.frame.digest : null,
    ess: st ? st[S.ess] : null,
    msPerStep: s.msEma,
    rolloutsPerSecond: rolloutsPerSecond(s),
    running: s.running,
    done: s.done,
    fatal: s.fatal,
    historyLength: s.history.steps.length,
    inspectedIterations: s.inspection ? s.inspection.iterations.length : 0,
    planning: planningText(s),
    hud: s.info && s.frame ? hudLineOf(s) : null,
    rollouts: st ? st[S.rollouts] : null,
    kick: st && S.kick != null ? st[S.kick] : null,
    disturb: s.info ? s.info.disturb : null,
    timeBudgetMs: s.info ? s.info.time_budget_ms : null,
  };
}

window.mpopi = Object.freeze({
  /** Read-only status: per controller { steps, totalReward, laps, lastError, digest, ess, msPerStep, … } plus fps. */
  status() {
    const a = sideStatus(app.sides.a), b = sideStatus(app.sides.b);
    return { fps: app.fps, drawMs: app.drawMs ?? null, reachedSpeed: app.playing ? reachedSpeed() : null, playing: app.playing, inspecting: inspecting(), multiples: app.multiples, env: app.applied ? app.applied.env : null, a, b, controllers: [a, b], bootError: app.bootError };
  },
  /** Runs both controllers to `n` steps from now (at the current speed), then pauses. */
  push,
  runSteps(n) { const base = Math.min(...Object.values(app.sides).map((s) => (s.frame ? s.frame.step : 0))); play(base + n); },
  play: () => play(),
  pause,
  step,
  reset,
  /** Test hook: make one controller's wasm module panic. */
  panic(id, message = 'test panic from the page') { post(app.sides[id], { type: ToWorker.PANIC, message }); },
  csv: csvText,
  /** The Experiment tab: { running, n, seed, done, total, results: { a: [...], b: [...] }, summary, csv }. */
  experiment: () => (app.experiment ? JSON.parse(JSON.stringify(app.experiment.snapshot())) : null),
  /** The scenario presets and the one the race matches. */
  scenario: () => (app.scenario ? app.scenario.id : null),
  /** Where each side's HUD is drawn: { a: { x, y, w, h, full }, b: … } in CSS px of the canvas
   *  (full: its lines are not shortened). */
  hud: () => JSON.parse(JSON.stringify(renderer.hud)),
  /** The guided tour: { active, started, index, count, arrived, step, scenario, targets }. */
  tour: () => (app.tour ? app.tour.snapshot() : null),
  /** The sample card while paused: { title, lines, terms: [[name, value]], total, j } or null, and
   *  the pick ({ side, j }). */
  card: () => (app.card ? JSON.parse(JSON.stringify({ ...app.card, pick: app.pick })) : null),
  /** The picked sample: { side, j } or null (set at once by the pointer, drawn at the next frame). */
  pick: () => (app.pick ? { ...app.pick } : null),
  /** The one-state comparison: { from, step, label, iterations } once its re-plan arrived, else null. */
  compare: () => {
    const s = app.compare && app.sides[app.compare];
    return s && s.replan ? { from: app.compare, step: s.replan.step, label: s.replan.label, iterations: s.replan.iterations.length, drawn: (app.lastScene ? app.lastScene.sides.map((x) => x.id) : []) } : null;
  },
  /** Where the cars were last drawn, as boxes in page CSS px: [{ side, x, y, w, h }]. */
  cars: () => {
    const r = document.querySelector('#scene').getBoundingClientRect();
    return renderer.carBoxes.map((b) => ({ side: b.side, x: b.x + r.left, y: b.y + r.top, w: b.w, h: b.h }));
  },
  /** The applied seed (as the seed field and the link carry it). */
  seed: () => (app.applied ? String(app.applied.seed) : null),
});

// --- start -------------------------------------------------------------------------------------

async function main() {
  await init();
  $('#version').textContent = `v${wasm.version()}`;
  renderer.setTrack(wasm.track_geometry());

  const params = new URLSearchParams(location.search);
  // On a laptop the side column opens on the race's numbers; leaving that layout while they are
  // shown brings the explanation back (the metrics then have their own column).
  selectTab(LAPTOP.matches ? 'numbers' : 'explain');
  LAPTOP.addEventListener('change', () => { if (!LAPTOP.matches && app.tab === 'numbers') selectTab('explain'); });
  ui.buildSettings($('#settings'), wasm.methods(), onFormChange);
  buildScenarioMenu();
  // A link names a scenario (or none: the default one when it sets no field). Every field of
  // the link applies on top of that scenario; without one, to the environment's defaults.
  const ignored = ui.ignoredQueryFields(location.search);
  let scenario = null;
  if (params.has('scenario')) {
    scenario = SCENARIOS.find((x) => x.id === params.get('scenario')) || null;
    if (!scenario) ignored.push(`scenario=${params.get('scenario')}`);
  } else if (!ui.hasConfigFields(location.search)) {
    scenario = SCENARIOS.find((x) => x.id === DEFAULT_SCENARIO) || SCENARIOS[0];
  }
  let form = scenario && !ui.hasConfigFields(location.search)
    ? ui.scenarioForm(wasm, scenario)
    : ui.formFromQuery(wasm, location.search, scenario ? ui.scenarioForm(wasm, scenario) : null);
  let errors = ui.validateForm(wasm, form);
  let linkError = null;
  if (errors.a || errors.b) {
    const rejected = ui.rejectedFields(wasm, location.search, scenario ? ui.scenarioForm(wasm, scenario) : null);
    linkError = rejected.length ? rejected.join('\n') : ui.cut((errors.a || errors.b).message, 200);
    app.form = form;
    ui.writeSettings($('#settings'), form);
    ui.showErrors($('#settings'), errors);
    // The page's own default race (the one it opens on), not an environment's defaults.
    const home = SCENARIOS.find((x) => x.id === DEFAULT_SCENARIO) || SCENARIOS[0];
    form = ui.scenarioForm(wasm, home);
    app.linkFallback = home.title;
  }
  const option = (sel, v) => [...$(sel).options].some((o) => o.value === v);
  const skip = (k) => ignored.push(`${k}=${ui.cut(params.get(k), 40)}`);
  if (params.has('speed')) {
    const v = params.get('speed');
    if (v === 'max' || Number(v) > 0) {
      app.speed = v === 'max' ? Infinity : Number(v);
      $('#sel-speed').value = v === 'max' ? 'max' : String(app.speed);
    } else skip('speed');
  }
  if (params.has('view')) {
    if (option('#sel-view', params.get('view'))) { app.view = params.get('view'); $('#sel-view').value = app.view; } else skip('view');
  }
  if (params.has('tab')) {
    if (['numbers', 'explain', 'settings', 'experiment'].includes(params.get('tab'))) selectTab(params.get('tab')); else skip('tab');
  }
  if (params.has('steps') && !/^[1-9][0-9]*$/.test(params.get('steps'))) skip('steps');
  const expN = params.has('exp') && /^[1-9][0-9]*$/.test(params.get('exp')) ? params.get('exp') : null;
  if (params.has('exp') && !expN) skip('exp');
  if (params.has('exp_seed') && !/^[0-9]+$/.test(params.get('exp_seed'))) skip('exp_seed');
  if (params.has('paused') && !['0', '1'].includes(params.get('paused'))) skip('paused');

  app.applied = ui.cloneForm(form);
  if (!linkError) {
    app.form = ui.cloneForm(form);
    ui.writeSettings($('#settings'), app.form);
  }
  const steps = params.has('steps') ? Number(params.get('steps')) : null;
  const paused = params.get('paused') === '1';
  app.playing = !paused;
  applyForm(app.applied, { until: Number.isInteger(steps) && steps > 0 ? steps : null });
  if (paused && !(steps > 0)) { app.playing = false; updateTransport(); }
  const notes = [];
  if (linkError) notes.push(`This link’s settings are invalid: ${linkError}\nRunning the page’s default race instead (${app.linkFallback}); fix the fields in Settings and press Apply & reset.`);
  if (ignored.length) notes.push(`Ignored in this link (unknown, or not for this environment): ${ignored.map((x) => ui.cut(x, 60)).join(', ')}.`);
  if (notes.length) {
    showBanner(notes.join('\n'));
    $('#banner').classList.toggle('info', !linkError);
  }
  // applyForm wrote the URL of the applied (default) config; keep the extra flags out of it.

  app.experiment = new Experiment({
    seeds: $('#exp-n'), first: $('#exp-seed'), run: $('#exp-run'), error: $('#exp-error'), progress: $('#exp-progress'),
    status: $('#exp-status'), summary: $('#exp-summary'), plot: $('#exp-plot'), rows: $('#exp-rows'), rowsHead: $('#exp-rows-head'),
    rowsNote: $('#exp-rows-note'), csv: $('#exp-csv'), link: $('#exp-link'), linkNote: $('#exp-link-note'), linkOut: $('#exp-link-out'), cli: $('#exp-cli'),
  }, {
    form: () => app.applied,
    configOf: ui.configOf,
    command: (form, side, n) => ui.experimentCommand(form, side, n),
    query: (form, extra) => ui.formToQuery(form, extra),
    onStart: () => { if (app.playing) pause(); },
    openSeed,
  });
  if (expN) {
    $('#exp-n').value = expN;
    if (params.has('exp_seed') && /^[0-9]+$/.test(params.get('exp_seed'))) $('#exp-seed').value = params.get('exp_seed');
    selectTab('experiment');
    app.experiment.start();
  }

  $('#banner .banner-close').onclick = () => hideBanner();
  $('#btn-play').onclick = () => (app.playing ? pause() : play());
  $('#btn-step').onclick = step;
  $('#btn-reset').onclick = reset;
  $('#btn-push').onclick = push;
  $('#sel-speed').onchange = (e) => {
    app.speed = e.target.value === 'max' ? Infinity : Number(e.target.value);
    for (const s of Object.values(app.sides)) post(s, { type: ToWorker.SPEED, speed: app.speed });
    app.dirty = true;
  };
  $('#sel-view').onchange = (e) => { app.view = e.target.value; for (const s of Object.values(app.sides)) s.snapCamera = true; app.dirty = true; };
  $('#sel-cap').onchange = (e) => {
    app.cap = Number(e.target.value);
    for (const s of Object.values(app.sides)) { post(s, { type: ToWorker.SET, cap: app.cap }); s.inspection = null; }
    if (!app.playing) requestInspection();
    app.dirty = true;
  };
  for (const id of ui.SIDES) $(`#show-${id}`).onchange = (e) => { app.show[id] = e.target.checked; app.dirty = true; };
  $('#scrub').oninput = (e) => { app.scrub = Number(e.target.value); app.dirty = true; };
  $('#sel-multiples').onchange = (e) => setMultiples(e.target.value);
  $('#btn-seed').onclick = newSeed;
  app.tour = new Tour({
    button: $('#btn-tour'), card: $('#tour-card'), count: $('#tour-count'), title: $('#tour-title'), text: $('#tour-text'),
    status: $('#tour-status'), back: $('#tour-back'), next: $('#tour-next'), explore: $('#tour-explore'), rings: $('#tour-rings'),
  }, tourHooks);
  for (const t of document.querySelectorAll('.tabs button')) t.onclick = () => selectTab(t.dataset.tab);
  $('#btn-link').onclick = async () => {
    const url = location.href;
    try { await navigator.clipboard.writeText(url); showBanner('Link copied: opening it reproduces this run step for step.', true); }
    catch { showBanner(`Copy this link: ${url}`, true); }
    $('#banner').classList.add('info');
  };
  $('#btn-png').onclick = () => $('#scene').toBlob((b) => b && download(`${fileStem()}.png`, b), 'image/png');
  $('#btn-csv').onclick = () => download(`${fileStem()}.csv`, new Blob([csvText()], { type: 'text/csv' }));
  document.addEventListener('keydown', (e) => {
    if (e.target.closest('input, select, textarea')) return;
    if (e.key === ' ') { e.preventDefault(); app.playing ? pause() : play(); }
    else if (e.key === 'ArrowRight') { e.preventDefault(); step(); }
    else if (e.key === ']' || e.key === '[') { e.preventDefault(); movePick(e.key === ']' ? 1 : -1); }
    else if (e.key === 'Escape' && app.pick) { app.pick = null; app.dirty = true; drawSampleCard(); }
  });
  // Point at (or tap) a sample or a plan while paused: the sample card shows its cost terms.
  const pickAt = (e, sticky) => {
    if (!inspecting() || !app.lastScene) return;
    const r = $('#scene').getBoundingClientRect();
    const hit = hitTest(app.lastScene.sides, renderer.views, e.clientX - r.left, e.clientY - r.top);
    if (hit && (!app.pick || hit.side !== app.pick.side || hit.j !== app.pick.j)) { app.pick = hit; app.dirty = true; }
    else if (!hit && sticky && app.pick) { app.pick = null; app.dirty = true; }
  };
  $('#scene').addEventListener('pointermove', (e) => { if (e.pointerType === 'mouse') pickAt(e, false); });
  $('#scene').addEventListener('click', (e) => pickAt(e, true));
  $('#sample-better').onclick = () => movePick(-1);
  $('#sample-worse').onclick = () => movePick(1);
  $('#sample-close').onclick = () => { app.pick = null; app.dirty = true; };
  for (const b of document.querySelectorAll('.btn-compare')) b.onclick = () => toggleCompare(b.dataset.side);
  for (const b of document.querySelectorAll('.btn-lambda')) b.onclick = () => changeLive({ [b.dataset.side]: { lambda: b.dataset.lambda } });
  $('#btn-live').onclick = () => changeLive(null);
  window.addEventListener('resize', () => { app.dirty = true; app.chartsDirty = true; });
  onChartResize(() => { app.chartsDirty = true; });
  updatePending();
  requestAnimationFrame(loop);
}

main().catch((e) => {
  app.bootError = String(e && e.message ? e.message : e);
  console.error(e);
  showBanner(`The page could not start: ${app.bootError}`);
});
