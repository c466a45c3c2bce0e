// @ts-check
// Changes to a running race without a reset, each a schedule entry of the run so that the link,
// the CSV and the CLI command replay it to the bit: the Push button's kick (STEP:kick:VALUE, the
// same for both sides) and planner settings changed mid-race (STEP:set:SIDE.FIELD=VALUE). Both
// apply from a control step neither side has planned yet (a few steps on while playing).
import { app, post, activeSides, invalidate } from './page-state.js';
import { ToWorker } from './protocol.js';
import { world } from './core.js';
import { SIDES, cloneForm, validateForm, matchScenario, assignments, invalidParts } from './form.js';
import { showBanner } from './banner.js';
import { updateScenario } from './scenarios-panel.js';
import { writeSettings, settingsRoot, showErrors, updatePending, updateCli } from './settings-panel.js';
import { updateUrl } from './address-bar.js';
import { LEAD } from './transport.js';

/** @typedef {import('./protocol.js').SideId} SideId */

const PUSH_VALUE = 3; // the Push button's kick: per car 3 m/s sideways and 0.9 rad/s of yaw; HalfCheetah 3 m/s back, Ant sideways (see src/disturb.rs)

/** The control step a change or a push made now applies from: the next step while paused, a
 *  few steps on while playing (so that neither side has planned it yet). */
function nextFreeStep() {
  return Math.max(...activeSides().map((s) => (s.frame ? s.frame.step : 0))) + (app.playing ? LEAD + 2 : 0);
}

/** Planner settings changed mid-race, from the next control step on, without a reset: `edits`
 *  ({ a?: { field: text }, b?: … }, form keys) or, when null, every planner field where the
 *  Settings form differs from the race. Each becomes a schedule entry STEP:set:SIDE.FIELD=VALUE
 *  of the run (link, CSV, CLI), so the run still replays to the bit.
 *  @param {Partial<Record<SideId, Record<string, string>>>|null} edits */
export function changeLive(edits) {
  if (!activeSides().length) return;
  const next = cloneForm(app.current || app.applied);
  if (edits) {
    for (const id of SIDES) if (edits[id]) Object.assign(next[id], edits[id]);
  } else {
    const raceKeys = /** @type {const} */ (['env', 'cars', 'seed', 'max_steps', 'budget', 'budget_ms']);
    const moved = raceKeys.filter((k) => String(app.form[k]) !== String(app.applied[k]));
    if (moved.length) { showBanner(`Only planner settings change mid-race; ${moved.join(', ')} need Apply & reset.`, true); return; }
    for (const id of SIDES) next[id] = { ...app.form[id] };
  }
  const errors = validateForm(next);
  if (errors.a || errors.b) { showErrors(settingsRoot(), errors, world(next.env)); showBanner(`Not changed: ${invalidParts(next, errors).join('; ')}.`, true); return; }
  if (!edits && app.lockNote) { showBanner(`Not changed: ${app.lockNote.message}`, true); return; }
  const at = nextFreeStep();
  const entries = [];
  for (const id of SIDES) {
    const list = assignments(app.current || app.applied, next, id);
    if (!list.length) continue;
    post(app.sides[id], { type: ToWorker.CHANGE, step: at, assignment: list.join(',') });
    entries.push(...list.map((x) => `${at}:set:${id}.${x}`));
  }
  if (!entries.length) return;
  const disturb = [String(app.applied.disturb ?? '').trim(), ...entries].filter(Boolean).join(',');
  // The run keeps its start settings (the link replays from them) and gains the changes; the
  // form shows the settings now in force.
  app.applied = { ...app.applied, disturb };
  app.current = { ...next, disturb };
  app.form = { ...cloneForm(app.form), ...cloneForm(next), disturb };
  writeSettings(settingsRoot(), app.form);
  app.scenario = matchScenario(app.applied, { anySeed: true });
  updateScenario();
  updateUrl();
  updateCli();
  updatePending();
  showBanner(`From step ${at}: ${entries.join(', ')} (no reset; in the link, the CSV and the CLI command).`, true, { info: true });
  invalidate({ charts: true });
}

/** The same push for both sides: a kick before the same control step (a few steps ahead while
 *  playing, so that neither side has planned it yet), kept in the run's schedule (URL, CSV, CLI). */
export function push() {
  const act = activeSides();
  if (act.length === 0) return;
  const at = nextFreeStep();
  const entry = `${at}:kick:${PUSH_VALUE}`;
  for (const f of [app.applied, app.form, app.current]) {
    if (!f) continue;
    const prev = String(f.disturb ?? '').trim();
    f.disturb = prev ? `${prev},${entry}` : entry;
  }
  for (const s of act) post(s, { type: ToWorker.DISTURB, step: at, value: PUSH_VALUE });
  writeSettings(settingsRoot(), app.form);
  updateUrl();
  updateCli();
  updatePending();
  showBanner(`Push: both sides get the same kick before step ${at} (${entry}; in the link, the CSV and the CLI command).`, true, { info: true });
}
