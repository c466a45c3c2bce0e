// @ts-check
// The settings form's model (strings as typed), the default race and the scenario presets'
// forms, the Controller config of a side, validation through the core's validate(), the
// equal-budget lock, mid-race changes as schedule entries and the equivalent CLI commands. No
// DOM: settings-panel.js draws the form. Which planner fields exist, which method uses which,
// and their CLI flags come from the core's params() and methods() (core.js).
import { world, param, params, adapts, usesParam, defaultSettings, validate } from './core.js';
import { presentation } from './worlds.js';
import { fmt } from './format.js';
import { SCENARIOS as MEASURED, DEFAULT_SCENARIO } from './scenarios.js';
import { MUJOCO_SCENARIOS } from './scenarios-mujoco.js';

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').Config} Config */
/** @typedef {import('./protocol.js').ConfigError} ConfigError */
/** @typedef {import('./protocol.js').PlannerConfig} PlannerConfig */
/** @typedef {import('./protocol.js').PlannerSettings} PlannerSettings */
/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./core.js').ParamInfo} ParamInfo */

/**
 * One side's planner fields as typed: every form parameter by its params() name, the noise as
 * std0, std1, … (formNoise), all strings.
 * @typedef {{ method: string } & Record<string, string>} SideForm
 */
/**
 * The settings form: the race's fields and both sides' planners, as typed. `replay`: a MuJoCo
 * scenario that plays committed native runs.
 * @typedef {object} Form
 * @property {string} env
 * @property {string} cars
 * @property {string} seed
 * @property {string} max_steps   '' = the world's default
 * @property {boolean} lock       the equal-budget lock
 * @property {'samples'|'time'} budget
 * @property {string} budget_ms
 * @property {string} disturb     the schedule, STEP:kick:VALUE,…,STEP:set:SIDE.FIELD=VALUE,…
 * @property {string} [rocks]     the 2-D lesson's rocks moved, x,y/x,y/x,y ('' or absent: where the lesson places them)
 * @property {boolean} [replay]
 * @property {SideForm} a
 * @property {SideForm} b
 */
/**
 * A scenario preset (scenarios.js, scenarios-mujoco.js).
 * `disturb`: the pushes every measured run had (the schedule of the form and of the commands).
 * @typedef {{ id: string, title: string, env: string, cars: number, seed: number, replay?: boolean, disturb?: string,
 *   verdict: string, strength?: string, claim?: string, watch: string, sentence: string, seedNote: string,
 *   numbers: { n: number }, commands: string[], files: string[],
 *   a: { method: string, samples: number, ais_iterations: number },
 *   b: { method: string, samples: number, ais_iterations: number } }} Scenario
 */
/** A note beside a field of the form: { side, row, message }. @typedef {{ side: SideId, row: string, message: string }} FieldNote */

export const SIDES = /** @type {const} */ (['a', 'b']);

/** The other side. @param {SideId} id @returns {SideId} */
export function otherSide(id) { return id === 'a' ? 'b' : 'a'; }

/** Every scenario preset: the measured ones, then MuJoCo's. @type {Scenario[]} */
export const SCENARIOS = [...MEASURED, ...MUJOCO_SCENARIOS];

/** The race the page opens on (and falls back to from a link it cannot apply). */
export function openingScenario() { return SCENARIOS.find((x) => x.id === DEFAULT_SCENARIO) || SCENARIOS[0]; }

/** The page's default race of a world: MPPI against MPOPI-CE (worlds.js sets their K, L, T). */
const DEFAULT_METHODS = { a: 'mppi', b: 'ce' };

/** Planner parameters the form does not offer (the CLI's anytime budget). */
const NOT_IN_FORM = ['max_rollouts'];

/** The core's planner parameters the form has, in the core's order (action_std as its noise fields). */
export function formParams() { return params().filter((p) => !NOT_IN_FORM.includes(p.name)); }

/** The noise fields of a world's form: one per channel of a car (car racing: steering, pedal),
 *  else one σ for every channel. @param {WorldInfo} w */
export function formNoise(w) {
  const n = w.cars ? w.channels.length : 1;
  return Array.from({ length: n }, (_, i) => `std${i}`);
}

/** A number if the text reads as one, otherwise the text itself (the core names the problem). @param {unknown} text */
function numberish(text) {
  const s = String(text ?? '').trim();
  if (s !== '' && Number.isFinite(Number(s))) return Number(s);
  return s;
}

/** Whether world `w` takes `cars` as its car count. @param {WorldInfo} w @param {unknown} cars */
function carsIn(w, cars) { return !!w.cars && Number.isInteger(cars) && Number(cars) >= w.cars[0] && Number(cars) <= w.cars[1]; }

/** The form model of one side from PlannerSettings (all values as strings). @param {PlannerSettings} s @param {WorldInfo} w @returns {SideForm} */
function sideFromSettings(s, w) {
  /** @type {SideForm} */
  const out = { method: s.method };
  for (const p of formParams()) if (p.name !== 'method' && p.name !== 'action_std') out[p.name] = String(s[p.name]);
  formNoise(w).forEach((k, i) => { out[k] = String(s.action_std[i] ?? ''); });
  return out;
}

/** One side of world `env` with method `m`'s reference settings (`cars` for a world with cars).
 *  @param {string} env @param {string} m @param {number} cars @returns {SideForm} */
export function sideDefaults(env, m, cars) {
  const w = world(env);
  return sideFromSettings(defaultSettings(env, m, w.cars ? cars : 1), w);
}

/** The default race of a world (worlds.js), with `cars` cars where it has cars. @param {string} env @param {number} cars @returns {Form} */
export function defaultForm(env, cars = 1) {
  const w = world(env);
  const n = w.cars ? cars : 1;
  const race = presentation(env).race;
  /** @param {SideId} id */
  const side = (id) => {
    const s = defaultSettings(env, DEFAULT_METHODS[id], n);
    if (race) Object.assign(s, race[id]);
    return sideFromSettings(s, w);
  };
  return { env, cars: String(n), seed: '1', max_steps: '', lock: true, budget: 'samples', budget_ms: '50', disturb: '', a: side('a'), b: side('b') };
}

/** The form of a scenario preset: the world's reference settings of each side's method with the
 *  preset's K and L, and the preset's start seed. @param {Scenario} sc @returns {Form} */
export function scenarioForm(sc) {
  const form = defaultForm(sc.env, sc.cars);
  for (const id of SIDES) {
    const p = sc[id];
    const s = sideDefaults(sc.env, p.method, sc.cars);
    s.samples = String(p.samples);
    s.ais_iterations = String(adapts(p.method) ? p.ais_iterations : 1);
    form[id] = s;
  }
  form.seed = String(sc.seed);
  if (sc.disturb) form.disturb = sc.disturb;
  if (sc.replay) form.replay = true; // MuJoCo: play the committed native run of these settings
  return form;
}

/** The scenario whose form equals `form` (seed aside when `anySeed`), or null. @param {Form} form */
export function matchScenario(form, { anySeed = false } = {}) {
  /** @param {Form} f */
  const norm = (f) => { const g = cloneForm(f); g.lock = true; if (anySeed) g.seed = ''; return JSON.stringify(g); };
  const want = norm(form);
  return SCENARIOS.find((sc) => norm(scenarioForm(sc)) === want) || null;
}

/** The scenario `form` departs from only by what the 2-D lesson invites: start points placed by
 *  a click (`STEP:nominal:…` entries), rocks dragged, one λ for both sides and A's samples off
 *  the equal budget (the lock off); null when it departs otherwise or not at all. @param {Form} form
 *  @returns {{ sc: Scenario, nominal: boolean, rocks: boolean, lambda: string|null, samples: string|null }|null} */
export function nearScenario(form) {
  const g = cloneForm(form);
  const rocks = movedRocks(g) != null;
  delete g.rocks;
  const entries = g.disturb.split(',').map((x) => x.trim()).filter(Boolean);
  const kept = entries.filter((x) => !/^\d+:nominal:/.test(x));
  const nominal = kept.length !== entries.length;
  g.disturb = kept.join(',');
  for (const sc of SCENARIOS) {
    const base = scenarioForm(sc);
    const lambda = g.a.lambda === g.b.lambda && g.a.lambda !== base.a.lambda ? g.a.lambda : null;
    const samples = !g.lock && g.a.samples !== base.a.samples ? g.a.samples : null;
    const h = cloneForm(g);
    if (lambda != null) { h.a.lambda = base.a.lambda; h.b.lambda = base.b.lambda; }
    if (samples != null) h.a.samples = base.a.samples;
    h.lock = true;
    if ((nominal || rocks || lambda != null || samples != null) && matchScenario(h, { anySeed: true }) === sc) return { sc, nominal, rocks, lambda, samples };
  }
  return null;
}

/** @template T @param {T} f @returns {T} */
export function cloneForm(f) { return JSON.parse(JSON.stringify(f)); }

/** @param {unknown} x @param {unknown} y */
export function sameForm(x, y) { return JSON.stringify(x) === JSON.stringify(y); }

/** The Controller config of one side (protocol.js) from the form model. `race`: for the race's
 *  controllers (a time budget applies); experiments always give the same samples.
 *  @param {Form} form @param {SideId} side @returns {Config} */
export function configOf(form, side, { race = false } = {}) {
  const s = form[side];
  const w = world(form.env);
  const cars = numberish(form.cars);
  /** @type {PlannerConfig} */
  const planner = { method: s.method };
  for (const p of formParams()) {
    if (p.name === 'method' || p.name === 'action_std') continue;
    planner[p.name] = p.kind === 'choice' ? s[p.name] : numberish(s[p.name]);
  }
  if (!adapts(s.method)) planner.ais_iterations = 1;
  // One σ per action channel: the noise fields repeated per car, or the one σ on every channel.
  const noise = formNoise(w).map((k) => numberish(s[k]));
  const copies = w.cars ? (carsIn(w, cars) ? Number(cars) : 1) : w.channels.length / noise.length;
  planner.action_std = [];
  for (let i = 0; i < copies; i++) planner.action_std.push(...noise);
  /** @type {Config} */
  const config = { env: form.env, seed: String(form.seed).trim(), planner };
  const disturb = sideSchedule(form.disturb, side);
  if (disturb !== '') config.disturb = disturb;
  if (race && form.budget === 'time') config.time_budget_ms = numberish(form.budget_ms);
  if (race && form.replay) config.replay = true;
  if (w.cars) config.cars = cars;
  if (w.max_steps_settable && String(form.max_steps).trim() !== '') config.max_steps = numberish(form.max_steps);
  const rocks = movedRocks(form);
  if (rocks) config.rocks = rocks;
  return config;
}

/** The form's moved rock layout (the 2-D lesson only), or null. @param {Form} form */
export function movedRocks(form) {
  const t = String(form.rocks ?? '').trim();
  return form.env === 'valley' && t !== '' ? t : null;
}

/** The core's FIELD=VALUE assignments that take side `side` from form `from` to form `to`
 *  (method first; the noise as action_std=σ₁/σ₂). @param {Form} from @param {Form} to @param {SideId} side */
export function assignments(from, to, side) {
  const a = from[side], b = to[side], out = [];
  if (a.method !== b.method) out.push(`method=${b.method}`);
  for (const p of formParams()) {
    if (p.name === 'method' || p.name === 'action_std') continue;
    if (String(a[p.name]).trim() !== String(b[p.name]).trim()) out.push(`${p.name}=${String(b[p.name]).trim()}`);
  }
  const keys = formNoise(world(to.env));
  /** @param {SideForm} s */
  const std = (s) => keys.map((k) => String(s[k]).trim()).join('/');
  if (std(a) !== std(b)) out.push(`action_std=${std(b)}`);
  return out;
}

/** One side's schedule from the page's (`disturb` in the link): every push, and the parameter
 *  changes `STEP:set:SIDE.FIELD=VALUE` of that side with the `SIDE.` dropped (the core's and the
 *  CLI's form); a change without a side applies to both. @param {unknown} text @param {SideId} side */
export function sideSchedule(text, side) {
  const out = [];
  for (const raw of String(text ?? '').split(',')) {
    const entry = raw.trim();
    if (!entry) continue;
    const m = /^([^:]*):\s*set\s*:\s*([ab])\.(.*)$/.exec(entry);
    if (!m) out.push(entry);
    else if (m[2] === side) out.push(`${m[1]}:set:${m[3]}`);
  }
  return out.join(',');
}

/** The steps before which the page's schedule pushes both sides (its kick entries), sorted. @param {unknown} text */
export function pushSteps(text) {
  const steps = String(text ?? '').split(',').map((e) => e.trim()).filter((e) => /^[^:]*:\s*kick\s*:/.test(e)).map((e) => Number(e.split(':')[0]));
  return [...new Set(steps.filter(Number.isInteger))].sort((x, y) => x - y);
}

/** The steps of a side's parameter changes in the page's schedule, sorted. @param {unknown} text @param {SideId} side */
export function changeSteps(text, side) {
  const steps = sideSchedule(text, side).split(',').filter((e) => /:\s*set\s*:/.test(e)).map((e) => Number(e.split(':')[0]));
  return [...new Set(steps.filter(Number.isInteger))].sort((x, y) => x - y);
}

/** Row key of the form for a core error's parameter. @param {ConfigError|null} err @param {WorldInfo} w */
export function rowOfParameter(err, w) {
  if (!err) return null;
  if (err.scope === 'env') return err.parameter === 'time_budget_ms' ? 'budget_ms' : err.parameter;
  if (err.parameter === 'action_std') {
    const keys = formNoise(w);
    const m = /channel (\d+)/.exec(err.message);
    return keys[m ? Number(m[1]) % keys.length : 0];
  }
  return err.parameter;
}

/** The labels of the race's own fields in the Settings form (settings-panel.js). */
const RACE_FIELDS = /** @type {Record<string, string>} */ ({
  env: 'Environment', cars: 'Cars', seed: 'Seed', max_steps: 'Episode cap', budget: 'Budget per step',
  budget_ms: 'Time per step (ms)', disturb: 'Pushes and changes',
});

/** The Settings field a core error is about, in the form's words: a race field's label, or the
 *  side and the planner row ("B’s samples per batch K", "A’s steering noise σ₁").
 *  @param {ConfigError} err @param {SideId} side @param {WorldInfo} w */
export function fieldName(err, side, w) {
  const row = rowOfParameter(err, w) ?? err.parameter;
  if (err.scope === 'env') return `the ${RACE_FIELDS[row] ?? row} field`;
  const noise = formNoise(w), i = noise.indexOf(row);
  let label;
  if (i >= 0) label = noise.length === w.channels.length ? `${w.channels[i]} noise σ${'₁₂₃₄₅₆₇₈₉'[i] ?? ''}` : 'action noise σ';
  else {
    const p = params().find((x) => x.name === row);
    label = p ? `${p.label}${p.symbol ? ` ${p.symbol}` : ''}` : row;
  }
  return `${side.toUpperCase()}’s ${label}`;
}

/** Why `form` cannot be applied, one entry per refused field, naming the side and the field
 *  before the core's message (a race field refused for both sides once), then the equal-budget
 *  lock's refusal. @param {Form} form @param {Record<SideId, ConfigError|null>} errors @param {FieldNote|null} lockNote */
export function invalidParts(form, errors = validateForm(form), lockNote = null) {
  const w = world(form.env);
  const out = [];
  const seen = new Set();
  for (const side of SIDES) {
    const err = errors[side];
    if (!err) continue;
    const key = err.scope === 'env' ? `env.${err.parameter}` : `${side}.${err.parameter}`;
    if (seen.has(key)) continue;
    seen.add(key);
    out.push(`${fieldName(err, side, w)}: ${err.message}`);
  }
  if (lockNote) out.push(lockNote.message);
  return out;
}

/** Validates both sides with the core's messages. @param {Form} form @returns {Record<SideId, ConfigError|null>} */
export function validateForm(form) {
  return { a: validate(configOf(form, 'a', { race: true })), b: validate(configOf(form, 'b', { race: true })) };
}

/** Effective samples K·L of a side, or null when K or L is not a whole number. @param {SideForm} sideForm */
export function effective(sideForm) {
  const k = numberish(sideForm.samples);
  const l = adapts(sideForm.method) ? numberish(sideForm.ais_iterations) : 1;
  return Number.isInteger(k) && Number.isInteger(l) ? Number(k) * Number(l) : null;
}

/** Equal-budget lock: after `edited` changed, set the other side's K so that K·L match. @param {Form} form @param {SideId} edited */
function applyLock(form, edited) {
  if (!form.lock) return;
  const eff = effective(form[edited]);
  if (!eff) return;
  const o = form[otherSide(edited)];
  const l = adapts(o.method) ? numberish(o.ais_iterations) : 1;
  if (!Number.isInteger(l) || Number(l) < 1) return;
  o.samples = String(Math.max(1, Math.round(eff / Number(l))));
}

/** The equal-budget lock after side `edited` changed K, L or its method: the other side's K is set
 *  so that K·L match, unless the edited side is invalid (the core's message shows) or the matching
 *  K would be refused; then neither side changes and the refusal is returned (null when the lock
 *  applied or is off). A change of L keeps the budget: the edited side's own K becomes the
 *  other's K·L over the new L (rounded; the other side then follows to the same K·L).
 *  @param {Form} form @param {SideId} edited @returns {FieldNote|null} */
export function lockOrRefuse(form, edited, row = 'samples') {
  if (!form.lock) return null;
  const other = otherSide(edited);
  const budget = effective(form[other]), l = numberish(form[edited].ais_iterations);
  if (row === 'ais_iterations' && budget && Number.isInteger(l) && Number(l) >= 1) {
    const kept = cloneForm(form);
    kept[edited].samples = String(Math.max(1, Math.round(budget / Number(l))));
    if (!validateForm(kept)[edited]) form[edited].samples = kept[edited].samples;
  }
  if (validateForm(form)[edited]) return null;
  const trial = cloneForm(form);
  applyLock(trial, edited);
  const err = validateForm(trial)[other];
  if (err && !validateForm(form)[other]) {
    const eff = effective(form[edited]);
    return {
      side: edited, row,
      message: `${edited.toUpperCase()}: the equal-budget lock would give ${other.toUpperCase()} K = ${trial[other].samples} for K·L = ${eff}, which ${other.toUpperCase()} refuses (${err.message}); nothing was changed on ${other.toUpperCase()}. Lower this value or untick the lock.`,
    };
  }
  form[other].samples = trial[other].samples;
  return null;
}

/** A λ this many times a batch's cost spread (max S − min S) leaves its worst sample e^(−0.01)
 *  of the best one's weight: the weights are uniform in all but name. */
const FLAT_LAMBDA = 100;
/** Without a batch to measure (before the first step), a λ from this on is flagged. */
const FLAT_LAMBDA_UNMEASURED = 1e5;

/** Legal values that make the planner degenerate, as warnings beside their fields (and in the
 *  banner when a race starts with them). `spread`: per side, the cost spread max S − min S of the
 *  race's latest batch, when there is one; a λ far above it makes the weights nearly uniform.
 *  @param {Form} form @param {Partial<Record<SideId, number|null>>} [spread] @returns {FieldNote[]} */
export function warnings(form, spread = {}) {
  /** @type {FieldNote[]} */
  const out = [];
  for (const side of SIDES) {
    const lambda = numberish(form[side].lambda);
    if (typeof lambda !== 'number' || !(lambda > 0)) continue;
    const s = spread[side];
    const measured = s != null && Number.isFinite(s) && s > 0;
    if (measured ? lambda < FLAT_LAMBDA * s : lambda < FLAT_LAMBDA_UNMEASURED) continue;
    const scale = measured ? `${fmt(lambda / s, 0)} times the cost spread of ${side.toUpperCase()}’s latest batch (max S − min S ≈ ${fmt(s, 1)})` : 'far above the cost spread (max S − min S) of a batch';
    out.push({
      side, row: 'lambda',
      message: `${side.toUpperCase()}: λ = ${String(form[side].lambda).trim()} is legal but degenerate: it is ${scale}, so every weight exp(−(S − min S)/λ) is nearly 1 and the weights are nearly uniform: every sample counts the same, and the plan is the plain mean of the batch, good and bad samples alike (ESS ≈ K).`,
    });
  }
  return out;
}

/** Switching a side's method: one that does not adapt (MPPI) forces L = 1, keeping the budget in
 *  K; leaving it splits the budget into L = 3 batches. @param {Form} form @param {SideId} side @param {string} method */
export function switchMethod(form, side, method) {
  const s = form[side];
  const eff = effective(s);
  const adapted = adapts(s.method);
  s.method = method;
  if (!adapts(method)) {
    if (eff) s.samples = String(eff);
    s.ais_iterations = '1';
  } else if (!adapted) {
    s.ais_iterations = '3';
    if (eff) s.samples = String(Math.max(1, Math.round(eff / 3)));
  }
}

/** The CLI command that replays one side's run: the same digest after `steps` steps (null: the
 *  episode's own end). @param {Form} form @param {SideId} side @param {number|string|null} steps */
export function cliCommand(form, side, steps, trials = 1) {
  const s = form[side];
  const w = world(form.env);
  const parts = ['mpopi run', `--env ${form.env}`];
  if (w.cars) parts.push(`--cars ${String(form.cars).trim()}`);
  parts.push(`${param('method').flag} ${s.method}`);
  for (const p of formParams()) {
    if (p.name === 'method' || !usesParam(s.method, p.name)) continue;
    const value = p.name === 'action_std' ? formNoise(w).map((k) => String(s[k]).trim()).join(',') : String(s[p.name]).trim();
    parts.push(`${p.flag} ${value}`);
  }
  parts.push(`--trials ${trials}`, `--seed ${String(form.seed).trim()}`);
  if (w.max_steps_settable && steps != null) parts.push(`--max-steps ${steps}`);
  const rocks = movedRocks(form);
  if (rocks) parts.push(`--rocks ${rocks}`);
  const disturb = sideSchedule(form.disturb, side);
  if (disturb !== '') parts.push(`--disturb ${disturb}`);
  parts.push('--json');
  return parts.join(' ');
}

/** The CLI command that measures the same experiment: `trials` seeds from the form's seed on,
 *  each episode to its end (or the form's episode cap). @param {Form} form @param {SideId} side @param {number} trials */
export function experimentCommand(form, side, trials) {
  const cap = String(form.max_steps).trim();
  return cliCommand(form, side, world(form.env).max_steps_settable && cap !== '' ? cap : null, trials);
}
