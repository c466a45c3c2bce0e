//! Drawable data that leaves the controller as plain JS objects: the track geometry and one
//! recorded AIS iteration (frames and inspections).

use super::set;
use crate::lens::drawn_batch;
use crate::planner::{IterationRecord, StepRecord};
use crate::settings::{Chosen, PlannerSettings};
use js_sys::{Float32Array, Object, Uint32Array};
use wasm_bindgen::prelude::*;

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
/// - `mean`: Float32Array, T × trace_len: the proposal mean U′ of this batch rolled out;
/// - `sample`: Uint32Array, kept: each kept trajectory's sample number k (same order as `traces`).
///
/// Also returns those sample numbers.
pub(super) fn iteration_object(
    rec: &StepRecord,
    it: &IterationRecord,
    index: usize,
    cap: usize,
    s: &PlannerSettings,
) -> (Object, Vec<usize>) {
    let k = it.costs.len();
    let d = drawn_batch(it, s.horizon * rec.trace_len, cap);
    let kept = d.samples.len();
    let weights: Vec<f32> = it.weights.iter().map(|&w| w as f32).collect();
    let elites = if s.method.info().chosen == Chosen::Elites { s.elites() } else { 0 };
    let o = Object::new();
    let num = |x: f64| JsValue::from_f64(x);
    set(&o, "index", &num(index as f64));
    set(&o, "count", &num(rec.iterations.len() as f64));
    set(&o, "final", &JsValue::from_bool(index + 1 == rec.iterations.len()));
    set(&o, "samples", &num(k as f64));
    set(&o, "kept", &num(kept as f64));
    set(&o, "thinned", &JsValue::from_bool(kept < k));
    set(&o, "ess", &num(it.ess));
    set(&o, "minCost", &num(d.min_cost));
    set(&o, "selected", &num(d.selected as f64));
    set(&o, "selectedTotal", &num(d.selected_total as f64));
    set(&o, "elites", &num(elites as f64));
    set(&o, "traces", &Float32Array::from(&d.traces[..]));
    set(&o, "info", &Float32Array::from(&d.info[..]));
    set(&o, "weights", &Float32Array::from(&weights[..]));
    set(&o, "mean", &Float32Array::from(&it.mean_trace[..]));
    let numbers: Vec<u32> = d.samples.iter().map(|&i| i as u32).collect();
    set(&o, "sample", &Uint32Array::from(&numbers[..]));
    (o, d.samples)
}
