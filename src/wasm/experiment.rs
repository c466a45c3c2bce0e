//! Experiments in the page: one whole seeded trial, exactly as `mpopi run` runs it.
//!
//! [`run_trial`] takes the same configuration object as the [`Controller`](super::Controller)
//! (`{ env, cars, seed, max_steps?, disturb?, planner }`) plus a trial index `i`, and calls the core's
//! [`crate::experiment::run_trial`] with the run seed `seed` and trial `i`, so the trial uses seed
//! `seed + i` for the start and the planner and its `digest` equals the one
//! `mpopi run ... --trials N --seed S --json` prints for trial `i`. The page's Experiment tab runs
//! these on a pool of module workers, one trial per call (no drawing, no recording).

use super::config::{js_error, parse_config, PageWorld};
use super::set;
use crate::experiment::{self, TrialResult};
use js_sys::Object;
use wasm_bindgen::prelude::*;

/// Largest trial index accepted (the CLI runs far fewer; this only rules out nonsense).
const MAX_TRIAL: f64 = 1_000_000.0;

/// Runs trial `trial` (0-based) of the experiment described by `config` to the end of its episode
/// and returns its outcome as a plain object with the fields of the CLI's `--json` trial line:
/// `{ trial, seed (string), planner, total_reward, steps, reward_per_step, success,
///    digest (16 hex digits), ...metrics }`, where the metrics are the environment's
/// (MountainCar: `steps_to_goal`, `reached_goal`, ...; car racing: `laps`, `lap_1_time`,
/// `lap_2_time`, `mean_speed`, `beta_violations`, `track_violations`, `completed`, ...) and are
/// `null` where they do not apply (e.g. a lap never completed).
/// Fails with the core's message on an invalid configuration or trial index; never panics.
#[wasm_bindgen]
pub fn run_trial(config: JsValue, trial: JsValue) -> Result<Object, JsError> {
    let c = parse_config(&config).map_err(js_error)?;
    if c.time_budget_ms.is_some() {
        return Err(JsError::new(
            "invalid time_budget_ms: experiments give both sides the same samples (a time budget is not reproducible)",
        ));
    }
    let index = match trial.as_f64() {
        Some(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= MAX_TRIAL => x as usize,
        _ => {
            return Err(JsError::new(&format!(
                "invalid trial: got {}, expected a whole number from 0 to {MAX_TRIAL}",
                trial.as_f64().map(|x| x.to_string()).unwrap_or_else(|| "a non-number".into())
            )))
        }
    };
    if c.seed.checked_add(index as u64).is_none() {
        return Err(JsError::new(&format!("invalid trial: seed {} + trial {index} does not fit in 64 bits", c.seed)));
    }
    let world: PageWorld = c.spec.build().map_err(js_error)?;
    let result = experiment::run_trial_disturbed(&world, &c.settings, c.seed, index, &c.schedule)
        .map_err(|e| JsError::new(&e.to_string()))?;
    Ok(trial_object(&result))
}

/// The fields of the CLI's JSON trial line, as a plain JS object.
fn trial_object(r: &TrialResult) -> Object {
    let o = Object::new();
    set(&o, "trial", &JsValue::from_f64(r.trial as f64));
    set(&o, "seed", &JsValue::from_str(&r.seed.to_string()));
    set(&o, "planner", &JsValue::from_str(r.planner));
    set(&o, "total_reward", &JsValue::from_f64(r.total_reward));
    set(&o, "steps", &JsValue::from_f64(r.steps as f64));
    set(&o, "reward_per_step", &JsValue::from_f64(r.reward_per_step));
    set(&o, "success", &JsValue::from_bool(r.success));
    set(&o, "digest", &JsValue::from_str(&format!("{:016x}", r.digest)));
    for m in &r.metrics {
        set(&o, m.name, &m.value.map(JsValue::from_f64).unwrap_or(JsValue::NULL));
    }
    o
}
