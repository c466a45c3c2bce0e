//! Planner settings: one plain struct with the reference's defaults, validated on construction.
//!
//! Every invalid value is rejected with a [`SettingsError`] whose message names the parameter,
//! the value and the allowed range, so the CLI and the page can show it to a learner as is.

use crate::covariance::CovEstimator;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which update of the proposal runs between the L batches of one control step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Plain MPPI: one batch of K samples (L must be 1).
    Mppi,
    /// μ-AIS: moves the mean to the λ_ais-weighted mean of the samples.
    Mu,
    /// μΣ-AIS: weighted mean and weighted covariance with λ_ais.
    MuSigma,
    /// Population Monte Carlo: multinomial resampling by the λ_ais weights.
    Pmc,
    /// Cross-entropy: mean and estimated covariance of the elite samples.
    Ce,
    /// CMA-ES, re-initialised every control step.
    Cma,
}

impl Method {
    /// Every method, in the order the CLI and the page list them.
    pub const ALL: [Method; 6] = [Method::Mppi, Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma];

    /// Short name used on the command line and in URLs (`mppi`, `mu`, `mu-sigma`, `pmc`, `ce`, `cma`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Mppi => "mppi",
            Method::Mu => "mu",
            Method::MuSigma => "mu-sigma",
            Method::Pmc => "pmc",
            Method::Ce => "ce",
            Method::Cma => "cma",
        }
    }

    /// Display name in the paper's notation.
    pub fn label(self) -> &'static str {
        match self {
            Method::Mppi => "MPPI",
            Method::Mu => "MPOPI μ-AIS",
            Method::MuSigma => "MPOPI μΣ-AIS",
            Method::Pmc => "MPOPI PMC",
            Method::Ce => "MPOPI CE",
            Method::Cma => "MPOPI CMA-ES",
        }
    }

    /// Parses a short name; the error lists the allowed names.
    pub fn parse(name: &str) -> Result<Method, String> {
        Method::ALL
            .iter()
            .copied()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("unknown planner '{name}' (expected one of: mppi, mu, mu-sigma, pmc, ce, cma)"))
    }
}

/// All settings of one planner. Fields a method does not use are ignored by it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlannerSettings {
    /// The AIS strategy (or plain MPPI).
    pub method: Method,
    /// T: control steps in the planned sequence (car 50, MountainCar 15).
    pub horizon: usize,
    /// K: sampled control sequences per batch.
    pub samples: usize,
    /// L: batches per control step; L − 1 AIS updates run between them. L = 1 is MPPI.
    pub ais_iterations: usize,
    /// λ: temperature of the final weights w ∝ exp(−(S − ρ)/λ) (car 10, MountainCar 0.1).
    pub lambda: f64,
    /// α ∈ [0, 1]: control-cost decoupling; the control term is weighted by γ = λ(1 − α). 1 removes it.
    pub alpha: f64,
    /// Standard deviation of each action channel per time step (car per car: 0.25, 0.316).
    pub action_std: Vec<f64>,
    /// λ_ais: temperature of the AIS weights of μ-AIS, μΣ-AIS and PMC (car 20, MountainCar 0.1).
    pub lambda_ais: f64,
    /// Fraction of the K samples kept as elites by CE and CMA-ES (reference: 0.2).
    pub elite_fraction: f64,
    /// Covariance estimator CE fits to its elites.
    pub cov_estimator: CovEstimator,
    /// σ₀: initial CMA-ES step size, reset every control step.
    pub cma_sigma: f64,
    /// Anytime budget: stop the AIS iterations once this many rollouts are used (None: all L).
    pub max_rollouts: Option<usize>,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings::car_racing(Method::Ce, 1)
    }
}

impl PlannerSettings {
    /// The reference's MountainCar settings: T = 15, λ = λ_ais = 0.1, σ = √1.5, K = 20, L = 5.
    pub fn mountain_car(method: Method) -> PlannerSettings {
        PlannerSettings {
            method,
            horizon: 15,
            samples: 20,
            ais_iterations: if method == Method::Mppi { 1 } else { 5 },
            lambda: 0.1,
            alpha: 1.0,
            action_std: vec![libm::sqrt(1.5)],
            lambda_ais: 0.1,
            elite_fraction: 0.2,
            cov_estimator: CovEstimator::Mle,
            cma_sigma: 0.5,
            max_rollouts: None,
        }
    }

    /// The reference's car-racing settings for `cars` cars: T = 50, λ = 10, λ_ais = 20,
    /// std (0.25, 0.316) per car, CE with Schäfer–Strimmer, K = 150, L = 10 (MPPI: L = 1).
    pub fn car_racing(method: Method, cars: usize) -> PlannerSettings {
        let mut action_std = Vec::with_capacity(2 * cars);
        for _ in 0..cars {
            action_std.push(0.25);
            action_std.push(libm::sqrt(0.1));
        }
        PlannerSettings {
            method,
            horizon: 50,
            samples: 150,
            ais_iterations: if method == Method::Mppi { 1 } else { 10 },
            lambda: 10.0,
            alpha: 1.0,
            action_std,
            lambda_ais: 20.0,
            elite_fraction: 0.2,
            cov_estimator: CovEstimator::Ss,
            cma_sigma: 0.5,
            max_rollouts: None,
        }
    }

    /// The paper's MuJoCo settings (Table II) for a robot with `action_dim` motors: T = 50,
    /// λ = 1, α = 1, Σ = 0.25·I per step (std 0.5), CE with Schäfer–Strimmer and elite fraction
    /// 0.2; MPPI K = 250, MPOPI K = 50, L = 5 (the smallest budget).
    pub fn mujoco(method: Method, action_dim: usize) -> PlannerSettings {
        PlannerSettings {
            method,
            horizon: 50,
            samples: if method == Method::Mppi { 250 } else { 50 },
            ais_iterations: if method == Method::Mppi { 1 } else { 5 },
            lambda: 1.0,
            alpha: 1.0,
            action_std: vec![0.5; action_dim],
            lambda_ais: 20.0,
            elite_fraction: 0.2,
            cov_estimator: CovEstimator::Ss,
            cma_sigma: 0.5,
            max_rollouts: None,
        }
    }

    /// Number of elites CE and CMA-ES keep: round(K · elite_fraction), as the reference.
    pub fn elites(&self) -> usize {
        libm::round(self.samples as f64 * self.elite_fraction) as usize
    }

    /// Effective samples K·L: the rollout budget of one control step.
    pub fn effective_samples(&self) -> usize {
        self.samples * self.ais_iterations
    }

    /// Checks every value against its allowed range for an environment with `action_dim` channels.
    pub fn validate(&self, action_dim: usize) -> Result<(), SettingsError> {
        let err = |parameter: &'static str, value: String, allowed: &str| {
            Err(SettingsError { parameter, value, allowed: allowed.to_string() })
        };
        if self.horizon == 0 {
            return err("horizon", "0".into(), "a whole number ≥ 1 (control steps planned ahead)");
        }
        if self.horizon > 1000 {
            return err("horizon", self.horizon.to_string(), "at most 1000");
        }
        if self.samples == 0 {
            return err("samples", "0".into(), "a whole number ≥ 1 (sampled sequences per batch)");
        }
        if self.samples > 100_000 {
            return err("samples", self.samples.to_string(), "at most 100000");
        }
        if self.ais_iterations == 0 {
            return err("ais_iterations", "0".into(), "a whole number ≥ 1 (L = 1 is plain MPPI)");
        }
        if self.ais_iterations > 1000 {
            return err("ais_iterations", self.ais_iterations.to_string(), "at most 1000");
        }
        if self.method == Method::Mppi && self.ais_iterations != 1 {
            return err(
                "ais_iterations",
                self.ais_iterations.to_string(),
                "exactly 1 for MPPI (give MPPI its budget through samples = K·L)",
            );
        }
        positive_finite("lambda", self.lambda)?;
        if !self.alpha.is_finite() || !(0.0..=1.0).contains(&self.alpha) {
            return err("alpha", self.alpha.to_string(), "a number in [0, 1]");
        }
        if self.action_std.len() != action_dim {
            return err(
                "action_std",
                format!("{} values", self.action_std.len()),
                &format!("one standard deviation per action channel: {action_dim} values for this environment"),
            );
        }
        for (i, &s) in self.action_std.iter().enumerate() {
            if !s.is_finite() || s <= 0.0 {
                return Err(SettingsError {
                    parameter: "action_std",
                    value: format!("{s} (channel {i})"),
                    allowed: "a finite number > 0 (the proposal covariance Σ must be positive definite)".into(),
                });
            }
        }
        let adapts = self.ais_iterations > 1;
        match self.method {
            Method::Mu | Method::MuSigma | Method::Pmc => positive_finite("lambda_ais", self.lambda_ais)?,
            Method::Ce | Method::Cma => {
                if !self.elite_fraction.is_finite() || self.elite_fraction <= 0.0 || self.elite_fraction > 1.0 {
                    return err("elite_fraction", self.elite_fraction.to_string(), "a number in (0, 1]");
                }
                if adapts && self.elites() < 2 {
                    return err(
                        "elite_fraction",
                        format!("{} ({} elites of {} samples)", self.elite_fraction, self.elites(), self.samples),
                        "a fraction that keeps at least 2 elites, round(K · fraction) ≥ 2, to fit a covariance",
                    );
                }
                if self.method == Method::Cma {
                    positive_finite("cma_sigma", self.cma_sigma)?;
                }
            }
            Method::Mppi => {}
        }
        if self.method == Method::Pmc && adapts && self.samples < 2 {
            return err("samples", self.samples.to_string(), "at least 2 for PMC (its covariance divides by K − 1)");
        }
        if let Some(b) = self.max_rollouts {
            if b < self.samples {
                return err(
                    "max_rollouts",
                    b.to_string(),
                    &format!("at least one batch: ≥ samples = {}", self.samples),
                );
            }
        }
        Ok(())
    }
}

fn positive_finite(parameter: &'static str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SettingsError { parameter, value: v.to_string(), allowed: "a finite number > 0".into() })
    }
}

/// A rejected setting: which parameter, the value given, and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingsError {
    /// The parameter's name as in [`PlannerSettings`] (e.g. `samples`).
    pub parameter: &'static str,
    /// The value that was given.
    pub value: String,
    /// The allowed range, in words.
    pub allowed: String,
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid {}: got {}, expected {}", self.parameter, self.value, self.allowed)
    }
}

impl std::error::Error for SettingsError {}
