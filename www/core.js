// @ts-check
// The core's tables and checks as the wasm module reports them (src/world.rs WORLDS,
// src/settings.rs METHODS and PARAMS, default_settings, validate): installed once per thread
// after init(), then looked up by name. Every per-world and per-method branch of the page reads
// these; none keeps its own list of worlds, methods or parameters.

/** @typedef {import('./protocol.js').PlannerSettings} PlannerSettings */
/** @typedef {import('./protocol.js').Config} Config */
/** @typedef {import('./protocol.js').ConfigError} ConfigError */

/**
 * One world of the core (worlds()).
 * @typedef {object} WorldInfo
 * @property {string} name            e.g. 'car-racing' (the config's and the CLI's `env`)
 * @property {string} label
 * @property {string} about
 * @property {string} tag
 * @property {'track'|'hill'|'robot'|'plane'|'cart-pole'} view   how it is drawn
 * @property {'race'|'steps-to-goal'|'table2'|'lesson'|'balance'} layout   how a sweep report tables it
 * @property {[number, number]|null} cars            the cars per side it takes, or null (no cars)
 * @property {number} max_steps                      the default episode cap
 * @property {boolean} max_steps_settable
 * @property {number} control_period_s               simulated seconds per control step
 * @property {boolean} clamps_itself
 * @property {string[]} channels                     action channels (per car for car racing)
 * @property {{ name: string, label: string, unit: string }[]} stats   its own stats, after the run's
 * @property {string} trace
 * @property {number} trace_len
 * @property {{ native: number, browser: number, unit: string }} work
 * @property {boolean} needs_mujoco
 */

/**
 * One planner method of the core (methods()).
 * @typedef {object} MethodInfo
 * @property {string} method
 * @property {string} name
 * @property {string} label       e.g. 'MPOPI CE'
 * @property {string} short       e.g. 'CE'
 * @property {string} about
 * @property {'nothing'|'elites'|'resampled'|'weighted'} chosen   what its AIS step picks from a batch
 * @property {'fixed'|'low-rank-samples'|'low-rank-elites'|'dense'} covariance
 * @property {string[]} params    the planner settings (params() names) it uses
 */

/**
 * One planner parameter of the core (params()).
 * @typedef {object} ParamInfo
 * @property {string} name        the PlannerSettings field
 * @property {string} symbol
 * @property {string} label
 * @property {string} help
 * @property {string} flag        the `mpopi run` flag
 * @property {'whole'|'number'|'numbers'|'choice'} kind
 * @property {string} range
 * @property {string[]} choices
 * @property {boolean} live       may change mid-race
 */

/**
 * What the page needs of the wasm module's free functions (a subset of ./pkg/mpopi.js).
 * @typedef {object} CoreApi
 * @property {() => any} worlds
 * @property {() => any} methods
 * @property {() => any} params
 * @property {(env: string, method: string, cars: number) => any} default_settings
 * @property {(config: any) => any} validate
 */

/** @type {{ api: CoreApi, worlds: WorldInfo[], methods: MethodInfo[], params: ParamInfo[] } | null} */
let core = null;

/** Reads the core's tables from the initialised wasm module (once per thread). @param {CoreApi} api */
export function installCore(api) {
  core = { api, worlds: api.worlds(), methods: api.methods(), params: api.params() };
}

function installed() {
  if (!core) throw new Error('the core\'s tables are not installed: call installCore(wasm) after init()');
  return core;
}

/** Every world of the core, in its order. */
export function worlds() { return installed().worlds; }

/** The world `name`, or undefined. @param {string} name */
export function findWorld(name) { return worlds().find((w) => w.name === name); }

/** The world `name`; throws for a name the core does not have. @param {string} name */
export function world(name) {
  const w = findWorld(name);
  if (!w) throw new Error(`unknown world '${name}' (the core has ${worlds().map((x) => x.name).join(', ')})`);
  return w;
}

/** Every planner method of the core, MPPI first. */
export function methods() { return installed().methods; }

/** The method `name`; throws for a name the core does not have. @param {string} name */
export function method(name) {
  const m = methods().find((x) => x.name === name);
  if (!m) throw new Error(`unknown method '${name}' (the core has ${methods().map((x) => x.name).join(', ')})`);
  return m;
}

/** Whether `name` is one of the core's methods. @param {string} name */
export function isMethod(name) { return methods().some((x) => x.name === name); }

/** Whether method `name` uses planner setting `param` (a method the core does not know uses none). @param {string} name @param {string} param */
export function usesParam(name, param) {
  return isMethod(name) && method(name).params.includes(param);
}

/** Whether method `name` adapts its proposal over several AIS iterations (MPPI does not: L = 1). @param {string} name */
export function adapts(name) { return usesParam(name, 'ais_iterations'); }

/** Every planner parameter of the core, in its order. */
export function params() { return installed().params; }

/** The parameter `name`; throws for a name the core does not have. @param {string} name */
export function param(name) {
  const p = params().find((x) => x.name === name);
  if (!p) throw new Error(`unknown planner parameter '${name}'`);
  return p;
}

/** The reference settings of `methodName` on `env` (`cars` for car racing). @param {string} env @param {string} methodName @param {number} cars @returns {PlannerSettings} */
export function defaultSettings(env, methodName, cars) { return installed().api.default_settings(env, methodName, cars); }

/** null when `config` is valid, else the core's { scope, parameter, message }. @param {Config} config @returns {ConfigError|null} */
export function validate(config) { return installed().api.validate(config) ?? null; }
