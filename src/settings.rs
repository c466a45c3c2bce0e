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

/// What the samples an AIS step chose are, so the page and the reports name them rightly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Chosen {
    /// Nothing is chosen: one batch (MPPI).
    Nothing,
    /// The best round(K · elite fraction) samples (CE, CMA-ES).
    Elites,
    /// Samples drawn again in proportion to their λ_ais weights (PMC; a sample may be drawn twice).
    Resampled,
    /// Every sample, weighted by exp(−S/λ_ais): those with weight > 0 moved the proposal (μ-AIS, μΣ-AIS).
    Weighted,
}

/// The form of a method's proposal covariance after an AIS update.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CovarianceForm {
    /// Σ stays the fixed diagonal Σ = diag(σ²) (MPPI, μ-AIS).
    Fixed,
    /// diag(σ²)·ε + a sum of K outer products (μΣ-AIS, PMC): rank K.
    LowRankSamples,
    /// Shrunk towards the diagonal plus round(K · elite fraction) outer products (CE).
    LowRankElites,
    /// A dense mT × mT matrix (CMA-ES).
    Dense,
}

/// One method's row of the core's table ([`METHODS`]): its names, what it adapts and which
/// settings apply to it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MethodInfo {
    /// The method.
    pub method: Method,
    /// Short name on the command line and in URLs (`mppi`, `mu`, `mu-sigma`, `pmc`, `ce`, `cma`).
    pub name: &'static str,
    /// Display name in the paper's notation (`MPOPI CE`).
    pub label: &'static str,
    /// The paper's column label (`CE`, `μ-AIS`).
    pub short: &'static str,
    /// What its AIS update does, in one sentence.
    pub about: &'static str,
    /// What the samples its AIS step chose are.
    pub chosen: Chosen,
    /// The form of its adapted covariance.
    pub covariance: CovarianceForm,
    /// The [`PARAMS`] that apply to it, by name.
    pub params: &'static [&'static str],
}

const ALL_METHODS_PARAMS: [&str; 6] = ["samples", "horizon", "lambda", "alpha", "action_std", "max_rollouts"];

/// Every method, in the order the CLI, the page and the paper list them.
pub const METHODS: [MethodInfo; 6] = [
    MethodInfo {
        method: Method::Mppi,
        name: "mppi",
        label: "MPPI",
        short: "MPPI",
        about: "one batch of K samples around U, averaged with weights exp(−S/λ); nothing adapts",
        chosen: Chosen::Nothing,
        covariance: CovarianceForm::Fixed,
        params: &ALL_METHODS_PARAMS,
    },
    MethodInfo {
        method: Method::Mu,
        name: "mu",
        label: "MPOPI μ-AIS",
        short: "μ-AIS",
        about: "moves the proposal's mean to the λ_ais-weighted mean of each batch; Σ stays fixed",
        chosen: Chosen::Weighted,
        covariance: CovarianceForm::Fixed,
        params: &["samples", "ais_iterations", "horizon", "lambda", "lambda_ais", "alpha", "action_std", "max_rollouts"],
    },
    MethodInfo {
        method: Method::MuSigma,
        name: "mu-sigma",
        label: "MPOPI μΣ-AIS",
        short: "μΣ-AIS",
        about: "moves the mean and refits Σ to the λ_ais-weighted mean and covariance of each batch",
        chosen: Chosen::Weighted,
        covariance: CovarianceForm::LowRankSamples,
        params: &["samples", "ais_iterations", "horizon", "lambda", "lambda_ais", "alpha", "action_std", "max_rollouts"],
    },
    MethodInfo {
        method: Method::Pmc,
        name: "pmc",
        label: "MPOPI PMC",
        short: "PMC",
        about: "draws K samples again in proportion to their λ_ais weights and fits the mean and Σ to them",
        chosen: Chosen::Resampled,
        covariance: CovarianceForm::LowRankSamples,
        params: &["samples", "ais_iterations", "horizon", "lambda", "lambda_ais", "alpha", "action_std", "max_rollouts"],
    },
    MethodInfo {
        method: Method::Ce,
        name: "ce",
        label: "MPOPI CE",
        short: "CE",
        about: "refits the mean and Σ to the best elite fraction of each batch, Σ with a shrinkage estimator fit for few samples",
        chosen: Chosen::Elites,
        covariance: CovarianceForm::LowRankElites,
        params: &[
            "samples",
            "ais_iterations",
            "horizon",
            "lambda",
            "alpha",
            "action_std",
            "elite_fraction",
            "cov_estimator",
            "max_rollouts",
        ],
    },
    MethodInfo {
        method: Method::Cma,
        name: "cma",
        label: "MPOPI CMA-ES",
        short: "CMA-ES",
        about: "CMA-ES from the elites: a dense covariance and a step size that adapt, restarted every control step",
        chosen: Chosen::Elites,
        covariance: CovarianceForm::Dense,
        params: &[
            "samples",
            "ais_iterations",
            "horizon",
            "lambda",
            "alpha",
            "action_std",
            "elite_fraction",
            "cma_sigma",
            "max_rollouts",
        ],
    },
];

/// What a parameter's value is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParamKind {
    /// A whole number.
    Whole,
    /// A real number.
    Number,
    /// One number per action channel (or fewer that repeat; see the world's layout).
    Numbers,
    /// One of `choices`.
    Choice,
}

/// One planner parameter's row of the core's table ([`PARAMS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ParamInfo {
    /// The [`PlannerSettings`] field (`lambda`).
    pub name: &'static str,
    /// Its symbol in the paper (`λ`; "" when it has none).
    pub symbol: &'static str,
    /// What it is, in a few words.
    pub label: &'static str,
    /// What it does, in one sentence (the CLI's help and the page's tooltip).
    pub help: &'static str,
    /// The `mpopi run` flag; without its `--`, the key of a sweep spec's cell.
    pub flag: &'static str,
    /// What its value is.
    pub kind: ParamKind,
    /// The allowed values in words (what [`PlannerSettings::validate`] checks).
    pub range: &'static str,
    /// The choices of a [`ParamKind::Choice`].
    pub choices: &'static [&'static str],
    /// Whether a run may change it mid-race (`STEP:set:FIELD=VALUE`, see [`crate::disturb`]).
    pub live: bool,
}

/// Every planner parameter, in the order the page's form and the CLI's help list them: the one
/// table the settings' fields, `STEP:set:`, sweep cells and `mpopi run` follow (tests/params.rs).
pub const PARAMS: [ParamInfo; 12] = [
    ParamInfo {
        name: "method",
        symbol: "",
        label: "planner",
        help: "MPPI draws one batch of K samples; MPOPI draws L batches and adapts the proposal in between",
        flag: "--planner",
        kind: ParamKind::Choice,
        range: "one of: mppi, mu, mu-sigma, pmc, ce, cma",
        choices: &["mppi", "mu", "mu-sigma", "pmc", "ce", "cma"],
        live: true,
    },
    ParamInfo {
        name: "samples",
        symbol: "K",
        label: "samples per batch",
        help: "sampled control sequences rolled out per batch",
        flag: "--samples",
        kind: ParamKind::Whole,
        range: "1 to 100000",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "ais_iterations",
        symbol: "L",
        label: "AIS iterations",
        help: "batches per control step; L − 1 proposal updates run between them (MPPI is L = 1)",
        flag: "--iterations",
        kind: ParamKind::Whole,
        range: "1 to 1000 (exactly 1 for MPPI)",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "horizon",
        symbol: "T",
        label: "horizon",
        help: "control steps planned ahead",
        flag: "--horizon",
        kind: ParamKind::Whole,
        range: "1 to 1000",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "lambda",
        symbol: "λ",
        label: "temperature",
        help: "final weights w ∝ exp(−S/λ): a small λ trusts only the best few samples",
        flag: "--lambda",
        kind: ParamKind::Number,
        range: "a finite number > 0",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "lambda_ais",
        symbol: "λ_ais",
        label: "AIS temperature",
        help: "temperature of the weights inside the μ-AIS, μΣ-AIS and PMC updates",
        flag: "--lambda-ais",
        kind: ParamKind::Number,
        range: "a finite number > 0",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "alpha",
        symbol: "α",
        label: "control-cost decoupling",
        help: "in [0, 1]; the control cost is weighted by λ(1 − α); the paper uses 1 (none)",
        flag: "--alpha",
        kind: ParamKind::Number,
        range: "a number in [0, 1]",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "action_std",
        symbol: "σ",
        label: "action noise",
        help: "standard deviation of the sampling noise of each action channel per time step",
        flag: "--sigma",
        kind: ParamKind::Numbers,
        range: "finite numbers > 0: 1 value, one per channel, or (car racing) one per car's pair",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "elite_fraction",
        symbol: "",
        label: "elite fraction",
        help: "CE and CMA-ES refit the proposal to this best share of the K samples",
        flag: "--elite-fraction",
        kind: ParamKind::Number,
        range: "a number in (0, 1] that keeps at least 2 elites",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "cov_estimator",
        symbol: "",
        label: "CE covariance",
        help: "how CE fits Σ′ to its elites: mle (the sample covariance) or a shrinkage estimator, steadier with few elites: lw (Ledoit–Wolf), ss (Schäfer–Strimmer), rblw (Rao–Blackwell Ledoit–Wolf), oas (oracle approximating shrinkage)",
        flag: "--cov-estimator",
        kind: ParamKind::Choice,
        range: "one of: mle, lw, ss, rblw, oas",
        choices: &["mle", "lw", "ss", "rblw", "oas"],
        live: true,
    },
    ParamInfo {
        name: "cma_sigma",
        symbol: "σ₀",
        label: "CMA step size",
        help: "initial CMA-ES step size, reset at every control step",
        flag: "--cma-sigma",
        kind: ParamKind::Number,
        range: "a finite number > 0",
        choices: &[],
        live: true,
    },
    ParamInfo {
        name: "max_rollouts",
        symbol: "",
        label: "rollout budget",
        help: "anytime budget: stop the AIS iterations once this many rollouts are used",
        flag: "--max-rollouts",
        kind: ParamKind::Whole,
        range: "at least K",
        choices: &[],
        live: false,
    },
];

/// The row of parameter `name`, if it is one.
pub fn param(name: &str) -> Option<&'static ParamInfo> {
    PARAMS.iter().find(|p| p.name == name)
}

impl Method {
    /// Every method, in the order the CLI and the page list them.
    pub const ALL: [Method; 6] = [Method::Mppi, Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma];

    /// This method's row of [`METHODS`].
    pub fn info(self) -> &'static MethodInfo {
        &METHODS[self as usize]
    }

    /// Short name used on the command line and in URLs (`mppi`, `mu`, `mu-sigma`, `pmc`, `ce`, `cma`).
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Display name in the paper's notation.
    pub fn label(self) -> &'static str {
        self.info().label
    }

    /// Whether parameter `name` applies to this method.
    pub fn uses(self, name: &str) -> bool {
        self.info().params.contains(&name)
    }

    /// Parses a short name; the error lists the allowed names.
    pub fn parse(name: &str) -> Result<Method, String> {
        Method::ALL.iter().copied().find(|m| m.name() == name).ok_or_else(|| {
            format!("unknown planner '{}' (expected one of: {})", crate::message::shown(name), Method::names())
        })
    }

    /// The short names of every method, comma separated, as error messages list them.
    pub fn names() -> String {
        Method::ALL.map(Method::name).join(", ")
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

    /// The 2-D lesson's settings ([`crate::env::valley`]): one hop (T = 1), σ = 1 m per axis;
    /// MPPI K = 200, MPOPI K = 40, L = 5 (the same 200 rollouts per step). λ = λ_ais = 1, from
    /// the `lesson-lambda` sweep: λ = 1 is the grid's common λ at which the worse of MPPI 200 and
    /// μ-AIS 40×5 is nearest its own best (both within 3.4 %), and λ_ais = 1 is μ-AIS's best.
    pub fn valley(method: Method) -> PlannerSettings {
        PlannerSettings {
            method,
            horizon: 1,
            samples: if method == Method::Mppi { 200 } else { 40 },
            ais_iterations: if method == Method::Mppi { 1 } else { 5 },
            lambda: 1.0,
            alpha: 1.0,
            action_std: vec![1.0, 1.0],
            lambda_ais: 1.0,
            elite_fraction: 0.2,
            cov_estimator: CovEstimator::Mle,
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
            return err("alpha", number_text(self.alpha), "a number in [0, 1]");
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
                    value: format!("{} (channel {i})", number_text(s)),
                    allowed: "a finite number > 0 (the proposal covariance Σ must be positive definite)".into(),
                });
            }
        }
        let adapts = self.ais_iterations > 1;
        match self.method {
            Method::Mu | Method::MuSigma | Method::Pmc => positive_finite("lambda_ais", self.lambda_ais)?,
            Method::Ce | Method::Cma => {
                if !self.elite_fraction.is_finite() || self.elite_fraction <= 0.0 || self.elite_fraction > 1.0 {
                    return err("elite_fraction", number_text(self.elite_fraction), "a number in (0, 1]");
                }
                if adapts && self.elites() < 2 {
                    return err(
                        "elite_fraction",
                        format!(
                            "{} ({} elites of {} samples)",
                            number_text(self.elite_fraction),
                            self.elites(),
                            self.samples
                        ),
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

/// A number as an error message echoes it: in exponent form when very large or small, so that
/// 1e300 reads "1e300", not its 301 digits.
pub fn number_text(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn positive_finite(parameter: &'static str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SettingsError { parameter, value: number_text(v), allowed: "a finite number > 0".into() })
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
