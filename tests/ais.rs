//! Each AIS update against its formula on a small hand-made batch.

use mpopi::ais::{
    Ais, Batch, Cma, CrossEntropy, Flow, MeanAis, MeanCovAis, PopulationMonteCarlo, Proposal, COV_JITTER,
};
use mpopi::covariance::{sample_covariance, CovEstimator};
use mpopi::random::{stream, Domain};
use nalgebra::DMatrix;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Four samples in R² (rows) with costs 0, 1, 2, 10, drawn around mean (0.5, −0.5).
const NOISE: [f64; 8] = [1.0, 0.0, 0.0, 2.0, -1.0, 1.0, 3.0, -2.0];
const COSTS: [f64; 4] = [0.0, 1.0, 2.0, 10.0];
const MEAN: [f64; 2] = [0.5, -0.5];

fn batch() -> Batch<'static> {
    Batch { noise: &NOISE, costs: &COSTS, dim: 2 }
}

fn proposal() -> Proposal {
    Proposal::diagonal(MEAN.to_vec(), &[1.0, 1.0])
}

fn softmax(lambda: f64) -> Vec<f64> {
    let raw: Vec<f64> = COSTS.iter().map(|c| (-c / lambda).exp()).collect();
    let eta: f64 = raw.iter().sum();
    raw.iter().map(|r| r / eta).collect()
}

fn row(k: usize) -> [f64; 2] {
    [NOISE[2 * k], NOISE[2 * k + 1]]
}

fn rng(seed: u64, _: u64) -> rand_chacha::ChaCha8Rng {
    stream(seed, Domain::Ais)
}

fn assert_close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() < 1e-12, "{what}: {a} vs {b}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mean_ais_moves_the_mean_by_the_weighted_noise() {
    let mut p = proposal();
    let mut sel = [0u32; 4];
    let flow = MeanAis::new(2.0).update(&mut p, &batch(), 0, &mut sel, &mut rng(0, 0));
    assert_eq!(flow, Flow::Continue);
    let w = softmax(2.0);
    for (d, m) in MEAN.iter().enumerate() {
        let expected = m + (0..4).map(|k| w[k] * row(k)[d]).sum::<f64>();
        assert_close(p.mean[d], expected, "μ-AIS mean");
    }
    assert!(p.is_diagonal(), "μ-AIS keeps the original Σ");
    assert_close(p.covariance()[(0, 0)], 1.0, "Σ unchanged");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mean_cov_ais_fits_the_weighted_moments() {
    let mut p = proposal();
    let mut sel = [0u32; 4];
    MeanCovAis::new(2.0).update(&mut p, &batch(), 0, &mut sel, &mut rng(0, 0));
    let w = softmax(2.0);
    let mu: Vec<f64> = (0..2).map(|d| (0..4).map(|k| w[k] * row(k)[d]).sum()).collect();
    let cov = p.covariance();
    for i in 0..2 {
        assert_close(p.mean[i], MEAN[i] + mu[i], "μΣ mean");
        for j in 0..2 {
            let expected: f64 = (0..4).map(|k| w[k] * (row(k)[i] - mu[i]) * (row(k)[j] - mu[j])).sum::<f64>()
                + if i == j { COV_JITTER } else { 0.0 };
            assert_close(cov[(i, j)], expected, "μΣ covariance (uncorrected, + 1e-8 I)");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn pmc_resamples_by_weight_and_uses_the_unbiased_covariance() {
    // A tiny λ_ais puts (numerically) all weight on sample 0: every draw picks it, so the
    // resampled set is K copies of row 0 — mean row 0, covariance 0 + 1e-8 I.
    let mut p = proposal();
    let mut sel = [0u32; 4];
    let flow = PopulationMonteCarlo::new(1e-3).update(&mut p, &batch(), 0, &mut sel, &mut rng(3, 0));
    assert_eq!(flow, Flow::Continue);
    assert_eq!(sel, [4, 0, 0, 0]);
    assert_close(p.mean[0], MEAN[0] + 1.0, "PMC mean");
    assert_close(p.mean[1], MEAN[1], "PMC mean");
    assert_close(p.covariance()[(0, 0)], COV_JITTER, "PMC covariance");
    // With flat weights the resampled counts c_i give Σ c_i (ε_i − μ)(ε_i − μ)ᵀ / (K − 1).
    let mut p = proposal();
    let mut sel = [0u32; 4];
    PopulationMonteCarlo::new(1e9).update(&mut p, &batch(), 0, &mut sel, &mut rng(5, 0));
    assert_eq!(sel.iter().sum::<u32>(), 4);
    let rows: Vec<[f64; 2]> = (0..4).flat_map(|k| std::iter::repeat_n(row(k), sel[k] as usize)).collect();
    let mu = [rows.iter().map(|r| r[0]).sum::<f64>() / 4.0, rows.iter().map(|r| r[1]).sum::<f64>() / 4.0];
    let c01 = rows.iter().map(|r| (r[0] - mu[0]) * (r[1] - mu[1])).sum::<f64>() / 3.0;
    assert_close(p.mean[0], MEAN[0] + mu[0], "PMC mean");
    assert_close(p.covariance()[(0, 1)], c01, "PMC unbiased covariance");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn cross_entropy_fits_the_elites_and_stops_when_they_agree() {
    let mut p = proposal();
    let mut sel = [0u32; 4];
    let flow = CrossEntropy::new(2, CovEstimator::Mle).update(&mut p, &batch(), 0, &mut sel, &mut rng(0, 0));
    assert_eq!(flow, Flow::Continue);
    assert_eq!(sel, [1, 1, 0, 0], "the two cheapest samples are the elites");
    let elite = DMatrix::from_row_slice(2, 2, &NOISE[..4]);
    let mle = sample_covariance(&elite).cov;
    assert_close(p.mean[0], MEAN[0] + 0.5, "CE mean");
    assert_close(p.mean[1], MEAN[1] + 1.0, "CE mean");
    let cov = p.covariance();
    assert_close(cov[(0, 1)], mle[(0, 1)], "CE covariance");
    assert_close(cov[(0, 0)], mle[(0, 0)] + COV_JITTER, "CE covariance + 1e-8 I");
    // Elite costs within 0.01 of each other: early stop, proposal untouched.
    let costs = [5.0, 5.004, 5.008, 9.0];
    let agreeing = Batch { noise: &NOISE, costs: &costs, dim: 2 };
    let mut q = proposal();
    let flow = CrossEntropy::new(3, CovEstimator::Ss).update(&mut q, &agreeing, 0, &mut sel, &mut rng(0, 0));
    assert_eq!(flow, Flow::Stop);
    assert_eq!(q.mean, MEAN.to_vec());
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn cma_scales_the_first_batch_moves_the_mean_and_adapts_sigma() {
    let mut p = proposal();
    let mut cma = Cma::new(4, 2, 0.5, &[1.0, 1.0]);
    cma.begin(&mut p, 3);
    assert_close(p.covariance()[(0, 0)], 0.25, "first batch drawn from σ₀²Σ");
    let mut one = proposal();
    Cma::new(4, 2, 0.5, &[1.0, 1.0]).begin(&mut one, 1);
    assert_close(one.covariance()[(0, 0)], 1.0, "with L = 1 CMA-ES draws from Σ, like MPPI");
    let mut sel = [0u32; 4];
    let flow = cma.update(&mut p, &batch(), 0, &mut sel, &mut rng(0, 0));
    assert_eq!(flow, Flow::Continue);
    assert_eq!(sel, [1, 1, 0, 0]);
    // Mean step Σ_{i≤μ} w_i ε_(i) with the textbook recombination weights of the two elites.
    let raw = [(2.5f64).ln(), (2.5f64).ln() - 2f64.ln()];
    let w = [raw[0] / (raw[0] + raw[1]), raw[1] / (raw[0] + raw[1])];
    assert_close(p.mean[0], MEAN[0] + w[0] * 1.0 + w[1] * 0.0, "CMA mean");
    assert_close(p.mean[1], MEAN[1] + w[0] * 0.0 + w[1] * 2.0, "CMA mean");
    assert!(cma.sigma() > 0.0 && cma.sigma() != 0.5, "σ adapts: {}", cma.sigma());
    let cov = p.covariance();
    assert!(cov[(0, 1)] == cov[(1, 0)] && cov[(0, 0)] > 0.0, "symmetric, positive");
    // begin() resets σ and C for the next control step.
    let mut again = proposal();
    cma.begin(&mut again, 3);
    assert_eq!(cma.sigma(), 0.5);
    assert_close(again.covariance()[(1, 1)], 0.25, "reset to σ₀²Σ");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn proposal_correlates_and_whitens_consistently() {
    let mut p = Proposal::diagonal(vec![0.0; 3], &[1.0, 4.0, 9.0]);
    let cov = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 0.5, 2.0, 3.0, 0.4, 0.5, 0.4, 2.0]);
    p.set_dense(&cov).unwrap();
    let back = p.covariance();
    for (a, b) in back.iter().zip(cov.iter()) {
        assert_close(*a, *b, "A Aᵀ = Σ");
    }
    let z = [0.3, -1.2, 0.7];
    let mut eps = [0.0; 3];
    p.correlate(&z, &mut eps);
    let mut y = [0.0; 3];
    p.whiten(&eps, &mut y);
    for i in 0..3 {
        assert_close(y[i], z[i], "A⁻¹ A z = z");
    }
    let not_pd = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    assert!(p.set_dense(&not_pd).is_err());
    assert_close(p.covariance()[(0, 0)], 4.0, "a rejected Σ leaves the proposal as it was");
}
