//! μΣ-AIS: moment matching of mean and covariance (a one-component mixture PMC).

use super::{add_weighted_mean, ais_weights, Ais, Batch, Flow, Proposal, COV_JITTER};
use rand_chacha::ChaCha8Rng;

/// μΣ-AIS: μ̂ = Σ w ε, Σ′ ← Σ w (ε − μ̂)(ε − μ̂)ᵀ + 1e-8·I (no bias correction), U′ ← U′ + μ̂.
pub struct MeanCovAis {
    lambda_ais: f64,
    weights: Vec<f64>,
    mu: Vec<f64>,
}

impl MeanCovAis {
    /// A μΣ-AIS step with temperature `lambda_ais` (> 0).
    pub fn new(lambda_ais: f64) -> MeanCovAis {
        MeanCovAis { lambda_ais, weights: Vec::new(), mu: Vec::new() }
    }
}

/// Σ_k w_k (ε_k − μ)(ε_k − μ)ᵀ + jitter·I over the samples with non-zero weight, set on the
/// proposal in its diagonal-plus-low-rank form: v_k = √w_k (ε_k − μ), D = jitter·I.
pub(super) fn set_weighted_covariance(
    proposal: &mut Proposal,
    batch: &Batch,
    weights: &[f64],
    mu: &[f64],
    jitter: f64,
) -> Result<(), &'static str> {
    let n = batch.dim;
    let mut vectors = Vec::new();
    for (k, &w) in weights.iter().enumerate() {
        if w != 0.0 {
            let root = w.sqrt();
            vectors.extend(batch.sample(k).iter().zip(mu).map(|(e, m)| root * (e - m)));
        }
    }
    proposal.set_low_rank(&vec![jitter; n], &vectors)
}

impl Ais for MeanCovAis {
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
        self.mu.clear();
        self.mu.resize(batch.dim, 0.0);
        add_weighted_mean(batch, &self.weights, &mut self.mu);
        if set_weighted_covariance(proposal, batch, &self.weights, &self.mu, COV_JITTER).is_err() {
            return Flow::Stop;
        }
        proposal.mean.iter_mut().zip(&self.mu).for_each(|(u, m)| *u += m);
        Flow::Continue
    }
}
