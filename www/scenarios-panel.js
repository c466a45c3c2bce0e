// @ts-check
// The Scenario menu, the header's claim, the one-line verdict beside the menu and the "This
// race" block of How it works: what the applied race's preset measured (or that it is not a
// measured race).
import { app, $, $as } from './page-state.js';
import { method, adapts } from './core.js';
import { SCENARIOS, nearScenario } from './form.js';
import { lambdaIndex, lambdaRow } from './lambda-control.js';
import { selectTab } from './tabs.js';

/** @typedef {import('./form.js').Scenario} Scenario */

/** A scenario side in a few characters: the method's short name and K (× L). @param {Scenario} sc @param {'a'|'b'} id */
function label(sc, id) {
  const s = sc[id];
  return adapts(s.method) ? `${method(s.method).short} ${s.samples}×${s.ais_iterations}` : `${method(s.method).short} ${s.samples}`;
}

/** The header's claim, the scenario menu, its one-line verdict and the "This race" block. */
export function updateScenario() {
  const sc = app.scenario;
  const sel = $as('#sel-scenario', HTMLSelectElement);
  sel.value = sc ? sc.id : '';
  const custom = sel.querySelector('option[value=""]');
  if (custom instanceof HTMLElement) custom.hidden = !!sc;
  $('#scenario-about').hidden = !sc;
  if (!sc) {
    $('#claim').textContent = 'Same budget: adapting the proposal often beats adding samples, not always (see Scenario).';
    $('#claim').title = $('#claim').textContent ?? '';
    // The lesson's own invitations (a click's start point, the λ control) say what they changed.
    const near = nearScenario(app.applied);
    // Measured when the λ test ran both sides' settings at this λ (and no start point was placed).
    const measured = !!near && !near.nominal && !near.rocks && lambdaIndex(app.applied.a.lambda) >= 0 && !!lambdaRow(app.applied.a) && !!lambdaRow(app.applied.b);
    const parts = near ? [near.lambda != null ? `λ = ${near.lambda}` : '', near.samples != null ? `A at K = ${near.samples}` : '', near.nominal ? 'your start point' : '', near.rocks ? 'your rocks' : ''].filter(Boolean) : [];
    const verdict = $('#scenario-verdict');
    verdict.textContent = near ? `${near.sc.title.replace(/:.*/, '')}, ${parts.join(', ')}${near.nominal && !near.rocks ? '' : measured ? ': measured (λ chart)' : ': not measured'}` : 'not measured: try the Experiment tab';
    // The whole story on hover: what changed, and that it was expected.
    verdict.title = near ? [`${near.sc.title}, changed as the lesson invites:`,
      near.lambda != null ? `both sides at λ = ${near.lambda}.` : '',
      near.samples != null ? `A’s MPPI with K = ${near.samples}, off the equal budget.` : '',
      !near.nominal ? (measured ? 'The λ test measured these settings over 1000 seeds (the λ chart beside the race).' : 'The λ test did not measure these settings.') : '',
      near.nominal ? 'a click placed the nominal plan U both proposals start from: this step is your experiment, not a measured run (the link, the CSV and the CLI command carry it).' : ''].filter(Boolean).join(' ') : '';
    return;
  }
  const n = sc.numbers.n;
  const winner = sc.verdict === 'a' || sc.verdict === 'b' ? sc.verdict : null;
  /** @param {'a'|'b'} id */
  const adaptive = (id) => adapts(sc[id].method);
  let claim;
  if (sc.claim) claim = sc.claim;
  // Short enough for two lines of the laptop's header.
  else if (sc.strength === 'small' && winner) claim = `Same budget (n = ${n}): a near tie; ${label(sc, winner)} is only slightly ahead, on reward/step.`;
  else if (sc.verdict === 'tie') claim = `Same budget, measured here (n = ${n}): a tie.`;
  else if (!winner) claim = `Measured here (n = ${n}): mixed.`;
  else if (adaptive(winner) && !adaptive(winner === 'a' ? 'b' : 'a')) claim = `Same budget (n = ${n}): here adapting the proposal beats adding samples.`;
  else if (!adaptive(winner)) claim = `Same budget: here adding samples beats adapting (n = ${n}).`;
  else claim = `Same method and budget: here ${label(sc, winner)} wins (n = ${n}).`;
  $('#claim').textContent = claim;
  $('#claim').title = claim;
  const tag = sc.claim ? `<b>one seed</b>, not a measurement`
    : sc.strength === 'small' && winner ? `<b>near tie</b>: <span class="c-${winner}">${label(sc, winner)}</span> slightly ahead on reward/step only, n = ${n}`
    : sc.verdict === 'tie' ? `<b>tie</b> at n = ${n}` : !winner ? `<b>mixed</b> at n = ${n}`
    : `<b class="c-${winner}">${label(sc, winner)}</b> better, n = ${n}`;
  // A short tag, so that beside the menu and the legend it keeps to their line where it can.
  $('#scenario-verdict').innerHTML = `${tag} <a href="#" id="scenario-more" title="What was measured, and the commands that measured it (How it works)" aria-label="what was measured" class="info">i</a>`;
  $('#scenario-more').onclick = (e) => { e.preventDefault(); selectTab('explain'); $('#scenario-about').scrollIntoView({ block: 'start' }); };
  $('#scenario-watch').innerHTML = `<b>Watch:</b> ${sc.watch}`;
  $('#scenario-sentence').innerHTML = `<b>Measured:</b> ${sc.sentence}`;
  $('#scenario-seed').textContent = sc.seedNote + (app.applied.seed !== String(sc.seed) ? ` (This race uses seed ${app.applied.seed}.)` : '');
  $('#scenario-cli').textContent = `${sc.commands.join('\n')}\n# raw results: ${sc.files.join(', ')}`;
}

/** Fills the Scenario menu; `open(sc)` runs a chosen preset. @param {(sc: Scenario) => void} open */
export function buildScenarioMenu(open) {
  const sel = $as('#sel-scenario', HTMLSelectElement);
  sel.innerHTML = '';
  for (const sc of SCENARIOS) sel.append(new Option(sc.title, sc.id));
  sel.append(new Option('Custom settings', ''));
  sel.onchange = () => {
    const sc = SCENARIOS.find((x) => x.id === sel.value);
    if (!sc) { updateScenario(); return; }
    open(sc);
  };
}
