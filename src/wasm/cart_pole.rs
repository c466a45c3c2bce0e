//! CartPole's drawing data: the limits and the pole's length, so the page draws the world the
//! planner sees from the core's constants.

use super::set;
use crate::env::cart_pole;
use js_sys::Object;
use wasm_bindgen::prelude::*;

/// `{ rail_limit (m), pole_length (m), angle_limit_deg }`.
#[wasm_bindgen]
pub fn cart_pole_geometry() -> Object {
    let o = Object::new();
    for (k, v) in [
        ("rail_limit", cart_pole::POSITION_LIMIT),
        ("pole_length", 2.0 * cart_pole::HALF_LENGTH),
        ("angle_limit_deg", cart_pole::ANGLE_LIMIT.to_degrees()),
    ] {
        set(&o, k, &JsValue::from_f64(v));
    }
    o
}
