//! CE: the cross-entropy method, fitting mean and covariance to the elite samples.

use super::{elites_agree, rank_by_cost, Ais, Batch, Flow, Proposal, COV_JITTER};
use crate::covariance::{shrinkage, CovEstimator};
use nalgebra::DMatrix;
use rand_chacha::ChaCha8Rng;

/// CE: elites = the `elites` lowest-cost samples; stop early when their costs agree within
/// 0.01; otherwise U′ ← U′ + mean(elite ε) and Σ′ ← Cov_est(elite ε) + 1e-8·I.
///
/// Every estimator gives Cov_est = (1 − λ*) S + λ* T with S = X_cᵀX_c/m (centred elites) and a
/// diagonal target T, so Σ′ is set as D + Σ_j v_j v_jᵀ with D = λ* T + 1e-8·I and
/// v_j = √((1 − λ*)/m) x_cj: the same Gaussian without an mT × mT matrix or its Cholesky.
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
    fn update(
        &mut self,
        proposal: &mut Proposal,
        batch: &Batch,
        _: usize,
        selected: &mut [u32],
        _: &mut ChaCha8Rng,
    ) -> Flow {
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
        let shrinkage = shrinkage(self.estimator, &elite);
        let mf = m as f64;
        let means: Vec<f64> = (0..n).map(|c| elite.column(c).iter().sum::<f64>() / mf).collect();
        let root = ((1.0 - shrinkage) / mf).sqrt();
        let mut vectors = Vec::with_capacity(m * n);
        for r in 0..m {
            vectors.extend((0..n).map(|c| root * (elite[(r, c)] - means[c])));
        }
        // diag(S) of the centred elites, then the estimator's diagonal target T.
        let mut target: Vec<f64> =
            (0..n).map(|c| elite.column(c).iter().map(|x| (x - means[c]) * (x - means[c])).sum::<f64>() / mf).collect();
        if self.estimator.shrinks_to_scaled_identity() {
            let mu = target.iter().sum::<f64>() / n as f64;
            target.iter_mut().for_each(|t| *t = mu);
        }
        let variances: Vec<f64> = target.iter().map(|t| shrinkage * t + COV_JITTER).collect();
        if proposal.set_low_rank(&variances, &vectors).is_err() {
            return Flow::Stop;
        }
        for (u, mean) in proposal.mean.iter_mut().zip(&means) {
            *u += mean;
        }
        Flow::Continue
    }
}
