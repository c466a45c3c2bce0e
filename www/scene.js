// @ts-check
// The scene handed to the renderer each frame, from the sides' latest messages: every side's
// state, plan and shown AIS batch, the one-state comparison's twin, the small multiples, the
// HUD's lines and the foot line.
import { app, sides, allDone, reachedSpeed, oneState } from './page-state.js';
import { THEME } from './draw-common.js';
import { world } from './core.js';
import { presentation } from './worlds.js';
import { otherSide, movedRocks } from './form.js';
import { rockCentres } from './plane-view.js';
import { fmt } from './format.js';
import { budgetOf, iterationText, hudLineOf, planningText } from './texts.js';
import { spread, adaptation } from './step-facts.js';

/** @typedef {import('./page-state.js').Side} Side */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./draw-common.js').Scene} Scene */
/** @typedef {import('./draw-common.js').SceneSide} SceneSide */
/** @typedef {import('./draw-common.js').Multiples} Multiples */
/** The batch a side shows, and where it came from. @typedef {import('./texts.js').Shown & { from: 'inspection'|'frame' }} ShownBatch */

/** Paused with the inspection of some step: the inspector shows every batch of it. */
export function inspecting() {
  return !app.playing && sides().some((s) => s.inspection && s.inspection.iterations.length);
}

/** The slider's batch while inspecting, else the final batch of the latest frame.
 *  @param {{ frame: Side['frame'], inspection: { iterations: Iteration[] }|null }} side @returns {ShownBatch|null} */
export function shownIteration(side) {
  if (inspecting() && side.inspection && side.inspection.iterations.length) {
    const its = side.inspection.iterations;
    const i = app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1);
    return { it: its[i], index: i, count: its.length, from: 'inspection' };
  }
  const it = side.frame && side.frame.iteration;
  return it ? { it, index: it.index, count: it.count, from: 'frame' } : null;
}

/** The scene of the latest frames (kept as app.lastScene, for picking and the sample card). @returns {Scene} */
export function sceneOf() {
  const insp = inspecting();
  const sameTime = app.applied.budget === 'time';
  /** @type {SceneSide[]} */
  const list = [];
  /** @type {string[]} */
  const thin = [];
  for (const side of sides()) {
    const info = side.info, frame = side.frame, w = side.world;
    if (!info || !frame || !w) continue;
    const shown = shownIteration(side);
    const it = shown ? shown.it : null;
    if (it && it.thinned) thin.push(`${it.kept}/${it.samples}`);
    const onTrack = w.view === 'track';
    const its = shown && shown.from === 'inspection' && side.inspection ? side.inspection.iterations : null;
    list.push({
      band: its && onTrack && it && it.kept > 1 ? spread(it, info) : null,
      prevMean: its && onTrack && shown && shown.index > 0 ? its[shown.index - 1].mean : null,
      pick: app.pick && app.pick.side === side.id && its ? app.pick.j : null,
      id: side.id, twinOf: null, color: side.color, info, world: w, state: frame.state, planned: frame.planned, bodies: frame.bodies,
      iteration: it, inspecting: insp && !!shown && shown.from === 'inspection', showSamples: app.show[side.id],
      name: `${side.id.toUpperCase()} · ${info.label}`,
      detail: `${budgetOf(info)} · T ${info.horizon}`,
      hudLine: hudLineOf(side, sameTime), busy: !side.done && planningText(side) != null,
      iterLabel: iterationText(info, shown),
      error: side.fatal ? `crashed: ${side.error}` : null,
      snapCamera: side.snapCamera,
      path: w.view === 'plane' ? { x: side.history.cols.x || [], y: side.history.cols.y || [] } : undefined,
    });
    side.snapCamera = false;
  }
  const a = app.sides.a;
  const t = a.frame && a.layout ? a.layout.get(a.frame.stats, 'time_s') : 0;
  const env = world(app.applied.env);
  const reached = app.playing ? reachedSpeed() : null;
  const asked = app.speed === Infinity ? 'max' : `×${app.speed}`;
  // The speed actually reached (the slowest side sets it) beside the one asked for.
  const speed = reached == null ? asked : `${asked}, reached ×${reached < 0.95 * app.speed || app.speed === Infinity ? fmt(reached, 1) : app.speed}`;
  const over = allDone() ? ' · both episodes over: Run again or Reset' : '';
  const compared = compareSides(list, insp);
  /** @type {Scene} */
  const scene = {
    world: env, camera: compared ? 'closeup' : app.view === 'auto' ? (insp ? 'closeup' : 'track') : app.view, sides: compared || list, fps: app.fps,
    footLine: `${presentation(env.name).clock(t)} · speed ${speed} · ${app.fps.toFixed(0)} fps${insp ? ' · paused: inspecting' : ''}${over}`,
    thinNote: thin.length ? `samples drawn ${thin.join(' · ')}, thinned by rank` : null,
    multiples: compared || app.inspect ? null : multiplesOf(list, insp),
    inspect: insp && !compared ? app.inspect : '',
    scrub: insp ? app.scrub : null,
    lenses: { a: app.sides.a.lens, b: app.sides.b.lens },
    oneState: null,
    covariance: { a: app.sides.a.covariance ? app.sides.a.covariance.images : null, b: app.sides.b.covariance ? app.sides.b.covariance.images : null },
    rocks: rocksShown(),
  };
  onePair(scene);
  app.lastScene = scene;
  return scene;
}

/** The 2-D lesson's rocks as the applied run has them (a rock being dragged where the pointer
 *  holds it), or null in another world. @returns {[number, number][]|null} */
function rocksShown() {
  const g = app.valley ? app.valley.geometry : null;
  if (!g || !app.applied || app.applied.env !== 'valley') return null;
  const rocks = rockCentres(movedRocks(app.applied), g);
  if (app.rockDrag) rocks[app.rockDrag.index] = app.rockDrag.at;
  return rocks;
}

/** The lens of one state: when paused on the lens with both methods planned from one side's
 *  state (app.lensFrom), both panels draw that pair, the other side's titled as its method from
 *  that state, on the pair's one grid. @param {Scene} scene */
function onePair(scene) {
  if (scene.inspect !== 'lens' || !oneState()) return;
  const from = app.sides[/** @type {'a'|'b'} */ (app.lensFrom)];
  const pair = from.lensPair;
  if (!pair || !from.frame || pair.step !== from.frame.step) { scene.lenses = { a: null, b: null }; return; }
  const other = otherSide(from.id);
  scene.lenses = /** @type {Scene['lenses']} */ ({ [from.id]: pair.own, [other]: pair.other });
  scene.oneState = from.id;
  scene.sides = scene.sides.map((s) => (s.id === other
    ? { ...s, name: `${other.toUpperCase()} · ${pair.other.label} from ${from.id.toUpperCase()}’s state`, detail: `K ${pair.other.samples} × L ${pair.other.ais_iterations}`, iterLabel: `${pair.other.iterations.length} batches, planned again from ${from.id.toUpperCase()}’s state (a copy: the race is untouched)` }
    : s.id === from.id ? { ...s, name: `${s.name} (as it ran)` } : s));
}

/** The one-state comparison: side X's step as it ran, beside the same step re-planned by the
 *  other side's method from X's state and nominal plan (a copy in X's worker), or null.
 *  @param {SceneSide[]} list @param {boolean} insp @returns {SceneSide[]|null} */
function compareSides(list, insp) {
  const id = app.compare;
  const from = id ? app.sides[id] : null;
  const own = id ? list.find((x) => x.id === id) : null;
  if (!id || !insp || !from || !own || !from.info || !from.frame || !from.replan || from.replan.step !== from.frame.step || !from.replan.iterations.length) return null;
  const other = otherSide(id);
  const r = from.replan, its = r.iterations;
  const i = app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1);
  const it = its[i];
  /** @type {ControllerInfo} */
  const info = { ...from.info, method: r.method, label: r.label, samples: r.samples, ais_iterations: r.ais_iterations, horizon: r.horizon, settings: app.sides[other].info?.settings ?? from.info.settings };
  const shown = { it, index: i, count: its.length };
  const twinId = `${id}2`;
  const onTrack = own.world.view === 'track';
  /** @type {SceneSide} */
  const twin = {
    ...own, id: twinId, twinOf: id, color: THEME[other], info, planned: r.planned, iteration: it, inspecting: true, showSamples: true,
    band: onTrack && it.kept > 1 ? spread(it, info) : null,
    prevMean: onTrack && i > 0 ? its[i - 1].mean : null,
    pick: app.pick && app.pick.side === twinId ? app.pick.j : null,
    // Short enough for a half-width panel at 1280 px: the rest is said in the inspector's box.
    name: `${other.toUpperCase()}’s ${r.label.replace('MPOPI ', '')} from ${id.toUpperCase()}’s state`,
    detail: `K ${r.samples} × L ${r.ais_iterations}${r.horizon !== own.info.horizon ? ` · T ${r.horizon}` : ''}`,
    hudLine: `a copy of step ${r.step}: race untouched`,
    iterLabel: iterationText(info, shown), snapCamera: own.snapCamera,
  };
  return [{ ...own, name: `${own.name} (as it ran)`, detail: `${budgetOf(own.info)}` }, twin];
}

/** Every AIS iteration of the side chosen in "Side by side" (while inspecting), or null.
 *  @param {SceneSide[]} list @param {boolean} insp @returns {Multiples|null} */
function multiplesOf(list, insp) {
  const side = app.multiples ? app.sides[app.multiples] : null;
  const scene = list.find((x) => x.id === app.multiples);
  if (!insp || !side || !side.info || !scene || !side.inspection || !side.inspection.iterations.length) return null;
  const its = side.inspection.iterations, info = side.info;
  const onTrack = scene.world.view === 'track';
  return {
    side: scene, iterations: its, shown: app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1), step: side.inspection.step,
    bands: onTrack ? its.map((it) => (it.kept > 1 ? spread(it, info) : null)) : null,
    changes: onTrack ? its.map((_, i) => adaptation(its, i, info)) : null,
  };
}

/** The scene side the sample card and the pick refer to: a race side, or the comparison's twin
 *  (`twinOf`). @param {SceneSide} s */
export function ownerOf(s) { return app.sides[s.twinOf ?? /** @type {'a'|'b'} */ (s.id)]; }
