// @ts-check
// The Settings tab: the form's table (built from the core's worlds() and params()), editing it
// (the equal-budget lock, the core's messages beside the fields, warnings for legal but
// degenerate values), the "changes pending" note, and the `mpopi run` commands that replay the
// race. Applying the form is the transport's (transport.js).
import { app, $, stepsShown, autoPool } from './page-state.js';
import { costSpread } from './step-facts.js';
import { MAX_POOL } from './protocol.js';
import { world, methods, usesParam, adapts } from './core.js';
import { offeredWorlds, presentation } from './worlds.js';
import { sentence, capitalise, echoCut } from './format.js';
import {
  SIDES, formParams, formNoise, defaultForm, cloneForm, sameForm, validateForm, effective, lockOrRefuse, warnings,
  switchMethod, rowOfParameter, cliCommand,
} from './form.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').ConfigError} ConfigError */
/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./form.js').Form} Form */
/** @typedef {import('./form.js').FieldNote} FieldNote */

/**
 * A row of the planners' table: a core parameter (params()), the read-only K·L, or a noise field.
 * @typedef {object} FormRow
 * @property {string} key        the form field (a params() name, 'effective', or std0, std1, …)
 * @property {string} param      the core parameter it sets (a method uses the row when its params list it)
 * @property {'select'|'int'|'num'|'readonly'} type
 * @property {string} label
 * @property {string} sym
 * @property {string} help
 * @property {number} [noise]    the noise field's index
 */

/** Subscript digits for σ₁, σ₂, …. @param {number} i */
const sub = (i) => String(i).replace(/\d/g, (d) => '₀₁₂₃₄₅₆₇₈₉'[Number(d)]);

/** The planners' rows: the core's parameters in its order, K·L after L, the noise as one row per
 *  noise field of the offered worlds (labelled per world by writeSettings). @returns {FormRow[]} */
function formRows() {
  const noise = Math.max(...offeredWorlds().map((w) => formNoise(w).length));
  /** @type {FormRow[]} */
  const rows = [];
  for (const p of formParams()) {
    const type = p.kind === 'choice' ? 'select' : p.kind === 'whole' ? 'int' : 'num';
    if (p.name === 'action_std') {
      for (let i = 0; i < noise; i++) rows.push({ key: `std${i}`, param: p.name, type: 'num', label: capitalise(p.label), sym: `σ${sub(i + 1)}`, help: sentence(p.help), noise: i });
      continue;
    }
    rows.push({ key: p.name, param: p.name, type, label: capitalise(p.label), sym: p.symbol, help: sentence(p.help) });
    if (p.name === 'ais_iterations') {
      rows.push({ key: 'effective', param: 'effective', type: 'readonly', label: 'Effective samples', sym: 'K·L', help: 'Rollouts per control step: the budget both sides should share.' });
    }
  }
  return rows;
}

/** @type {FormRow[]} */
let ROWS = [];

/** @param {string} tag @param {Record<string, string>} attrs @param {...(Node|string|null)} children */
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c != null) e.append(c);
  return e;
}

/** The labels of a noise row in world `w`: a per-channel σ (a car's steering, pedal; the hill's
 *  force) is named after its channel, one σ for every channel is the core's "action noise".
 *  @param {WorldInfo} w @param {FormRow} row */
function noiseText(w, row) {
  const i = row.noise ?? 0;
  const perChannel = formNoise(w).length === w.channels.length;
  return {
    label: perChannel ? `${capitalise(w.channels[i])} noise` : row.label,
    help: presentation(w.name).noiseHelp[i] ?? row.help,
  };
}

/**
 * Builds the settings table into `root`; `onChange(kind, side, key, value)` is called on every edit.
 * @param {HTMLElement} root
 * @param {(kind: 'env'|'planner', side: SideId|null, key: string, value: string|boolean) => void} onChange
 */
export function buildSettings(root, onChange) {
  ROWS = formRows();
  root.innerHTML = '';
  const envTable = el('div', { class: 'set-grid env-grid' });
  /** @param {string} key @param {string} label @param {Node} input @param {string} help */
  const envRow = (key, label, input, help) => {
    envTable.append(
      el('div', { class: 'set-label', 'data-row': key }, el('label', { for: `f-${key}`, text: label })),
      el('div', { class: 'set-input wide' }, input),
      el('div', { class: 'help', 'data-help': key, text: help }),
      el('div', { class: 'err', 'data-err': `env.${key}` }),
    );
  };
  const envSel = el('select', { id: 'f-env', 'data-key': 'env' },
    ...offeredWorlds().map((w) => el('option', { value: w.name, text: `${w.label}${w.needs_mujoco ? ' (MuJoCo)' : ''}` })));
  envRow('env', 'Environment', envSel, 'The track with 1–6 cars per side, the MountainCar hill, CartPole, the 2-D lesson, or a Table II MuJoCo robot (loads MuJoCo, 11 MB).');
  envRow('cars', 'Cars', el('select', { id: 'f-cars', 'data-key': 'cars' }), 'Each planner drives all its cars with one joint action (2 per car).');
  envRow('seed', 'Seed', el('div', { class: 'seed-row' },
    el('input', { id: 'f-seed', 'data-key': 'seed', type: 'text', inputmode: 'numeric', autocomplete: 'off' }),
    el('button', { id: 'btn-seed', type: 'button', text: 'New', title: 'Draw a fresh seed from the browser’s randomness and restart the race with it (the link carries it)' })),
    'Seeds both planners and the start: the same seed gives the same run, step for step. New: a fresh random seed, applied at once.');
  envRow('max_steps', 'Episode cap', el('input', { id: 'f-max_steps', 'data-key': 'max_steps', type: 'text', inputmode: 'numeric', autocomplete: 'off' }), '');
  envRow('lock', 'Equal effective budget', el('input', { id: 'f-lock', type: 'checkbox', 'data-key': 'lock' }),
    'Editing K or L on one side sets the other side’s K so both use K·L rollouts.');
  const budgetSel = el('select', { id: 'f-budget', 'data-key': 'budget' },
    el('option', { value: 'samples', text: 'Same samples' }), el('option', { value: 'time', text: 'Same time' }));
  envRow('budget', 'Budget per step', budgetSel,
    'Same samples: each side draws its K·L. Same time: both get the same milliseconds per step: MPPI grows its batch (up to 8192), MPOPI draws batches of K until the time or its L is spent (give it a large L); not reproducible to the bit.');
  envRow('budget_ms', 'Time per step (ms)', el('input', { id: 'f-budget_ms', 'data-key': 'budget_ms', type: 'text', inputmode: 'decimal', autocomplete: 'off' }),
    'The milliseconds each side may plan one control step in the same-time mode.');
  envRow('disturb', 'Pushes and changes', el('input', { id: 'f-disturb', 'data-key': 'disturb', type: 'text', autocomplete: 'off', placeholder: 'e.g. 120:kick:3,200:set:b.lambda=50' }),
    'STEP:kick:VALUE,…: before that step each car gets VALUE m/s sideways and 0.3·VALUE rad/s of yaw (MountainCar: 0.01·VALUE of velocity); the Push button adds one. STEP:set:b.lambda=50 changes a planner setting of one side (a. or b.) from that step on, without a reset; Apply from the next step adds them.');

  // Not a field of the race: the page's own (the link's `cores`), applied when a race starts.
  const coresSel = el('select', { id: 'f-cores' }, el('option', { value: 'auto', text: `Auto: ${autoPool()} (this machine)` }),
    ...Array.from({ length: MAX_POOL }, (_, i) => el('option', { value: String(i + 1), text: String(i + 1) })));
  envRow('cores', 'Workers per side', coresSel,
    'Rollout workers each side plans with: same digests for any number. Auto: this machine’s cores less one, split between the sides. 1: the side’s own worker rolls out. MuJoCo and the same-time budget always use 1. Applied at Reset.');

  const grid = el('div', { class: 'set-grid planner-grid' });
  grid.append(el('div', { class: 'set-head' }), el('div', { class: 'set-head side-a', text: 'A' }), el('div', { class: 'set-head side-b', text: 'B' }));
  for (const row of ROWS) {
    const label = el('div', { class: 'set-label', 'data-row': row.key },
      el('span', { class: 'row-title' }, el('span', { class: 'row-name', text: row.label }), row.sym ? el('span', { class: 'sym', text: ` ${row.sym}` }) : null));
    grid.append(label);
    for (const side of SIDES) {
      let input;
      if (row.key === 'method') {
        input = el('select', { 'data-side': side, 'data-key': row.key, 'aria-label': `${side.toUpperCase()} planner` });
        for (const m of methods()) input.append(el('option', { value: m.name, text: m.label.replace('MPOPI ', '') }));
      } else if (row.type === 'select') {
        input = el('select', { 'data-side': side, 'data-key': row.key, 'aria-label': `${side.toUpperCase()} ${row.label}` });
        for (const v of formParams().find((p) => p.name === row.param)?.choices ?? []) input.append(el('option', { value: v, text: v }));
      } else if (row.type === 'readonly') {
        input = el('output', { 'data-side': side, 'data-key': row.key });
      } else {
        input = el('input', { 'data-side': side, 'data-key': row.key, type: 'text', autocomplete: 'off',
          inputmode: row.type === 'int' ? 'numeric' : 'decimal', 'aria-label': `${side.toUpperCase()} ${row.label}` });
      }
      grid.append(el('div', { class: `set-input side-${side}`, 'data-row': row.key }, input));
    }
    grid.append(el('div', { class: 'help', 'data-help': row.key, text: row.help }));
    grid.append(el('div', { class: 'err', 'data-err': `planner.${row.key}` }));
  }

  root.append(el('h3', { text: 'Race' }), envTable, el('h3', { text: 'Planners' }), grid);

  root.addEventListener('input', (e) => {
    const t = e.target;
    if (!(t instanceof HTMLInputElement || t instanceof HTMLSelectElement) || !t.dataset.key) return;
    const side = t.dataset.side === 'a' || t.dataset.side === 'b' ? t.dataset.side : null;
    onChange(side ? 'planner' : 'env', side, t.dataset.key, t instanceof HTMLInputElement && t.type === 'checkbox' ? t.checked : t.value);
  });
}

/** An input or select of the form. @param {HTMLElement} root @param {string} sel */
function field(root, sel) {
  const e = root.querySelector(sel);
  if (!(e instanceof HTMLInputElement || e instanceof HTMLSelectElement || e instanceof HTMLOutputElement)) throw new Error(`the settings form has no field ${sel}`);
  return e;
}

/** @param {HTMLElement} root @param {string} sel */
function part(root, sel) {
  const e = root.querySelector(sel);
  if (!(e instanceof HTMLElement)) throw new Error(`the settings form has no ${sel}`);
  return e;
}

/** Writes the form model into the inputs (and greys out fields the method or world does not use).
 *  @param {HTMLElement} root @param {Form} form */
export function writeSettings(root, form) {
  const w = world(form.env);
  const noise = formNoise(w).length;
  /** @param {string} sel @param {string} v */
  const set = (sel, v) => { const e = field(root, sel); if (e.value !== v) e.value = v; };
  const cars = field(root, '[data-key="cars"]');
  if (w.cars && cars instanceof HTMLSelectElement && cars.options.length !== w.cars[1] - w.cars[0] + 1) {
    cars.innerHTML = '';
    for (let i = w.cars[0]; i <= w.cars[1]; i++) cars.append(el('option', { value: String(i), text: `${i} per side` }));
  }
  set('[data-key="env"]', form.env);
  set('[data-key="cars"]', String(form.cars));
  set('[data-key="seed"]', form.seed);
  set('[data-key="max_steps"]', form.max_steps);
  const lock = field(root, '[data-key="lock"]');
  if (lock instanceof HTMLInputElement) lock.checked = !!form.lock;
  set('[data-key="budget"]', form.budget || 'samples');
  set('[data-key="budget_ms"]', form.budget_ms ?? '50');
  set('[data-key="disturb"]', form.disturb ?? '');
  const ms = field(root, '[data-key="budget_ms"]');
  if (!(ms instanceof HTMLOutputElement)) ms.disabled = form.budget !== 'time';
  part(root, '.set-label[data-row="budget_ms"]').classList.toggle('na', form.budget !== 'time');
  const cap = field(root, '[data-key="max_steps"]');
  if (cap instanceof HTMLInputElement) cap.placeholder = String(w.max_steps);
  const capHelp = presentation(w.name).capHelp;
  if (part(root, '[data-help="max_steps"]').textContent !== capHelp) part(root, '[data-help="max_steps"]').textContent = capHelp;
  for (const [key, applies] of /** @type {[string, boolean][]} */ ([['cars', !!w.cars], ['max_steps', w.max_steps_settable]])) {
    const e = field(root, `[data-key="${key}"]`);
    if (!(e instanceof HTMLOutputElement)) e.disabled = !applies;
    part(root, `.set-label[data-row="${key}"]`).classList.toggle('na', !applies);
  }
  for (const row of ROWS) {
    const label = part(root, `.set-label[data-row="${row.key}"]`);
    const help = part(root, `[data-help="${row.key}"]`);
    const hidden = row.noise != null && row.noise >= noise;
    if (row.noise != null) {
      const t = noiseText(w, row);
      part(label, '.row-name').textContent = t.label;
      help.textContent = t.help;
    }
    label.classList.toggle('hidden', hidden);
    help.classList.toggle('hidden', hidden);
    for (const side of SIDES) {
      const s = form[side];
      const input = field(root, `[data-side="${side}"][data-key="${row.key}"]`);
      part(root, `.set-input[data-row="${row.key}"].side-${side}`).classList.toggle('hidden', hidden);
      if (row.key === 'effective') {
        const eff = effective(s);
        input.textContent = eff == null ? '—' : String(eff);
        continue;
      }
      const v = row.key === 'ais_iterations' && !adapts(s.method) ? '1' : s[row.key] ?? '';
      if (input.value !== v) input.value = v;
      const applies = row.key === 'method' || usesParam(s.method, row.param);
      if (!(input instanceof HTMLOutputElement)) input.disabled = !applies;
      part(root, `.set-input[data-row="${row.key}"].side-${side}`).classList.toggle('na', !applies);
    }
    part(root, `[data-err="planner.${row.key}"]`).classList.toggle('hidden', hidden);
  }
}

/** Shows the core's messages next to the fields they name; true when both sides are valid.
 *  @param {HTMLElement} root @param {Record<SideId, ConfigError|null>} errors @param {WorldInfo} w */
export function showErrors(root, errors, w) {
  root.querySelectorAll('.err').forEach((e) => { e.textContent = ''; e.classList.remove('on'); });
  root.querySelectorAll('.invalid').forEach((e) => e.classList.remove('invalid'));
  /** @type {Map<Element, string[]>} */
  const byRow = new Map();
  for (const side of SIDES) {
    const err = errors[side];
    if (!err) continue;
    const row = rowOfParameter(err, w);
    const key = err.scope === 'env' ? `env.${row}` : `planner.${row}`;
    const slot = root.querySelector(`[data-err="${key}"]`) || root.querySelector('[data-err="planner.method"]');
    if (!slot) continue;
    const text = err.scope === 'env' ? echoCut(err.message) : `${side.toUpperCase()}: ${echoCut(err.message)}`;
    const prev = byRow.get(slot) || [];
    if (!prev.includes(text)) prev.push(text);
    byRow.set(slot, prev);
    const input = err.scope === 'env'
      ? root.querySelector(`[data-key="${row}"]:not([data-side])`)
      : root.querySelector(`[data-side="${side}"][data-key="${row}"]`);
    if (input) input.classList.add('invalid');
  }
  root.querySelectorAll('.err.warn').forEach((e) => e.classList.remove('warn'));
  for (const [slot, texts] of byRow) { slot.textContent = texts.join('\n'); slot.classList.add('on'); }
  return !errors.a && !errors.b;
}

/** Shows one note beside its field; `kind`: 'err' or 'warn'. @param {HTMLElement} root @param {FieldNote} note @param {'err'|'warn'} kind */
function showNote(root, note, kind) {
  const slot = root.querySelector(`[data-err="planner.${note.row}"]`) || root.querySelector('[data-err="planner.method"]');
  if (!slot) return;
  const hadText = slot.textContent !== '';
  slot.textContent = hadText ? `${slot.textContent}\n${note.message}` : note.message;
  if (!hadText && kind === 'warn') slot.classList.add('warn');
  slot.classList.add('on');
  const input = root.querySelector(`[data-side="${note.side}"][data-key="${note.row}"]`);
  if (input && kind === 'err') input.classList.add('invalid');
}

/** The settings form's root. */
export function settingsRoot() { return $('#settings'); }

/** The form was edited: `kind` 'env' for a race field, else side's planner field `key`.
 *  @param {'env'|'planner'} kind @param {SideId|null} side @param {string} key @param {string|boolean} value */
export function onFormChange(kind, side, key, value) {
  const f = app.form;
  if (kind === 'env') {
    if (key === 'env') {
      const seed = f.seed, lock = f.lock;
      app.form = defaultForm(String(value), 1);
      Object.assign(app.form, { seed, lock });
    } else if (key === 'lock') {
      f.lock = !!value;
      if (value) app.lockNote = lockOrRefuse(f, 'a');
    } else {
      /** @type {Record<string, unknown>} */ (f)[key] = value;
    }
  } else if (side && key === 'method') {
    switchMethod(f, side, String(value));
    app.lockNote = lockOrRefuse(f, side, 'method');
  } else if (side) {
    f[side][key] = String(value);
    if (key === 'samples' || key === 'ais_iterations') app.lockNote = lockOrRefuse(f, side, key);
  }
  writeSettings(settingsRoot(), app.form);
  showFormErrors();
  updatePending();
}

/** The core's messages beside the fields, the equal-budget lock's refusal and the warnings for
 *  legal but degenerate values; true when the form can be applied. */
export function showFormErrors() {
  const root = settingsRoot();
  const ok = showErrors(root, validateForm(app.form), world(app.form.env));
  if (app.lockNote && app.form.lock && effective(app.form.a) !== effective(app.form.b)) showNote(root, app.lockNote, 'err');
  else app.lockNote = null;
  for (const w of warnings(app.form, costSpreads())) showNote(root, w, 'warn');
  return ok && !app.lockNote;
}

/** Each side's cost spread (max S − min S) in the race's latest batch, for the λ warning. */
export function costSpreads() {
  return { a: costSpread(app.sides.a.frame?.iteration ?? null), b: costSpread(app.sides.b.frame?.iteration ?? null) };
}

/** Writes `form` into the Settings tab with the core's messages (a form not yet applied). @param {Form} form */
export function showForm(form) {
  writeSettings(settingsRoot(), form);
  showErrors(settingsRoot(), validateForm(form), world(form.env));
}

/** The "changes pending" note and the Reset button's "Apply & reset". */
export function updatePending() {
  const a = cloneForm(app.form), b = cloneForm(app.current || app.applied || app.form);
  a.lock = b.lock = true;
  const pending = !sameForm(a, b);
  $('#pending').hidden = !pending;
  $('#btn-reset').classList.toggle('attention', pending);
  $('#btn-reset').textContent = pending ? 'Apply & reset' : 'Reset';
}

/** The `mpopi run` commands that replay each side of the race so far. */
export function updateCli() {
  const w = world(app.applied.env);
  const steps = Math.max(1, stepsShown());
  const when = w.max_steps_settable ? `after ${steps} steps` : 'once the episode is over';
  let text = SIDES.map((id) => `# ${id.toUpperCase()}, ${when}:\n${cliCommand(app.applied, id, steps)}`).join('\n');
  if (app.applied.budget === 'time') text = `# Same-time budget: not reproducible to the bit; these commands replay the same-samples run.\n${text}`;
  if (w.needs_mujoco) text = `# MuJoCo: the CLI (built with --features mujoco) runs MuJoCo 3.3.7 natively, the page 3.3.8 in wasm; the runs part within a few steps, so the digests differ (docs/mujoco-drift.md).\n${text}`;
  const cli = $('#cli');
  if (cli.textContent !== text) cli.textContent = text;
}
