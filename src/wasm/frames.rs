//! Drawable data that leaves the controller as plain JS objects: the track geometry and one
//! recorded AIS iteration (frames and inspections).

use super::set;
use crate::lens::drawn_by_rank;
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
    let per = s.horizon * rec.trace_len;
    // Ranked by cost (ascending = weight descending, without the ties of underflowed weights).
    let drawn = drawn_by_rank(&it.costs, cap);
    let kept = drawn.len();
    let mut traces = Vec::with_capacity(kept * per);
    let mut info = Vec::with_capacity(kept * 4);
    let denom = (k.max(2) - 1) as f64;
    let mut samples = Vec::with_capacity(kept);
    for &(rank, i) in &drawn {
        samples.push(i);
        if it.traces.len() >= (i + 1) * per {
            traces.extend_from_slice(&it.traces[i * per..(i + 1) * per]);
        }
        info.extend([
            (rank as f64 / denom) as f32,
            it.weights.get(i).copied().unwrap_or(0.0) as f32,
            it.selected.get(i).copied().unwrap_or(0) as f32,
            it.costs[i] as f32,
        ]);
    }
    let weights: Vec<f32> = it.weights.iter().map(|&w| w as f32).collect();
    let selected = it.selected.iter().filter(|&&c| c > 0).count();
    let selected_total: u64 = it.selected.iter().map(|&c| u64::from(c)).sum();
    let elites = if s.method.info().chosen == Chosen::Elites { s.elites() } else { 0 };
    let min_cost = it.costs.iter().copied().filter(|c| c.is_finite()).fold(f64::INFINITY, f64::min);
    let o = Object::new();
    let num = |x: f64| JsValue::from_f64(x);
    set(&o, "index", &num(index as f64));
    set(&o, "count", &num(rec.iterations.len() as f64));
    set(&o, "final", &JsValue::from_bool(index + 1 == rec.iterations.len()));
    set(&o, "samples", &num(k as f64));
    set(&o, "kept", &num(kept as f64));
    set(&o, "thinned", &JsValue::from_bool(kept < k));
    set(&o, "ess", &num(it.ess));
    set(&o, "minCost", &num(min_cost));
    set(&o, "selected", &num(selected as f64));
    set(&o, "selectedTotal", &num(selected_total as f64));
    set(&o, "elites", &num(elites as f64));
    set(&o, "traces", &Float32Array::from(&traces[..]));
    set(&o, "info", &Float32Array::from(&info[..]));
    set(&o, "weights", &Float32Array::from(&weights[..]));
    set(&o, "mean", &Float32Array::from(&it.mean_trace[..]));
    let numbers: Vec<u32> = samples.iter().map(|&i| i as u32).collect();
    set(&o, "sample", &Uint32Array::from(&numbers[..]));
    (o, samples)
}
