//! The wasm-bindgen facade the page uses (compiled for `wasm32` only).
//!
//! One [`Controller`] lives in each of the page's module Web Workers. It owns a world of the
//! registry ([`crate::world`]: car racing, MountainCar, the 2-D lesson, the Table II robots) and
//! a [`Planner`](crate::Planner) with recording on, and it mirrors the CLI's trial 0 exactly:
//! `env.reset(seed)`, `Planner::new(&env, settings, seed)`, then plan/step with a running
//! [`Digest`](crate::experiment::Digest) over every action value and reward. A run seen in the
//! page therefore replays bit-identically with
//! `mpopi run --env car-racing --cars N --planner ... --trials 1 --seed S --max-steps STEPS --json`.
//!
//! Nothing here panics on bad input: every configuration is validated first and every fallible
//! call returns `Result<_, JsError>` carrying the core's message. A panic hook stores the panic
//! message so the worker can fetch it with [`take_panic`] after a `RuntimeError` and show it.
//!
//! Frames leave as plain JS objects of `Float32Array`/`Float64Array`s (copies the worker can
//! transfer). Their layouts are documented on the functions below and, for JS, in
//! `www/protocol.js`.
//!
//! Files: this one (start-up, panic hook, version, JS object helpers); `config.rs` (parsing and
//! validating a configuration, reference defaults, the method list); `controller.rs` (the
//! [`Controller`] type and its stats); `frames.rs` (the track geometry and the iteration objects
//! of frames and inspections); `experiment.rs` (one whole seeded trial, as the CLI runs it, for the Experiment tab);
//! `bench.rs` (timed car workloads for `scripts/bench-wasm.sh`); `lesson.rs` (the 2-D lesson's
//! valley geometry); `cart_pole.rs` (CartPole's limits and pole, for its drawing); `pool.rs` (the rollout pool's workers); `mujoco.rs` (HalfCheetah and Ant
//! over MuJoCo's wasm build, which the worker drives from JS); `seed.rs` (a fresh seed from the
//! platform's randomness, the page's "New seed").

mod bench;
mod cart_pole;
mod config;
mod controller;
mod experiment;
mod frames;
mod lesson;
mod mujoco;
mod pool;
mod seed;

pub use bench::{bench_car, bench_mujoco};
pub use cart_pole::cart_pole_geometry;
pub use config::{default_settings, methods, params, validate, worlds};
pub use controller::{Controller, CAR_STATE_LEN, RUN_STATS};
pub use experiment::run_trial;
pub use frames::track_geometry;
pub use lesson::valley_geometry;
pub use mujoco::{mujoco_model_xml, mujoco_rollout_check};
pub use pool::RolloutWorker;
pub use seed::random_seed;

use js_sys::{Object, Reflect};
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
// Plain JS object helpers shared by the files of this module

fn set(o: &Object, key: &str, value: &JsValue) {
    // Reflect.set on a fresh plain object cannot fail.
    let _ = Reflect::set(o, &JsValue::from_str(key), value);
}

fn get(o: &JsValue, key: &str) -> JsValue {
    Reflect::get(o, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}
