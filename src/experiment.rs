//! Experiments: seeded closed-loop trials and their summaries (mean ± 1.96·SE, median with its
//! distribution-free 95 % interval), shared by the CLI and the page.
//!
//! Trial `i` of a run with seed `s` uses seed `s + i` (as the reference) for both the
//! environment's start and the planner's noise (different [`crate::random`] domains), so results
//! do not depend on how many threads run the trials.

use crate::disturb::Schedule;
use crate::env::{Environment, Metric};
pub use crate::episode::Digest;
use crate::episode::Episode;
use crate::settings::{PlannerSettings, SettingsError};
use serde::Serialize;

/// The outcome of one closed-loop episode.
#[derive(Clone, Debug, Serialize)]
pub struct TrialResult {
    /// Index of the trial within its run (0-based).
    pub trial: usize,
    /// The trial's own seed (run seed + trial index).
    pub seed: u64,
    /// Short planner name (`mppi`, `ce`, ...).
    pub planner: &'static str,
    /// Sum of the rewards of all real steps.
    pub total_reward: f64,
    /// Control steps executed.
    pub steps: usize,
    /// Total reward divided by steps.
    pub reward_per_step: f64,
    /// The environment's success criterion (goal reached; two clean laps).
    pub success: bool,
    /// Environment-specific outcomes (see each environment's `metrics`).
    pub metrics: Vec<Metric>,
    /// FNV-1a digest of every action and reward bit pattern: equal digests mean equal runs.
    pub digest: u64,
}

/// The seed of trial `trial` in a run seeded with `seed`.
pub fn trial_seed(seed: u64, trial: usize) -> u64 {
    seed.wrapping_add(trial as u64)
}

/// Runs one episode of `env` (reset from the trial's seed) under a planner with `settings`.
pub fn run_trial<E: Environment>(
    env: &E,
    settings: &PlannerSettings,
    seed: u64,
    trial: usize,
) -> Result<TrialResult, SettingsError> {
    run_trial_disturbed(env, settings, seed, trial, &Schedule::none())
}

/// [`run_trial`] with the pushes, parameter changes and nominal plans of `schedule` applied
/// before planning their control steps (a change continues the planner from its state:
/// [`Planner::continued`](crate::Planner::continued)).
pub fn run_trial_disturbed<E: Environment>(
    env: &E,
    settings: &PlannerSettings,
    seed: u64,
    trial: usize,
    schedule: &Schedule,
) -> Result<TrialResult, SettingsError> {
    let seed_i = trial_seed(seed, trial);
    let mut run = Episode::new(env, settings.clone(), seed_i, schedule.clone())?;
    while !run.env.done() {
        run.step()?;
    }
    let (total, steps, env) = (run.total_reward, run.steps, &run.env);
    Ok(TrialResult {
        trial,
        seed: seed_i,
        planner: settings.method.name(),
        total_reward: total,
        steps,
        reward_per_step: if steps > 0 { total / steps as f64 } else { 0.0 },
        success: env.success(),
        metrics: env.metrics(),
        digest: run.digest.value(),
    })
}

/// Runs `trials` episodes on a pool of `threads` threads (natively; wasm has none and runs them
/// one after another). Trials and the sample chunks inside each control step share the pool, so
/// one trial uses every thread too. Results are in trial order and independent of `threads`.
pub fn run_trials<E: Environment>(
    env: &E,
    settings: &PlannerSettings,
    seed: u64,
    trials: usize,
    threads: usize,
) -> Result<Vec<TrialResult>, SettingsError> {
    settings.validate(env.action_dim())?;
    let run = |i| run_trial(env, settings, seed, i);
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        with_threads(threads, || (0..trials).into_par_iter().map(run).collect())
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = threads;
        (0..trials).map(run).collect()
    }
}

/// Runs `work` inside a rayon pool of `threads` threads (at least 1), so every parallel step
/// inside it (trials, sample chunks) uses that many. On wasm, which has no threads, it just runs.
pub fn with_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let pool =
            rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build().expect("a thread pool can be built");
        pool.install(work)
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = threads;
        work()
    }
}

/// Summary statistics of one metric over trials.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Stats {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1; 0 for n = 1).
    pub std: f64,
    /// Lower end of mean ± 1.96·std/√n.
    pub ci95_low: f64,
    /// Upper end of mean ± 1.96·std/√n.
    pub ci95_high: f64,
    /// Median.
    pub median: f64,
    /// Lower end of the distribution-free 95 % interval of the median (an order statistic).
    pub median_ci95_low: f64,
    /// Upper end of that interval.
    pub median_ci95_high: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Stats {
    /// Statistics of `values` (non-finite values dropped); None when nothing is left.
    pub fn of(values: &[f64]) -> Option<Stats> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let nf = n as f64;
        let mean = v.iter().sum::<f64>() / nf;
        let std =
            if n > 1 { (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (nf - 1.0)).sqrt() } else { 0.0 };
        let half = 1.96 * std / nf.sqrt();
        let median = if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) };
        let (lo, hi) = median_ci_ranks(n);
        Some(Stats {
            n,
            mean,
            std,
            ci95_low: mean - half,
            ci95_high: mean + half,
            median,
            median_ci95_low: v[lo - 1],
            median_ci95_high: v[hi - 1],
            min: v[0],
            max: v[n - 1],
        })
    }
}

/// 1-based ranks (j, k) of the distribution-free 95 % median interval for n sorted values:
/// ceil(nq ∓ 1.96·√(nq(1−q))) with q = 1/2, clipped to [1, n] (facts §5.7).
pub fn median_ci_ranks(n: usize) -> (usize, usize) {
    let nf = n as f64;
    let spread = 1.96 * (nf * 0.25).sqrt();
    let clip = |x: f64| (libm::ceil(x) as i64).clamp(1, n as i64) as usize;
    (clip(nf * 0.5 - spread), clip(nf * 0.5 + spread))
}

/// The summary of a run: success rate and statistics of every numeric outcome.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Number of trials.
    pub trials: usize,
    /// Fraction of trials that succeeded.
    pub success_rate: f64,
    /// (name, statistics) of total_reward, steps, reward_per_step and each environment metric.
    pub metrics: Vec<(String, Stats)>,
}

impl Summary {
    /// Summarises trial results (all from the same environment kind).
    pub fn of(results: &[TrialResult]) -> Summary {
        let mut names: Vec<&str> = vec!["total_reward", "steps", "reward_per_step"];
        if let Some(first) = results.first() {
            names.extend(first.metrics.iter().map(|m| m.name));
        }
        let metrics = names
            .iter()
            .filter_map(|&name| {
                let values: Vec<f64> = results.iter().filter_map(|r| r.value(name)).collect();
                Stats::of(&values).map(|s| (name.to_string(), s))
            })
            .collect();
        let successes = results.iter().filter(|r| r.success).count();
        Summary {
            trials: results.len(),
            success_rate: if results.is_empty() { 0.0 } else { successes as f64 / results.len() as f64 },
            metrics,
        }
    }

    /// The statistics of one named metric.
    pub fn get(&self, name: &str) -> Option<&Stats> {
        self.metrics.iter().find(|(n, _)| n == name).map(|(_, s)| s)
    }
}

impl TrialResult {
    /// The value of a named outcome: a built-in one or an environment metric.
    pub fn value(&self, name: &str) -> Option<f64> {
        match name {
            "total_reward" => Some(self.total_reward),
            "steps" => Some(self.steps as f64),
            "reward_per_step" => Some(self.reward_per_step),
            _ => self.metrics.iter().find(|m| m.name == name).and_then(|m| m.value),
        }
    }
}
