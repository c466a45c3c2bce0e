// @ts-check
// The race's numbers: the summary table and the live charts of the applied world (worlds.js
// says which rows and charts), the table's head and the legend of which colour is which planner.
import { app, $, sides } from './page-state.js';
import { presentation } from './worlds.js';
import { lineChart } from './charts.js';
import { drawBatchChart } from './batch-chart.js';
import { fmt } from './format.js';
import { budgetOf, shortLabel, paperLabel, tableLabel, statReader, rolloutsPerSecond } from './texts.js';
import { SIDES, changeSteps, pushSteps, effective, movedRocks } from './form.js';
import { THEME } from './draw-common.js';
import { LAMBDAS, drawLambdaChart, lambdaText, lambdaIndex, sharedLambda } from './lambda-control.js';

/** The steps the charts mark, as last drawn (for the tests): { step, kind: 'push'|'change', color }. */
export const chartMarks = /** @type {{ step: number, kind: 'push'|'change', color: string }[]} */ ([]);

/** @typedef {import('./page-state.js').Side} Side */
/** @typedef {import('./worlds.js').RowContext} RowContext */

/** The table's head and the legend above the race: which colour is which planner. */
export function updateSummaryHead() {
  for (const id of SIDES) {
    const info = app.sides[id].info;
    $(`#sum-${id}`).textContent = info ? `${id.toUpperCase()} · ${tableLabel(info)}` : id.toUpperCase();
  }
  /** @param {'a'|'b'} id */
  const who = (id) => { const info = app.sides[id].info; return info ? `${shortLabel(info)} ${budgetOf(info).replace('K ', '').replace(' × L ', '×')}` : '…'; };
  /** @param {'a'|'b'} id */
  const short = (id) => { const info = app.sides[id].info; return info ? paperLabel(info) : '…'; };
  $('#legend').innerHTML = SIDES.map((id) => `<span class="c-${id}" title="${id.toUpperCase()} (this colour): ${who(id)}"><i class="swatch s-${id}"></i>${id.toUpperCase()} ${short(id)}</span>`).join(' ');
}

/** What a summary row reads of a side with a frame. @param {Side} s @returns {RowContext|null} */
function rowContext(s) {
  if (!s.info || !s.frame) return null;
  const digest = app.applied.budget === 'time' ? `${s.frame.digest} (time budget: not reproducible)` : s.frame.digest;
  return { v: statReader(s), info: s.info, msEma: s.msEma, rolloutsPerSecond: rolloutsPerSecond(s), digest, pool: s.frame.pool };
}

/** The summary table of the applied world (rebuilt when the world changes). */
export function drawSummary() {
  const env = app.applied.env;
  const rows = presentation(env).summary;
  const body = $('#summary tbody');
  if (!(body instanceof HTMLTableSectionElement)) return;
  if (body.dataset.env !== env) {
    body.innerHTML = rows.map((r) => `<tr title="${r.tip}"><td>${r.label}</td><td class="${r.mono ? 'mono' : ''}"></td><td class="${r.mono ? 'mono' : ''}"></td></tr>`).join('');
    body.dataset.env = env;
  }
  const contexts = sides().map(rowContext);
  rows.forEach((row, r) => {
    contexts.forEach((c, k) => {
      const cell = body.rows[r].cells[k + 1];
      const text = c ? row.text(c) : '—';
      if (cell.textContent !== text) cell.textContent = text;
    });
  });
}

/** A lens's batches as the cost-per-batch chart reads them. @param {import('./protocol.js').Lens} l
 *  @returns {import('./protocol.js').Batches} */
function lensBatches(l) {
  const its = l.iterations;
  const col = (/** @type {(it: import('./protocol.js').LensBatch) => number} */ f) => Float64Array.from(its.map(f));
  const median = (/** @type {Float64Array} */ c) => { const s = Array.from(c).sort((p, q) => p - q); return s[Math.floor((s.length - 1) / 2)]; };
  return {
    samples: col((it) => it.costs.length), best: col((it) => Math.min(...it.costs)), median: col((it) => median(it.costs)),
    clean: col((it) => it.clean), costs: Float64Array.from(its.flatMap((it) => Array.from(it.costs))),
  };
}

/** The cost-per-batch chart of the current step (batch-chart.js), both sides on one axis; paused
 *  on the lens of one state, both methods' batches of that one state (the same problem). */
export function drawBatches() {
  const canvas = document.querySelector('#batch-costs');
  if (!(canvas instanceof HTMLCanvasElement)) return;
  const scene = app.lastScene;
  const one = scene && scene.inspect === 'lens' && scene.oneState ? scene : null;
  const title = $('#batch-title');
  const note = one ? `(both from ${String(one.oneState).toUpperCase()}’s state, above the better best; log)` : '(above the better side’s best; log)';
  if (title.textContent !== note) title.textContent = note;
  drawBatchChart(canvas, sides().map((s) => {
    const lens = one ? one.lenses[s.id] : null;
    return {
      id: s.id, color: s.color, label: s.info ? `${s.id.toUpperCase()} ${shortLabel(s.info)}` : s.id.toUpperCase(),
      batches: lens ? lensBatches(lens) : s.frame ? s.frame.batches : null, replay: !!(s.info && s.info.replay),
      planned: lens ? lens.iterations.length : s.info ? s.info.ais_iterations : undefined,
    };
  }), $('#batch-figures'));
}

/** The 2-D lesson's λ control (lambda-control.js): shown in the lesson only; the slider on the
 *  applied λ of both sides, the measured cost against λ, and each side's ESS in the batch that
 *  made its plan this step. */
export function drawLessonLambda() {
  $('#btn-rocks').hidden = !movedRocks(app.applied);
  const box = $('#lesson-lambda');
  const lesson = presentation(app.applied.env).immediate && LAMBDAS.length > 0;
  box.hidden = !lesson;
  if (!lesson) return;
  const range = /** @type {HTMLInputElement} */ (document.querySelector('#lambda-range'));
  range.max = String(LAMBDAS.length - 1);
  const shared = sharedLambda(app.applied.a, app.applied.b);
  const lambda = shared ?? Number(app.applied.b.lambda);
  if (document.activeElement !== range && lambdaIndex(lambda) >= 0) range.value = String(lambdaIndex(lambda));
  $('#lambda-value').textContent = shared != null ? `= ${lambda}` : `A ${app.applied.a.lambda}, B ${app.applied.b.lambda}`;
  const list = sides().map((s) => {
    const its = s.inspection ? s.inspection.iterations : null;
    const it = its && its.length ? its[its.length - 1] : s.frame ? s.frame.iteration : null;
    return { id: s.id, color: s.color, form: app.applied[s.id], ess: it ? it.ess : null, samples: it ? it.samples : null };
  });
  drawLambdaChart(/** @type {HTMLCanvasElement} */ (document.querySelector('#lambda-chart')), list, lambda);
  const html = lambdaText(list, lambda);
  const double = $('#btn-double');
  const k = Number(app.applied.a.samples), kb = effective(app.applied.b) ?? k;
  double.textContent = k > kb ? `Back to ${kb} for A (the equal budget)` : `Double A’s samples (MPPI ${2 * k})`;
  const text = $('#lambda-text');
  if (text.innerHTML !== html) text.innerHTML = html;
}

/** The running mean (in %) of shares over the steps so far; a step without one (NaN) keeps it.
 *  @param {number[]} xs @returns {number[]} */
function runningPercent(xs) {
  let sum = 0, k = 0;
  return xs.map((x) => { if (Number.isFinite(x)) { sum += x; k++; } return k ? (100 * sum) / k : NaN; });
}

/** The live charts of the applied world (rebuilt when the world changes). */
export function drawCharts() {
  const env = app.applied.env;
  // A replay plans nothing in the tab, so it has no ESS to chart.
  const replay = sides().every((s) => s.info && s.info.replay);
  const defs = presentation(env).charts.filter((d) => !(replay && d.stat === 'ess'));
  const root = $('#charts');
  const shape = replay ? `${env} replay` : env;
  if (root.dataset.env !== shape) {
    root.innerHTML = defs.map((d) => `<div class="chart" data-chart="${d.stat}"><h5><span>${d.title}</span><span class="vals"></span></h5><canvas></canvas></div>`).join('')
      + '<p class="help chart-key" hidden></p>';
    root.dataset.env = shape;
  }
  const xMax = Math.max(10, ...sides().map((s) => s.history.steps.length));
  // The run's schedule on every chart: each side's planner changes, and the pushes both sides get.
  /** @type {import('./charts.js').ChartMark[]} */
  const marks = [
    ...SIDES.flatMap((id) => changeSteps(app.applied.disturb, id).map((step) => ({ step, color: app.sides[id].color }))),
    ...pushSteps(app.applied.disturb).map((step) => ({ step, color: THEME.busy, solid: true })),
  ];
  chartMarks.splice(0, chartMarks.length, ...marks.map((m) => ({ step: m.step, kind: /** @type {'push'|'change'} */ (m.solid ? 'push' : 'change'), color: m.color })));
  const key = root.querySelector('.chart-key');
  if (key instanceof HTMLElement) {
    const pushes = marks.some((m) => m.solid), changes = marks.some((m) => !m.solid);
    const text = [pushes ? 'solid yellow line: a push (both sides)' : '', changes ? 'dashed line: a planner setting changed (in that side’s colour)' : ''].filter(Boolean).join(' · ');
    key.hidden = !text;
    if (text && key.textContent !== `On the charts: ${text}.`) key.textContent = `On the charts: ${text}.`;
  }
  for (const d of defs) {
    const box = root.querySelector(`[data-chart="${d.stat}"]`);
    const canvas = box && box.querySelector('canvas'), el = box && box.querySelector('.vals');
    if (!canvas || !el) continue;
    const series = [];
    const vals = [];
    const now = (/** @type {number[]} */ ys) => (ys.length ? fmt(ys[ys.length - 1], d.digits) : '—');
    for (const s of sides()) {
      const cols = s.history.cols;
      if (d.stat === 'clean') {
        // The running mean of each step's clean share: B's first batch dashed, its last solid.
        const first = runningPercent(cols.clean_first || []), last = runningPercent(cols.clean_last || []);
        const adapts = s.info ? s.info.ais_iterations > 1 : false;
        if (adapts) series.push({ xs: s.history.steps, ys: first, color: s.color, dash: true });
        series.push({ xs: s.history.steps, ys: last, color: s.color });
        vals.push(`<span class="c-${s.id}">${adapts ? `${now(first)} → ${now(last)}` : now(last)}</span>`);
        continue;
      }
      const raw = cols[d.stat] || [];
      // ESS as a share of the batch's K: one scale for both sides, whatever their K.
      const ys = d.share && cols.rollouts && cols.iterations ? raw.map((v, i) => (100 * v * cols.iterations[i]) / cols.rollouts[i])
        : d.value ? raw.map(d.value) : raw;
      series.push({ xs: s.history.steps, ys, color: s.color });
      vals.push(`<span class="c-${s.id}">${now(ys)}</span>`);
    }
    lineChart(canvas, { series, xMax, zero: d.stat === 'ess', marks });
    const v = vals.join(' · ');
    if (el.innerHTML !== v) el.innerHTML = v;
  }
}
