//! μ-AIS: moment matching of the mean only, with its own temperature λ_ais.

use super::{add_weighted_mean, ais_weights, Ais, Batch, Flow, Proposal};
use rand_chacha::ChaCha8Rng;

/// μ-AIS: U′ ← U′ + Σ_k w_k ε_k with w ∝ exp(−S/λ_ais); Σ′ stays the original Σ.
pub struct MeanAis {
    lambda_ais: f64,
    weights: Vec<f64>,
}

impl MeanAis {
    /// A μ-AIS step with temperature `lambda_ais` (> 0).
    pub fn new(lambda_ais: f64) -> MeanAis {
        MeanAis { lambda_ais, weights: Vec::new() }
    }
}

impl Ais for MeanAis {
    fn update(
        &mut self,
        proposal: &mut Proposal,
        batch: &Batch,
        _: usize,
        selected: &mut [u32],
        _: &mut ChaCha8Rng,
    ) -> Flow {
        if !ais_weights(batch, self.lambda_ais, &mut self.weights, selected) {
            return Flow::Stop;
        }
        add_weighted_mean(batch, &self.weights, &mut proposal.mean);
        Flow::Continue
    }
}
