//! Adaptive importance sampling (AIS): the one step in which the MPOPI variants differ.
//!
//! A strategy sees the batch just rolled out (noise ε_k relative to the proposal mean U′, and
//! costs S_k) and updates the proposal N(U′, Σ′) for the next batch. Everything else (sampling,
//! rollouts, the final weighted average, the shift) is shared in [`crate::planner`].

mod ce;
mod cma;
mod mu;
mod mu_sigma;
mod pmc;
mod proposal;

pub use ce::CrossEntropy;
pub use cma::{rank_mu_update, Cma, CmaConstants};
pub use mu::MeanAis;
pub use mu_sigma::MeanCovAis;
pub use pmc::PopulationMonteCarlo;
pub use proposal::{cholesky_in_place, Proposal};

use crate::settings::{Method, PlannerSettings};
use rand_chacha::ChaCha8Rng;

/// Regularisation added to every adapted covariance (the reference's `10e-9 * I`).
pub const COV_JITTER: f64 = 1e-8;

/// CE and CMA-ES stop iterating once consecutive sorted elite costs differ by less than this.
pub const ELITE_AGREEMENT: f64 = 0.01;

/// One batch of K rolled-out samples: noise rows ε_k (K × mT, row-major) and their costs S_k.
pub struct Batch<'a> {
    /// ε_k stacked row by row, relative to the mean the batch was drawn around.
    pub noise: &'a [f64],
    /// S_k: trajectory cost of each sample (may be non-finite).
    pub costs: &'a [f64],
    /// mT: length of one control sequence.
    pub dim: usize,
}

impl Batch<'_> {
    /// Number of samples K.
    pub fn len(&self) -> usize {
        self.costs.len()
    }

    /// Whether the batch holds no samples.
    pub fn is_empty(&self) -> bool {
        self.costs.is_empty()
    }

    /// ε_k, the noise of sample `k`.
    pub fn sample(&self, k: usize) -> &[f64] {
        &self.noise[k * self.dim..(k + 1) * self.dim]
    }
}

/// Whether the AIS loop goes on after an update.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// The proposal was updated; draw the next batch from it.
    Continue,
    /// Stop iterating: the batch just seen becomes the final batch (early stop or no usable update).
    Stop,
}

/// One AIS method: its update of the proposal (U′, Σ′) from one batch.
pub trait Ais: Send {
    /// Prepares a control step: resets per-step state and may replace the first proposal
    /// (CMA-ES draws from σ₀²Σ when L > 1). `iterations` is L.
    fn begin(&mut self, _proposal: &mut Proposal, _iterations: usize) {}

    /// Updates the proposal from the batch of AIS iteration `iteration` (0-based, < L − 1) and
    /// counts in `selected` how often each sample was chosen (elite or resampled).
    fn update(
        &mut self,
        proposal: &mut Proposal,
        batch: &Batch,
        iteration: usize,
        selected: &mut [u32],
        rng: &mut ChaCha8Rng,
    ) -> Flow;
}

/// Builds the strategy of `settings.method` for sequences of length `dim`; None for plain MPPI.
pub fn strategy(settings: &PlannerSettings, base_variances: &[f64]) -> Option<Box<dyn Ais>> {
    match settings.method {
        Method::Mppi => None,
        Method::Mu => Some(Box::new(MeanAis::new(settings.lambda_ais))),
        Method::MuSigma => Some(Box::new(MeanCovAis::new(settings.lambda_ais))),
        Method::Pmc => Some(Box::new(PopulationMonteCarlo::new(settings.lambda_ais))),
        Method::Ce => Some(Box::new(CrossEntropy::new(settings.elites(), settings.cov_estimator))),
        Method::Cma => {
            Some(Box::new(Cma::new(settings.samples, settings.elites(), settings.cma_sigma, base_variances)))
        }
    }
}

/// Information-theoretic weights w_k = exp(−(S_k − ρ)/λ)/η with ρ = min S. Non-finite costs get
/// weight 0. Returns false (and all zeros) when no cost is finite.
pub fn softmax_weights(costs: &[f64], lambda: f64, weights: &mut [f64]) -> bool {
    let rho = costs.iter().copied().filter(|c| c.is_finite()).fold(f64::INFINITY, f64::min);
    if !rho.is_finite() {
        weights.iter_mut().for_each(|w| *w = 0.0);
        return false;
    }
    let mut eta = 0.0;
    for (w, &c) in weights.iter_mut().zip(costs) {
        *w = if c.is_finite() { libm::exp(-(c - rho) / lambda) } else { 0.0 };
        eta += *w;
    }
    // eta ≥ 1 because the minimum contributes exp(0) = 1.
    weights.iter_mut().for_each(|w| *w /= eta);
    true
}

/// The λ_ais weights of μ-AIS and μΣ-AIS: fills `weights` and marks every sample with non-zero
/// weight in `selected`. False when no cost is finite.
pub fn ais_weights(batch: &Batch, lambda_ais: f64, weights: &mut Vec<f64>, selected: &mut [u32]) -> bool {
    weights.resize(batch.len(), 0.0);
    if !softmax_weights(batch.costs, lambda_ais, weights) {
        return false;
    }
    for (s, &w) in selected.iter_mut().zip(weights.iter()) {
        *s += u32::from(w > 0.0);
    }
    true
}

/// Effective sample size 1/Σw² of normalised weights, in [1, K].
pub fn effective_sample_size(weights: &[f64]) -> f64 {
    let s: f64 = weights.iter().map(|w| w * w).sum();
    if s > 0.0 {
        1.0 / s
    } else {
        0.0
    }
}

/// Indices of the samples sorted by cost, best first; non-finite costs sort last. Stable.
pub fn rank_by_cost(costs: &[f64], order: &mut Vec<usize>) {
    let key = |c: f64| if c.is_finite() { c } else { f64::INFINITY };
    order.clear();
    order.extend(0..costs.len());
    order.sort_by(|&a, &b| key(costs[a]).total_cmp(&key(costs[b])));
}

/// The CE/CMA early-stop test: the elites' sorted costs all agree within [`ELITE_AGREEMENT`].
pub fn elites_agree(costs: &[f64], order: &[usize], elites: usize) -> bool {
    let e = &order[..elites.min(order.len())];
    e.windows(2).all(|p| (costs[p[1]] - costs[p[0]]).abs() < ELITE_AGREEMENT)
}

/// Adds Σ_k w_k ε_k to `out` (the weighted mean of the noise), skipping zero weights.
pub fn add_weighted_mean(batch: &Batch, weights: &[f64], out: &mut [f64]) {
    for (k, &w) in weights.iter().enumerate() {
        if w != 0.0 {
            for (o, e) in out.iter_mut().zip(batch.sample(k)) {
                *o += w * e;
            }
        }
    }
}
