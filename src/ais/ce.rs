//! CE: the cross-entropy method, fitting mean and covariance to the elite samples.

use super::{elites_agree, rank_by_cost, Ais, Batch, Flow, Proposal, COV_JITTER};
use crate::covariance::{estimate, CovEstimator};
use nalgebra::DMatrix;
use rand_chacha::ChaCha8Rng;

/// CE: elites = the `elites` lowest-cost samples; stop early when their costs agree within
/// 0.01; otherwise U′ ← U′ + mean(elite ε) and Σ′ ← Cov_est(elite ε) + 1e-8·I.
pub struct CrossEntropy {
    elites: usize,
    estimator: CovEstimator,
    order: Vec<usize>,
}

impl CrossEntropy {
    /// A CE step keeping `elites` (≥ 2) samples and fitting Σ′ with `estimator`.
    pub fn new(elites: usize, estimator: CovEstimator) -> CrossEntropy {
        CrossEntropy { elites, estimator, order: Vec::new() }
    }
}

impl Ais for CrossEntropy {
    fn update(&mut self, proposal: &mut Proposal, batch: &Batch, _: usize, selected: &mut [u32], _: &mut ChaCha8Rng) -> Flow {
        rank_by_cost(batch.costs, &mut self.order);
        let m = self.elites.min(batch.len());
        for &i in &self.order[..m] {
            selected[i] += 1;
        }
        if m < 2 || elites_agree(batch.costs, &self.order, m) {
            return Flow::Stop;
        }
        let n = batch.dim;
        let elite = DMatrix::from_fn(m, n, |r, c| batch.sample(self.order[r])[c]);
        let mut cov = estimate(self.estimator, &elite).cov;
        for i in 0..n {
            cov[(i, i)] += COV_JITTER;
        }
        if proposal.set_dense(&cov).is_err() {
            return Flow::Stop;
        }
        for c in 0..n {
            let mean = elite.column(c).iter().sum::<f64>() / m as f64;
            proposal.mean[c] += mean;
        }
        Flow::Continue
    }
}
