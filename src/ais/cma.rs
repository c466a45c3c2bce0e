//! CMA-ES as the AIS step, following Kochenderfer & Wheeler, *Algorithms for Optimization*,
//! Alg. 8.9 (Hansen's CMA-ES with active negative weights), re-initialised every control step.
//!
//! Differences from the MPOPIS reference code, on purpose (facts §3.8 a–d): the rank-μ term is
//! the full Σ w⁰_i δ_i δ_iᵀ over all samples; the negative-weight scaling uses the dimension n;
//! the mean moves by Σ w_i ε_i (δ = ε/σ); and ranks between the μ elites and the negative half
//! get weight 0 instead of a positive one. One deliberate change from the book: C^{-1/2} is
//! replaced by A⁻¹ with C = A Aᵀ (Cholesky), which costs O(n²) instead of an eigendecomposition;
//! both whiten a draw from N(0, C) exactly, and they coincide while C is diagonal.

use super::{elites_agree, rank_by_cost, Ais, Batch, Flow, Proposal};
use crate::lanes::{Lane, Lanes};
use rand_chacha::ChaCha8Rng;

/// The CMA-ES constants for dimension n, K samples and μ elites (Alg. 8.9's formulas).
#[derive(Clone, Debug)]
pub struct CmaConstants {
    /// Recombination weights by rank (best first): the μ elites positive (sum 1), the worst
    /// negative (sum −(1 + c_1/c_μ)), the rest 0.
    pub weights: Vec<f64>,
    /// μ: number of elites.
    pub mu: usize,
    /// μ_eff = 1 / Σ_{i≤μ} w_i².
    pub mu_eff: f64,
    /// c_σ: step-size path learning rate.
    pub c_sigma: f64,
    /// d_σ: step-size damping.
    pub d_sigma: f64,
    /// c_c (the book's c_Σ): covariance path learning rate.
    pub c_c: f64,
    /// c_1: rank-one update rate.
    pub c_1: f64,
    /// c_μ: rank-μ update rate.
    pub c_mu: f64,
    /// E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²)).
    pub expected_norm: f64,
    /// What the negative weights are scaled by when the book's update would make C indefinite:
    /// Hansen's bound α_posdef = (1 − c_1 − c_μ)/(n c_μ) over their sum 1 + c_1/c_μ where it is
    /// lower, else 0 (the negative part is dropped).
    pub posdef_scale: f64,
}

impl CmaConstants {
    /// Constants for dimension `n`, `samples` = K and `mu` elites (1 ≤ μ ≤ K).
    pub fn new(n: usize, samples: usize, mu: usize) -> CmaConstants {
        let nf = n as f64;
        let raw: Vec<f64> =
            (1..=samples).map(|i| libm::log((samples as f64 + 1.0) / 2.0) - libm::log(i as f64)).collect();
        let pos_sum: f64 = raw[..mu].iter().sum();
        let mut weights: Vec<f64> = raw.iter().map(|w| w / pos_sum).collect();
        let mu_eff = 1.0 / weights[..mu].iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * f64::max(0.0, libm::sqrt((mu_eff - 1.0) / (nf + 1.0)) - 1.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mu_eff);
        let c_mu = f64::min(1.0 - c_1, 2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0) * (nf + 2.0) + mu_eff));
        let neg_sum: f64 = raw[mu..].iter().filter(|&&w| w < 0.0).sum();
        for (w, &r) in weights[mu..].iter_mut().zip(&raw[mu..]) {
            *w = if r < 0.0 && neg_sum < 0.0 && c_mu > 0.0 { -(1.0 + c_1 / c_mu) * r / neg_sum } else { 0.0 };
        }
        let expected_norm = libm::sqrt(nf) * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let (book, posdef) = (1.0 + c_1 / c_mu, (1.0 - c_1 - c_mu) / (nf * c_mu));
        let posdef_scale = if posdef < book { posdef / book } else { 0.0 };
        CmaConstants { weights, mu, mu_eff, c_sigma, d_sigma, c_c, c_1, c_mu, expected_norm, posdef_scale }
    }
}

/// CMA-ES state for one control step: σ, C, the paths; reset to (σ₀, Σ, 0, 0) at every step.
pub struct Cma {
    k: CmaConstants,
    sigma0: f64,
    base_variances: Vec<f64>,
    sigma: f64,
    /// C, symmetric, kept as its upper triangle row-major (n × n; below the diagonal unused).
    c: Vec<f64>,
    /// The next C while an update forms it (then swapped with `c`).
    upper: Vec<f64>,
    p_sigma: Vec<f64>,
    p_c: Vec<f64>,
    order: Vec<usize>,
    delta_w: Vec<f64>,
    white: Vec<f64>,
    deltas: Vec<f64>,
    scales: Vec<f64>,
    whitened: Vec<f64>,
}

impl Cma {
    /// CMA-ES over sequences with base variances Σ = diag(`base_variances`), K `samples`,
    /// `elites` = μ, initial step size `sigma0`.
    pub fn new(samples: usize, elites: usize, sigma0: f64, base_variances: &[f64]) -> Cma {
        let n = base_variances.len();
        Cma {
            k: CmaConstants::new(n, samples, elites.clamp(1, samples)),
            sigma0,
            base_variances: base_variances.to_vec(),
            sigma: sigma0,
            c: vec![0.0; n * n],
            upper: vec![0.0; n * n],
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            order: Vec::new(),
            delta_w: vec![0.0; n],
            white: vec![0.0; n],
            deltas: Vec::new(),
            scales: Vec::new(),
            whitened: Vec::new(),
        }
    }

    /// The current step size σ (for inspection and tests).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
}

impl Ais for Cma {
    fn begin(&mut self, proposal: &mut Proposal, iterations: usize) {
        let n = self.base_variances.len();
        self.sigma = self.sigma0;
        self.c.iter_mut().for_each(|c| *c = 0.0);
        for (i, &v) in self.base_variances.iter().enumerate() {
            self.c[i * n + i] = v;
        }
        self.p_sigma.iter_mut().for_each(|p| *p = 0.0);
        self.p_c.iter_mut().for_each(|p| *p = 0.0);
        // With L = 1 CMA-ES must equal MPPI, so only scale the first batch when it will adapt.
        if iterations > 1 {
            let s2 = self.sigma * self.sigma;
            let scaled: Vec<f64> = self.base_variances.iter().map(|v| s2 * v).collect();
            proposal.set_diagonal(&scaled);
        }
        debug_assert_eq!(proposal.dim(), n);
    }

    fn update(
        &mut self,
        proposal: &mut Proposal,
        batch: &Batch,
        iteration: usize,
        selected: &mut [u32],
        _: &mut ChaCha8Rng,
    ) -> Flow {
        let n = batch.dim;
        let nf = n as f64;
        let k = &self.k;
        rank_by_cost(batch.costs, &mut self.order);
        for &i in &self.order[..k.mu] {
            selected[i] += 1;
        }
        if elites_agree(batch.costs, &self.order, k.mu) {
            return Flow::Stop;
        }
        let sigma = self.sigma;
        // δw = Σ_{i≤μ} w_i δ_(i), δ = ε/σ; the mean moves (at the end) by σ δw = Σ w_i ε_(i).
        self.delta_w.iter_mut().for_each(|d| *d = 0.0);
        for (rank, &i) in self.order[..k.mu].iter().enumerate() {
            let w = k.weights[rank] / sigma;
            for (d, e) in self.delta_w.iter_mut().zip(batch.sample(i)) {
                *d += w * e;
            }
        }
        // Step-size path: A_C⁻¹ δw with A_C = A/σ (A factors σ²C), i.e. σ A⁻¹ δw.
        proposal.whiten(&self.delta_w, &mut self.white);
        let cs = (k.c_sigma * (2.0 - k.c_sigma) * k.mu_eff).sqrt();
        for (p, w) in self.p_sigma.iter_mut().zip(&self.white) {
            *p = (1.0 - k.c_sigma) * *p + cs * sigma * w;
        }
        let norm_ps = self.p_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();
        self.sigma = sigma * libm::exp((k.c_sigma / k.d_sigma) * (norm_ps / k.expected_norm - 1.0));
        let generation = (iteration + 1) as f64;
        let h_sigma = norm_ps / libm::sqrt(1.0 - libm::pow(1.0 - k.c_sigma, 2.0 * generation))
            < (1.4 + 2.0 / (nf + 1.0)) * k.expected_norm;
        let h = if h_sigma { 1.0 } else { 0.0 };
        let cc = (k.c_c * (2.0 - k.c_c) * k.mu_eff).sqrt();
        for (p, d) in self.p_c.iter_mut().zip(&self.delta_w) {
            *p = (1.0 - k.c_c) * *p + h * cc * d;
        }
        // C ← (1 − c1 − cμ) C + c1 (p_c p_cᵀ + (1 − h) c_c (2 − c_c) C) + cμ Σ w⁰_i δ_i δ_iᵀ,
        // computed on the upper triangle only (the Cholesky reads no other part).
        let keep = 1.0 - k.c_1 - k.c_mu + k.c_1 * (1.0 - h) * k.c_c * (2.0 - k.c_c);
        kept_part(&mut self.upper, &self.c, &self.p_c, keep, k.c_1);
        // δ = ε/σ of every sample with a non-zero weight, in rank order; those with negative
        // weights are whitened together: ‖C^{-1/2} δ‖² via A_C⁻¹ δ = σ A⁻¹ δ.
        self.deltas.clear();
        self.scales.clear();
        for (rank, &s) in self.order.iter().enumerate() {
            if k.weights[rank] != 0.0 {
                self.deltas.extend(batch.sample(s).iter().map(|e| e / sigma));
                self.scales.push(k.weights[rank]);
            }
        }
        self.whitened.clear();
        for (t, &w) in self.scales.iter().enumerate() {
            if w < 0.0 {
                self.whitened.extend_from_slice(&self.deltas[t * n..(t + 1) * n]);
            }
        }
        proposal.whiten_in_place(&mut self.whitened);
        let mut negative = self.whitened.chunks_exact(n);
        for w in self.scales.iter_mut() {
            let w0 = if *w >= 0.0 {
                *w
            } else {
                let white = negative.next().expect("one whitened row per negative weight");
                let norm2 = sigma * sigma * white.iter().map(|x| x * x).sum::<f64>();
                if norm2 > 0.0 {
                    nf * *w / norm2
                } else {
                    0.0
                }
            };
            *w = k.c_mu * w0;
        }
        rank_mu_update(&mut self.upper, &self.deltas, &self.scales, n);
        std::mem::swap(&mut self.c, &mut self.upper);
        let s2 = self.sigma * self.sigma;
        if !s2.is_finite() {
            return Flow::Stop;
        }
        if proposal.set_dense_upper(&self.c, s2).is_err() {
            // The negative weights made C indefinite (in a few dimensions, with the worst samples
            // on one line): redo this update with their sum held at Hansen's bound, which keeps
            // C positive definite. Where the book's update stays positive definite (every run of
            // the paper's worlds) nothing changes.
            self.scales.iter_mut().filter(|w| **w < 0.0).for_each(|w| *w *= k.posdef_scale);
            kept_part(&mut self.c, &self.upper, &self.p_c, keep, k.c_1);
            rank_mu_update(&mut self.c, &self.deltas, &self.scales, n);
            if proposal.set_dense_upper(&self.c, s2).is_err() {
                return Flow::Stop;
            }
        }
        proposal.mean.iter_mut().zip(&self.delta_w).for_each(|(u, d)| *u += sigma * d);
        Flow::Continue
    }
}

/// The part of the new C kept from the old one: `out` = keep·C + c_1 p_c p_cᵀ on the upper
/// triangle (row-major n × n, as `c`).
fn kept_part(out: &mut [f64], c: &[f64], p_c: &[f64], keep: f64, c_1: f64) {
    let n = p_c.len();
    for i in 0..n {
        let (row, c) = (&mut out[i * n + i..(i + 1) * n], &c[i * n + i..(i + 1) * n]);
        let pi = c_1 * p_c[i];
        for ((u, &c), &pj) in row.iter_mut().zip(c).zip(&p_c[i..]) {
            *u = keep * c + pi * pj;
        }
    }
}

/// upper\[i\]\[j\] += Σ_t (scale_t δ_t\[i\]) δ_t\[j\] for j ≥ i, the samples t added in order. Tiles of
/// `ROWS` rows × W columns are summed in registers over every t (a symmetric rank-k update), so
/// each δ_t[j..j+W] is loaded once per tile; every element sums in the same order at every W.
/// Entries below the diagonal that a tile straddles are written too, and never read.
pub fn rank_mu_update(upper: &mut [f64], deltas: &[f64], scales: &[f64], n: usize) {
    assert!(
        upper.len() == n * n && deltas.len() == scales.len() * n,
        "an n × n matrix and one δ of length n per scale"
    );
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU has AVX-512F, checked just above.
        return unsafe { rank_mu_avx512(upper, deltas, scales, n) };
    }
    rank_mu_tiles::<8>(upper, deltas, scales, n)
}

#[inline(always)]
fn rank_mu_tiles<const W: usize>(upper: &mut [f64], deltas: &[f64], scales: &[f64], n: usize) {
    const ROWS: usize = 4;
    let count = scales.len();
    let (full, full8) = (n - n % W, n - n % 8);
    let mut si = vec![0.0; ROWS * count];
    let mut i0 = 0;
    while i0 < n {
        // Whole blocks of ROWS rows, then single rows: the tile's height is a constant, so its
        // sums stay in registers.
        let rows = if n - i0 >= ROWS { ROWS } else { 1 };
        for r in 0..rows {
            for (t, &scale) in scales.iter().enumerate() {
                si[r * count + t] = scale * deltas[t * n + i0 + r];
            }
        }
        // Columns in blocks of W, then of 8 (the narrow tail of n), then one by one.
        let (wide, narrow) = (i0 - i0 % W, full.max(i0 - i0 % 8));
        if rows == ROWS {
            rank_mu_rows::<W, ROWS>(upper, deltas, &si, n, i0, wide..full);
            rank_mu_rows::<8, ROWS>(upper, deltas, &si, n, i0, narrow..full8);
        } else {
            rank_mu_rows::<W, 1>(upper, deltas, &si, n, i0, wide..full);
            rank_mu_rows::<8, 1>(upper, deltas, &si, n, i0, narrow..full8);
        }
        for r in 0..rows {
            let i = i0 + r;
            for j in full8.max(i)..n {
                let mut acc = upper[i * n + j];
                for t in 0..count {
                    acc += si[r * count + t] * deltas[t * n + j];
                }
                upper[i * n + j] = acc;
            }
        }
        i0 += rows;
    }
}

/// Rows i0..i0+R of [`rank_mu_tiles`] over the W-column blocks of `columns` (a multiple of W
/// long), R × W sums in registers across every sample; `si[r·count + t]` = scale_t δ_t[i0 + r].
#[inline(always)]
fn rank_mu_rows<const W: usize, const R: usize>(
    upper: &mut [f64],
    deltas: &[f64],
    si: &[f64],
    n: usize,
    i0: usize,
    columns: std::ops::Range<usize>,
) {
    let count = deltas.len() / n;
    for j0 in columns.step_by(W) {
        let mut acc = [Lanes::<W>::splat(0.0); R];
        for (r, acc) in acc.iter_mut().enumerate() {
            *acc = Lanes::from_slice(&upper[(i0 + r) * n + j0..]);
        }
        for t in 0..count {
            let d = Lanes::<W>::from_slice(&deltas[t * n + j0..]);
            for (r, acc) in acc.iter_mut().enumerate() {
                *acc = *acc + Lanes::splat(si[r * count + t]) * d;
            }
        }
        for (r, acc) in acc.iter().enumerate() {
            acc.write_to(&mut upper[(i0 + r) * n + j0..]);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn rank_mu_avx512(upper: &mut [f64], deltas: &[f64], scales: &[f64], n: usize) {
    rank_mu_tiles::<32>(upper, deltas, scales, n)
}
