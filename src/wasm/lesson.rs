//! The 2-D lesson's drawing data: the valley's geometry and its landscape over the whole map
//! (the cost of landing anywhere), so the page draws the world the planner sees.

use super::set;
use crate::env::valley::{self, Valley};
use js_sys::{Float64Array, Object};
use wasm_bindgen::prelude::*;

/// The valley as numbers: `{ map: [w, h], start, goal ([x, y]), goal_radius, radius,
/// half_width, rock_radius, reach, bends: [[cx, cy, up (1/0)], …] }`, in metres.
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
    o
}

/// The landscape (the cost of landing at a point, without the hop's effort) on a `nx` × `ny`
/// grid over the map, row-major from the bottom-left corner: point (i, j) at x = i·w/(nx−1),
/// y = j·h/(ny−1).
#[wasm_bindgen]
pub fn valley_landscape(nx: usize, ny: usize) -> Result<Float64Array, JsError> {
    if !(2..=1000).contains(&nx) || !(2..=1000).contains(&ny) {
        return Err(JsError::new("invalid grid: expected 2 to 1000 points a side"));
    }
    let [w, h] = valley::MAP;
    let mut out = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            out.push(Valley::landscape([w * i as f64 / (nx - 1) as f64, h * j as f64 / (ny - 1) as f64]));
        }
    }
    Ok(Float64Array::from(&out[..]))
}
