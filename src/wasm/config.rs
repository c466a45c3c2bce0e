//! A controller's configuration from JS: parsing, validation with the core's messages, the
//! reference defaults and the list of methods.

use super::{get, set};
use crate::budget::{self, Limits, Shape};
use crate::covariance::CovEstimator;
use crate::disturb::Schedule;
use crate::env::car::CarRacing;
use crate::env::mujoco::Robot;
use crate::settings::{Method, PlannerSettings};
use js_sys::{Array, Object};
use wasm_bindgen::prelude::*;

/// Which world a controller drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum EnvKind {
    CarRacing,
    MountainCar,
    /// A Table II robot, simulated by MuJoCo's wasm build in JS (`super::mujoco`).
    Mujoco(Robot),
}

impl EnvKind {
    fn parse(name: &str) -> Option<EnvKind> {
        match name {
            "car-racing" => Some(EnvKind::CarRacing),
            "mountain-car" => Some(EnvKind::MountainCar),
            _ => Robot::parse(name).map(EnvKind::Mujoco),
        }
    }

    pub(super) fn name(self) -> &'static str {
        match self {
            EnvKind::CarRacing => "car-racing",
            EnvKind::MountainCar => "mountain-car",
            EnvKind::Mujoco(r) => r.name(),
        }
    }

    fn defaults(self, method: Method, cars: usize) -> PlannerSettings {
        match self {
            EnvKind::CarRacing => PlannerSettings::car_racing(method, cars),
            EnvKind::MountainCar => PlannerSettings::mountain_car(method),
            EnvKind::Mujoco(r) => PlannerSettings::mujoco(method, r.action_dim()),
        }
    }

    /// m: action channels of the world.
    pub(super) fn action_dim(self, cars: usize) -> usize {
        match self {
            EnvKind::CarRacing => 2 * cars,
            EnvKind::MountainCar => 1,
            EnvKind::Mujoco(r) => r.action_dim(),
        }
    }
}

/// A validated configuration: `{ env, cars, seed, max_steps?, disturb?, time_budget_ms?,
/// planner: {...PlannerSettings} }`.
pub(super) struct Config {
    pub(super) kind: EnvKind,
    pub(super) cars: usize,
    pub(super) seed: u64,
    pub(super) max_steps: Option<usize>,
    pub(super) settings: PlannerSettings,
    pub(super) schedule: Schedule,
    pub(super) time_budget_ms: Option<f64>,
}

/// Largest time budget per control step a race may give (ms).
pub(super) const MAX_TIME_BUDGET_MS: f64 = 10_000.0;

/// In a time budget, MPPI's one batch may grow to this many samples (or the K given, if more).
pub(super) const TIME_MODE_SAMPLES: usize = 8192;

impl Config {
    /// The world's shape for the resource guard (recording on, as the page's controllers run).
    fn shape_of(kind: EnvKind, cars: usize) -> Shape {
        match kind {
            EnvKind::CarRacing => Shape { action_dim: 2 * cars, bodies: cars, bodies_are: "cars", trace_len: 2 * cars },
            EnvKind::MountainCar => Shape { action_dim: 1, bodies: 1, bodies_are: "cars", trace_len: 1 },
            // A MuJoCo control step (5 substeps of about 20 µs, Ant about 80 µs, in wasm) costs
            // as much as this many car-steps of the guard's model.
            EnvKind::Mujoco(r) => {
                let bodies = if r == Robot::Ant { 1400 } else { 400 };
                let bodies_are = "car-steps' worth of work (one MuJoCo control step costs that many)";
                Shape { action_dim: r.action_dim(), bodies, bodies_are, trace_len: 3 }
            }
        }
    }
}

/// A rejected configuration: the parameter (a `PlannerSettings` field name, or `env`, `cars`,
/// `seed`, `max_steps`), whether it sits in `planner` or at the top level, and the message.
pub(super) struct ConfigError {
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

pub(super) fn parse_config(config: &JsValue) -> Result<Config, ConfigError> {
    if !config.is_object() {
        return Err(ConfigError::top("env", format!("the configuration must be an object, got {}", describe(config))));
    }
    let env_v = get(config, "env");
    let kind = env_v.as_string().and_then(|s| EnvKind::parse(&s)).ok_or_else(|| {
        ConfigError::top(
            "env",
            format!("invalid env: got {}, expected car-racing, mountain-car, half-cheetah or ant", describe(&env_v)),
        )
    })?;

    let cars_v = get(config, "cars");
    let cars = match kind {
        EnvKind::MountainCar | EnvKind::Mujoco(_) => 1,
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

    let disturb_v = get(config, "disturb");
    let schedule = if disturb_v.is_undefined() || disturb_v.is_null() {
        Schedule::none()
    } else {
        let text = disturb_v.as_string().ok_or_else(|| {
            ConfigError::top(
                "disturb",
                format!("invalid disturb: got {}, expected text STEP:kick:VALUE[,...]", describe(&disturb_v)),
            )
        })?;
        Schedule::parse(&text).map_err(|m| ConfigError::top("disturb", m))?
    };

    let budget_v = get(config, "time_budget_ms");
    let time_budget_ms = if budget_v.is_undefined() || budget_v.is_null() {
        None
    } else {
        match budget_v.as_f64() {
            Some(x) if x.is_finite() && x > 0.0 && x <= MAX_TIME_BUDGET_MS => Some(x),
            _ => {
                return Err(ConfigError::top(
                    "time_budget_ms",
                    format!(
                    "invalid time_budget_ms: got {}, expected a number of milliseconds in (0, {MAX_TIME_BUDGET_MS}]",
                    describe(&budget_v)
                ),
                ))
            }
        }
    };

    let settings = planner_settings(kind, cars, &get(config, "planner"), time_budget_ms.is_some())?;
    schedule.check(&settings, kind.action_dim(cars)).map_err(|e| ConfigError::top("disturb", e.to_string()))?;
    Ok(Config { kind, cars, seed, max_steps, settings, schedule, time_budget_ms })
}

/// The planner object of a configuration (`{ method, ...PlannerSettings }`) read, validated and
/// checked against the browser's resource guard; `time_budget`: MPPI's batch gets its capacity.
pub(super) fn planner_settings(
    kind: EnvKind,
    cars: usize,
    planner: &JsValue,
    time_budget: bool,
) -> Result<PlannerSettings, ConfigError> {
    if !planner.is_object() {
        return Err(ConfigError::planner("method", "the configuration needs a planner object with a method".into()));
    }
    let mut settings = parse_settings(kind, cars, planner)?;
    settings.validate(kind.action_dim(cars)).map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
    // In a time budget MPPI's batch grows with the time it gets, up to this capacity.
    if time_budget && settings.method == Method::Mppi {
        settings.samples = settings.samples.max(TIME_MODE_SAMPLES);
    }
    let shape = Config::shape_of(kind, cars);
    budget::check(&settings, &shape, &Limits::BROWSER).map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
    Ok(settings)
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
/// field name (`samples`, `lambda`, ...) or `env`/`cars`/`seed`/`max_steps`/`disturb`/
/// `time_budget_ms`, and `message` is the
/// core's learner-readable explanation (e.g. "invalid samples: got 0, expected a whole number ≥ 1 ...").
#[wasm_bindgen]
pub fn validate(config: JsValue) -> JsValue {
    match parse_config(&config) {
        Ok(_) => JsValue::NULL,
        Err(e) => e.to_js(),
    }
}

/// The reference settings of `method` on `env` ("car-racing" with `cars` cars, "mountain-car",
/// or the Table II settings of "half-cheetah" and "ant"), as a plain `PlannerSettings` object.
#[wasm_bindgen]
pub fn default_settings(env: &str, method: &str, cars: usize) -> Result<JsValue, JsError> {
    let kind = EnvKind::parse(env).ok_or_else(|| {
        JsError::new(&format!("unknown env '{env}' (expected car-racing, mountain-car, half-cheetah or ant)"))
    })?;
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
