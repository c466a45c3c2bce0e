// The settings form: its model (strings as typed), the default race, the URL encoding of a
// configuration, validation through the core's validate(), and the equivalent CLI command.

export const SIDES = ['a', 'b'];

// Planner fields of one side, in display order. `applies(method)` says which methods use a
// field; the others show it disabled.
const AIS_TEMP = ['mu', 'mu-sigma', 'pmc'];
const ELITE = ['ce', 'cma'];
export const PLANNER_ROWS = [
  { key: 'method', label: 'Planner', type: 'select',
    help: 'MPPI draws one batch of K samples; MPOPI draws L batches and adapts the proposal in between.' },
  { key: 'samples', label: 'Samples per batch', sym: 'K', type: 'int',
    help: 'Sampled control sequences rolled out per batch.' },
  { key: 'ais_iterations', label: 'AIS iterations', sym: 'L', type: 'int', applies: (m) => m !== 'mppi',
    help: 'Batches per control step (L − 1 proposal updates). MPPI is L = 1.' },
  { key: 'effective', label: 'Effective samples', sym: 'K·L', type: 'readonly',
    help: 'Rollouts per control step: the budget both sides should share.' },
  { key: 'horizon', label: 'Horizon', sym: 'T', type: 'int',
    help: 'Control steps planned ahead (car: 0.1 s each, so T = 50 is 5 s).' },
  { key: 'lambda', label: 'Temperature', sym: 'λ', type: 'num',
    help: 'Final weights w ∝ exp(−S/λ): a small λ trusts only the best few samples.' },
  { key: 'lambda_ais', label: 'AIS temperature', sym: 'λ_ais', type: 'num', applies: (m) => AIS_TEMP.includes(m),
    help: 'Temperature of the weights inside the μ-AIS, μΣ-AIS and PMC updates.' },
  { key: 'alpha', label: 'Control-cost decoupling', sym: 'α', type: 'num',
    help: 'In [0, 1]; the control cost is weighted by λ(1 − α). The paper uses 1 (none).' },
  { key: 'std0', label: 'Steering noise', sym: 'σ₁', type: 'num', mcLabel: 'Force noise',
    help: 'Std of the noise on the steering command (range −1…1) per time step.',
    mcHelp: 'Std of the noise on the engine force (range −1…1) per time step.' },
  { key: 'std1', label: 'Pedal noise', sym: 'σ₂', type: 'num', carOnly: true,
    help: 'Std of the noise on the throttle/brake pedal (−1 brake … +1 throttle).' },
  { key: 'elite_fraction', label: 'Elite fraction', type: 'num', applies: (m) => ELITE.includes(m),
    help: 'CE and CMA-ES refit the proposal to this best share of the K samples.' },
  { key: 'cov_estimator', label: 'CE covariance', type: 'select', applies: (m) => m === 'ce',
    help: 'How CE fits Σ′ to its elites: mle (plain sample covariance) or a shrinkage estimator — lw (Ledoit–Wolf), ss (Schäfer–Strimmer), rblw, oas — steadier with few elites.' },
  { key: 'cma_sigma', label: 'CMA step size', sym: 'σ₀', type: 'num', applies: (m) => m === 'cma',
    help: 'Initial CMA-ES step size, reset at every control step.' },
];

export const COV_ESTIMATORS = [
  ['mle', 'mle', 'sample covariance (maximum likelihood)'], ['lw', 'lw', 'Ledoit–Wolf shrinkage'],
  ['ss', 'ss', 'Schäfer–Strimmer shrinkage'], ['rblw', 'rblw', 'Rao–Blackwellised Ledoit–Wolf'],
  ['oas', 'oas', 'oracle-approximating shrinkage'],
];

/** Keys of a side's planner fields that are numbers, with their PlannerSettings name. */
const NUMERIC = ['samples', 'ais_iterations', 'horizon', 'lambda', 'lambda_ais', 'alpha', 'elite_fraction', 'cma_sigma'];

/** A number if the text reads as one, otherwise the text itself (the core names the problem). */
export function numberish(text) {
  const s = String(text ?? '').trim();
  if (s !== '' && Number.isFinite(Number(s))) return Number(s);
  return s;
}

/** The form model of one side from PlannerSettings (all values as strings). */
function sideFromSettings(s) {
  const out = { method: s.method };
  for (const k of NUMERIC) out[k] = String(s[k]);
  out.std0 = String(s.action_std[0]);
  out.std1 = String(s.action_std.length > 1 ? s.action_std[1] : '');
  out.cov_estimator = s.cov_estimator;
  return out;
}

/** The default race of an environment: MPPI with K·L samples against MPOPI-CE with K × L. */
export function defaultForm(wasm, env = 'car-racing', cars = 1) {
  const car = env === 'car-racing';
  const a = wasm.default_settings(env, 'mppi', car ? cars : 1);
  const b = wasm.default_settings(env, 'ce', car ? cars : 1);
  if (car) {
    // The paper's single-car point: MPOPI reaches MPPI's peak with 375 samples × 3 iterations.
    a.samples = 1125; a.ais_iterations = 1; a.horizon = 50;
    b.samples = 375; b.ais_iterations = 3; b.horizon = 50;
  } else if (env === 'mountain-car') {
    // MountainCar (Fig. 2): MPOPI K = 20 per iteration, MPPI K = 20·L.
    a.samples = 100; a.ais_iterations = 1;
    b.samples = 20; b.ais_iterations = 5;
  }
  return { env, cars: String(car ? cars : 1), seed: '1', max_steps: '', lock: true, budget: 'samples', budget_ms: '50', disturb: '', a: sideFromSettings(a), b: sideFromSettings(b) };
}

/** The form of a scenario preset (www/scenarios.js): the environment's reference settings of each
 *  side's method with the preset's K and L, and the preset's start seed. */
export function scenarioForm(wasm, sc) {
  const form = defaultForm(wasm, sc.env, sc.cars);
  for (const side of SIDES) {
    const p = sc[side];
    const s = sideFromSettings(wasm.default_settings(sc.env, p.method, sc.env === 'car-racing' ? sc.cars : 1));
    s.samples = String(p.samples);
    s.ais_iterations = String(p.method === 'mppi' ? 1 : p.ais_iterations);
    form[side] = s;
  }
  form.seed = String(sc.seed);
  if (sc.replay) form.replay = true; // MuJoCo: play the committed native run of these settings
  return form;
}

/** The scenario whose form equals `form` (seed aside when `anySeed`), or null. */
export function matchScenario(wasm, scenarios, form, { anySeed = false } = {}) {
  const norm = (f) => { const g = cloneForm(f); g.lock = true; if (anySeed) g.seed = ''; return JSON.stringify(g); };
  const want = norm(form);
  return scenarios.find((sc) => norm(scenarioForm(wasm, sc)) === want) || null;
}

export function cloneForm(f) { return JSON.parse(JSON.stringify(f)); }

export function sameForm(x, y) { return JSON.stringify(x) === JSON.stringify(y); }

/** The Controller config of one side (see protocol.js) from the form model. `race`: for the
 *  race's controllers (a time budget applies); experiments always give the same samples. */
export function configOf(form, side, { race = false } = {}) {
  const s = form[side];
  const car = form.env === 'car-racing';
  const cars = numberish(form.cars);
  const planner = { method: s.method };
  for (const k of NUMERIC) planner[k] = numberish(s[k]);
  if (s.method === 'mppi') planner.ais_iterations = 1;
  planner.cov_estimator = s.cov_estimator;
  const std = car ? [numberish(s.std0), numberish(s.std1)] : [numberish(s.std0)];
  const n = car && Number.isInteger(cars) && cars >= 1 && cars <= 6 ? cars : (MUJOCO_MOTORS[form.env] || 1);
  planner.action_std = [];
  for (let i = 0; i < n; i++) planner.action_std.push(...std);
  const config = { env: form.env, seed: String(form.seed).trim(), planner };
  const disturb = sideSchedule(form.disturb, side);
  if (disturb !== '') config.disturb = disturb;
  if (race && form.budget === 'time') config.time_budget_ms = numberish(form.budget_ms);
  if (race && form.replay) config.replay = true;
  if (car) {
    config.cars = cars;
    if (String(form.max_steps).trim() !== '') config.max_steps = numberish(form.max_steps);
  }
  return config;
}

/** The core's FIELD=VALUE assignments that take side `side` from form `from` to form `to`
 *  (method first; the noise std as action_std=σ₁/σ₂). */
export function assignments(from, to, side) {
  const a = from[side], b = to[side], out = [];
  if (a.method !== b.method) out.push(`method=${b.method}`);
  for (const k of NUMERIC) if (String(a[k]).trim() !== String(b[k]).trim()) out.push(`${k}=${String(b[k]).trim()}`);
  if (a.cov_estimator !== b.cov_estimator) out.push(`cov_estimator=${b.cov_estimator}`);
  const car = to.env === 'car-racing';
  const std = (s) => (car ? `${String(s.std0).trim()}/${String(s.std1).trim()}` : String(s.std0).trim());
  if (std(a) !== std(b)) out.push(`action_std=${std(b)}`);
  return out;
}

/** One side's schedule from the page's (`disturb` in the link): every push, and the parameter
 *  changes `STEP:set:SIDE.FIELD=VALUE` of that side with the `SIDE.` dropped (the core's and the
 *  CLI's form); a change without a side applies to both. */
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

/** The steps of a side's parameter changes in the page's schedule, sorted. */
export function changeSteps(text, side) {
  const steps = sideSchedule(text, side).split(',').filter((e) => /:\s*set\s*:/.test(e)).map((e) => Number(e.split(':')[0]));
  return [...new Set(steps.filter(Number.isInteger))].sort((x, y) => x - y);
}

/** Motors of the MuJoCo robots: one action_std value of the form is given to each. */
const MUJOCO_MOTORS = { 'half-cheetah': 6, ant: 8 };

/** The env a link names (an unknown one: car racing). */
function envOfQuery(v) { return v === 'mountain-car' || Object.hasOwn(MUJOCO_MOTORS, v) ? v : 'car-racing'; }

/** Row key of the form for a core error's parameter. */
export function rowOfParameter(err) {
  if (!err) return null;
  if (err.scope === 'env') return err.parameter === 'time_budget_ms' ? 'budget_ms' : err.parameter;
  if (err.parameter === 'action_std') {
    const m = /channel (\d+)/.exec(err.message);
    return m && Number(m[1]) % 2 === 1 ? 'std1' : 'std0';
  }
  return err.parameter;
}

/** Validates both sides: { a: error|null, b: error|null } with the core's messages. */
export function validateForm(wasm, form) {
  const out = {};
  for (const side of SIDES) out[side] = wasm.validate(configOf(form, side, { race: true }));
  return out;
}

/** Effective samples K·L of a side, or null when K or L is not a whole number. */
export function effective(sideForm) {
  const k = numberish(sideForm.samples);
  const l = sideForm.method === 'mppi' ? 1 : numberish(sideForm.ais_iterations);
  return Number.isInteger(k) && Number.isInteger(l) ? k * l : null;
}

/** Equal-budget lock: after `edited` changed, set the other side's K so that K·L match. */
export function applyLock(form, edited) {
  if (!form.lock) return;
  const other = edited === 'a' ? 'b' : 'a';
  const eff = effective(form[edited]);
  if (!eff) return;
  const o = form[other];
  const l = o.method === 'mppi' ? 1 : numberish(o.ais_iterations);
  if (!Number.isInteger(l) || l < 1) return;
  o.samples = String(Math.max(1, Math.round(eff / l)));
}

/** The equal-budget lock after side `edited` changed K, L or its method: the other side's K is set
 *  so that K·L match, unless the edited side is invalid (the core's message shows) or the matching
 *  K would be refused; then neither side changes and the refusal is returned as
 *  { side, row, message } (null when the lock applied or is off). */
export function lockOrRefuse(wasm, form, edited, row = 'samples') {
  if (!form.lock) return null;
  const other = edited === 'a' ? 'b' : 'a';
  if (validateForm(wasm, form)[edited]) return null;
  const trial = cloneForm(form);
  applyLock(trial, edited);
  const err = validateForm(wasm, trial)[other];
  if (err && !validateForm(wasm, form)[other]) {
    const eff = effective(form[edited]);
    return {
      side: edited, row,
      message: `${edited.toUpperCase()}: the equal-budget lock would give ${other.toUpperCase()} K = ${trial[other].samples} for K·L = ${eff}, which ${other.toUpperCase()} refuses (${err.message}); nothing was changed on ${other.toUpperCase()}. Lower this value or untick the lock.`,
    };
  }
  form[other].samples = trial[other].samples;
  return null;
}

/** Legal values that make the planner degenerate, as { side, row, message } warnings. */
export function warnings(form) {
  const out = [];
  for (const side of SIDES) {
    const lambda = numberish(form[side].lambda);
    if (typeof lambda === 'number' && lambda >= 1e5) {
      out.push({ side, row: 'lambda', message: `${side.toUpperCase()}: λ = ${form[side].lambda} is legal but degenerate: every weight exp(−(S − min S)/λ) is then about 1/K, so the plan is the plain average of all samples, good and bad alike (ESS ≈ K).` });
    }
  }
  return out;
}

/** Shows one note ({ side, row, message }) beside its field; `kind`: 'err' or 'warn'. */
export function showNote(root, note, kind) {
  const slot = root.querySelector(`[data-err="planner.${note.row}"]`) || root.querySelector('[data-err="planner.method"]');
  if (!slot) return;
  const hadText = slot.textContent !== '';
  slot.textContent = hadText ? `${slot.textContent}\n${note.message}` : note.message;
  if (!hadText && kind === 'warn') slot.classList.add('warn');
  slot.classList.add('on');
  const input = root.querySelector(`[data-side="${note.side}"][data-key="${note.row}"]`);
  if (input && kind === 'err') input.classList.add('invalid');
}

/** Switching a side's method: MPPI forces L = 1 (keeping the budget in K); leaving MPPI splits
 *  the budget into L = 3 batches. */
export function switchMethod(form, side, method) {
  const s = form[side];
  const eff = effective(s);
  const wasMppi = s.method === 'mppi';
  s.method = method;
  if (method === 'mppi') {
    if (eff) s.samples = String(eff);
    s.ais_iterations = '1';
  } else if (wasMppi) {
    s.ais_iterations = '3';
    if (eff) s.samples = String(Math.max(1, Math.round(eff / 3)));
  }
}

// --- URL -------------------------------------------------------------------------------------

const URL_FIELDS = ['method', ...NUMERIC, 'cov_estimator'];

/** The query string of a form: env, cars, seed, max_steps and every planner field of both sides. */
export function formToQuery(form, extra = {}) {
  const p = new URLSearchParams();
  p.set('env', form.env);
  if (form.env === 'car-racing') p.set('cars', String(form.cars).trim());
  p.set('seed', String(form.seed).trim());
  if (form.env === 'car-racing' && String(form.max_steps).trim() !== '') p.set('max_steps', String(form.max_steps).trim());
  for (const side of SIDES) {
    const s = form[side];
    for (const k of URL_FIELDS) p.set(`${side}.${k}`, String(s[k]).trim());
    p.set(`${side}.action_std`, form.env === 'car-racing' ? `${s.std0.trim()},${s.std1.trim()}` : s.std0.trim());
  }
  p.set('lock', form.lock ? '1' : '0');
  if (form.budget === 'time') { p.set('budget', 'time'); p.set('budget_ms', String(form.budget_ms).trim()); }
  if (String(form.disturb ?? '').trim() !== '') p.set('disturb', String(form.disturb).trim());
  for (const [k, v] of Object.entries(extra)) if (v != null) p.set(k, String(v));
  return p.toString();
}

/** A form from a query string. Missing fields come from `base` (a scenario's form, when the link
 *  names one) if its env and cars agree with the link's, otherwise from the environment's
 *  defaults (for car racing without env or cars: the 1-car race at 1125). */
export function formFromQuery(wasm, query, base = null) {
  const p = new URLSearchParams(query);
  const baseEnv = base ? base.env : 'car-racing';
  const env = p.has('env') ? envOfQuery(p.get('env')) : baseEnv;
  const carsText = p.get('cars') ?? (base && base.env === env ? String(base.cars) : '1');
  const cars = Number(carsText);
  const useBase = base && base.env === env && (env !== 'car-racing' || String(base.cars) === carsText.trim());
  const form = useBase ? cloneForm(base) : defaultForm(wasm, env, Number.isInteger(cars) && cars >= 1 && cars <= 6 ? cars : 1);
  form.cars = env === 'car-racing' ? carsText : '1';
  if (p.has('seed')) form.seed = p.get('seed');
  if (p.has('max_steps') && env === 'car-racing') form.max_steps = p.get('max_steps');
  if (p.has('lock')) form.lock = p.get('lock') !== '0';
  form.budget = p.get('budget') === 'time' ? 'time' : (p.has('budget') ? 'samples' : (form.budget || 'samples'));
  if (p.has('budget_ms')) form.budget_ms = p.get('budget_ms');
  form.budget_ms ??= '50';
  form.disturb = p.has('disturb') ? p.get('disturb') : (form.disturb ?? '');
  for (const side of SIDES) {
    const s = form[side];
    const method = p.get(`${side}.method`);
    if (method && method !== s.method) {
      // Take the method's own reference defaults before the given fields.
      try {
        Object.assign(s, sideFromSettings(wasm.default_settings(env, method, env === 'car-racing' ? (Number(form.cars) || 1) : 1)));
      } catch { s.method = method; }
    }
    for (const k of URL_FIELDS) if (p.has(`${side}.${k}`)) s[k] = p.get(`${side}.${k}`);
    if (p.has(`${side}.action_std`)) {
      const parts = p.get(`${side}.action_std`).split(',');
      s.std0 = parts[0] ?? '';
      if (env === 'car-racing') s.std1 = parts[1] ?? parts[0] ?? '';
    }
  }
  return form;
}

/** `text` cut to `max` characters (with an ellipsis and the full length). */
export function cut(text, max) {
  const s = String(text);
  return s.length <= max ? s : `${s.slice(0, max)}… (${s.length} characters)`;
}

/** Every configuration field of a link that is refused on its own (applied alone on top of
 *  `base`, with the link's env and cars), as "field=value: the core's message", values cut. */
export function rejectedFields(wasm, query, base = null) {
  const p = new URLSearchParams(query);
  const out = [];
  for (const [k, v] of p) {
    if (PAGE_PARAMS.includes(k) || k === 'env' || k === 'lock') continue;
    const one = new URLSearchParams();
    for (const keep of ['env', 'cars']) if (p.has(keep) && keep !== k) one.set(keep, p.get(keep));
    one.set(k, v);
    const errs = validateForm(wasm, formFromQuery(wasm, one.toString(), base));
    const err = errs.a || errs.b;
    if (err) out.push(`${k}=${cut(v, 40)}: ${cut(err.message, 300)}`);
  }
  return out;
}

/** Page options a link may carry besides the configuration (main.js reads and checks them). */
export const PAGE_PARAMS = ['speed', 'view', 'tab', 'steps', 'paused', 'scenario', 'exp', 'exp_seed'];

/** Whether a query string sets any configuration field (not only page options). */
export function hasConfigFields(query) {
  return [...new URLSearchParams(query).keys()].some((k) => !PAGE_PARAMS.includes(k));
}

/** Fields of a query string that formFromQuery cannot apply, as `key=value`: names it does not
 *  know, an unknown env (the default race's car racing is used), and cars / max_steps on
 *  MountainCar (which has neither). A query without env applies its fields to car racing. */
export function ignoredQueryFields(query) {
  const p = new URLSearchParams(query);
  const known = new Set(['env', 'cars', 'seed', 'max_steps', 'lock', 'budget', 'budget_ms', 'disturb', ...PAGE_PARAMS]);
  for (const side of SIDES) for (const k of [...URL_FIELDS, 'action_std']) known.add(`${side}.${k}`);
  const mountain = p.get('env') === 'mountain-car';
  const out = [];
  for (const [k, v] of p) {
    const env = k === 'env' && v !== 'car-racing' && envOfQuery(v) === 'car-racing';
    if (!known.has(k) || env || (mountain && (k === 'cars' || k === 'max_steps'))) out.push(v === '' ? k : `${k}=${v}`);
  }
  return out;
}

/** The CLI command that replays one side's run: the same digest after `steps` steps. */
export function cliCommand(form, side, steps, trials = 1) {
  const s = form[side];
  const car = form.env === 'car-racing';
  const parts = ['mpopi run', `--env ${form.env}`];
  if (car) parts.push(`--cars ${String(form.cars).trim()}`);
  parts.push(`--planner ${s.method}`, `--samples ${s.samples.trim()}`);
  if (s.method !== 'mppi') parts.push(`--iterations ${s.ais_iterations.trim()}`);
  parts.push(`--horizon ${s.horizon.trim()}`, `--lambda ${s.lambda.trim()}`, `--alpha ${s.alpha.trim()}`);
  parts.push(`--sigma ${car ? `${s.std0.trim()},${s.std1.trim()}` : s.std0.trim()}`);
  if (AIS_TEMP.includes(s.method)) parts.push(`--lambda-ais ${s.lambda_ais.trim()}`);
  if (ELITE.includes(s.method)) parts.push(`--elite-fraction ${s.elite_fraction.trim()}`);
  if (s.method === 'ce') parts.push(`--cov-estimator ${s.cov_estimator}`);
  if (s.method === 'cma') parts.push(`--cma-sigma ${s.cma_sigma.trim()}`);
  parts.push(`--trials ${trials}`, `--seed ${String(form.seed).trim()}`);
  if ((car || Object.hasOwn(MUJOCO_MOTORS, form.env)) && steps != null) parts.push(`--max-steps ${steps}`);
  const disturb = sideSchedule(form.disturb, side);
  if (disturb !== '') parts.push(`--disturb ${disturb}`);
  parts.push('--json');
  return parts.join(' ');
}

/** The CLI command that measures the same experiment: `trials` seeds from the form's seed on,
 *  each episode to its end (or the form's episode cap). */
export function experimentCommand(form, side, trials) {
  const cap = String(form.max_steps).trim();
  return cliCommand(form, side, form.env === 'car-racing' && cap !== '' ? cap : null, trials);
}

// --- DOM -------------------------------------------------------------------------------------

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k === 'html') e.innerHTML = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c != null) e.append(c);
  return e;
}

/** Builds the settings table into `root`; `onChange(kind, side, key)` is called on every edit. */
export function buildSettings(root, methods, onChange) {
  root.innerHTML = '';
  const envTable = el('div', { class: 'set-grid env-grid' });
  const envRow = (key, label, input, help) => {
    envTable.append(
      el('div', { class: 'set-label', 'data-row': key }, el('label', { for: `f-${key}`, text: label })),
      el('div', { class: 'set-input wide' }, input),
      el('div', { class: 'help', text: help }),
      el('div', { class: 'err', 'data-err': `env.${key}` }),
    );
  };
  const envSel = el('select', { id: 'f-env', 'data-key': 'env' },
    el('option', { value: 'car-racing', text: 'Car racing' }), el('option', { value: 'mountain-car', text: 'MountainCar' }),
    el('option', { value: 'half-cheetah', text: 'HalfCheetah (MuJoCo)' }), el('option', { value: 'ant', text: 'Ant (MuJoCo)' }));
  envRow('env', 'Environment', envSel, 'The track with 1–6 cars per side, the MountainCar hill, or a Table II MuJoCo robot (loads MuJoCo, 11 MB).');
  const carsSel = el('select', { id: 'f-cars', 'data-key': 'cars' });
  for (let i = 1; i <= 6; i++) carsSel.append(el('option', { value: String(i), text: `${i} per side` }));
  envRow('cars', 'Cars', carsSel, 'Each planner drives all its cars with one joint action (2 per car).');
  envRow('seed', 'Seed', el('div', { class: 'seed-row' },
    el('input', { id: 'f-seed', 'data-key': 'seed', type: 'text', inputmode: 'numeric', autocomplete: 'off' }),
    el('button', { id: 'btn-seed', type: 'button', text: 'New', title: 'Draw a fresh seed from the browser’s randomness and restart the race with it (the link carries it)' })),
    'Seeds both planners and the start: the same seed gives the same run, step for step. New: a fresh random seed, applied at once.');
  envRow('max_steps', 'Episode cap', el('input', { id: 'f-max_steps', 'data-key': 'max_steps', type: 'text', inputmode: 'numeric', placeholder: '2500', autocomplete: 'off' }),
    'Control steps before the race stops (default 2500 = 250 s); 2 laps end it sooner.');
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

  const grid = el('div', { class: 'set-grid planner-grid' });
  grid.append(el('div', { class: 'set-head' }), el('div', { class: 'set-head side-a', text: 'A' }), el('div', { class: 'set-head side-b', text: 'B' }));
  for (const row of PLANNER_ROWS) {
    const label = el('div', { class: 'set-label', 'data-row': row.key },
      el('span', { class: 'row-title' }, el('span', { class: 'row-name', text: row.label }), row.sym ? el('span', { class: 'sym', text: ` ${row.sym}` }) : null));
    grid.append(label);
    for (const side of SIDES) {
      let input;
      if (row.type === 'select' && row.key === 'method') {
        input = el('select', { 'data-side': side, 'data-key': row.key, 'aria-label': `${side.toUpperCase()} planner` });
        for (const m of methods) input.append(el('option', { value: m.name, text: m.label.replace('MPOPI ', '') }));
      } else if (row.type === 'select') {
        input = el('select', { 'data-side': side, 'data-key': row.key, 'aria-label': `${side.toUpperCase()} ${row.label}` });
        for (const [v, t, title] of COV_ESTIMATORS) input.append(el('option', { value: v, text: t, title }));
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
    if (!t.dataset || !t.dataset.key) return;
    onChange(t.dataset.side ? 'planner' : 'env', t.dataset.side || null, t.dataset.key, t.type === 'checkbox' ? t.checked : t.value);
  });
}

/** Writes the form model into the inputs (and greys out fields the method does not use). */
export function writeSettings(root, form) {
  const car = form.env === 'car-racing';
  const set = (sel, v) => { const e = root.querySelector(sel); if (e && e.value !== v) e.value = v; };
  set('[data-key="env"]', form.env);
  set('[data-key="cars"]', String(form.cars));
  set('[data-key="seed"]', form.seed);
  set('[data-key="max_steps"]', form.max_steps);
  root.querySelector('[data-key="lock"]').checked = !!form.lock;
  set('[data-key="budget"]', form.budget || 'samples');
  set('[data-key="budget_ms"]', form.budget_ms ?? '50');
  set('[data-key="disturb"]', form.disturb ?? '');
  root.querySelector('[data-key="budget_ms"]').disabled = form.budget !== 'time';
  root.querySelector('.set-label[data-row="budget_ms"]').classList.toggle('na', form.budget !== 'time');
  for (const key of ['cars', 'max_steps']) {
    const e = root.querySelector(`[data-key="${key}"]`);
    e.disabled = !car;
    root.querySelector(`.set-label[data-row="${key}"]`).classList.toggle('na', !car);
  }
  for (const row of PLANNER_ROWS) {
    const label = root.querySelector(`.set-label[data-row="${row.key}"]`);
    const help = root.querySelector(`[data-help="${row.key}"]`);
    if (row.mcLabel) {
      label.querySelector('.row-name').textContent = car ? row.label : row.mcLabel;
      help.textContent = car ? row.help : row.mcHelp;
    }
    label.classList.toggle('hidden', !!row.carOnly && !car);
    help.classList.toggle('hidden', !!row.carOnly && !car);
    for (const side of SIDES) {
      const s = form[side];
      const input = root.querySelector(`[data-side="${side}"][data-key="${row.key}"]`);
      input.closest('.set-input').classList.toggle('hidden', !!row.carOnly && !car);
      if (row.key === 'effective') {
        const eff = effective(s);
        input.textContent = eff == null ? '—' : String(eff);
        continue;
      }
      let v = row.key === 'ais_iterations' && s.method === 'mppi' ? '1' : s[row.key];
      if (input.value !== v) input.value = v;
      const applies = !row.applies || row.applies(s.method);
      input.disabled = !applies;
      input.closest('.set-input').classList.toggle('na', !applies);
    }
    root.querySelector(`[data-err="planner.${row.key}"]`).classList.toggle('hidden', !!row.carOnly && !car);
  }
}

/** Shows the core's messages next to the fields they name; returns true when both sides are valid. */
export function showErrors(root, errors) {
  root.querySelectorAll('.err').forEach((e) => { e.textContent = ''; e.classList.remove('on'); });
  root.querySelectorAll('.invalid').forEach((e) => e.classList.remove('invalid'));
  const byRow = new Map();
  for (const side of SIDES) {
    const err = errors[side];
    if (!err) continue;
    const row = rowOfParameter(err);
    const key = err.scope === 'env' ? `env.${row}` : `planner.${row}`;
    const slot = root.querySelector(`[data-err="${key}"]`) || root.querySelector('[data-err="planner.method"]');
    const text = err.scope === 'env' ? err.message : `${side.toUpperCase()}: ${err.message}`;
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
