//! PMC: population Monte Carlo with one Gaussian proposal and multinomial resampling.

use super::mu_sigma::set_weighted_covariance;
use super::{softmax_weights, Ais, Batch, Flow, Proposal, COV_JITTER};
use rand::distr::weighted::WeightedIndex;
use rand::distr::Distribution;
use rand_chacha::ChaCha8Rng;

/// PMC: draw K indices from Categorical(w), w ∝ exp(−S/λ_ais); U′ ← U′ + mean of the resampled
/// noise; Σ′ ← their unbiased sample covariance (divisor K − 1) + 1e-8·I.
pub struct PopulationMonteCarlo {
    lambda_ais: f64,
    weights: Vec<f64>,
    counts: Vec<f64>,
    mu: Vec<f64>,
}

impl PopulationMonteCarlo {
    /// A PMC step with temperature `lambda_ais` (> 0).
    pub fn new(lambda_ais: f64) -> PopulationMonteCarlo {
        PopulationMonteCarlo { lambda_ais, weights: Vec::new(), counts: Vec::new(), mu: Vec::new() }
    }
}

impl Ais for PopulationMonteCarlo {
    fn update(
        &mut self,
        proposal: &mut Proposal,
        batch: &Batch,
        _: usize,
        selected: &mut [u32],
        rng: &mut ChaCha8Rng,
    ) -> Flow {
        let k = batch.len();
        self.weights.resize(k, 0.0);
        if k < 2 || !softmax_weights(batch.costs, self.lambda_ais, &mut self.weights) {
            return Flow::Stop;
        }
        let Ok(categorical) = WeightedIndex::new(&self.weights) else {
            return Flow::Stop;
        };
        // A resampled set is the batch with multiplicities: keep the counts, not copies.
        self.counts.clear();
        self.counts.resize(k, 0.0);
        for _ in 0..k {
            let i = categorical.sample(rng);
            self.counts[i] += 1.0;
            selected[i] += 1;
        }
        // Mean of the resampled set (multiplicity c_i / K), then covariance with divisor K − 1:
        // Σ_i c_i (ε_i − μ)(ε_i − μ)ᵀ / (K − 1) is the weighted form with weights c_i/(K − 1).
        let kf = k as f64;
        self.mu.clear();
        self.mu.resize(batch.dim, 0.0);
        for (i, &c) in self.counts.iter().enumerate() {
            if c > 0.0 {
                for (m, e) in self.mu.iter_mut().zip(batch.sample(i)) {
                    *m += c * e;
                }
            }
        }
        self.mu.iter_mut().for_each(|m| *m /= kf);
        self.counts.iter_mut().for_each(|c| *c /= kf - 1.0);
        if set_weighted_covariance(proposal, batch, &self.counts, &self.mu, COV_JITTER).is_err() {
            return Flow::Stop;
        }
        proposal.mean.iter_mut().zip(&self.mu).for_each(|(u, m)| *u += m);
        Flow::Continue
    }
}
