//! The wasm-bindgen facade the page uses (compiled for `wasm32` only).
//!
//! One [`Controller`] lives in each of the page's module Web Workers. It owns an environment
//! (MountainCar or car racing) and a [`Planner`] with recording on, and it mirrors the CLI's
//! trial 0 exactly: `env.reset(seed)`, `Planner::new(&env, settings, seed)`, then plan/step with
//! a running [`Digest`] over every action value and reward. A run seen in the page therefore
//! replays bit-identically with
//! `mpopi run --env car-racing --cars N --planner ... --trials 1 --seed S --max-steps STEPS --json`.
//!
//! Nothing here panics on bad input: every configuration is validated first and every fallible
//! call returns `Result<_, JsError>` carrying the core's message. A panic hook stores the panic
//! message so the worker can fetch it with [`take_panic`] after a `RuntimeError` and show it.
//!
//! Frames leave as plain JS objects of `Float32Array`/`Float64Array`s (copies the worker can
//! transfer). Their layouts are documented on the functions below and, for JS, in
//! `www/protocol.js`.

use crate::covariance::CovEstimator;
use crate::env::car::CarRacing;
use crate::env::mountain_car::MountainCar;
use crate::env::Environment;
use crate::experiment::Digest;
use crate::planner::{IterationRecord, Planner, StepRecord};
use crate::settings::{Method, PlannerSettings};
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect};
use std::sync::Mutex;
use wasm_bindgen::prelude::*;

/// The message of the last panic, kept for [`take_panic`].
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);
}

/// Runs when the module is instantiated: installs the panic hook.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let message = info.to_string();
        if let Ok(mut slot) = LAST_PANIC.lock() {
            *slot = Some(message.clone());
        }
        console_error(&format!("mpopi panicked: {message}"));
    }));
}

/// The message of the last panic (then cleared), or `undefined`. Call it after a wasm call threw
/// a `RuntimeError`: the instance is unusable afterwards and must be replaced.
#[wasm_bindgen]
pub fn take_panic() -> Option<String> {
    LAST_PANIC.lock().ok().and_then(|mut slot| slot.take())
}

/// Test hook: panics with `message`, so the page's panic path can be exercised.
#[wasm_bindgen]
pub fn trigger_panic_for_test(message: &str) {
    panic!("{message}");
}

/// The crate version, shown in the page footer.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

// ---------------------------------------------------------------------------------------------
// Configuration

/// Which world a controller drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EnvKind {
    CarRacing,
    MountainCar,
}

impl EnvKind {
    fn parse(name: &str) -> Option<EnvKind> {
        match name {
            "car-racing" => Some(EnvKind::CarRacing),
            "mountain-car" => Some(EnvKind::MountainCar),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            EnvKind::CarRacing => "car-racing",
            EnvKind::MountainCar => "mountain-car",
        }
    }

    fn defaults(self, method: Method, cars: usize) -> PlannerSettings {
        match self {
            EnvKind::CarRacing => PlannerSettings::car_racing(method, cars),
            EnvKind::MountainCar => PlannerSettings::mountain_car(method),
        }
    }
}

/// A validated configuration: `{ env, cars, seed, max_steps?, planner: {...PlannerSettings} }`.
struct Config {
    kind: EnvKind,
    cars: usize,
    seed: u64,
    max_steps: Option<usize>,
    settings: PlannerSettings,
}

/// A rejected configuration: the parameter (a `PlannerSettings` field name, or `env`, `cars`,
/// `seed`, `max_steps`), whether it sits in `planner` or at the top level, and the message.
struct ConfigError {
    scope: &'static str,
    parameter: String,
    message: String,
}

impl ConfigError {
    fn top(parameter: &str, message: String) -> ConfigError {
        ConfigError { scope: "env", parameter: parameter.to_string(), message }
    }

    fn planner(parameter: &str, message: String) -> ConfigError {
        ConfigError { scope: "planner", parameter: parameter.to_string(), message }
    }

    fn to_js(&self) -> JsValue {
        let o = Object::new();
        set(&o, "scope", &JsValue::from_str(self.scope));
        set(&o, "parameter", &JsValue::from_str(&self.parameter));
        set(&o, "message", &JsValue::from_str(&self.message));
        o.into()
    }
}

impl From<ConfigError> for JsError {
    fn from(e: ConfigError) -> JsError {
        JsError::new(&e.message)
    }
}

fn set(o: &Object, key: &str, value: &JsValue) {
    // Reflect.set on a fresh plain object cannot fail.
    let _ = Reflect::set(o, &JsValue::from_str(key), value);
}

fn get(o: &JsValue, key: &str) -> JsValue {
    Reflect::get(o, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// How a JS value reads in a message: strings quoted, the rest as JS prints them.
fn describe(v: &JsValue) -> String {
    if let Some(s) = v.as_string() {
        if s.trim().is_empty() {
            "an empty value".to_string()
        } else {
            format!("\"{s}\"")
        }
    } else if let Some(x) = v.as_f64() {
        format!("{x}")
    } else if v.is_null() || v.is_undefined() {
        "nothing".to_string()
    } else {
        String::from(js_sys::JSON::stringify(v).unwrap_or_else(|_| "?".into()))
    }
}

/// A whole number from a JS number (or a decimal string, for seeds beyond 2^53).
fn whole(v: &JsValue) -> Option<u64> {
    if let Some(x) = v.as_f64() {
        (x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_991.0).then_some(x as u64)
    } else {
        v.as_string().and_then(|s| s.trim().parse::<u64>().ok())
    }
}

/// What a planner field holds, for the message when a value has the wrong type.
fn expected(field: &str) -> &'static str {
    match field {
        "horizon" | "samples" | "ais_iterations" | "max_rollouts" => "a whole number",
        "action_std" => "a list of numbers, one per action channel",
        "method" => "one of: mppi, mu, mu-sigma, pmc, ce, cma",
        "cov_estimator" => "one of: mle, lw, ss, rblw, oas",
        _ => "a number",
    }
}

fn parse_config(config: &JsValue) -> Result<Config, ConfigError> {
    if !config.is_object() {
        return Err(ConfigError::top("env", format!("the configuration must be an object, got {}", describe(config))));
    }
    let env_v = get(config, "env");
    let kind = env_v.as_string().and_then(|s| EnvKind::parse(&s)).ok_or_else(|| {
        ConfigError::top("env", format!("invalid env: got {}, expected car-racing or mountain-car", describe(&env_v)))
    })?;

    let cars_v = get(config, "cars");
    let cars = match kind {
        EnvKind::MountainCar => 1,
        EnvKind::CarRacing if cars_v.is_undefined() || cars_v.is_null() => 1,
        EnvKind::CarRacing => {
            let n = whole(&cars_v).ok_or_else(|| {
                ConfigError::top(
                    "cars",
                    format!("invalid cars: got {}, expected a whole number from 1 to 6", describe(&cars_v)),
                )
            })?;
            // CarRacing::new gives the core's range message.
            CarRacing::new(n as usize).map_err(|m| ConfigError::top("cars", format!("invalid cars: {m}")))?;
            n as usize
        }
    };

    let seed_v = get(config, "seed");
    let seed = if seed_v.is_undefined() || seed_v.is_null() {
        1
    } else {
        whole(&seed_v).ok_or_else(|| {
            ConfigError::top(
                "seed",
                format!(
                    "invalid seed: got {}, expected a whole number from 0 to 18446744073709551615",
                    describe(&seed_v)
                ),
            )
        })?
    };

    let max_v = get(config, "max_steps");
    let max_steps = if max_v.is_undefined() || max_v.is_null() {
        None
    } else if kind == EnvKind::MountainCar {
        return Err(ConfigError::top(
            "max_steps",
            "invalid max_steps: it applies to car racing only (MountainCar always stops after 200 steps)".into(),
        ));
    } else {
        match whole(&max_v) {
            Some(n) if n >= 1 => Some(n as usize),
            _ => {
                return Err(ConfigError::top(
                    "max_steps",
                    format!(
                        "invalid max_steps: got {}, expected a whole number ≥ 1 (control steps per episode)",
                        describe(&max_v)
                    ),
                ))
            }
        }
    };

    let planner = get(config, "planner");
    if !planner.is_object() {
        return Err(ConfigError::planner("method", "the configuration needs a planner object with a method".into()));
    }
    let settings = parse_settings(kind, cars, &planner)?;
    let action_dim = match kind {
        EnvKind::CarRacing => 2 * cars,
        EnvKind::MountainCar => 1,
    };
    settings.validate(action_dim).map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
    Ok(Config { kind, cars, seed, max_steps, settings })
}

/// The environment's reference settings for the given method, overlaid with the fields given.
fn parse_settings(kind: EnvKind, cars: usize, planner: &JsValue) -> Result<PlannerSettings, ConfigError> {
    let method_v = get(planner, "method");
    let method = match method_v.as_string() {
        Some(s) => Method::parse(&s).map_err(|m| ConfigError::planner("method", format!("invalid method: {m}")))?,
        None => {
            return Err(ConfigError::planner(
                "method",
                format!(
                    "invalid method: got {}, expected one of: mppi, mu, mu-sigma, pmc, ce, cma",
                    describe(&method_v)
                ),
            ))
        }
    };
    let base = kind.defaults(method, cars);
    let overlay = |fields: &JsValue| -> Result<PlannerSettings, serde_wasm_bindgen::Error> {
        let merged = serde_wasm_bindgen::to_value(&base)?;
        let merged: Object = merged.unchecked_into();
        Object::assign(&merged, fields.unchecked_ref());
        serde_wasm_bindgen::from_value(merged.into())
    };
    match overlay(planner) {
        Ok(s) => Ok(s),
        Err(_) => {
            // Find the first field that fails on its own, to name it in the message.
            let planner_obj: &Object = planner.unchecked_ref();
            for key in Object::keys(planner_obj).iter() {
                let Some(name) = key.as_string() else { continue };
                let value = get(planner, &name);
                let single = Object::new();
                set(&single, &name, &value);
                if overlay(&single.into()).is_err() {
                    if name == "cov_estimator" {
                        if let Some(s) = value.as_string() {
                            if let Err(m) = CovEstimator::parse(&s) {
                                return Err(ConfigError::planner(&name, format!("invalid cov_estimator: {m}")));
                            }
                        }
                    }
                    return Err(ConfigError::planner(
                        &name,
                        format!("invalid {name}: got {}, expected {}", describe(&value), expected(&name)),
                    ));
                }
            }
            Err(ConfigError::planner("method", "invalid planner settings".into()))
        }
    }
}

/// Checks a configuration without building anything: `null` when it is valid, otherwise
/// `{ scope: "env" | "planner", parameter, message }` where `parameter` is a `PlannerSettings`
/// field name (`samples`, `lambda`, ...) or `env`/`cars`/`seed`/`max_steps`, and `message` is the
/// core's learner-readable explanation (e.g. "invalid samples: got 0, expected a whole number ≥ 1 ...").
#[wasm_bindgen]
pub fn validate(config: JsValue) -> JsValue {
    match parse_config(&config) {
        Ok(_) => JsValue::NULL,
        Err(e) => e.to_js(),
    }
}

/// The reference settings of `method` on `env` ("car-racing" with `cars` cars, or
/// "mountain-car"), as a plain `PlannerSettings` object.
#[wasm_bindgen]
pub fn default_settings(env: &str, method: &str, cars: usize) -> Result<JsValue, JsError> {
    let kind = EnvKind::parse(env)
        .ok_or_else(|| JsError::new(&format!("unknown env '{env}' (expected car-racing or mountain-car)")))?;
    let method = Method::parse(method).map_err(|m| JsError::new(&m))?;
    if kind == EnvKind::CarRacing {
        CarRacing::new(cars).map_err(|m| JsError::new(&m))?;
    }
    serde_wasm_bindgen::to_value(&kind.defaults(method, cars)).map_err(|e| JsError::new(&e.to_string()))
}

/// Every planner method as `[{ name, label }]` in the core's order (MPPI first).
#[wasm_bindgen]
pub fn methods() -> Array {
    Method::ALL
        .iter()
        .map(|m| {
            let o = Object::new();
            set(&o, "name", &JsValue::from_str(m.name()));
            set(&o, "label", &JsValue::from_str(m.label()));
            JsValue::from(o)
        })
        .collect()
}

/// The track as one `Float32Array`: `[n, centre x0, y0, …, left x0, y0, …, right x0, y0, …]`
/// (n points per line, metres), then the half-width.
#[wasm_bindgen]
pub fn track_geometry() -> Float32Array {
    let track = crate::env::car::Track::shared();
    let n = track.centre().len();
    let mut out = Vec::with_capacity(2 + 6 * n);
    out.push(n as f32);
    for line in [track.centre(), track.left(), track.right()] {
        for p in line {
            out.push(p[0] as f32);
            out.push(p[1] as f32);
        }
    }
    out.push(track.half_width() as f32);
    Float32Array::from(&out[..])
}

// ---------------------------------------------------------------------------------------------
// The controller

/// The environment a controller drives.
enum World {
    Car(Box<CarRacing>),
    Mountain(MountainCar),
}

/// Names of the values in [`Controller::stats`], in order. Values that do not apply to the
/// environment are NaN (e.g. `speed` for MountainCar, `position` for car racing).
pub const STAT_NAMES: [&str; 27] = [
    "steps",          // control steps taken
    "time_s",         // simulated seconds (car: steps × 0.1 s; MountainCar: steps)
    "reward",         // reward of the last step
    "total_reward",   // cumulative reward
    "done",           // 1 once the episode is over
    "success",        // 1 if the finished episode counts as a success
    "iterations",     // AIS batches drawn in the last control step (≤ L)
    "rollouts",       // rollouts used in the last control step (K × iterations)
    "ess",            // effective sample size 1/Σw² of the final weights
    "min_cost",       // lowest cost of the final batch
    "degenerate",     // 1 if every final cost was non-finite
    "samples",        // K
    "ais_iterations", // L
    "laps",           // laps counted (car)
    "lap1_time",      // seconds from the start when lap 1 was completed (car)
    "lap2_time",      // seconds from the start when lap 2 was completed (car)
    "speed",          // mean |v| over the cars, m/s (car)
    "speed_max",      // largest |v| over the cars, m/s (car)
    "beta_deg",       // largest |β| over the cars, degrees (car)
    "distance",       // largest distance from the centre line, m (car)
    "viol_beta",      // steps with some |β| > 45° (car)
    "viol_track",     // steps with some car off the track (car)
    "viol_collision", // steps with two cars within 4 m (car)
    "progress_laps",  // laps driven by the slowest car, by arc length (car)
    "position",       // x (MountainCar)
    "velocity",       // v (MountainCar)
    "cars",           // number of cars (MountainCar: 1)
];

/// Values per car in [`Controller::state`] for car racing: x, y, ψ, |v|, β, δ.
pub const CAR_STATE_LEN: usize = 6;

/// One side of the race: an environment and its planner, stepped by the page's worker.
#[wasm_bindgen]
pub struct Controller {
    world: World,
    planner: Planner,
    kind: EnvKind,
    cars: usize,
    seed: u64,
    max_steps: Option<usize>,
    digest: Digest,
    steps: usize,
    reward: f64,
    total_reward: f64,
    action: Vec<f64>,
}

#[wasm_bindgen]
impl Controller {
    /// Builds a controller from `{ env, cars, seed, max_steps?, planner: {...} }`: resets the
    /// environment from `seed` and seeds the planner with `seed`, as the CLI's trial 0 does.
    /// Missing planner fields take the environment's reference defaults for that method.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<Controller, JsError> {
        let c = parse_config(&config)?;
        let (world, planner) = match c.kind {
            EnvKind::CarRacing => {
                let mut env = CarRacing::new(c.cars).map_err(|m| JsError::new(&m))?;
                if let Some(s) = c.max_steps {
                    env = env.with_max_steps(s);
                }
                env.reset(c.seed);
                let planner = Planner::new(&env, c.settings, c.seed).map_err(|e| JsError::new(&e.to_string()))?;
                (World::Car(Box::new(env)), planner)
            }
            EnvKind::MountainCar => {
                let mut env = MountainCar::new();
                env.reset(c.seed);
                let planner = Planner::new(&env, c.settings, c.seed).map_err(|e| JsError::new(&e.to_string()))?;
                (World::Mountain(env), planner)
            }
        };
        let mut planner = planner;
        planner.set_recording(true);
        Ok(Controller {
            world,
            planner,
            kind: c.kind,
            cars: c.cars,
            seed: c.seed,
            max_steps: c.max_steps,
            digest: Digest::new(),
            steps: 0,
            reward: 0.0,
            total_reward: 0.0,
            action: Vec::new(),
        })
    }

    /// Plans one control step, applies the action and returns the step's reward. Fails once the
    /// episode is over.
    pub fn step(&mut self) -> Result<f64, JsError> {
        if self.done() {
            return Err(JsError::new("the episode is over: press Reset to start again"));
        }
        self.action.clear();
        match &self.world {
            World::Car(e) => self.action.extend_from_slice(self.planner.plan(e.as_ref())),
            World::Mountain(e) => self.action.extend_from_slice(self.planner.plan(e)),
        }
        for &a in &self.action {
            self.digest.push(a);
        }
        let r = match &mut self.world {
            World::Car(e) => e.step(&self.action),
            World::Mountain(e) => e.step(&self.action),
        };
        self.digest.push(r);
        self.steps += 1;
        self.reward = r;
        self.total_reward += r;
        Ok(r)
    }

    /// Whether the episode is over (car: 2 laps, a violation limit or the step cap;
    /// MountainCar: goal or 200 steps).
    pub fn done(&self) -> bool {
        match &self.world {
            World::Car(e) => e.done(),
            World::Mountain(e) => e.done(),
        }
    }

    /// Control steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The running FNV-1a digest over every action value and reward, as 16 hex digits (the
    /// CLI's `digest` for a run of the same number of steps).
    pub fn digest(&self) -> String {
        format!("{:016x}", self.digest.value())
    }

    /// The last action applied (2 per car: steer, pedal; MountainCar: force).
    pub fn action(&self) -> Float64Array {
        Float64Array::from(&self.action[..])
    }

    /// Static facts about this controller: `{ env, cars, seed, max_steps, method, label,
    /// samples, ais_iterations, effective_samples, horizon, trace_len, action_dim, stat_names,
    /// car_state_len, settings }`.
    pub fn info(&self) -> Result<JsValue, JsError> {
        let s = self.planner.settings();
        let o = Object::new();
        set(&o, "env", &JsValue::from_str(self.kind.name()));
        set(&o, "cars", &JsValue::from_f64(self.cars as f64));
        set(&o, "seed", &JsValue::from_str(&self.seed.to_string()));
        set(&o, "max_steps", &self.max_steps.map_or(JsValue::NULL, |m| JsValue::from_f64(m as f64)));
        set(&o, "method", &JsValue::from_str(s.method.name()));
        set(&o, "label", &JsValue::from_str(s.method.label()));
        set(&o, "samples", &JsValue::from_f64(s.samples as f64));
        set(&o, "ais_iterations", &JsValue::from_f64(s.ais_iterations as f64));
        set(&o, "effective_samples", &JsValue::from_f64(s.effective_samples() as f64));
        set(&o, "horizon", &JsValue::from_f64(s.horizon as f64));
        set(&o, "trace_len", &JsValue::from_f64(self.trace_len() as f64));
        set(&o, "action_dim", &JsValue::from_f64(self.action_dim() as f64));
        set(&o, "car_state_len", &JsValue::from_f64(CAR_STATE_LEN as f64));
        let names: Array = STAT_NAMES.iter().map(|n| JsValue::from_str(n)).collect();
        set(&o, "stat_names", &names);
        set(&o, "settings", &serde_wasm_bindgen::to_value(s).map_err(|e| JsError::new(&e.to_string()))?);
        Ok(o.into())
    }

    /// Per-step metrics in the order of [`STAT_NAMES`] (`info().stat_names`).
    pub fn stats(&self) -> Float64Array {
        Float64Array::from(&self.stats_vec()[..])
    }

    /// The drawable state. Car racing: [`CAR_STATE_LEN`] values per car (x, y in m, ψ in rad,
    /// |v| in m/s, β in rad, δ in rad). MountainCar: [x, v, sin(3x)].
    pub fn state(&self) -> Float32Array {
        let mut out = Vec::new();
        match &self.world {
            World::Car(e) => {
                for c in e.cars() {
                    out.extend([c.x, c.y, c.psi, c.speed(), c.beta(), c.delta].map(|v| v as f32));
                }
            }
            World::Mountain(e) => {
                out.extend([e.position, e.velocity, MountainCar::height(e.position)].map(|v| v as f32));
            }
        }
        Float32Array::from(&out[..])
    }

    /// Number of AIS batches recorded for the last control step (0 before the first step).
    pub fn iterations(&self) -> usize {
        self.record().map_or(0, |r| r.iterations.len())
    }

    /// The planned (weighted-mean) trajectory of the last control step: T × trace_len values
    /// (car: x, y per car per time step; MountainCar: x per time step).
    pub fn planned(&self) -> Float32Array {
        Float32Array::from(self.record().map_or(&[][..], |r| &r.planned[..]))
    }

    /// One AIS iteration of the last control step, with at most `cap` sampled trajectories
    /// (chosen evenly by weight rank when K > cap). See [`iteration_object`] for the layout.
    pub fn iteration(&self, index: usize, cap: usize) -> Result<Object, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        let it = rec.iterations.get(index).ok_or_else(|| {
            JsError::new(&format!(
                "iteration {index} does not exist (the last step drew {} batches)",
                rec.iterations.len()
            ))
        })?;
        Ok(iteration_object(rec, it, index, cap, self.planner.settings()))
    }

    /// Every AIS iteration of the last control step, as an array of [`Controller::iteration`] objects.
    pub fn inspect(&self, cap: usize) -> Result<Array, JsError> {
        let rec = self.record().ok_or_else(|| JsError::new("nothing recorded yet: take a step first"))?;
        Ok(rec
            .iterations
            .iter()
            .enumerate()
            .map(|(i, it)| JsValue::from(iteration_object(rec, it, i, cap, self.planner.settings())))
            .collect())
    }
}

impl Controller {
    fn record(&self) -> Option<&StepRecord> {
        self.planner.record().filter(|r| !r.iterations.is_empty())
    }

    fn trace_len(&self) -> usize {
        match &self.world {
            World::Car(e) => e.trace_len(),
            World::Mountain(e) => e.trace_len(),
        }
    }

    fn action_dim(&self) -> usize {
        match &self.world {
            World::Car(e) => e.action_dim(),
            World::Mountain(e) => e.action_dim(),
        }
    }

    fn stats_vec(&self) -> Vec<f64> {
        let st = self.planner.status();
        let s = self.planner.settings();
        let nan = f64::NAN;
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        let (done, success) = match &self.world {
            World::Car(e) => (e.done(), e.success()),
            World::Mountain(e) => (e.done(), e.success()),
        };
        let mut v = vec![
            self.steps as f64,
            match &self.world {
                World::Car(e) => self.steps as f64 * e.params().dt,
                World::Mountain(_) => self.steps as f64,
            },
            self.reward,
            self.total_reward,
            b(done),
            b(success),
            st.iterations as f64,
            st.rollouts as f64,
            st.ess,
            st.min_cost,
            b(st.degenerate),
            s.samples as f64,
            s.ais_iterations as f64,
        ];
        match &self.world {
            World::Car(e) => {
                let n = e.num_cars();
                let dt = e.params().dt;
                let lap = |k: usize| e.lap_steps().get(k).map_or(nan, |&st| st as f64 * dt);
                let speeds = (0..n).map(|i| e.speed(i));
                let viol = e.violations();
                v.extend([
                    e.laps() as f64,
                    lap(0),
                    lap(1),
                    speeds.clone().sum::<f64>() / n as f64,
                    speeds.fold(0.0, f64::max),
                    (0..n).map(|i| e.beta(i).abs()).fold(0.0, f64::max).to_degrees(),
                    (0..n).map(|i| e.distance(i)).fold(0.0, f64::max),
                    viol.beta as f64,
                    viol.track as f64,
                    viol.collision as f64,
                    (0..n).map(|i| e.progress_laps(i)).fold(f64::MAX, f64::min),
                    nan,
                    nan,
                    n as f64,
                ]);
            }
            World::Mountain(e) => {
                v.extend([nan; 11]);
                v.extend([e.position, e.velocity, 1.0]);
            }
        }
        debug_assert_eq!(v.len(), STAT_NAMES.len());
        v
    }
}

/// Builds the JS object of one recorded iteration:
///
/// - `index`, `count` (batches in this step), `final` (true on the batch that formed U),
///   `samples` (K), `kept` (trajectories sent), `thinned` (kept < K), `ess`, `minCost`,
///   `selected` (samples the AIS step chose: elites / resampled, distinct), `selectedTotal`
///   (with multiplicity), `elites` (round(K·fraction) for CE/CMA, else 0);
/// - `traces`: Float32Array, kept × T × trace_len, ordered from the worst-ranked sample to the
///   best (draw in order, so the best end on top);
/// - `info`: Float32Array, kept × 4: rank fraction (0 = best/highest weight … 1 = worst),
///   weight, times selected by the AIS step, cost — same order as `traces`;
/// - `weights`: Float32Array of all K weights (sample order), for the histogram;
/// - `mean`: Float32Array, T × trace_len: the proposal mean U′ of this batch rolled out.
fn iteration_object(rec: &StepRecord, it: &IterationRecord, index: usize, cap: usize, s: &PlannerSettings) -> Object {
    let k = it.costs.len();
    let per = s.horizon * rec.trace_len;
    // Rank by cost (ascending = weight descending, without the ties of underflowed weights).
    let key = |i: usize| if it.costs[i].is_finite() { it.costs[i] } else { f64::INFINITY };
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
    let cap = cap.max(1);
    let ranks: Vec<usize> = if k <= cap {
        (0..k).collect()
    } else if cap == 1 {
        vec![0]
    } else {
        (0..cap).map(|i| ((i as f64) * (k - 1) as f64 / (cap - 1) as f64).round() as usize).collect()
    };
    let kept = ranks.len();
    let mut traces = Vec::with_capacity(kept * per);
    let mut info = Vec::with_capacity(kept * 4);
    let denom = (k.max(2) - 1) as f64;
    for &rank in ranks.iter().rev() {
        let i = order[rank];
        if it.traces.len() >= (i + 1) * per {
            traces.extend_from_slice(&it.traces[i * per..(i + 1) * per]);
        }
        info.extend([
            (rank as f64 / denom) as f32,
            it.weights.get(i).copied().unwrap_or(0.0) as f32,
            it.selected.get(i).copied().unwrap_or(0) as f32,
            it.costs[i] as f32,
        ]);
    }
    let weights: Vec<f32> = it.weights.iter().map(|&w| w as f32).collect();
    let selected = it.selected.iter().filter(|&&c| c > 0).count();
    let selected_total: u64 = it.selected.iter().map(|&c| u64::from(c)).sum();
    let elites = match s.method {
        Method::Ce | Method::Cma => s.elites(),
        _ => 0,
    };
    let min_cost = it.costs.iter().copied().filter(|c| c.is_finite()).fold(f64::INFINITY, f64::min);
    let o = Object::new();
    let num = |x: f64| JsValue::from_f64(x);
    set(&o, "index", &num(index as f64));
    set(&o, "count", &num(rec.iterations.len() as f64));
    set(&o, "final", &JsValue::from_bool(index + 1 == rec.iterations.len()));
    set(&o, "samples", &num(k as f64));
    set(&o, "kept", &num(kept as f64));
    set(&o, "thinned", &JsValue::from_bool(kept < k));
    set(&o, "ess", &num(it.ess));
    set(&o, "minCost", &num(min_cost));
    set(&o, "selected", &num(selected as f64));
    set(&o, "selectedTotal", &num(selected_total as f64));
    set(&o, "elites", &num(elites as f64));
    set(&o, "traces", &Float32Array::from(&traces[..]));
    set(&o, "info", &Float32Array::from(&info[..]));
    set(&o, "weights", &Float32Array::from(&weights[..]));
    set(&o, "mean", &Float32Array::from(&it.mean_trace[..]));
    o
}
