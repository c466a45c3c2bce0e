// @ts-check
// The page's live state, the one object `app` every panel module reads and writes: the settings
// being edited and the race's, both race sides (their workers and the latest messages from
// them), what the inspector shows, and one invalidate() that asks the animation loop to redraw.
// (What a link carries of it is link.js's table; the address bar is kept by address-bar.js.)
import { DEFAULT_TRACE_CAP } from './protocol.js';
import { THEME } from './draw-common.js';
import { presentation } from './worlds.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').FrameBody} FrameBody */
/** @typedef {import('./protocol.js').InspectionBody} InspectionBody */
/** @typedef {import('./protocol.js').Replan} Replan */
/** @typedef {import('./protocol.js').StatLayout} StatLayout */
/** @typedef {import('./protocol.js').ToWorkerMessage} ToWorkerMessage */
/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./form.js').Form} Form */
/** @typedef {import('./form.js').Scenario} Scenario */
/** @typedef {import('./form.js').FieldNote} FieldNote */
/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./step-facts.js').SampleFacts} SampleFacts */
/** @typedef {import('./link.js').ViewName} ViewName */
/** @typedef {import('./link.js').TabName} TabName */

/** The per-step metrics a side reported, for the charts and the CSV. @typedef {{ cols: Record<string, number[]>, ms: number[], digest: string[], steps: number[] }} History */

/**
 * One race side: its worker and what it last reported.
 * @typedef {object} Side
 * @property {SideId} id
 * @property {string} color
 * @property {Worker|null} worker
 * @property {number} epoch          of the last INIT (older messages are dropped)
 * @property {number} seq            of the last RUN/PAUSE/STEP
 * @property {ControllerInfo|null} info
 * @property {WorldInfo|null} world   the core's entry of info.env
 * @property {StatLayout|null} layout the layout of its frames' stats
 * @property {FrameBody|null} frame
 * @property {History} history
 * @property {InspectionBody|null} inspection
 * @property {Replan|null} replan    the one-state comparison's re-plan of this side's paused step
 * @property {string|null} error
 * @property {boolean} fatal
 * @property {boolean} running
 * @property {boolean} done
 * @property {boolean} ready
 * @property {number|null} msEma
 * @property {boolean} snapCamera
 * @property {number[]} times        performance.now() of the latest frames
 * @property {{ step: number, since: number }|null} planning   the step being planned and when it was asked for
 * @property {import('./protocol.js').Lens|null} lens   the shown step through the lens (the lens view, the 2-D lesson)
 * @property {{ step: number, own: import('./protocol.js').Lens, other: import('./protocol.js').OtherLens }|null} lensPair   the lens of this side's state, both methods (the lens's "one state")
 * @property {{ step: number, images: import('./protocol.js').CovarianceImage[] }|null} covariance   the shown step's correlation images
 */

/** @returns {History} */
function newHistory() { return { cols: {}, ms: [], digest: [], steps: [] }; }

/** A side's state before (or right after) an INIT. */
export function freshSide() {
  return {
    info: null, world: null, layout: null, frame: null, history: newHistory(), inspection: null, replan: null, error: null,
    running: false, done: false, msEma: null, ready: false, snapCamera: true, planning: null, times: [], lens: null, lensPair: null, covariance: null,
  };
}

/** @param {SideId} id @returns {Side} */
function makeSide(id) {
  return { id, color: THEME[id], worker: null, epoch: 0, seq: 0, fatal: false, ...freshSide() };
}

export const app = {
  /** @type {Form} the settings being edited */
  form: /** @type {any} */ (null),
  /** @type {Form} the settings the running controllers were built from (the link replays it) */
  applied: /** @type {any} */ (null),
  /** @type {Form|null} the settings in force after mid-race changes (null: as applied) */
  current: null,
  /** @type {Record<SideId, Side>} */
  sides: { a: makeSide('a'), b: makeSide('b') },
  playing: false,  // the user's intent: play or pause
  speed: 1,
  /** @type {ViewName} */
  view: 'auto',
  cap: DEFAULT_TRACE_CAP,
  /** @type {number|null} shown AIS iteration while inspecting (null: the final one) */
  scrub: null,
  /** @type {SideId|''} the side whose AIS iterations are drawn side by side while inspecting */
  multiples: '',
  /** @type {import('./link.js').InspectView} while paused: the lens or the covariance view */
  inspect: /** @type {import('./link.js').InspectView} */ (''),
  /** @type {[number, number][]|null} the lens's two named coordinates, [t, channel] each (null: where B's proposal moved) */
  lensAxes: /** @type {[number, number][]|null} */ (null),
  /** @type {'a'|'b'|'own'} whose state the lens plans both methods from ('own': each side its own) */
  lensFrom: /** @type {'a'|'b'|'own'} */ ('a'),
  /** @type {number|null} rollout workers per side the link or Settings set (null: poolSize() from the machine's cores) */
  cores: /** @type {number|null} */ (null),
  /** @type {{ index: number, at: [number, number] }|null} the 2-D lesson's rock being dragged, and where it is now */
  rockDrag: /** @type {{ index: number, at: [number, number] }|null} */ (null),
  /** @type {import('./plane-view.js').Valley|null} the 2-D lesson's valley (its geometry, from the core at start) */
  valley: /** @type {import('./plane-view.js').Valley|null} */ (null),
  fps: 0,
  /** @type {number|null} */
  drawMs: null,
  /** @type {TabName} the side column's tab (on a laptop 'numbers' shows the metrics there) */
  tab: 'explain',
  show: { a: true, b: true },
  /** @type {string|null} */
  bootError: null,
  /** @type {Scenario|null} the preset the applied settings match (any seed) */
  scenario: null,
  /** @type {import('./experiment.js').Experiment|null} */
  experiment: null,
  /** @type {import('./tour.js').Tour|null} */
  tour: null,
  /** @type {{ side: string, j: number|'plan' }|null} the inspected sample while paused (j: index among the kept, or 'plan') */
  pick: null,
  /** @type {SampleFacts|null} what the sample card shows */
  card: null,
  /** @type {SideId|null} the one-state comparison: the side whose step the other method re-plans */
  compare: null,
  /** @type {FieldNote|null} the equal-budget lock's refusal, shown beside the field */
  lockNote: null,
  /** @type {Scene|null} the scene last drawn */
  lastScene: null,
};

/** What the animation loop redraws next: the scene (and inspector), and the summary, charts and CLI text. */
export const redraw = { scene: true, charts: true };

/** Asks the animation loop to redraw the scene, and with `charts` the summary table, charts and CLI text. */
export function invalidate({ charts = false } = {}) {
  redraw.scene = true;
  if (charts) redraw.charts = true;
}

/** Whether the lens plans both methods from one side's state (the race's worlds; the lesson
 *  plans each side from its own point on the one landscape of its hop box). */
export function oneState() {
  const w = app.sides.a.world || app.sides.b.world;
  return app.lensFrom !== 'own' && !!w && w.view !== 'plane';
}

/** Both sides, A first. */
export function sides() { return [app.sides.a, app.sides.b]; }

/** Sides that can still take steps. */
export function activeSides() { return sides().filter((s) => s.ready && !s.done && !s.fatal); }

/** The larger control step any side has shown. */
export function stepsShown() { return Math.max(0, ...sides().map((s) => (s.frame ? s.frame.step : 0))); }

/** Whether every side's episode is over (nothing left to play). */
export function allDone() {
  return sides().every((s) => s.ready && s.frame) && sides().every((s) => s.done || s.fatal);
}

/** Wall seconds per control step at speed 1 of a side's world (worlds.js). @param {Side} side */
export function paceOf(side) { return side.info ? presentation(side.info.env).pace_s : 0.1; }

/** Control steps per second of wall time over the last second or so, for the side that is
 *  slowest (what the race reaches), as a multiple of real time; null when not measured. */
export function reachedSpeed() {
  const now = performance.now();
  /** @type {number|null} */
  let worst = null;
  for (const s of sides()) {
    if (!s.running || s.done || s.times.length < 3) continue;
    const recent = s.times.filter((t) => now - t < 2000);
    if (recent.length < 3) return 0;
    const rate = ((recent.length - 1) * 1000) / (recent[recent.length - 1] - recent[0]) * paceOf(s);
    worst = worst == null ? rate : Math.min(worst, rate);
  }
  return worst;
}

/** @param {Side} side @param {ToWorkerMessage} msg */
export function post(side, msg) { if (side.worker) side.worker.postMessage(msg); }

/** The element `sel`, checked to be a `type` (a missing or wrong element throws at once).
 *  @template {Element} T @param {string} sel @param {new () => T} type @returns {T} */
export function $as(sel, type) {
  const e = document.querySelector(sel);
  if (!(e instanceof type)) throw new Error(`the page has no ${type.name} ${sel}`);
  return e;
}

/** The element `sel` (an HTMLElement). @param {string} sel */
export function $(sel) { return $as(sel, HTMLElement); }

/** Rollout workers per side: the link's or Settings' `cores`, else the machine's cores less one
 *  for drawing, split between the two sides (at least one each; one means the side's own worker
 *  rolls out, no pool). */
export function poolSize() { return app.cores ?? autoPool(); }

/** The pool size of this machine: its cores less one for drawing, split between the two sides. */
export function autoPool() {
  const cores = typeof navigator !== 'undefined' && navigator.hardwareConcurrency ? navigator.hardwareConcurrency : 2;
  return Math.max(1, Math.floor((cores - 1) / 2));
}
