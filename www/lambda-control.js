// @ts-check
// The 2-D lesson's λ control: one temperature λ for both sides, chosen from the grid of the λ
// test (LESSON_LAMBDA in scenarios.js, generated from results/lesson-lambda), beside the
// measured trip cost against λ of each side's configuration (the current λ marked) and each
// side's ESS in the batch that made its plan this step, so a learner sees what λ does: a small λ
// follows the single best sample (ESS ≈ 1), a large one averages bad samples in (ESS near K).
import { THEME, FONT, fitText } from './draw-common.js';
import { fit } from './charts.js';
import { method, adapts, usesParam } from './core.js';
import { fmt } from './format.js';
import { LESSON_LAMBDA } from './scenarios.js';

/** @typedef {import('./form.js').SideForm} SideForm */
/** @typedef {{ method: string, samples: number, ais_iterations: number, lambda_ais: number|null, cost: [number, number, number][] }} LambdaRow */
/** A side as the control draws it. @typedef {{ id: 'a'|'b', color: string, form: SideForm, ess: number|null, samples: number|null }} LambdaSide */

/** The grid of λ the test measured. */
export const LAMBDAS = LESSON_LAMBDA ? LESSON_LAMBDA.lambdas : [];

/** The λ test's row of a side's configuration (method, K, L and, where the method reads it,
 *  λ_ais), or null when the test did not measure it. @param {SideForm} s @returns {LambdaRow|null} */
export function lambdaRow(s) {
  if (!LESSON_LAMBDA) return null;
  const l = adapts(s.method) ? Number(s.ais_iterations) : 1;
  const ais = usesParam(s.method, 'lambda_ais') ? Number(s.lambda_ais) : null;
  const row = LESSON_LAMBDA.rows.find((r) => r.method === s.method && r.samples === Number(s.samples)
    && r.ais_iterations === l && r.lambda_ais === ais);
  return row ? /** @type {LambdaRow} */ (row) : null;
}

/** The grid index of λ, or -1 when λ is not on the grid. @param {string|number} lambda */
export function lambdaIndex(lambda) { return LAMBDAS.indexOf(Number(lambda)); }

/** "MPPI 200", "μ-AIS 40×5". @param {SideForm} s */
export function sideLabel(s) { return adapts(s.method) ? `${method(s.method).short} ${s.samples}×${s.ais_iterations}` : `${method(s.method).short} ${s.samples}`; }

/** What λ does to one side's batch this step, from its ESS: one sentence, or '' without a step.
 *  @param {number|null} ess @param {number|null} samples */
export function essMeaning(ess, samples) {
  if (ess == null || !samples) return '';
  if (ess < 1.5) return 'one sample makes the plan';
  if (ess > 0.5 * samples) return 'most samples share the weight, bad ones too';
  return `about ${Math.round(ess)} samples share the weight`;
}

/** The figures drawn, for the page's tests: the λ marked and each side's measured cost there.
 *  @type {{ lambda: number|null, sides: Record<string, { row: boolean, cost: number|null }> }} */
export const drawnLambda = { lambda: null, sides: {} };

/** Draws the cost-against-λ chart of both sides (log λ, cost axis from the rows drawn, their 95 %
 *  intervals as bands), the current λ as a vertical line. @param {HTMLCanvasElement} canvas
 *  @param {LambdaSide[]} list @param {number} lambda */
export function drawLambdaChart(canvas, list, lambda) {
  const { ctx, w, h } = fit(canvas);
  ctx.clearRect(0, 0, w, h);
  drawnLambda.lambda = lambda;
  drawnLambda.sides = {};
  const rows = list.map((s) => ({ ...s, row: lambdaRow(s.form) }));
  const drawn = rows.filter((r) => r.row);
  const left = 40, right = 8, top = 16, bottom = 18;
  if (!LAMBDAS.length || !drawn.length) {
    ctx.fillStyle = THEME.muted; ctx.font = `11px ${FONT}`;
    ctx.fillText('neither side’s settings were in the λ test', left, top + 14);
    for (const r of rows) drawnLambda.sides[r.id] = { row: false, cost: null };
    return;
  }
  const costs = drawn.flatMap((r) => /** @type {LambdaRow} */ (r.row).cost.flat());
  // A log cost axis: MPPI's cost grows many times over at large λ.
  const lo = Math.log10(Math.min(...costs) * 0.95), hi = Math.log10(Math.max(...costs) * 1.05);
  const lx0 = Math.log10(LAMBDAS[0]), lx1 = Math.log10(LAMBDAS[LAMBDAS.length - 1]);
  const X = (/** @type {number} */ l) => left + ((Math.log10(l) - lx0) / (lx1 - lx0)) * (w - left - right);
  const Y = (/** @type {number} */ c) => h - bottom - ((Math.log10(c) - lo) / (hi - lo)) * (h - top - bottom);
  ctx.font = `10px ${FONT}`;
  ctx.strokeStyle = THEME.line; ctx.fillStyle = THEME.muted; ctx.lineWidth = 1;
  const decade = Math.floor(lo), last = Math.ceil(hi);
  for (let e = decade; e <= last; e++) {
    for (const m of [1, 2, 5]) {
      const c = m * 10 ** e;
      if (Math.log10(c) < lo || Math.log10(c) > hi) continue;
      const y = Y(c);
      ctx.beginPath(); ctx.moveTo(left, y); ctx.lineTo(w - right, y); ctx.stroke();
      ctx.fillText(String(c), 2, y + 3);
    }
  }
  ctx.textAlign = 'center';
  // Every λ's label where there is room, else every other one (and always the last).
  const every = (w - left - right) / Math.max(1, LAMBDAS.length - 1) < 30 ? 2 : 1;
  LAMBDAS.forEach((l, i) => { if (i % every === 0 || i === LAMBDAS.length - 1) ctx.fillText(String(l), X(l), h - 5); });
  ctx.textAlign = 'left';
  ctx.fillText(fitText(ctx, 'measured trip cost against λ (both log)', w - left - right), left, 10);
  for (const r of drawn) {
    const row = /** @type {LambdaRow} */ (r.row);
    ctx.fillStyle = r.color; ctx.globalAlpha = 0.2;
    ctx.beginPath();
    LAMBDAS.forEach((l, i) => ctx.lineTo(X(l), Y(row.cost[i][2])));
    for (let i = LAMBDAS.length - 1; i >= 0; i--) ctx.lineTo(X(LAMBDAS[i]), Y(row.cost[i][1]));
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.strokeStyle = r.color; ctx.lineWidth = 2;
    ctx.beginPath();
    LAMBDAS.forEach((l, i) => (i ? ctx.lineTo(X(l), Y(row.cost[i][0])) : ctx.moveTo(X(l), Y(row.cost[i][0]))));
    ctx.stroke();
  }
  const at = lambdaIndex(lambda);
  if (at >= 0) {
    ctx.strokeStyle = THEME.text; ctx.lineWidth = 1; ctx.setLineDash([3, 3]);
    ctx.beginPath(); ctx.moveTo(X(lambda), top); ctx.lineTo(X(lambda), h - bottom); ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const r of rows) {
    const c = r.row && at >= 0 ? r.row.cost[at][0] : null;
    drawnLambda.sides[r.id] = { row: !!r.row, cost: c };
    if (c == null) continue;
    ctx.beginPath(); ctx.arc(X(lambda), Y(c), 4, 0, 2 * Math.PI);
    ctx.fillStyle = r.color; ctx.fill();
    ctx.strokeStyle = THEME.text; ctx.lineWidth = 1; ctx.stroke();
  }
}

/** The text beside the chart: per side its measured cost at this λ (or why there is none) and
 *  its ESS this step with what that means. @param {LambdaSide[]} list @param {number} lambda */
export function lambdaText(list, lambda) {
  const at = lambdaIndex(lambda);
  const n = LESSON_LAMBDA ? LESSON_LAMBDA.n : 0;
  return list.map((s) => {
    const row = lambdaRow(s.form);
    const cost = row && at >= 0 ? `trip cost ${fmt(row.cost[at][0], 1)} (${n} seeds)` : row ? 'λ not on the test’s grid' : 'settings not in the λ test';
    const ess = s.ess == null ? '' : `<br>this step: ESS ${fmt(s.ess, 1)} of ${s.samples}, ${essMeaning(s.ess, s.samples)}`;
    return `<span class="c-${s.id}"><b>${s.id.toUpperCase()}</b> ${sideLabel(s.form)}</span>: ${cost}${ess}`;
  }).join('<br>');
}

/** Whether both sides run at one λ of the grid (the control can show it).
 *  @param {SideForm} a @param {SideForm} b */
export function sharedLambda(a, b) {
  return a.lambda === b.lambda && lambdaIndex(a.lambda) >= 0 ? Number(a.lambda) : null;
}
