//! Covariance estimators for the cross-entropy (CE) adaptive-importance-sampling step.
//!
//! All estimators take a sample matrix `X` with one sample per row (m × p), centre each column,
//! and start from the uncorrected sample covariance `S = XcᵀXc / m` (divisor m, as
//! CovarianceEstimation.jl v0.2 with `corrected = false`, which the paper's reference
//! implementation uses). The shrinkage estimators return `Σ̂ = (1 − λ*) S + λ* F` with the
//! intensity λ* clamped to [0, 1]:
//!
//! | estimator | λ* | target F |
//! |---|---|---|
//! | [`sample_covariance`] (`mle`) | 0 | — |
//! | [`ledoit_wolf`] (`lw`) | Ledoit & Wolf (2004), as in CovarianceEstimation.jl | diag(S) |
//! | [`schafer_strimmer`] (`ss`) | Schäfer & Strimmer (2005), on standardised data | diag(S) |
//! | [`rblw`] | Chen, Wiesel, Eldar & Hero (2010), eqs. 17, 19 | (tr S / p)·I |
//! | [`oas`] | Chen, Wiesel, Eldar & Hero (2010), eq. 23 | (tr S / p)·I |
//!
//! With `x` the centred data and sums over off-diagonal pairs i ≠ j:
//!
//! * lw: `λ* = [Σ (1/m)Σ_k x_ki² x_kj² − Σ s_ij²] / (m Σ s_ij²)`.
//! * ss: the same on standardised data, `r_ij = s_ij / √(s_ii s_jj)`,
//!   `u_kij = x_ki² x_kj² / (s_ii s_jj)`: `λ* = Σ [mean_k u_kij − r_ij²] / (m Σ r_ij²)`.
//! * rblw: `λ* = [((m−2)/m) tr(S²) + (tr S)²] / [(m+2)(tr(S²) − (tr S)²/p)]`.
//! * oas: `λ* = [(1 − 2/p) tr(S²) + (tr S)²] / [(m + 1 − 2/p)(tr(S²) − (tr S)²/p)]`.
//!
//! Degenerate inputs never produce NaN (for finite samples):
//!
//! * m ≤ 1 (including an empty sample set): the p × p zero matrix, shrinkage 0 (with one sample
//!   the centred data is exactly zero, so this is also what the formulas give for `S`).
//! * A zero denominator gives λ* = 0. This happens exactly when `S` already equals its target
//!   (lw/ss: all off-diagonal entries zero, e.g. p = 1; rblw/oas: `S = (tr S / p)·I`, e.g.
//!   p = 1 or all-constant data), so `Σ̂ = S` whatever λ* is and only the reported
//!   intensity depends on the choice; 0 means "nothing was shrunk".
//! * ss: columns with zero variance have no correlation; every pair involving one is left out of
//!   both λ sums (their covariances are zero anyway). If fewer than two columns vary, λ* = 0.
//!   The varying columns are standardised first (`z_ki = x_ki / √s_ii`, so `r_ij = mean_k z_ki
//!   z_kj` and `u_kij = z_ki² z_kj²`), which keeps tiny variances from underflowing `s_ii s_jj`.
//! * rblw/oas: the denominator `tr(S²) − (tr S)²/p` is evaluated as `‖S − (tr S / p)·I‖_F²`
//!   (mathematically identical), a sum of squares that cannot go negative through rounding
//!   and is zero exactly when `S` equals the target.
//! * A λ* that comes out NaN (only possible for non-finite samples) is reported as 0.
//!
//! Everything is plain loops over contiguous columns (no BLAS, no std float maths beyond
//! `sqrt`), so native and wasm builds give bit-identical results. Cost is O(m·p²): only the
//! upper triangle is computed and then mirrored.

use nalgebra::DMatrix;

/// Which covariance estimator CE uses for its elite set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CovEstimator {
    /// Uncorrected sample covariance S (maximum likelihood), no shrinkage.
    Mle,
    /// Ledoit–Wolf shrinkage towards diag(S).
    Lw,
    /// Schäfer–Strimmer shrinkage of the correlations, i.e. towards diag(S).
    Ss,
    /// Rao–Blackwellised Ledoit–Wolf shrinkage towards (tr S / p)·I.
    Rblw,
    /// Oracle-approximating shrinkage towards (tr S / p)·I.
    Oas,
}

impl CovEstimator {
    /// All estimators, in declaration order: mle, lw, ss, rblw, oas.
    pub const ALL: [CovEstimator; 5] =
        [CovEstimator::Mle, CovEstimator::Lw, CovEstimator::Ss, CovEstimator::Rblw, CovEstimator::Oas];

    /// Whether the shrinkage target is (tr S / p)·I (rblw, oas) rather than diag(S) (lw, ss;
    /// mle does not shrink).
    pub fn shrinks_to_scaled_identity(self) -> bool {
        matches!(self, CovEstimator::Rblw | CovEstimator::Oas)
    }

    /// Short CLI/URL name: "mle", "lw", "ss", "rblw", "oas" (same as the serde name).
    pub fn name(self) -> &'static str {
        match self {
            CovEstimator::Mle => "mle",
            CovEstimator::Lw => "lw",
            CovEstimator::Ss => "ss",
            CovEstimator::Rblw => "rblw",
            CovEstimator::Oas => "oas",
        }
    }

    /// Parses a short name (exact, lower case); the error message lists the allowed names.
    pub fn parse(name: &str) -> Result<Self, String> {
        Self::ALL.iter().copied().find(|e| e.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|e| e.name()).collect();
            format!(
                "unknown covariance estimator '{}' (expected one of: {})",
                crate::message::shown(name),
                names.join(", ")
            )
        })
    }
}

/// A covariance estimate and the shrinkage intensity λ* ∈ [0, 1] that produced it (0 for mle).
#[derive(Clone, Debug)]
pub struct Estimate {
    /// The p × p covariance estimate (exactly symmetric).
    pub cov: DMatrix<f64>,
    /// Shrinkage intensity λ* ∈ [0, 1]; always 0 for the sample covariance.
    pub shrinkage: f64,
}

/// Estimates the covariance of `samples` (one sample per row, m × p) with `estimator`.
pub fn estimate(estimator: CovEstimator, samples: &DMatrix<f64>) -> Estimate {
    match estimator {
        CovEstimator::Mle => sample_covariance(samples),
        CovEstimator::Lw => ledoit_wolf(samples),
        CovEstimator::Ss => schafer_strimmer(samples),
        CovEstimator::Rblw => rblw(samples),
        CovEstimator::Oas => oas(samples),
    }
}

/// The shrinkage intensity λ* that [`estimate`] would report, without forming the p × p matrix:
/// every sum over pairs of coordinates is rewritten as sums over samples, using the m × m Gram
/// matrix (Σ_ij s_ij² = ‖Xc Xcᵀ‖_F²/m², Σ_{i<j} Σ_k x_ki² x_kj² = Σ_k [(Σ_i x_ki²)² − Σ_i x_ki⁴]/2),
/// so it costs O(m² p) instead of O(m p²). Equal to `estimate(..).shrinkage` up to rounding.
pub fn shrinkage(estimator: CovEstimator, samples: &DMatrix<f64>) -> f64 {
    let (m, p) = samples.shape();
    if m < 2 || p == 0 || estimator == CovEstimator::Mle {
        return 0.0;
    }
    let mf = m as f64;
    let xc = centred(samples);
    let diag: Vec<f64> = (0..p).map(|i| xc.column(i).iter().map(|x| x * x).sum::<f64>() / mf).collect();
    // Σ_{i<j} (of squared pairwise means) and Σ_{i<j} mean_k y_ki² y_kj² for the rows y of `data`.
    // Every sum over k runs in k order from zero, as nalgebra's row `dot` and `iter().sum()` add
    // (only the sign of a zero sum could differ, and it is squared), so the bits are those of the
    // plain row-by-row form; the dot products of row a with rows b..b+W are formed together, from
    // the W consecutive elements of each column, so their independent chains of additions overlap.
    let pair_sums = |data: &DMatrix<f64>| {
        let (xs, len) = (data.as_slice(), data.ncols());
        let (mut gram_sq, mut fourth) = (0.0, 0.0);
        for a in 0..m {
            let ra = data.row(a);
            let sq: f64 = ra.iter().map(|v| v * v).sum();
            let quad: f64 = ra.iter().map(|v| v * v * v * v).sum();
            fourth += (sq * sq - quad) / 2.0;
            gram_sq += sq * sq;
            let mut b = a + 1;
            b = dots_with::<8>(xs, m, len, a, b, &mut gram_sq);
            b = dots_with::<4>(xs, m, len, a, b, &mut gram_sq);
            dots_with::<1>(xs, m, len, a, b, &mut gram_sq);
        }
        (gram_sq / (mf * mf), fourth / mf)
    };
    match estimator {
        CovEstimator::Mle => 0.0,
        CovEstimator::Lw => {
            let (frob_sq, fourth) = pair_sums(&xc);
            let diag_sq: f64 = diag.iter().map(|d| d * d).sum();
            let off_sq = (frob_sq - diag_sq) / 2.0;
            ratio(fourth - off_sq, mf * off_sq)
        }
        CovEstimator::Ss => {
            let active: Vec<usize> = (0..p).filter(|&i| diag[i] > 0.0).collect();
            let mut z = DMatrix::<f64>::zeros(m, active.len());
            for (a, &i) in active.iter().enumerate() {
                let sd = diag[i].sqrt();
                for (dst, src) in z.column_mut(a).iter_mut().zip(xc.column(i).iter()) {
                    *dst = *src / sd;
                }
            }
            let (frob_sq, fourth) = pair_sums(&z);
            let r_diag_sq: f64 =
                (0..active.len()).map(|a| (z.column(a).iter().map(|v| v * v).sum::<f64>() / mf).powi(2)).sum();
            let r_sq = (frob_sq - r_diag_sq) / 2.0;
            ratio(fourth - r_sq, mf * r_sq)
        }
        CovEstimator::Rblw | CovEstimator::Oas => {
            let (tr_s2, _) = pair_sums(&xc);
            let tr: f64 = diag.iter().sum();
            let mu = tr / p as f64;
            let diag_sq: f64 = diag.iter().map(|d| d * d).sum();
            let diag_dev: f64 = diag.iter().map(|d| (d - mu) * (d - mu)).sum();
            let dev = diag_dev + (tr_s2 - diag_sq);
            if estimator == CovEstimator::Rblw {
                rblw_intensity(mf, tr_s2, tr * tr, dev)
            } else {
                oas_intensity(mf, p as f64, tr_s2, tr * tr, dev)
            }
        }
    }
}

/// Uncorrected sample covariance `S = XcᵀXc / m` (the Gaussian MLE); shrinkage 0.
pub fn sample_covariance(samples: &DMatrix<f64>) -> Estimate {
    let p = samples.ncols();
    if samples.nrows() < 2 {
        return zero(p);
    }
    let xc = centred(samples);
    Estimate { cov: scatter(&xc), shrinkage: 0.0 }
}

/// Ledoit–Wolf shrinkage of S towards its diagonal ("target D"), λ* as in the module docs.
pub fn ledoit_wolf(samples: &DMatrix<f64>) -> Estimate {
    let (m, p) = samples.shape();
    if m < 2 {
        return zero(p);
    }
    let mf = m as f64;
    let xc = centred(samples);
    let mut s = DMatrix::<f64>::zeros(p, p);
    for i in 0..p {
        let ci = xc.column(i);
        let ci = ci.as_slice();
        s[(i, i)] = dot(ci, ci) / mf;
    }
    // Sums over i < j; the i ≠ j sums of the formula are twice these, and the 2 cancels.
    let mut fourth = 0.0; // Σ (1/m) Σ_k x_ki² x_kj²
    let mut off_sq = 0.0; // Σ s_ij²
    for j in 1..p {
        let cj = xc.column(j);
        let cj = cj.as_slice();
        for i in 0..j {
            let ci = xc.column(i);
            let (cross, cross_sq) = pair_sums(ci.as_slice(), cj);
            let sij = cross / mf;
            s[(i, j)] = sij;
            fourth += cross_sq / mf;
            off_sq += sij * sij;
        }
    }
    let lambda = ratio(fourth - off_sq, mf * off_sq);
    shrink_to_diagonal(&mut s, lambda);
    Estimate { cov: s, shrinkage: lambda }
}

/// Schäfer–Strimmer shrinkage of the correlations towards zero, i.e. of S towards diag(S).
pub fn schafer_strimmer(samples: &DMatrix<f64>) -> Estimate {
    let (m, p) = samples.shape();
    if m < 2 {
        return zero(p);
    }
    let mf = m as f64;
    let xc = centred(samples);
    let mut s = scatter(&xc);
    // Standardise the columns that vary: z_ki = x_ki / √s_ii, so that r_ij = mean_k z_ki z_kj
    // and u_kij = z_ki² z_kj² (scaling first avoids under/overflow of s_ii·s_jj).
    let active: Vec<usize> = (0..p).filter(|&i| s[(i, i)] > 0.0).collect();
    let mut z = DMatrix::<f64>::zeros(m, active.len());
    for (a, &i) in active.iter().enumerate() {
        let sd = s[(i, i)].sqrt();
        for (dst, src) in z.column_mut(a).iter_mut().zip(xc.column(i).iter()) {
            *dst = *src / sd;
        }
    }
    let mut var_sum = 0.0; // Σ [mean_k u_kij − r_ij²]
    let mut r_sq = 0.0; // Σ r_ij²
    for b in 1..active.len() {
        let zb = z.column(b);
        let zb = zb.as_slice();
        for a in 0..b {
            let (cross, cross_sq) = pair_sums(z.column(a).as_slice(), zb);
            let r = cross / mf;
            var_sum += cross_sq / mf - r * r;
            r_sq += r * r;
        }
    }
    let lambda = ratio(var_sum, mf * r_sq);
    shrink_to_diagonal(&mut s, lambda);
    Estimate { cov: s, shrinkage: lambda }
}

/// Rao–Blackwellised Ledoit–Wolf shrinkage towards (tr S / p)·I (Chen et al. 2010, eqs. 17, 19).
pub fn rblw(samples: &DMatrix<f64>) -> Estimate {
    let mf = samples.nrows() as f64;
    shrink_to_scaled_identity(samples, |tr_s2, tr_s_sq, dev| rblw_intensity(mf, tr_s2, tr_s_sq, dev))
}

fn rblw_intensity(mf: f64, tr_s2: f64, tr_s_sq: f64, dev: f64) -> f64 {
    ratio((mf - 2.0) / mf * tr_s2 + tr_s_sq, (mf + 2.0) * dev)
}

fn oas_intensity(mf: f64, pf: f64, tr_s2: f64, tr_s_sq: f64, dev: f64) -> f64 {
    ratio((1.0 - 2.0 / pf) * tr_s2 + tr_s_sq, (mf + 1.0 - 2.0 / pf) * dev)
}

/// Oracle-approximating shrinkage towards (tr S / p)·I (Chen et al. 2010, eq. 23).
pub fn oas(samples: &DMatrix<f64>) -> Estimate {
    let mf = samples.nrows() as f64;
    let pf = samples.ncols() as f64;
    shrink_to_scaled_identity(samples, |tr_s2, tr_s_sq, dev| oas_intensity(mf, pf, tr_s2, tr_s_sq, dev))
}

/// Shared body of rblw and oas. `intensity(tr(S²), (tr S)², ‖S − μI‖_F²)` returns λ*.
fn shrink_to_scaled_identity(samples: &DMatrix<f64>, intensity: impl FnOnce(f64, f64, f64) -> f64) -> Estimate {
    let (m, p) = samples.shape();
    if m < 2 || p == 0 {
        return zero(p);
    }
    let mut s = scatter(&centred(samples));
    let tr: f64 = (0..p).map(|i| s[(i, i)]).sum();
    let mu = tr / p as f64;
    let mut diag_sq = 0.0; // Σ s_ii²
    let mut diag_dev = 0.0; // Σ (s_ii − μ)²
    let mut off_sq = 0.0; // Σ_{i<j} s_ij²
    for j in 0..p {
        let d = s[(j, j)];
        diag_sq += d * d;
        diag_dev += (d - mu) * (d - mu);
        for i in 0..j {
            off_sq += s[(i, j)] * s[(i, j)];
        }
    }
    let tr_s2 = diag_sq + 2.0 * off_sq;
    let dev = diag_dev + 2.0 * off_sq;
    let lambda = intensity(tr_s2, tr * tr, dev);
    let keep = 1.0 - lambda;
    for j in 0..p {
        for i in 0..j {
            let v = keep * s[(i, j)];
            s[(i, j)] = v;
            s[(j, i)] = v;
        }
        s[(j, j)] = keep * s[(j, j)] + lambda * mu;
    }
    Estimate { cov: s, shrinkage: lambda }
}

/// The p × p zero matrix with shrinkage 0 (the answer for m ≤ 1).
fn zero(p: usize) -> Estimate {
    Estimate { cov: DMatrix::zeros(p, p), shrinkage: 0.0 }
}

/// Column-centred copy of `samples` (requires m ≥ 1).
fn centred(samples: &DMatrix<f64>) -> DMatrix<f64> {
    let mf = samples.nrows() as f64;
    let mut xc = samples.clone();
    for mut col in xc.column_iter_mut() {
        let mean = col.iter().sum::<f64>() / mf;
        for v in col.iter_mut() {
            *v -= mean;
        }
    }
    xc
}

/// `XcᵀXc / m` from centred data: upper triangle by column dot products, then mirrored.
fn scatter(xc: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, p) = xc.shape();
    let mf = m as f64;
    let mut s = DMatrix::<f64>::zeros(p, p);
    for j in 0..p {
        let cj = xc.column(j);
        let cj = cj.as_slice();
        for i in 0..=j {
            let v = dot(xc.column(i).as_slice(), cj) / mf;
            s[(i, j)] = v;
            s[(j, i)] = v;
        }
    }
    s
}

/// For column-major `xs` (m rows, `len` columns), adds 2·g² to `gram_sq` for the dot products g
/// of row `a` with rows b, b+1, … in groups of `W` while a whole group fits (in b order, each
/// sum in column order); returns the first row not done.
fn dots_with<const W: usize>(xs: &[f64], m: usize, len: usize, a: usize, mut b: usize, gram_sq: &mut f64) -> usize {
    while b + W <= m {
        let mut g = [0.0f64; W];
        for k in 0..len {
            let x = xs[k * m + a];
            let rows: &[f64; W] = xs[k * m + b..k * m + b + W].try_into().expect("W elements");
            for (g, r) in g.iter_mut().zip(rows) {
                *g += x * r;
            }
        }
        for g in g {
            *gram_sq += 2.0 * g * g;
        }
        b += W;
    }
    b
}

/// Σ_k a_k b_k.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// (Σ_k a_k b_k, Σ_k a_k² b_k²) in one pass.
fn pair_sums(a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut cross = 0.0;
    let mut cross_sq = 0.0;
    for (x, y) in a.iter().zip(b) {
        let w = x * y;
        cross += w;
        cross_sq += w * w;
    }
    (cross, cross_sq)
}

/// `num / den` clamped to [0, 1]; 0 when `den` is not positive or the result is NaN.
fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 {
        let r = num / den;
        if r >= 1.0 {
            return 1.0;
        }
        if r > 0.0 {
            return r;
        }
    }
    0.0 // zero/negative/NaN denominator, or a negative/NaN ratio
}

/// Given S with its upper triangle (and diagonal) filled, writes `(1 − λ) S + λ diag(S)` into
/// the whole matrix: off-diagonals scaled by 1 − λ and mirrored, diagonal kept exactly.
fn shrink_to_diagonal(s: &mut DMatrix<f64>, lambda: f64) {
    let keep = 1.0 - lambda;
    let p = s.ncols();
    for j in 0..p {
        for i in 0..j {
            let v = keep * s[(i, j)];
            s[(i, j)] = v;
            s[(j, i)] = v;
        }
    }
}
