//! Resource guards: what a planner would cost before it is built.
//!
//! [`estimate`] gives the memory a [`Planner`](crate::Planner) holds and the time one control
//! step takes; [`check`] refuses settings beyond a [`Limits`] with a [`SettingsError`] that names
//! the parameter to lower and the estimate, so the page shows it beside the field and the CLI
//! prints it (the CLI with [`Limits::NATIVE`], the browser tab with [`Limits::BROWSER`]).
//!
//! Memory: noise and controls, K·m·T f64 each; costs, weights and selection counts per sample;
//! the proposal (CMA-ES: a dense packed factor, its covariance and the Cholesky work space, about
//! 3.5 (mT)² f64; CE: r = round(K·elite fraction) vectors of mT; μΣ-AIS and PMC: up to K vectors);
//! with recording, K·T·trace_len f32, the K·m·T controls and the batch's proposal per iteration
//! plus the chunk buffers.
//! Work: K·L·T·cars car-steps, K·L·mT normal draws, plus K·(L−1)·mT·r terms of a low-rank
//! proposal and K·(L−1)·(mT)²/2 + (L−1)·(mT)³/3 for CMA-ES; each at a measured cost per target.

use crate::settings::{CovarianceForm, PlannerSettings, SettingsError};

/// The shape of the world a planner would drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// m: action channels per control step.
    pub action_dim: usize,
    /// Simulated bodies one rollout step advances (cars; MountainCar: 1), or for a world whose
    /// step is dearer, how many car-steps of work one of its steps is.
    pub bodies: usize,
    /// What `bodies` counts, in the plural, for messages: "cars", or for MuJoCo "car-steps' worth".
    pub bodies_are: &'static str,
    /// Values per trace point when recording (0 when not recording).
    pub trace_len: usize,
}

/// Where a planner would run: its memory limit and the longest control step allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Most bytes the planner may hold.
    pub max_bytes: u64,
    /// Longest estimated control step, in seconds.
    pub max_step_seconds: f64,
    /// Nanoseconds per car-step of a rollout (measured on this project's machine).
    pub ns_per_body_step: f64,
    /// Nanoseconds per multiply-add of proposal work (sampling, low-rank and dense factors).
    pub ns_per_flop: f64,
}

impl Limits {
    /// The CLI: 8 GiB, 10 s per step, native single-thread costs.
    pub const NATIVE: Limits =
        Limits { max_bytes: 8 << 30, max_step_seconds: 10.0, ns_per_body_step: 150.0, ns_per_flop: 1.0 };
    /// A browser tab's worker: 1 GiB, 10 s per step, wasm costs (about twice native).
    pub const BROWSER: Limits =
        Limits { max_bytes: 1 << 30, max_step_seconds: 10.0, ns_per_body_step: 300.0, ns_per_flop: 2.0 };
}

/// What one planner is estimated to cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resources {
    /// Bytes held by the planner (buffers, proposal, recording).
    pub bytes: f64,
    /// Rollout body-steps per control step: K·L·T·bodies.
    pub body_steps: f64,
    /// Proposal multiply-adds per control step (normals, low-rank or dense factor).
    pub flops: f64,
}

impl Resources {
    /// Estimated seconds per control step under `limits`' costs.
    pub fn step_seconds(&self, limits: &Limits) -> f64 {
        (self.body_steps * limits.ns_per_body_step + self.flops * limits.ns_per_flop) * 1e-9
    }
}

/// Estimates memory and work of a planner with `settings` on a world of `shape` (no allocation;
/// products are in f64 so absurd settings cannot overflow).
pub fn estimate(settings: &PlannerSettings, shape: &Shape) -> Resources {
    let k = settings.samples as f64;
    let l = settings.ais_iterations as f64;
    let t = settings.horizon as f64;
    let n = shape.action_dim as f64 * t;
    let adapts = settings.ais_iterations > 1;
    // Rank of a low-rank proposal, and whether a dense one is kept.
    let form = settings.method.info().covariance;
    let rank = match form {
        CovarianceForm::LowRankElites if adapts => settings.elites() as f64,
        CovarianceForm::LowRankSamples if adapts => k,
        CovarianceForm::Fixed
        | CovarianceForm::Dense
        | CovarianceForm::LowRankElites
        | CovarianceForm::LowRankSamples => 0.0,
    };
    let dense = form == CovarianceForm::Dense;
    let mut bytes = 2.0 * k * n * 8.0 + k * (8.0 + 8.0 + 4.0) + 4.0 * n * 8.0;
    bytes += 2.0 * rank * n * 8.0; // the vectors, and the strategy's copy while it builds them
    if dense {
        bytes += 3.5 * n * n * 8.0;
    }
    if shape.trace_len > 0 {
        // Traces, per-sample values, the controls, and the batch's proposal (mean, diagonal, the
        // low-rank vectors or the packed dense factor).
        let proposal = (2.0 * n + rank * n + if dense { n * (n + 1.0) / 2.0 } else { 0.0 }) * 8.0;
        let per_iteration = k * t * shape.trace_len as f64 * 4.0 + k * 41.0 + k * n * 8.0 + proposal;
        bytes += (l + 1.0) * per_iteration;
    }
    let body_steps = k * l * t * shape.bodies.max(1) as f64;
    let mut flops = k * l * n * 20.0; // a normal draw and the clamping, in multiply-add units
    flops += k * (l - 1.0) * n * rank;
    if dense {
        flops += k * l * n * n / 2.0 + (l - 1.0) * (n * n * n / 3.0 + k * n * n);
    }
    Resources { bytes, body_steps, flops }
}

/// Refuses `settings` whose estimate exceeds `limits`: the error names the parameter that most
/// exceeds its reference value (samples, horizon or ais_iterations) and quotes the estimate.
pub fn check(settings: &PlannerSettings, shape: &Shape, limits: &Limits) -> Result<Resources, SettingsError> {
    let r = estimate(settings, shape);
    let blame = |with_l: bool| {
        let mut cands = vec![("samples", settings.samples as f64 / 150.0), ("horizon", settings.horizon as f64 / 50.0)];
        if with_l {
            cands.push(("ais_iterations", settings.ais_iterations as f64 / 10.0));
        }
        cands.into_iter().fold(("samples", f64::MIN), |best, c| if c.1 > best.1 { c } else { best }).0
    };
    let value = |p: &str| match p {
        "horizon" => settings.horizon.to_string(),
        "ais_iterations" => settings.ais_iterations.to_string(),
        _ => settings.samples.to_string(),
    };
    if r.bytes > limits.max_bytes as f64 {
        let p = blame(false);
        return Err(SettingsError {
            parameter: p,
            value: format!("{} (the planner would hold ≈ {})", value(p), bytes_text(r.bytes)),
            allowed: format!(
                "settings that fit in {} (memory grows with samples K × horizon T × {} action channels{}): lower samples or horizon",
                bytes_text(limits.max_bytes as f64),
                shape.action_dim,
                if dense_proposal(settings) { ", and with (mT)² for CMA-ES" } else { "" }
            ),
        });
    }
    let seconds = r.step_seconds(limits);
    if seconds > limits.max_step_seconds {
        let p = blame(true);
        return Err(SettingsError {
            parameter: p,
            value: format!("{} (one control step would take ≈ {:.1} s)", value(p), seconds),
            allowed: format!(
                "settings that plan a step in about {} s or less (work grows with K × L × T{}{}): lower samples, ais_iterations or horizon",
                limits.max_step_seconds,
                if shape.bodies > 1 { format!(" × {} {}", shape.bodies, shape.bodies_are) } else { String::new() },
                match settings.method.info().covariance {
                    CovarianceForm::Dense => " and (mT)² for CMA-ES",
                    CovarianceForm::LowRankElites | CovarianceForm::LowRankSamples if settings.ais_iterations > 1 => {
                        " and K × mT × rank for the adapted proposal"
                    }
                    CovarianceForm::Fixed | CovarianceForm::LowRankElites | CovarianceForm::LowRankSamples => "",
                }
            ),
        });
    }
    Ok(r)
}

fn dense_proposal(settings: &PlannerSettings) -> bool {
    settings.method.info().covariance == CovarianceForm::Dense
}

/// Bytes as a short human text (KiB, MiB, GiB).
pub fn bytes_text(bytes: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{v:.0} {}", UNITS[u])
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}
