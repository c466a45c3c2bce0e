//! μΣ-AIS: moment matching of mean and covariance (a one-component mixture PMC).

use super::{add_weighted_mean, ais_weights, Ais, Batch, Flow, Proposal, COV_JITTER};
use nalgebra::DMatrix;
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

/// Σ_k w_k (ε_k − μ)(ε_k − μ)ᵀ + jitter·I over the samples with non-zero weight.
pub(super) fn weighted_covariance(batch: &Batch, weights: &[f64], mu: &[f64], jitter: f64) -> DMatrix<f64> {
    let n = batch.dim;
    let mut upper = vec![0.0; n * n];
    let mut d = vec![0.0; n];
    for (k, &w) in weights.iter().enumerate() {
        if w == 0.0 {
            continue;
        }
        for ((di, e), m) in d.iter_mut().zip(batch.sample(k)).zip(mu) {
            *di = e - m;
        }
        for i in 0..n {
            let wi = w * d[i];
            let row = &mut upper[i * n..(i + 1) * n];
            for j in i..n {
                row[j] += wi * d[j];
            }
        }
    }
    DMatrix::from_fn(n, n, |i, j| {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        upper[a * n + b] + if i == j { jitter } else { 0.0 }
    })
}

impl Ais for MeanCovAis {
    fn update(&mut self, proposal: &mut Proposal, batch: &Batch, _: usize, selected: &mut [u32], _: &mut ChaCha8Rng) -> Flow {
        if !ais_weights(batch, self.lambda_ais, &mut self.weights, selected) {
            return Flow::Stop;
        }
        self.mu.clear();
        self.mu.resize(batch.dim, 0.0);
        add_weighted_mean(batch, &self.weights, &mut self.mu);
        let cov = weighted_covariance(batch, &self.weights, &self.mu, COV_JITTER);
        if proposal.set_dense(&cov).is_err() {
            return Flow::Stop;
        }
        proposal.mean.iter_mut().zip(&self.mu).for_each(|(u, m)| *u += m);
        Flow::Continue
    }
}
