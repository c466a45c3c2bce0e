// @ts-check
// The race's transport: one module worker per side (worker.js, protocol.js), the lockstep that
// keeps them within LEAD steps of each other, what each worker reports, Play / Pause / Step and
// the Speed, and building both controllers from a form (Reset, a scenario, a seed, the step shown
// re-planned). Changes to a running race are live-changes.js's, the paused step's views are asked
// for by inspector.js, the 2-D lesson's controls are lesson.js's.
import { app, $, invalidate, post, sides, activeSides, allDone, freshSide, stepsShown, poolSize } from './page-state.js';
import { ToWorker, FromWorker, StatLayout } from './protocol.js';
import { world } from './core.js';
import { presentation } from './worlds.js';
import { cloneForm, configOf, validateForm, matchScenario, scenarioForm, invalidParts, warnings, SIDES } from './form.js';
import { showBanner, hideBanner } from './banner.js';
import { selectTab } from './tabs.js';
import { updateScenario } from './scenarios-panel.js';
import { writeSettings, settingsRoot, showForm, showFormErrors, updatePending, updateCli, costSpreads } from './settings-panel.js';
import { updateScrubber, updateLensAxes, requestInspection, requestLens } from './inspector.js';
import { updateSummaryHead } from './summary.js';
import { updateUrl } from './address-bar.js';
import { errorText, cut } from './format.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').FromWorkerMessage} FromWorkerMessage */
/** @typedef {import('./protocol.js').RunMessage} RunMessage */
/** @typedef {import('./page-state.js').Side} Side */
/** @typedef {import('./form.js').Form} Form */
/** @typedef {import('./form.js').Scenario} Scenario */

export const LEAD = 2; // lockstep: a controller may run this many steps ahead of the other

// --- workers ---------------------------------------------------------------------------------

/** @param {Side} side */
function spawn(side) {
  const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  w.onmessage = (/** @type {MessageEvent<FromWorkerMessage>} */ e) => onWorkerMessage(side, e.data);
  w.onerror = (e) => {
    side.error = `worker failed to start: ${e.message || 'unknown error'}`;
    side.fatal = true;
    showBanner(`${side.id.toUpperCase()}: ${side.error}`);
    invalidate();
  };
  return w;
}

/** RUN/PAUSE/STEP carry a sequence number; STATE replies to older commands are ignored.
 *  @param {Side} side @param {Omit<RunMessage, 'seq'> | { type: 'pause' } | { type: 'step' }} msg */
function command(side, msg) { side.seq += 1; post(side, { ...msg, seq: side.seq }); }

function limit() {
  const act = activeSides();
  // A side still loading (a MuJoCo worker takes seconds) holds the other at its first steps.
  const loading = sides().filter((s) => s.worker && !s.ready && !s.fatal && !s.error);
  if (act.length + loading.length < 2) return Infinity;
  return Math.min(...act.map((s) => (s.frame ? s.frame.step : 0)), ...loading.map(() => 0)) + LEAD;
}

/** @type {number|null} */
let lastLimit = null;
function updateLimit() {
  if (!app.playing) return;
  const l = limit();
  if (l === lastLimit) return;
  lastLimit = l;
  for (const s of sides()) post(s, { type: ToWorker.LIMIT, limit: l });
}

/** @param {Side} side @param {FromWorkerMessage} msg */
function onWorkerMessage(side, msg) {
  if (msg.epoch !== side.epoch) return; // from a replaced controller
  switch (msg.type) {
    case FromWorker.READY:
      side.info = msg.info;
      side.world = world(msg.info.env);
      side.layout = new StatLayout(msg.info.stat_names, msg.info.env);
      side.ready = true;
      side.error = null;
      updateSummaryHead();
      updateLensAxes();
      break;
    case FromWorker.FRAME: {
      side.frame = msg;
      const layout = side.layout;
      if (!layout || !side.info) break;
      side.done = layout.get(msg.stats, 'done') === 1;
      if (msg.step > 0) {
        const h = side.history;
        h.steps.push(msg.step);
        side.info.stat_names.forEach((name, i) => (h.cols[name] ||= []).push(msg.stats[i]));
        h.ms.push(msg.msPerStep);
        h.digest.push(msg.digest);
        // Each step's share of samples that met no penalty, in its first and last batch.
        const b = msg.batches, n = b ? b.samples.length : 0;
        (h.cols.clean_first ||= []).push(b && n ? b.clean[0] / b.samples[0] : NaN);
        (h.cols.clean_last ||= []).push(b && n ? b.clean[n - 1] / b.samples[n - 1] : NaN);
        side.msEma = side.msEma == null ? msg.msPerStep : 0.85 * side.msEma + 0.15 * msg.msPerStep;
        side.times.push(performance.now());
        if (side.times.length > 60) side.times.shift();
      }
      if (side.inspection && side.inspection.step !== msg.step) side.inspection = null;
      if (side.replan && side.replan.step !== msg.step) side.replan = null;
      if (side.lens && side.lens.step !== msg.step) side.lens = null;
      if (side.lensPair && side.lensPair.step !== msg.step) side.lensPair = null;
      if (side.covariance && side.covariance.step !== msg.step) side.covariance = null;
      // The 2-D lesson draws every step through the lens of its two channels (cheap: one hop).
      if (side.world && side.world.view === 'plane' && msg.step > 0 && (!app.playing || app.speed !== Infinity)) requestLens(side);
      if (side.planning && msg.step >= side.planning.step) side.planning = null;
      invalidate({ charts: true });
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
      invalidate();
      updateScrubber();
      break;
    case FromWorker.LENS:
      if (!side.frame || msg.step !== side.frame.step) break;
      side.lens = msg.lens;
      if (msg.error && app.inspect === 'lens') showBanner(`${side.id.toUpperCase()}: the lens failed: ${msg.error}`, true);
      // The default plane is B's (where its proposal moved and changed most): A's batch is drawn on it.
      if (side.id === 'b' && msg.lens && app.inspect === 'lens' && !app.lensAxes) requestLens(app.sides.a, { axes: msg.lens.axes });
      invalidate();
      break;
    case FromWorker.LENS_PAIR:
      if (!side.frame || msg.step !== side.frame.step) break;
      side.lensPair = msg.pair ? { step: msg.step, own: msg.pair.own, other: msg.pair.other } : null;
      if (msg.error && app.inspect === 'lens') showBanner(`${side.id.toUpperCase()}: the one-state lens failed: ${msg.error}`, true);
      // The cost-per-batch chart then draws the pair's batches: the charts redraw too.
      invalidate({ charts: true });
      break;
    case FromWorker.COVARIANCE:
      if (!side.frame || msg.step !== side.frame.step) break;
      side.covariance = { step: msg.step, images: msg.images };
      invalidate();
      break;
    case FromWorker.REPLANNED:
      if (side.frame && msg.step === side.frame.step) side.replan = msg.result;
      invalidate();
      break;
    case FromWorker.INFO:
      side.info = msg.info;
      updateSummaryHead();
      invalidate();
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
      invalidate();
      updateLimit();
      break;
    default:
      break;
  }
}

/** A worker stopped (pause, step, `until`, episode over): when both did, bring them to the same
 *  control step (a paused side may be up to LEAD steps behind), then look inside that step. */
function onSideStopped() {
  if (app.playing && sides().every((s) => !s.running)) {
    app.playing = false;
    updateTransport();
  }
  if (!app.playing && !alignSteps()) { requestInspection(); updateUrl(); }
}

/** While paused: runs every live side that is behind up to the step of the one ahead (as fast as
 *  it goes); true while one has to catch up. */
function alignSteps() {
  const live = sides().filter((s) => s.ready && !s.fatal && !s.done && s.frame);
  if (live.some((s) => s.running)) return true;
  const ahead = Math.max(...sides().filter((s) => s.ready && !s.fatal && s.frame).map((s) => (s.frame ? s.frame.step : 0)));
  const behind = live.filter((s) => s.frame && s.frame.step < ahead);
  for (const s of behind) command(s, { type: ToWorker.RUN, speed: Infinity, limit: Infinity, until: ahead });
  return behind.length > 0;
}

// --- transport -------------------------------------------------------------------------------

/** Plays both sides (to `until` steps, then pauses) at `speed` (default: the Speed menu's). Once
 *  both episodes are over, Play runs the race again from the start. */
export function play(until = Infinity, speed = app.speed) {
  if (allDone() && until === Infinity) { applyForm(app.applied, { until: Infinity, speed }); return; }
  hideBanner(true);
  app.playing = true;
  app.scrub = null;
  app.compare = null; // the comparison is of a paused step
  lastLimit = null;
  for (const s of sides()) {
    s.inspection = null;
    if (s.fatal) continue;
    command(s, { type: ToWorker.RUN, speed, limit: limit(), until });
  }
  lastLimit = limit();
  updateTransport();
  updateUrl();
  invalidate();
}

export function pause() {
  app.playing = false;
  for (const s of sides()) command(s, { type: ToWorker.PAUSE });
  updateTransport();
}

export function step() {
  app.playing = false;
  app.scrub = null;
  const now = performance.now();
  for (const s of sides()) {
    if (s.fatal) continue;
    if (s.ready && s.frame && !s.done) s.planning = { step: s.frame.step + 1, since: now };
    command(s, { type: ToWorker.STEP });
  }
  updateTransport();
}

/** Runs both sides `n` steps on from the one behind, then pauses. @param {number} n */
export function runSteps(n) { play(Math.min(...sides().map((s) => (s.frame ? s.frame.step : 0))) + n); }

/** The Speed menu changed: live, in both workers. @param {number} speed */
export function setSpeed(speed) {
  app.speed = speed;
  for (const s of sides()) post(s, { type: ToWorker.SPEED, speed });
  invalidate();
}

/** Trajectories drawn per batch changed: live; a paused step is inspected again. @param {number} cap */
export function setCap(cap) {
  app.cap = cap;
  for (const s of sides()) { post(s, { type: ToWorker.SET, cap }); s.inspection = null; }
  if (!app.playing) requestInspection();
  invalidate();
}

/** Builds both controllers from `form` (already valid). Keeps playing if it was playing.
 *  @param {Form} form @param {{ until?: number|null, speed?: number }} [opts] */
export function applyForm(form, { until = null, speed = app.speed } = {}) {
  app.applied = cloneForm(form);
  app.current = null;
  app.scenario = matchScenario(app.applied, { anySeed: true });
  updateScenario();
  updateUrl();
  if (app.experiment) app.experiment.describe();
  const wasPlaying = app.playing || until != null;
  app.playing = false;
  app.scrub = null;
  // A rebuilt race has no paused step to compare: "Back to the race" does not outlive it.
  app.compare = null;
  hideBanner();
  const pace_s = presentation(app.applied.env).pace_s;
  for (const id of SIDES) {
    const side = app.sides[id];
    side.epoch += 1;
    Object.assign(side, freshSide());
    if (side.fatal || !side.worker) {
      if (side.worker) side.worker.terminate();
      side.worker = spawn(side);
      side.fatal = false;
    }
    post(side, { type: ToWorker.INIT, id, epoch: side.epoch, config: configOf(app.applied, id, { race: true }), pace_s, pool: poolSize() });
    post(side, { type: ToWorker.SET, cap: app.cap });
  }
  if (wasPlaying) play(until ?? Infinity, speed);
  updateTransport();
  updatePending();
  updateCli();
  invalidate({ charts: true });
}

/** Reset: applies the Settings form, or says why not, naming each refused side and field (and
 *  shows the Settings tab). A race restarted with a schedule (pushes, mid-race changes) or a
 *  degenerate setting says so: both stay in force after the reset. */
export function reset() {
  if (!showFormErrors()) {
    selectTab('settings');
    const why = invalidParts(app.form, validateForm(app.form), app.lockNote);
    showBanner(`Not applied: ${why.join('; ')}.\nThe race keeps running with the previous settings; each message is also beside its field in Settings.`, true);
    return false;
  }
  const notes = warnings(app.form, costSpreads()).map((w) => w.message);
  applyForm(app.form);
  const schedule = String(app.applied.disturb ?? '').trim();
  if (schedule) {
    notes.unshift(`Restarted with the run’s schedule ${cut(schedule, 160)}: pushes and mid-race changes are part of its settings (in the link, the CSV and the CLI command) and apply again; clear “Pushes and changes” in Settings, then Apply & reset, to race without them.`);
  }
  if (notes.length) showBanner(notes.join('\n'), true, { info: true });
  return true;
}

/** Opens a scenario preset in the Settings form and the race (playing, unless `play` is false).
 *  @param {Scenario} sc */
export function openScenario(sc, { play: start = true } = {}) {
  app.form = scenarioForm(sc);
  showForm(app.form);
  if (start) app.playing = true;
  applyForm(app.form);
}

/** Opens one seed of the experiment in the race (and plays it). @param {string} seed */
export function openSeed(seed) {
  if (app.experiment && app.experiment.running()) return;
  const form = cloneForm(app.experiment && app.experiment.state ? app.experiment.state.form : app.applied);
  form.seed = String(seed);
  app.form = cloneForm(form);
  writeSettings(settingsRoot(), app.form);
  app.playing = true;
  applyForm(form);
  $('.stage').scrollIntoView({ block: 'nearest' });
}

/** "New seed": a fresh seed from the platform's randomness (drawn in the wasm core), into the
 *  seed field, then Reset, so the race, the link and the CLI command carry it.
 *  @param {() => number} randomSeed the core's random_seed */
export function newSeed(randomSeed) {
  let seed;
  try { seed = String(randomSeed()); } catch (e) {
    showBanner(`No new seed: ${errorText(e)}`, true);
    return;
  }
  app.form.seed = seed;
  writeSettings(settingsRoot(), app.form);
  // The 2-D lesson keeps its step: the same step planned with new samples.
  if (!(presentation(app.applied.env).immediate && replanShown())) reset();
}

/** The 2-D lesson's way with a change: when the Settings form is valid, the race is rebuilt with
 *  it and run at once to the step shown, so that step is planned again; false (the fields say
 *  why) when it is not. */
export function replanShown() {
  if (!showFormErrors()) return false;
  applyForm(app.form, { until: Math.max(1, stepsShown()), speed: Infinity });
  return true;
}

/** The Play button: Pause while playing, "Run again" once both episodes are over. */
export function updateTransport() {
  const over = !app.playing && allDone();
  $('#btn-play').textContent = app.playing ? 'Pause' : over ? 'Run again' : 'Play';
  $('#btn-play').title = over ? 'Both episodes are over: run the race again from the start (as Reset)' : 'Play / pause (space)';
}

/** Test hook: make one controller's wasm module panic. @param {SideId} id */
export function panic(id, message = 'test panic from the page') { post(app.sides[id], { type: ToWorker.PANIC, message }); }

/** Test hook: make rollout worker `index` of one side throw on its next job, or terminate it.
 *  @param {SideId} id @param {number} index @param {'throw'|'terminate'} how */
export function poolFault(id, index, how) { post(app.sides[id], { type: ToWorker.POOL_FAULT, index, how }); }
