// @ts-check
// window.mpopi: the page's read-only status and a few actions, for the browser tests (and for
// anyone poking at the page from the console).
import { app, sides, reachedSpeed } from './page-state.js';
import { renderer } from './animation.js';
import { inspecting } from './scene.js';
import { csvText } from './export.js';
import { chartMarks } from './summary.js';
import { drawn as drawnBatches, empty as emptyBatches } from './batch-chart.js';
import { drawnLambda } from './lambda-control.js';
import { meanSpread, covarianceCaptions } from './covariance-view.js';
import { hudLineOf, planningText, rolloutsPerSecond, statReader } from './texts.js';
import { play, pause, step, reset, runSteps, panic, poolFault } from './transport.js';
import { push } from './live-changes.js';

/** @typedef {import('./page-state.js').Side} Side */

/** One controller as the tests read it. @param {Side} s */
function sideStatus(s) {
  const v = s.frame && s.layout ? statReader(s) : null;
  return {
    id: s.id,
    method: s.info ? s.info.method : null,
    label: s.info ? s.info.label : null,
    samples: s.info ? s.info.samples : null,
    iterations: s.info ? s.info.ais_iterations : null,
    lambda: s.info ? s.info.settings.lambda : null,
    horizon: s.info ? s.info.horizon : null,
    actionDim: s.info ? s.info.action_dim : null,
    steps: s.frame ? s.frame.step : 0,
    totalReward: v ? v('total_reward') : 0,
    laps: v && s.layout && s.layout.has('laps') && Number.isFinite(v('laps')) ? v('laps') : 0,
    lastError: s.error,
    digest: s.frame ? s.frame.digest : null,
    ess: v ? v('ess') : null,
    msPerStep: s.msEma,
    rolloutsPerSecond: rolloutsPerSecond(s),
    running: s.running,
    done: s.done,
    fatal: s.fatal,
    historyLength: s.history.steps.length,
    inspectedIterations: s.inspection ? s.inspection.iterations.length : 0,
    planning: planningText(s),
    hud: s.info && s.frame ? hudLineOf(s, app.applied.budget === 'time') : null,
    rollouts: v ? v('rollouts') : null,
    kick: v ? v('kick') : null,
    disturb: s.info ? s.info.disturb : null,
    timeBudgetMs: s.info ? s.info.time_budget_ms : null,
  };
}

export const hook = Object.freeze({
  /** Read-only status: per controller { steps, totalReward, laps, lastError, digest, ess, msPerStep, … } plus fps. */
  status() {
    const [a, b] = sides().map(sideStatus);
    return { fps: app.fps, drawMs: app.drawMs ?? null, reachedSpeed: app.playing ? reachedSpeed() : null, playing: app.playing, inspecting: inspecting(), multiples: app.multiples, env: app.applied ? app.applied.env : null, a, b, controllers: [a, b], bootError: app.bootError };
  },
  push,
  /** Runs both controllers to `n` steps from now (at the current speed), then pauses. */
  runSteps,
  play: () => play(),
  pause,
  step,
  reset,
  /** Test hook: make one controller's wasm module panic. */
  panic,
  /** Test hook: make a side's rollout worker throw, or terminate it. */
  poolFault,
  /** Each side's rollout workers as its worker reported them at READY ({ size, asked, why }). */
  pools: () => Object.fromEntries(sides().map((s) => [s.id, s.info && s.info.pool ? { ...s.info.pool } : null])),
  csv: csvText,
  /** The Experiment tab: { running, n, seed, done, total, results: { a: [...], b: [...] }, summary, csv }. */
  experiment: () => (app.experiment ? JSON.parse(JSON.stringify(app.experiment.snapshot())) : null),
  /** The scenario the race matches. */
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
  /** The one-state comparison: { from, step, label, iterations, drawn } once its re-plan arrived, else null. */
  compare: () => {
    const s = app.compare ? app.sides[app.compare] : null;
    return s && s.replan ? { from: app.compare, step: s.replan.step, label: s.replan.label, iterations: s.replan.iterations.length, drawn: (app.lastScene ? app.lastScene.sides.map((x) => x.id) : []) } : null;
  },
  /** Where the cars were last drawn, as boxes in page CSS px: [{ side, x, y, w, h }]. */
  cars: () => {
    const r = renderer.canvas.getBoundingClientRect();
    return renderer.carBoxes.map((b) => ({ side: b.side, x: b.x + r.left, y: b.y + r.top, w: b.w, h: b.h }));
  },
  /** Where the MuJoCo lanes (or the side-by-side panels) were last drawn, in page CSS px:
   *  [{ side, panel, lane, content (between the label strips), robot (the bodies' box), cloud }]. */
  robots: () => {
    const r = renderer.canvas.getBoundingClientRect();
    /** @param {{ x: number, y: number, w: number, h: number }|null} b */
    const page = (b) => (b ? { x: b.x + r.left, y: b.y + r.top, w: b.w, h: b.h } : null);
    return renderer.robotBoxes.map((b) => ({ side: b.side, panel: b.panel, lane: page(b.lane), content: page(b.content), robot: page(b.robot), cloud: page(b.cloud) }));
  },
  /** The views of a paused step: each side's lens ({ step, batches, cells, names, axes (first 4
   *  values), covariances (2 × 2 per batch), means, plan }) and covariance images ({ step, count,
   *  size }), and the inspector's view. */
  views: () => ({
    inspect: app.inspect,
    lensAxes: app.lensAxes,
    lensFrom: app.lensFrom,
    /** The lens of one state as the scene draws it: per panel its batches, the grid's costs
     *  hashed (bit for bit), the plan, each batch's drawn-sample mean and its 1σ ellipse. */
    oneState: (() => {
      const scene = app.lastScene;
      if (!scene || !scene.oneState) return null;
      /** @param {Float64Array} a */
      const hash = (a) => { let h = 2166136261; for (const w of new Uint32Array(a.buffer, a.byteOffset, a.length * 2)) h = Math.imul(h ^ w, 16777619) >>> 0; return h; };
      return {
        from: scene.oneState,
        panels: Object.fromEntries(/** @type {const} */ (['a', 'b']).map((id) => {
          const l = scene.lenses[id];
          return [id, l ? {
            batches: l.iterations.length, grid: hash(l.grid.costs), cells: l.grid.cells, plan: Array.from(l.plan), axes: Array.from(l.axes.slice(0, 4)),
            drawnMeans: l.iterations.map((it) => { let a = 0, b = 0; const k = it.points.length / 2; for (let j = 0; j < k; j++) { a += it.points[2 * j] / k; b += it.points[2 * j + 1] / k; } return [a, b]; }),
            means: l.iterations.map((it) => Array.from(it.mean)), cov: l.iterations.map((it) => Array.from(it.cov)),
          } : null];
        })),
      };
    })(),
    sides: Object.fromEntries(sides().map((s) => [s.id, {
      lens: s.lens ? {
        step: s.lens.step, batches: s.lens.iterations.length, cells: s.lens.grid.cells, names: s.lens.names,
        axes: Array.from(s.lens.axes), cov: s.lens.iterations.map((it) => Array.from(it.cov)),
        means: s.lens.iterations.map((it) => Array.from(it.mean)), plan: Array.from(s.lens.plan),
        // How many points each batch drew.
        drawn: s.lens.iterations.map((it) => it.points.length / 2),
        gridCosts: s.lens.grid.costs.length, from: Array.from(s.lens.from),
      } : null,
      covariance: s.covariance ? {
        step: s.covariance.step, count: s.covariance.images.length, size: s.covariance.images[0] ? s.covariance.images[0].size : 0,
        // Per batch, σ / σ_prior averaged over every channel and time step.
        spread: s.covariance.images.map(meanSpread),
      } : null,
    }])),
  }),
  /** The covariance view's captions per side ({ correlation, spread } with its last batch shown). */
  covarianceCaptions: () => Object.fromEntries(sides().map((s) => [s.id, s.covariance && s.covariance.images.length ? covarianceCaptions(s.covariance.images, s.covariance.images.length - 1) : null])),
  /** Batch `l` of side `id`'s lens as drawn: each sample's point (as its proposal drew it), cost
   *  and how often the AIS step chose it, and the proposal's covariance on the plane. */
  lensBatch: (/** @type {'a'|'b'} */ id, /** @type {number} */ l) => {
    const lens = app.sides[id].lens;
    const it = lens ? lens.iterations[l] : null;
    return it ? { points: Array.from(it.points), costs: Array.from(it.costs), chosen: Array.from(it.chosen), cov: Array.from(it.cov) } : null;
  },
  /** The 2-D lesson's rocks as last drawn ([[x, y], …] in m), or null in another world. */
  rocks: () => (app.lastScene && app.lastScene.rocks ? app.lastScene.rocks.map((r) => [...r]) : null),
  /** Where the 2-D lesson's panels were last drawn (page CSS px) and the point each hops from:
   *  [{ side, x, y, w, h, from, px (the from point in page px), s (px per metre) }]. */
  planes: () => {
    const r = renderer.canvas.getBoundingClientRect();
    return renderer.planePanels.map((p) => ({
      side: p.id, x: p.x + r.left, y: p.y + r.top, w: p.w, h: p.h, from: p.from,
      px: [p.v.X(p.from[0]) + r.left, p.v.Y(p.from[1]) + r.top], s: p.v.s, key: [...p.key],
    }));
  },
  /** Where CartPole's futures strips were last drawn (page CSS px): [{ side, x, y, w, h, futures
   *  (sampled lines drawn), span (± degrees shown), limitsShown }]. */
  poles: () => {
    const r = renderer.canvas.getBoundingClientRect();
    return renderer.polePanels.map((p) => ({ side: p.id, x: p.x + r.left, y: p.y + r.top, w: p.w, h: p.h, futures: p.futures, span: p.span, limitsShown: p.limitsShown }));
  },
  /** Page px of future step t of kept sample j (or 'plan') of `side` as CartPole's strip drew it, or null.
   *  @param {string} side @param {number|'plan'} j @param {number} t */
  polePoint: (side, j, t) => {
    const v = renderer.views[side], s = app.lastScene ? app.lastScene.sides.find((x) => x.id === side) : null;
    if (!v || !s) return null;
    const r = renderer.canvas.getBoundingClientRect();
    const it = s.iteration;
    const [x, y] = j === 'plan' ? v.P(s.planned, 0, t) : it ? v.P(it.traces, j * (it.traces.length / it.kept), t) : [NaN, NaN];
    return [x + r.left, y + r.top];
  },
  /** The lesson's λ chart as last drawn: the λ marked and per side whether its settings have a
   *  row in the λ test and the measured cost there. */
  lambda: () => JSON.parse(JSON.stringify(drawnLambda)),
  /** The cost-per-batch chart as drawn: per side and batch { clean (share), median, best (above
   *  the side's best) }. */
  batches: () => JSON.parse(JSON.stringify(drawnBatches)),
  /** The line the cost-per-batch chart shows instead of batches ('' when it draws them). */
  batchChartNote: () => emptyBatches.note,
  /** The race's schedule as applied (pushes, changes, nominal plans). */
  disturb: () => (app.applied ? String(app.applied.disturb ?? '') : null),
  /** The steps the live charts mark: [{ step, kind: 'push'|'change', color }]. */
  marks: () => chartMarks.map((m) => ({ ...m })),
  /** The applied seed (as the seed field and the link carry it). */
  seed: () => (app.applied ? String(app.applied.seed) : null),
});

/** @typedef {typeof hook} Hook */
