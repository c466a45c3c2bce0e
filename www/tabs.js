// @ts-check
// The side column's tabs. On a laptop (761–1199 px) the race's metrics are a tab of their own
// ("Numbers"); elsewhere they always show, and asking for that tab shows "How it works".
// Beside the race (≥ 1200 px) the cost-per-batch chart heads the side column, so the metrics
// column keeps its table and five charts on one screen; elsewhere it heads the metrics.
import { app, $ } from './page-state.js';

/** @typedef {import('./link.js').TabName} TabName */

/** The laptop layout, where the metrics are the "Numbers" tab. */
export const LAPTOP = window.matchMedia('(min-width: 761px) and (max-width: 1199px)');

/** The wide layout, with the side column, the race and the metrics in three columns. */
const WIDE = window.matchMedia('(min-width: 1200px)');

/** Puts the cost-per-batch chart at the head of the side column (wide) or of the metrics. */
export function placeBatchChart() {
  const chart = $('.batch-chart');
  const home = WIDE.matches ? $('.sidebar') : $('.metrics');
  if (chart.parentElement !== home) home.prepend(chart);
}
WIDE.addEventListener('change', placeBatchChart);

/** @param {TabName} name */
export function selectTab(name) {
  if (name === 'numbers' && !LAPTOP.matches) name = 'explain'; // elsewhere the metrics always show
  for (const t of document.querySelectorAll('.tabs button')) {
    if (t instanceof HTMLElement) t.setAttribute('aria-selected', String(t.dataset.tab === name));
  }
  for (const p of ['explain', 'settings', 'experiment']) $(`#pane-${p}`).hidden = name !== p;
  $('.layout').dataset.tab = name;
  app.tab = name;
  if (name === 'experiment' && app.experiment) { app.experiment.describe(); app.experiment.render(); }
}
