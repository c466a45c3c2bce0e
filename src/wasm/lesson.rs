//! The 2-D lesson's drawing data: the valley's geometry, so the page draws the world the planner
//! sees (the costs under the dots come from the lens: `Controller::lens`).

use super::set;
use crate::env::valley;
use js_sys::{Float64Array, Object};
use wasm_bindgen::prelude::*;

/// The valley as numbers: `{ map: [w, h], start, goal ([x, y]), goal_radius, radius,
/// half_width, rock_radius, reach, bends: [[cx, cy, up (1/0)], …], rocks: [[x, y], …] (where the
/// lesson places them; a run's `rocks` moves them) }`, in metres.
#[wasm_bindgen]
pub fn valley_geometry() -> Object {
    let o = Object::new();
    let pair = |v: [f64; 2]| JsValue::from(Float64Array::from(&v[..]));
    set(&o, "map", &pair(valley::MAP));
    set(&o, "start", &pair(valley::START));
    set(&o, "goal", &pair(valley::GOAL));
    for (k, v) in [
        ("goal_radius", valley::GOAL_RADIUS),
        ("radius", valley::RADIUS),
        ("half_width", valley::HALF_WIDTH),
        ("rock_radius", valley::ROCK_RADIUS),
        ("reach", valley::REACH),
    ] {
        set(&o, k, &JsValue::from_f64(v));
    }
    let bends: js_sys::Array = (0..valley::BENDS)
        .map(|i| {
            let (c, up) = valley::bend(i);
            JsValue::from(Float64Array::from(&[c[0], c[1], if up { 1.0 } else { 0.0 }][..]))
        })
        .collect();
    set(&o, "bends", &bends);
    let rocks: js_sys::Array = valley::ROCKS.iter().map(|c| JsValue::from(Float64Array::from(&c[..]))).collect();
    set(&o, "rocks", &rocks);
    o
}
