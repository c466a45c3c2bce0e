// @ts-check
// Cost per batch, while racing: for each side, every sample cost of the current control step,
// batch by batch (ℓ = 0 … L − 1 for MPOPI, one batch for MPPI), on one log axis both sides share:
// the cost above the better side's best sample of the step (one zero for both, so the two sides'
// costs compare), so that collision penalties (tens of thousands) do not flatten the rest. Each batch shows its median (white bar) and best (green
// bar), and the figure a learner reads at a glance: the share of its samples whose rollout met
// no penalty (no collision, no drift past |β| = 45°, no step off the track; the lesson: no rock).
import { THEME, FONT, fitText } from './draw-common.js';
import { fit } from './charts.js';

/** @typedef {import('./protocol.js').Batches} Batches */
/** `planned`: the side's L (batches it may draw per step). @typedef {{ id: string, color: string, label: string, batches: Batches|null, replay?: boolean, planned?: number }} BatchSide */

/** The figures drawn, for the page's tests: per side and batch { clean share, median and best
 *  above the side's best }. @type {Record<string, { clean: number, median: number, best: number }[]>} */
export const drawn = {};
/** The line drawn in place of the chart when no side has a step ('' when the chart is drawn). */
export const empty = { note: '' };

/** @param {HTMLCanvasElement} canvas @param {BatchSide[]} list @param {HTMLElement} figures */
export function drawBatchChart(canvas, list, figures) {
  const { ctx, w, h } = fit(canvas);
  ctx.clearRect(0, 0, w, h);
  const left = 36, right = 6, top = 6, bottom = 28;
  // The better side's best sample of the step: one zero of the costs on the axis for both.
  const bests = list.map((s) => (s.batches ? Math.min(...Array.from(s.batches.best).filter(Number.isFinite)) : Infinity));
  const zero = Math.min(...bests.filter(Number.isFinite), Infinity);
  const groups = list.map((s) => ({ ...s, n: s.batches ? s.batches.best.length : 0, best: Number.isFinite(zero) ? zero : 0 }));
  const total = groups.reduce((k, g) => k + Math.max(1, g.n), 0);
  if (!groups.some((g) => g.n)) {
    ctx.fillStyle = THEME.muted; ctx.font = `11px ${FONT}`;
    empty.note = list.some((s) => s.replay) ? 'a replay: nothing is planned in this tab' : 'no step yet';
    ctx.fillText(empty.note, left, top + 14);
    figures.textContent = '';
    return;
  }
  empty.note = '';
  // The log axis: 1 + (cost − the side's best of the step), up to the largest above-best value.
  let max = 1;
  for (const g of groups) {
    if (!g.batches) continue;
    for (const c of g.batches.costs) if (Number.isFinite(c)) max = Math.max(max, c - g.best);
  }
  const top10 = Math.ceil(Math.log10(1 + max));
  const Y = (/** @type {number} */ d) => h - bottom - (Math.log10(1 + Math.max(0, d)) / Math.max(1, top10)) * (h - top - bottom);
  ctx.strokeStyle = THEME.line; ctx.fillStyle = THEME.muted; ctx.font = `10px ${FONT}`; ctx.lineWidth = 1;
  for (let e = 0; e <= top10; e += Math.max(1, Math.ceil(top10 / 4))) {
    const y = Y(10 ** e - 1);
    ctx.beginPath(); ctx.moveTo(left, y); ctx.lineTo(w - right, y); ctx.stroke();
    ctx.fillText(e === 0 ? 'best' : `+1e${e}`, 2, y + 3);
  }
  const slot = (w - left - right) / total;
  let x = left;
  const texts = [];
  for (const g of groups) {
    drawn[g.id] = [];
    const b = g.batches;
    if (!b || !g.n) { x += slot; continue; }
    const best = g.best;
    let at = 0;
    const shares = [];
    for (let l = 0; l < g.n; l++) {
      const k = b.samples[l];
      const cx = x + slot * (l + 0.5), half = Math.min(16, slot * 0.32);
      ctx.fillStyle = g.color;
      ctx.globalAlpha = k > 200 ? 0.35 : 0.6;
      for (let i = 0; i < k; i++) {
        const c = b.costs[at + i];
        if (!Number.isFinite(c)) continue;
        // A fixed jitter per sample (its index), so a redraw does not shimmer.
        const j = ((i * 0.618034) % 1) * 2 - 1;
        ctx.fillRect(cx + j * half - 1, Y(c - best) - 1, 2, 2);
      }
      ctx.globalAlpha = 1;
      const med = b.median[l] - best, bst = b.best[l] - best;
      ctx.fillStyle = THEME.text; ctx.fillRect(cx - half - 3, Y(med) - 1, 2 * half + 6, 2.5);
      ctx.fillStyle = THEME.good; ctx.fillRect(cx - half - 3, Y(bst) - 1, 2 * half + 6, 2.5);
      const share = b.clean[l] / Math.max(1, k);
      shares.push(share);
      drawn[g.id].push({ clean: share, median: med, best: bst });
      ctx.fillStyle = share < 0.5 ? THEME.bad : THEME.text;
      ctx.font = `10px ${FONT}`;
      ctx.textAlign = 'center';
      ctx.fillText(`${Math.round(100 * share)}%`, cx, h - bottom + 11);
      ctx.fillStyle = THEME.muted;
      ctx.fillText(g.n > 1 ? `ℓ${l}` : 'one', cx, h - bottom + 22);
      ctx.textAlign = 'left';
      at += k;
    }
    ctx.fillStyle = g.color;
    ctx.font = `700 10px ${FONT}`;
    // The side's letter alone when its label does not fit its batches' width (A's one batch).
    const room = slot * g.n - 4;
    ctx.fillText(ctx.measureText(g.label).width <= room ? g.label : fitText(ctx, g.id.toUpperCase(), room), x + 2, top + 9);
    // A batch count under the side's L: the step stopped early (CE, CMA-ES) and spent less.
    const short = g.planned && g.n < g.planned ? ` (stopped early: ${g.n} of ${g.planned} batches)` : '';
    texts.push(`<span class="c-${g.id}">${g.id.toUpperCase()}: ${shares.map((s) => `${Math.round(100 * s)}`).join(' → ')} %${short}</span>`);
    x += slot * g.n;
    ctx.strokeStyle = THEME.line;
    ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, h - bottom + 22); ctx.stroke();
  }
  const html = `<span class="help">Share of each batch’s samples that met no penalty:</span> ${texts.join(' · ')}`;
  if (figures.innerHTML !== html) figures.innerHTML = html;
}
