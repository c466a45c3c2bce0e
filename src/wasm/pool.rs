//! The page's rollout pool: a [`RolloutWorker`] in each of a side's rollout workers rolls out
//! one piece of each batch on its replica of the side's world ([`crate::pool`]); the side's
//! [`super::Controller`] draws the batch and takes the pieces back.

use super::config::{js_error, parse_config, PageWorld};
use super::set;
use crate::env::Environment;
use crate::pool::{decode, Replica};
use js_sys::{Float32Array, Float64Array, Object, Uint8Array};
use wasm_bindgen::prelude::*;

/// A replica of one side's world that rolls out pieces of its batches.
#[wasm_bindgen]
pub struct RolloutWorker {
    replica: Replica<PageWorld>,
}

#[wasm_bindgen]
impl RolloutWorker {
    /// The world of the side's configuration (`Controller`'s), reset from its seed. A MuJoCo
    /// robot needs this worker's own simulator loaded first (`www/mujoco-sim.js`).
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<RolloutWorker, JsError> {
        let c = parse_config(&config).map_err(js_error)?;
        let world: PageWorld = c.spec.build().map_err(js_error)?;
        Ok(RolloutWorker { replica: Replica::new(&world, c.seed) })
    }

    /// Entries of the side's world log replayed so far.
    pub fn applied(&self) -> usize {
        self.replica.applied()
    }

    /// Replays the side's world log from entry `applied()` on (`Controller::log_since`).
    pub fn apply(&mut self, log: Float64Array) -> Result<(), JsError> {
        let ops = decode(&log.to_vec(), self.replica.env().action_dim()).map_err(|m| JsError::new(&m))?;
        self.replica.apply(&ops);
        Ok(())
    }

    /// Rolls out the control sequences `controls` (samples × T·m) `horizon` steps from the
    /// replica: `{ costs: Float64Array, penalised: Uint8Array, traces: Float32Array }` (traces
    /// and marks only when `record`).
    pub fn roll_out(&self, controls: Float64Array, horizon: usize, record: bool) -> Result<Object, JsError> {
        let m = self.replica.env().action_dim();
        let controls = controls.to_vec();
        if horizon == 0 || !controls.len().is_multiple_of(m * horizon) {
            return Err(JsError::new(&format!(
                "{} control values are not whole sequences of {horizon} × {m}",
                controls.len()
            )));
        }
        let r = self.replica.roll_out(&controls, horizon, record);
        let o = Object::new();
        set(&o, "costs", &Float64Array::from(&r.costs[..]));
        let marks: Vec<u8> = r.penalised.iter().map(|&p| u8::from(p)).collect();
        set(&o, "penalised", &Uint8Array::from(&marks[..]));
        set(&o, "traces", &Float32Array::from(&r.traces[..]));
        Ok(o)
    }
}
