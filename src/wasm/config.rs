//! A controller's configuration from JS: parsing, validation with the core's messages, the
//! reference defaults and the list of methods.

use super::mujoco::MujocoWeb;
use super::{get, set};
use crate::covariance::CovEstimator;
use crate::disturb::Schedule;
use crate::settings::{Method, ParamKind, PlannerSettings};
use crate::world::{names, ConfigError, Target, World, WorldOptions, WorldSpec};
use js_sys::Object;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// The world a page's controller drives: the registry's, with the robots on MuJoCo's wasm build.
pub(super) type PageWorld = World<MujocoWeb>;

/// A validated configuration: `{ env, cars, seed, max_steps?, distance?, disturb?,
/// time_budget_ms?, planner: {...PlannerSettings} }`.
pub(super) struct Config {
    pub(super) spec: WorldSpec,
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

/// A [`ConfigError`] as the page reads it: `{ scope: "env" | "planner", parameter, message }`.
fn error_object(e: &ConfigError) -> JsValue {
    let o = Object::new();
    set(&o, "scope", &JsValue::from_str(if e.planner { "planner" } else { "env" }));
    set(&o, "parameter", &JsValue::from_str(&e.parameter));
    set(&o, "message", &JsValue::from_str(&e.message));
    o.into()
}

/// The core's error as the exception a wasm call throws.
pub(super) fn js_error(e: ConfigError) -> JsError {
    JsError::new(&e.message)
}

/// How a JS value reads in a message: strings quoted, the rest as JS prints them, each cut at 60
/// characters (a 5000-character value is not echoed whole).
fn describe(v: &JsValue) -> String {
    if let Some(s) = v.as_string() {
        if s.trim().is_empty() {
            "an empty value".to_string()
        } else {
            format!("\"{}\"", crate::world::shown(&s))
        }
    } else if let Some(x) = v.as_f64() {
        crate::settings::number_text(x)
    } else if v.is_null() || v.is_undefined() {
        "nothing".to_string()
    } else {
        crate::world::shown(&String::from(js_sys::JSON::stringify(v).unwrap_or_else(|_| "?".into())))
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

/// What a planner field holds, for the message when a value has the wrong type, from the core's
/// parameter table (a choice lists its names there).
fn expected(field: &str) -> &'static str {
    match crate::settings::param(field) {
        Some(p) if p.kind == ParamKind::Choice => p.range,
        Some(p) if p.kind == ParamKind::Whole => "a whole number",
        Some(p) if p.kind == ParamKind::Numbers => "a list of numbers, one per action channel",
        _ => "a number",
    }
}

/// A whole number option of the configuration (absent or null: None), with the message naming
/// `name` and what it takes.
fn whole_option(config: &JsValue, name: &str, takes: &str) -> Result<Option<u64>, ConfigError> {
    let v = get(config, name);
    if v.is_undefined() || v.is_null() {
        return Ok(None);
    }
    whole(&v)
        .map(Some)
        .ok_or_else(|| ConfigError::world(name, format!("invalid {name}: got {}, expected {takes}", describe(&v))))
}

pub(super) fn parse_config(config: &JsValue) -> Result<Config, ConfigError> {
    if !config.is_object() {
        return Err(ConfigError::world(
            "env",
            format!("the configuration must be an object, got {}", describe(config)),
        ));
    }
    let env_v = get(config, "env");
    let name = env_v.as_string().ok_or_else(|| {
        ConfigError::world("env", format!("invalid env: got {}, expected one of: {}", describe(&env_v), names()))
    })?;
    let info = crate::world::info(&name)?;
    // The page sends `cars` for every world; it means something only where the world has cars.
    let cars = match info.cars {
        Some((lo, hi)) => whole_option(config, "cars", &format!("a whole number from {lo} to {hi}"))?,
        None => None,
    };
    let seed = whole_option(config, "seed", "a whole number from 0 to 18446744073709551615")?.unwrap_or(1);
    let max_steps = whole_option(config, "max_steps", "a whole number ≥ 1 (control steps per episode)")?;
    let distance_v = get(config, "distance");
    let distance = if distance_v.is_undefined() || distance_v.is_null() { None } else { distance_v.as_string() };
    let rocks_v = get(config, "rocks");
    let rocks = if rocks_v.is_undefined() || rocks_v.is_null() {
        None
    } else {
        let text = rocks_v.as_string().ok_or_else(|| {
            ConfigError::world("rocks", format!("invalid rocks: got {}, expected text x,y/x,y/x,y", describe(&rocks_v)))
        })?;
        Some(crate::world::parse_rocks(&text)?)
    };
    let options =
        WorldOptions { cars: cars.map(|c| c as usize), max_steps: max_steps.map(|s| s as usize), distance, rocks };
    let spec = WorldSpec::new(&name, &options)?;

    let disturb_v = get(config, "disturb");
    let disturb = if disturb_v.is_undefined() || disturb_v.is_null() {
        String::new()
    } else {
        disturb_v.as_string().ok_or_else(|| {
            ConfigError::world(
                "disturb",
                format!("invalid disturb: got {}, expected text STEP:kick:VALUE[,...]", describe(&disturb_v)),
            )
        })?
    };

    let budget_v = get(config, "time_budget_ms");
    let time_budget_ms = if budget_v.is_undefined() || budget_v.is_null() {
        None
    } else {
        match budget_v.as_f64() {
            Some(x) if x.is_finite() && x > 0.0 && x <= MAX_TIME_BUDGET_MS => Some(x),
            _ => {
                return Err(ConfigError::world(
                    "time_budget_ms",
                    format!(
                    "invalid time_budget_ms: got {}, expected a number of milliseconds in (0, {MAX_TIME_BUDGET_MS}]",
                    describe(&budget_v)
                ),
                ))
            }
        }
    };

    let (settings, schedule) = planner_settings(&spec, &get(config, "planner"), time_budget_ms.is_some(), &disturb)?;
    let max_steps = max_steps.map(|s| s as usize);
    Ok(Config { spec, seed, max_steps, settings, schedule, time_budget_ms })
}

/// The planner object of a configuration (`{ method, ...PlannerSettings }`) read over the world's
/// reference settings and checked as every run is ([`World::check_run`], the browser's guard),
/// with the pushes `disturb`; `time_budget`: MPPI's batch gets its capacity.
pub(super) fn planner_settings(
    world: &WorldSpec,
    planner: &JsValue,
    time_budget: bool,
    disturb: &str,
) -> Result<(PlannerSettings, Schedule), ConfigError> {
    if !planner.is_object() {
        return Err(ConfigError::planner("method", "the configuration needs a planner object with a method".into()));
    }
    let mut settings = parse_settings(world, planner)?;
    settings.validate(world.action_dim()).map_err(|e| ConfigError::planner(e.parameter, e.to_string()))?;
    // In a time budget MPPI's batch grows with the time it gets, up to this capacity.
    if time_budget && settings.method == Method::Mppi {
        settings.samples = settings.samples.max(TIME_MODE_SAMPLES);
    }
    let schedule = world.check_run(&settings, disturb, Target::Browser)?;
    Ok((settings, schedule))
}

/// The environment's reference settings for the given method, overlaid with the fields given.
fn parse_settings(world: &WorldSpec, planner: &JsValue) -> Result<PlannerSettings, ConfigError> {
    let method_v = get(planner, "method");
    let method = match method_v.as_string() {
        Some(s) => Method::parse(&s).map_err(|m| ConfigError::planner("method", format!("invalid method: {m}")))?,
        None => {
            return Err(ConfigError::planner(
                "method",
                format!("invalid method: got {}, expected one of: {}", describe(&method_v), Method::names()),
            ))
        }
    };
    let base = world.defaults(method);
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
        Err(e) => error_object(&e),
    }
}

/// The reference settings of `method` on `env` (any registered world; `cars` for car racing),
/// as a plain `PlannerSettings` object.
#[wasm_bindgen]
pub fn default_settings(env: &str, method: &str, cars: usize) -> Result<JsValue, JsError> {
    let info = crate::world::info(env).map_err(js_error)?;
    let method = Method::parse(method).map_err(|m| JsError::new(&m))?;
    let options = WorldOptions { cars: info.cars.map(|_| cars), ..WorldOptions::default() };
    let settings = WorldSpec::new(env, &options).map_err(js_error)?.defaults(method);
    serde_wasm_bindgen::to_value(&settings).map_err(|e| JsError::new(&e.to_string()))
}

/// Every registered world as the core's table ([`crate::world::WORLDS`]): `[{ name, label,
/// about, tag, view ("track" | "hill" | "robot" | "plane"), cars ([min, max] or null),
/// max_steps, max_steps_settable, control_period_s, clamps_itself, channels, stats ([{ name,
/// label, unit }]), work, needs_mujoco }]`.
#[wasm_bindgen]
pub fn worlds() -> Result<JsValue, JsError> {
    table(&crate::world::WORLDS)
}

/// Every planner method as the core's table ([`crate::settings::METHODS`]), MPPI first:
/// `[{ method, name, label, short, about, chosen ("nothing" | "elites" | "resampled" |
/// "weighted"), covariance ("fixed" | "low-rank-samples" | "low-rank-elites" | "dense"), params }]`.
#[wasm_bindgen]
pub fn methods() -> Result<JsValue, JsError> {
    table(&crate::settings::METHODS)
}

/// Every planner parameter as the core's table ([`crate::settings::PARAMS`]): `[{ name, symbol,
/// label, help, flag, kind ("whole" | "number" | "numbers" | "choice"), range, choices, live }]`.
#[wasm_bindgen]
pub fn params() -> Result<JsValue, JsError> {
    table(&crate::settings::PARAMS)
}

/// A core table as plain JS objects and arrays.
fn table<T: Serialize + ?Sized>(rows: &T) -> Result<JsValue, JsError> {
    rows.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}
