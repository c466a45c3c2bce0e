// @ts-check
// "Inside one step": the AIS iteration slider, each side's box (weight histogram, ESS bars, the
// line about the shown batch, why ESS ≈ 1 and a larger λ to try), the sample card of the picked
// sample, "Side by side" and the one-state comparison ("What would B do from A's state?"); and
// what it asks the paused sides' workers for: all the step's AIS batches, and the view chosen
// (the lens, the covariance images; the 2-D lesson's lens of every step).
import { app, $, $as, invalidate, post, sides, oneState } from './page-state.js';
import { ToWorker } from './protocol.js';
import { histogram, essBars, essScale } from './charts.js';
import { nextPick, sampleFacts, adaptation, essNote, largerLambda, termHelp, lambdaOutcome } from './step-facts.js';
import { inspecting, shownIteration, ownerOf } from './scene.js';
import { iterationText, budgetOf } from './texts.js';
import { SIDES, otherSide, configOf, sideSchedule } from './form.js';
import { fmt } from './format.js';
import { presentation } from './worlds.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./page-state.js').Side} Side */
/**
 * What one inspector box shows: the side itself, or in the one-state comparison, for the other
 * side's box, its method re-planned from the compared side's state.
 * @typedef {{ color: string, info: ControllerInfo|null, frame: Side['frame'], inspection: { step: number, iterations: Iteration[] }|null, title?: string }} BoxSource
 */

/** @param {SideId} id @returns {BoxSource} */
function inspectorSource(id) {
  const from = app.compare ? app.sides[app.compare] : null;
  const twin = app.lastScene && app.lastScene.sides.find((x) => x.twinOf != null);
  if (!from || id === app.compare || !twin || !from.replan || !inspecting()) return app.sides[id];
  return { ...app.sides[id], info: twin.info, inspection: { step: from.replan.step, iterations: from.replan.iterations }, frame: from.frame, title: twin.name };
}

/** Under the lens of one state, the other side's box speaks of its method re-planned from the
 *  compared side's state (what its panel draws), not of its own race: { title, text }, or null.
 *  @param {SideId} id */
function pairBox(id) {
  const scene = app.lastScene;
  const from = scene && scene.oneState;
  const pair = from ? app.sides[from].lensPair : null;
  if (!from || from === id || !pair || !inspecting()) return null;
  const its = pair.other.iterations;
  const i = app.scrub == null ? its.length - 1 : Math.min(app.scrub, its.length - 1);
  const it = its[i], k = it.costs.length, F = from.toUpperCase();
  return {
    title: `${id.toUpperCase()} · ${pair.other.label} · K ${pair.other.samples} × L ${pair.other.ais_iterations} from ${F}’s state`,
    text: `planned again from ${F}’s state of step ${pair.step} (a copy: the race is untouched) · ℓ = ${i} of ${its.length} batches · ESS ${fmt(it.ess, 1)} of ${k} · ${it.clean} of ${k} samples met no penalty`,
  };
}

/** Both sides' inspector boxes, then the sample card. */
export function drawInspector() {
  const sources = { a: inspectorSource('a'), b: inspectorSource('b') };
  const insp = inspecting();
  const scale = essScale(...SIDES.map((x) => (insp && sources[x].inspection ? sources[x].inspection.iterations : null)));
  for (const id of SIDES) {
    const side = sources[id];
    const info = side.info;
    const box = $(`.insp[data-side="${id}"]`);
    /** @param {string} sel */
    const inBox = (sel) => { const e = box.querySelector(sel); if (!(e instanceof HTMLElement)) throw new Error(`no ${sel} in the inspector`); return e; };
    /** @param {string} sel */
    const canvas = (sel) => { const e = inBox(sel); if (!(e instanceof HTMLCanvasElement)) throw new Error(`${sel} is no canvas`); return e; };
    const shown = info ? shownIteration(side) : null;
    inBox('h4').textContent = side.title || (info ? `${id.toUpperCase()} · ${info.label} · ${budgetOf(info)}` : id.toUpperCase());
    // A replay plans nothing in the tab: no weights or ESS to draw, only the line that says so.
    // The lens and the covariance view draw every batch themselves, and take the figures' room.
    const bare = !!(info && info.replay) || (insp && app.inspect !== '');
    for (const f of box.querySelectorAll('figure')) if (f instanceof HTMLElement) f.hidden = bare;
    histogram(canvas('.hist'), shown ? shown.it.weights : null, side.color);
    const its = insp && side.inspection ? side.inspection.iterations : null;
    essBars(canvas('.essbars'), its, shown ? shown.index : 0, side.color, scale);
    let text = info ? iterationText(info, shown) : '';
    if (shown && shown.it.thinned) text += ` · ${shown.it.kept} of ${shown.it.samples} trajectories drawn`;
    const change = its && shown && info ? adaptation(its, shown.index, info) : null;
    if (change && shown) {
      text += ` · ±1σ band ${fmt(change.band, 1)} m${shown.index > 0 ? ` (ℓ = 0: ${fmt(change.band0, 1)} m)` : ''}`;
      if (change.move != null) text += ` · mean moved ${fmt(change.move, 2)} m since ℓ = ${shown.index - 1}`;
    }
    const paired = pairBox(id);
    if (paired) { text = paired.text; inBox('h4').textContent = paired.title; }
    inBox('.insp-text').textContent = text;
    const lambda = info ? Number(info.settings.lambda) : NaN;
    // The 2-D lesson has its own λ control (both sides at once): the note points there, and the
    // race's "Try λ" offer is not made.
    const lesson = !!(info && presentation(info.env).immediate);
    const base = its && shown ? essNote(shown.it, lambda) : null;
    const note = base && lesson ? `${base} Drag the λ slider above the race’s numbers to see what a larger λ does.` : base;
    // A λ changed mid-race: what it did, from the run itself (reward, speed, ESS before and after).
    // The side's own schedule (sideSchedule: its `SIDE.` dropped, changes for both kept), latest λ change.
    const changes = sideSchedule(app.applied.disturb, id).split(',').map((e) => /^(\d+):set:lambda=(.+)$/.exec(e)).filter((m) => m !== null);
    const last = changes.reduce((/** @type {RegExpExecArray|null} */ l, m) => (!l || Number(m[1]) >= Number(l[1]) ? m : l), null);
    const outcome = last && !side.title && !paired ? lambdaOutcome(app.sides[id].history, Number(last[1]), last[2], id.toUpperCase()) : null;
    const resultEl = inBox('.lambda-result');
    resultEl.hidden = !outcome;
    if (outcome && resultEl.textContent !== outcome) resultEl.textContent = outcome;
    const noteEl = inBox('.ess-note');
    noteEl.hidden = !note || !!paired;
    inBox('.btn-lambda').hidden = lesson || !!paired;
    const noteText = noteEl.firstChild;
    if (note && noteText && noteText.textContent !== note) noteText.textContent = note;
    if (shown) {
      // The button changes the race's side `id` (never the one-state comparison's copy, which
      // this box shows when it is the other side's method re-planned): it says which. (Kept
      // current while hidden, so it never shows a stale offer.)
      const btn = inBox('.btn-lambda'), v = String(largerLambda(shown.it, lambda));
      const copy = !!side.title;
      const text = `Try λ = ${v} for ${id.toUpperCase()} in the race, from the next step${copy ? ' (not for the copy shown here)' : ''}`;
      btn.dataset.lambda = v;
      if (btn.textContent !== text) btn.textContent = text;
    }
    const cmp = $as(`.btn-compare[data-side="${id}"]`, HTMLButtonElement);
    const other = otherSide(id);
    cmp.disabled = !insp || !side.inspection || !app.sides[other].info;
    cmp.textContent = app.compare === id ? 'Back to the race' : `What would ${other.toUpperCase()} do from ${id.toUpperCase()}’s state?`;
    cmp.classList.toggle('attention', app.compare === id);
  }
  drawSampleCard();
}

/** The sample card: the picked sample's (or the plan's) cost terms, weight, rank and role. */
function drawSampleCard() {
  const card = $('#sample-card');
  const scene = app.lastScene;
  const pick = app.pick;
  const s = pick && scene && inspecting() ? scene.sides.find((x) => x.id === pick.side) : null;
  card.hidden = !inspecting();
  for (const id of ['#sample-better', '#sample-worse', '#sample-close']) $(id).hidden = !s;
  const body = $('#sample-card .sample-body');
  if (!s || !pick || (pick.j !== 'plan' && (!s.iteration || !s.iteration.terms || pick.j >= s.iteration.kept))) {
    app.card = null;
    const hint = '<p class="help">Point at (or tap) a sampled line or a plan to see its cost terms, weight and rank; <kbd>]</kbd> <kbd>[</kbd> step through the samples by rank, <kbd>Esc</kbd> closes.</p>';
    if (body.innerHTML !== hint) body.innerHTML = hint;
    return;
  }
  const owner = ownerOf(s);
  const planTerms = s.twinOf ? owner.replan && owner.replan.planTerms : owner.inspection && owner.inspection.planTerms;
  const f = sampleFacts(s, pick, owner.info ? owner.info.cost_terms : [], planTerms);
  app.card = f;
  // The twin is drawn in the colour of the side whose method it re-planned with.
  const colour = s.twinOf ? otherSide(s.twinOf) : s.id;
  const sign = (/** @type {number} */ v) => (v > 0 ? `+${fmt(v, 1)}` : fmt(v, 1));
  const chips = f.terms.filter(([, v]) => v !== 0).map(([n, v]) => `<span class="term" data-term="${n}" title="${termHelp(s.info, n) ?? n}">${n} <b>${sign(v)}</b></span>`);
  const zero = f.terms.filter(([, v]) => v === 0).map(([n]) => n);
  const html = `<p><i class="swatch s-pick"></i><b class="c-${colour}">${f.title}</b> · ${f.lines.join(' · ')}</p>`
    + `<p class="terms">cost S = <b data-term="total">${fmt(f.total, 1)}</b> = ${chips.join(' ')}${zero.length ? ` <span class="help">(0: ${zero.join(', ')})</span>` : ''} <span class="help">cost = −reward</span></p>`
    + f.notes.map((n) => `<p class="help term-note">${n}</p>`).join('');
  if (body.innerHTML !== html) body.innerHTML = html;
  card.hidden = false;
}

/** Moves the pick one sample by rank (dir +1: worse, −1: better) on the picked side, or starts
 *  on the first side's plan. @param {number} dir */
export function movePick(dir) {
  const scene = app.lastScene;
  if (!scene || !inspecting()) return;
  const pick = app.pick;
  const s = (pick && scene.sides.find((x) => x.id === pick.side)) || scene.sides.find((x) => x.iteration && x.iteration.terms);
  if (!s) return;
  app.pick = nextPick(s, app.pick, dir);
  invalidate();
  drawSampleCard(); // the card follows the key at once, not at the next frame
}

/** Drops the pick (Esc, Close). */
export function clearPick() { app.pick = null; invalidate(); drawSampleCard(); }

/** Re-plans side `id`'s paused step with the other side's settings (on a copy in its worker), or
 *  leaves the comparison. @param {SideId} id */
export function toggleCompare(id) {
  if (app.compare === id) { app.compare = null; app.pick = null; invalidate(); return; }
  const side = app.sides[id];
  app.compare = id;
  app.pick = null;
  side.replan = null;
  post(side, { type: ToWorker.REPLAN, planner: configOf(app.applied, otherSide(id)).planner, cap: app.cap });
  invalidate();
}

/** The AIS iteration slider: its range, value, label and hint. */
export function updateScrubber() {
  const insp = inspecting();
  const counts = sides().map((s) => (s.inspection ? s.inspection.iterations.length : 0));
  const max = Math.max(1, ...counts);
  const scrub = $as('#scrub', HTMLInputElement);
  scrub.disabled = !insp;
  // Offered only while a paused step has batches to walk through (it takes no room while racing).
  $as('#btn-scrub-play', HTMLButtonElement).hidden = !insp || max < 2;
  scrub.max = String(max - 1);
  const value = app.scrub == null ? max - 1 : Math.min(app.scrub, max - 1);
  scrub.value = String(value);
  $('#scrub-label').textContent = insp ? `ℓ = ${value} (0–${max - 1})` : 'ℓ = —';
  const view = app.inspect === 'lens' ? 'the lens' : app.inspect === 'covariance' ? 'the covariance view' : '';
  $('#scrub-hint').textContent = !insp && view ? `${view} shows a paused step: press Pause (or Step) and it opens on that step`
    : !insp ? 'Pause or Step first'
    : max === 1 ? 'one batch: nothing adapts (MPPI, or L = 1)'
    : value === 0 ? 'ℓ = 0: the unadapted proposal N(U, Σ)'
    : value === max - 1 ? `ℓ = ${value}: the last batch, refitted ${value}×; it forms the plan`
    : `ℓ = ${value}: drawn from the proposal refitted ${value}×`;
}

/** "Side by side": every AIS iteration of side `value` ('' = off) while inspecting. @param {string} value */
export function setMultiples(value) {
  app.multiples = value === 'a' || value === 'b' ? value : '';
  $as('#sel-multiples', HTMLSelectElement).value = app.multiples;
  invalidate();
}

/** The lens's Plane menu: automatic (where B's proposal moved and changed most) or two named
 *  entries of the plan (each channel at t = 0 against itself a few steps on, and the first two
 *  channels at t = 0), shown only with the lens. */
export function updateLensAxes() {
  const w0 = sides().map((s) => s.world).find(Boolean);
  const lens = app.inspect === 'lens' && !!w0 && w0.view !== 'plane';
  $('#lens-from-label').hidden = !lens;
  // Enlarge is offered with the views a class looks at together (the lens, the covariance).
  const enlarge = $('#btn-enlarge');
  enlarge.hidden = app.inspect === '' && !document.body.classList.contains('focus-view');
  // One state's plane is fixed by its rule (along the two plans' difference): no Plane choice.
  const label = $('#lens-axes-label');
  label.hidden = !lens || oneState();
  const sel = $as('#sel-lens-axes', HTMLSelectElement);
  const w = sides().map((s) => s.world).find(Boolean);
  const info = sides().map((s) => s.info).find(Boolean);
  if (!w || !info) return;
  const key = `${w.name}/${info.action_dim}/${info.horizon}`;
  if (sel.dataset.key !== key) {
    sel.dataset.key = key;
    const per = w.channels.length;
    const name = (/** @type {number} */ c) => (w.cars ? `car ${Math.floor(c / per) + 1} ${w.channels[c % per]}` : w.channels[c % per]);
    const later = Math.min(10, info.horizon - 1);
    /** @type {{ value: string, text: string }[]} */
    const options = [{ value: '', text: 'where B’s proposal moved most' }];
    if (info.action_dim > 1) options.push({ value: '0:0,0:1', text: `${name(0)} vs ${name(1)} at t = 0` });
    if (later > 0) for (let c = 0; c < Math.min(info.action_dim, 4); c++) options.push({ value: `0:${c},${later}:${c}`, text: `${name(c)} at t = 0 vs t = ${later}` });
    sel.innerHTML = '';
    for (const o of options) sel.append(new Option(o.text, o.value));
  }
  sel.value = app.lensAxes ? app.lensAxes.map((e) => `${e[0]}:${e[1]}`).join(',') : '';
}

// --- what the inspector asks the workers for ----------------------------------------------------

/** Asks every paused side with a step for all the AIS batches of that step, and for the view
 *  the inspector shows (the lens, the covariance). */
export function requestInspection() {
  for (const s of sides()) {
    if (!s.ready || s.fatal || !s.frame || s.frame.step === 0) continue;
    if (!(s.inspection && s.inspection.step === s.frame.step)) post(s, { type: ToWorker.INSPECT, cap: app.cap });
  }
  requestViews();
}

/** The lens's grid points a side. */
export const LENS_CELLS = 24;

/** Asks side `side` for its shown step through the lens: the lesson's plane of its two channels
 *  through 0 over the whole hop box, the named coordinates of the lens, `plane` (B's axes, for
 *  A), or where the side's own proposal moved (B first: A follows on B's axes).
 *  @param {Side} side @param {import('./protocol.js').LensPlane|null} [plane] */
export function requestLens(side, plane = null) {
  if (!side.ready || side.fatal || !side.frame || side.frame.step === 0 || !side.world) return;
  if (side.world.view === 'plane') {
    const reach = app.valley ? app.valley.geometry.reach : 2;
    post(side, { type: ToWorker.LENS, plane: { first: [0, 0], second: [0, 1], zero: true }, cells: 48, range: [-reach, reach, -reach, reach] });
    return;
  }
  const named = app.lensAxes ? { first: app.lensAxes[0], second: app.lensAxes[1] } : null;
  post(side, { type: ToWorker.LENS, plane: plane ?? named, cells: LENS_CELLS, range: null });
}

/** While paused, asks both sides for what the inspector's view needs (the lens: B's default plane
 *  first; the covariance: every batch's correlation image). */
export function requestViews() {
  if (app.playing) return;
  if (app.inspect === 'lens' && oneState()) {
    // Both methods from one side's state: that side's worker plans the other's method too.
    const from = app.sides[/** @type {'a'|'b'} */ (app.lensFrom)];
    if (from.ready && !from.fatal && from.frame && from.frame.step > 0) {
      post(from, { type: ToWorker.LENS_PAIR, planner: configOf(app.applied, otherSide(from.id)).planner, cells: LENS_CELLS });
    }
  } else if (app.inspect === 'lens') {
    const b = app.sides.b;
    if (app.lensAxes || !b.ready || b.fatal) for (const s of sides()) requestLens(s);
    else requestLens(b);
  } else if (app.inspect === 'covariance') {
    for (const s of sides()) if (s.ready && !s.fatal && s.frame && s.frame.step > 0) post(s, { type: ToWorker.COVARIANCE, size: 256 });
  }
}

/** The inspector's view changed (Trajectories, Lens, Covariance) or the lens's axes: asks for it.
 *  @param {import('./link.js').InspectView} view @param {[number, number][]|null} [axes] */
export function setInspect(view, axes = app.lensAxes) {
  app.inspect = view;
  app.lensAxes = axes;
  for (const s of sides()) { s.lens = s.world && s.world.view === 'plane' ? s.lens : null; s.lensPair = null; s.covariance = null; }
  requestViews();
  invalidate();
}
