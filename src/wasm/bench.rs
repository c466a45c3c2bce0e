//! The wasm benchmark: the native `mpopi bench` car workloads timed inside the wasm module, so
//! `scripts/bench-wasm.sh` can print wasm-in-node figures beside the native ones, and the page's
//! MuJoCo planner steps (the JS simulator of `www/mujoco-sim.js` must be installed).

use super::mujoco::MujocoWeb;
use crate::env::car::CarRacing;
use crate::env::mujoco::Robot;
use crate::env::Environment;
use crate::{Method, Planner, PlannerSettings};
use js_sys::{Function, Reflect};
use wasm_bindgen::prelude::*;

/// `performance.now()` in ms (node and browsers, window or worker).
fn now() -> Result<f64, JsError> {
    let performance = Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .map_err(|_| JsError::new("no performance clock"))?;
    let f: Function = Reflect::get(&performance, &JsValue::from_str("now"))
        .map_err(|_| JsError::new("no performance.now"))?
        .dyn_into()
        .map_err(|_| JsError::new("performance.now is not a function"))?;
    f.call0(&performance)
        .map_err(|_| JsError::new("performance.now failed"))?
        .as_f64()
        .ok_or_else(|| JsError::new("performance.now gave no number"))
}

/// Median milliseconds per control step of `steps` closed-loop car-racing steps (`cars` cars,
/// `method` with K = `samples`, L = `iterations`, seed 1, recording off), rolling out batched
/// (SIMD lanes) or, with `reference`, by clone and step.
#[wasm_bindgen]
pub fn bench_car(
    cars: usize,
    method: &str,
    samples: usize,
    iterations: usize,
    steps: usize,
    reference: bool,
) -> Result<f64, JsError> {
    let method = Method::parse(method).map_err(|e| JsError::new(&e))?;
    let mut env = CarRacing::new(cars).map_err(|e| JsError::new(&e))?;
    let s = PlannerSettings { samples, ais_iterations: iterations, ..PlannerSettings::car_racing(method, cars) };
    env.reset(1);
    let mut planner = Planner::new(&env, s, 1).map_err(|e| JsError::new(&e.to_string()))?;
    planner.set_reference_rollouts(reference);
    let mut times = Vec::with_capacity(steps);
    for _ in 0..steps.max(1) {
        let t0 = now()?;
        let a = planner.plan(&env).to_vec();
        times.push(now()? - t0);
        env.step(&a);
        if env.done() {
            env.reset(1);
        }
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Mean milliseconds per control step of `steps` closed-loop steps of a MuJoCo robot
/// ("half-cheetah" or "ant") planned by `method` with K = `samples`, L = `iterations` and the
/// Table II settings otherwise (seed 1, recording off), so that it compares with the mean time
/// the JS simulator reports for the same steps (`simTimeMs` in `www/mujoco-sim.js`).
#[wasm_bindgen]
pub fn bench_mujoco(
    robot: &str,
    method: &str,
    samples: usize,
    iterations: usize,
    steps: usize,
) -> Result<f64, JsError> {
    let robot = Robot::parse(robot)
        .ok_or_else(|| JsError::new(&format!("unknown robot '{robot}' (expected half-cheetah or ant)")))?;
    let method = Method::parse(method).map_err(|e| JsError::new(&e))?;
    let mut env = MujocoWeb::new(robot).map_err(|e| JsError::new(&e))?;
    let s =
        PlannerSettings { samples, ais_iterations: iterations, ..PlannerSettings::mujoco(method, robot.action_dim()) };
    env.reset(1);
    let mut planner = Planner::new(&env, s, 1).map_err(|e| JsError::new(&e.to_string()))?;
    let t0 = now()?;
    for _ in 0..steps.max(1) {
        let a = planner.plan(&env).to_vec();
        env.step(&a);
    }
    Ok((now()? - t0) / steps.max(1) as f64)
}
