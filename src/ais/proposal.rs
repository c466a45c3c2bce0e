//! The joint Gaussian proposal N(U′, Σ′) over the whole control sequence (length mT).
//!
//! Σ′ is kept in a form that makes a sample cheap:
//! - diagonal (plain MPPI, μ-AIS, the first batch): per-element standard deviations, ε = s ∘ z,
//!   O(mT) per sample;
//! - diagonal plus low rank, Σ′ = D + Σ_j v_j v_jᵀ (what CE's shrinkage estimators, μΣ-AIS and
//!   PMC produce: a few weighted sample deviations plus a diagonal): ε = √D ∘ z + Σ_j ζ_j v_j with
//!   ζ ~ N(0, I_r) drawn after z, O(mT·r) per sample and no mT×mT matrix at all;
//! - dense (CMA-ES): the Cholesky factor A (Σ′ = A Aᵀ), ε = A z, O((mT)²) per sample.

use crate::lanes::{Lane, Lanes};
use nalgebra::DMatrix;

#[derive(Clone, Debug)]
enum Factor {
    /// Σ′ = diag(std²).
    Diagonal(Vec<f64>),
    /// Lower-triangular A, packed by rows: row i holds A[i][0..=i] at offset i(i+1)/2.
    Dense(Vec<f64>),
    /// Σ′ = diag(std²) + Σ_j v_j v_jᵀ, the r vectors v_j stored one after another.
    LowRank { std: Vec<f64>, vectors: Vec<f64> },
}

/// A Gaussian proposal over control sequences: mean U′ and covariance Σ′ (held as its factor).
#[derive(Clone, Debug)]
pub struct Proposal {
    /// U′: the mean the next batch is drawn around (interleaved by time step).
    pub mean: Vec<f64>,
    factor: Factor,
}

impl Proposal {
    /// A proposal with a diagonal covariance given by its variances.
    pub fn diagonal(mean: Vec<f64>, variances: &[f64]) -> Proposal {
        Proposal { mean, factor: Factor::Diagonal(variances.iter().map(|v| v.sqrt()).collect()) }
    }

    /// Length mT of the sequences.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Whether Σ′ is currently diagonal.
    pub fn is_diagonal(&self) -> bool {
        matches!(self.factor, Factor::Diagonal(_))
    }

    /// Replaces Σ′ by a diagonal covariance with these variances (reusing the buffers).
    pub fn set_diagonal(&mut self, variances: &[f64]) {
        match &mut self.factor {
            Factor::Diagonal(s) => {
                s.clear();
                s.extend(variances.iter().map(|v| v.sqrt()));
            }
            _ => self.factor = Factor::Diagonal(variances.iter().map(|v| v.sqrt()).collect()),
        }
    }

    /// Replaces Σ′ by diag(`variances`) + Σ_j v_j v_jᵀ, with the vectors v_j (each of length mT)
    /// one after another in `vectors`. Fails, leaving Σ′ unchanged, when a value is not finite
    /// or a variance is not positive (then Σ′ would not be positive definite).
    pub fn set_low_rank(&mut self, variances: &[f64], vectors: &[f64]) -> Result<(), &'static str> {
        let n = self.dim();
        assert!(
            variances.len() == n && vectors.len().is_multiple_of(n.max(1)),
            "low-rank covariance size must match the sequence length"
        );
        if variances.iter().chain(vectors).any(|v| !v.is_finite()) {
            return Err("covariance has non-finite entries");
        }
        if variances.iter().any(|&v| v <= 0.0) {
            return Err("covariance is not positive definite");
        }
        self.factor = Factor::LowRank { std: variances.iter().map(|v| v.sqrt()).collect(), vectors: vectors.to_vec() };
        Ok(())
    }

    /// Standard normals a sample needs beyond the mT of z: the rank r of a low-rank Σ′, else 0.
    pub fn extra_normals(&self) -> usize {
        match &self.factor {
            Factor::LowRank { vectors, .. } => vectors.len() / self.dim().max(1),
            _ => 0,
        }
    }

    /// Replaces Σ′ by a dense symmetric covariance. Fails, leaving Σ′ unchanged, when it is not
    /// positive definite or not finite.
    pub fn set_dense(&mut self, cov: &DMatrix<f64>) -> Result<(), &'static str> {
        let n = self.dim();
        assert_eq!(cov.nrows(), n, "covariance size must match the sequence length");
        if cov.iter().any(|v| !v.is_finite()) {
            return Err("covariance has non-finite entries");
        }
        self.factor_lower(cov.as_slice().to_vec())
    }

    /// Replaces Σ′ by `scale`·C for a symmetric C given by its upper triangle, row-major in
    /// `upper` (n × n; entries below the diagonal are ignored). The same bits as
    /// [`Proposal::set_dense`] of the matrix `scale`·C, without forming it.
    pub fn set_dense_upper(&mut self, upper: &[f64], scale: f64) -> Result<(), &'static str> {
        let n = self.dim();
        assert_eq!(upper.len(), n * n, "covariance size must match the sequence length");
        // Row-major upper = column-major lower: what the Cholesky reads.
        let l: Vec<f64> = upper.iter().map(|v| v * scale).collect();
        if (0..n).any(|i| l[i * n + i..(i + 1) * n].iter().any(|v| !v.is_finite())) {
            return Err("covariance has non-finite entries");
        }
        self.factor_lower(l)
    }

    /// Factors the covariance whose lower triangle is in column-major `l` (finite) and packs A.
    fn factor_lower(&mut self, mut l: Vec<f64>) -> Result<(), &'static str> {
        let n = self.dim();
        if !cholesky_in_place(&mut l, n) {
            return Err("covariance is not positive definite");
        }
        let mut packed = match std::mem::replace(&mut self.factor, Factor::Dense(Vec::new())) {
            Factor::Dense(mut p) => {
                p.clear();
                p
            }
            _ => Vec::with_capacity(n * (n + 1) / 2),
        };
        for i in 0..n {
            packed.extend((0..=i).map(|j| l[j * n + i]));
        }
        self.factor = Factor::Dense(packed);
        Ok(())
    }

    /// Writes a draw from N(0, Σ′) given standard normals `z` (mT of them, then
    /// [`Proposal::extra_normals`] more): ε = A z for a factor A of Σ′.
    pub fn correlate(&self, z: &[f64], eps: &mut [f64]) {
        let n = self.dim();
        eps.copy_from_slice(&z[..n]);
        self.correlate_in_place(eps, &z[n..]);
    }

    /// Replaces every row z of `rows` (sequences of length mT, one after another) by a draw
    /// ε from N(0, Σ′); `extra` holds each row's [`Proposal::extra_normals`] further normals.
    /// Every element of ε is summed in one fixed order (a dense factor runs on lanes of samples,
    /// each lane in the scalar order), so the result depends on neither lane width nor batch.
    pub fn correlate_in_place(&self, rows: &mut [f64], extra: &[f64]) {
        let n = self.dim();
        match &self.factor {
            Factor::LowRank { std, vectors } => {
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has AVX-512F, checked just above.
                    return unsafe { low_rank_avx512(std, vectors, rows, extra) };
                }
                low_rank(std, vectors, rows, extra)
            }
            Factor::Diagonal(s) => {
                for row in rows.chunks_exact_mut(n) {
                    row.iter_mut().zip(s).for_each(|(e, si)| *e *= si);
                }
            }
            Factor::Dense(a) => {
                #[cfg(target_arch = "x86_64")]
                {
                    if std::arch::is_x86_feature_detected!("avx512f") {
                        // SAFETY: the CPU has AVX-512F, checked just above.
                        return unsafe { dense_avx512(a, n, rows) };
                    }
                    if std::arch::is_x86_feature_detected!("avx2") {
                        // SAFETY: the CPU has AVX2, checked just above.
                        return unsafe { dense_avx2(a, n, rows) };
                    }
                }
                dense_lanes::<8>(a, n, rows)
            }
        }
    }

    /// Writes y = A⁻¹ v (forward substitution): whitens a vector drawn from N(0, Σ′).
    pub fn whiten(&self, v: &[f64], y: &mut [f64]) {
        y.copy_from_slice(v);
        self.whiten_in_place(y);
    }

    /// Replaces every row v of `rows` (sequences of length mT, one after another) by A⁻¹ v. A
    /// dense factor is applied to lanes of rows at once, each lane in the scalar order, so the
    /// result does not depend on the lane width or on how many rows come together.
    pub fn whiten_in_place(&self, rows: &mut [f64]) {
        let n = self.dim();
        match &self.factor {
            Factor::Diagonal(s) => {
                for row in rows.chunks_exact_mut(n) {
                    row.iter_mut().zip(s).for_each(|(y, si)| *y /= si);
                }
            }
            Factor::Dense(a) => {
                #[cfg(target_arch = "x86_64")]
                {
                    if std::arch::is_x86_feature_detected!("avx512f") {
                        // SAFETY: the CPU has AVX-512F, checked just above.
                        return unsafe { whiten_avx512(a, n, rows) };
                    }
                    if std::arch::is_x86_feature_detected!("avx2") {
                        // SAFETY: the CPU has AVX2, checked just above.
                        return unsafe { whiten_avx2(a, n, rows) };
                    }
                }
                whiten_lanes::<8>(a, n, rows)
            }
            Factor::LowRank { .. } => {
                // Not on any hot path (CMA-ES, the one caller, keeps a dense factor).
                let mut dense = self.clone();
                dense.set_dense(&self.covariance()).expect("D + VVᵀ with D > 0 is positive definite");
                dense.whiten_in_place(rows);
            }
        }
    }

    /// Σ′ v, from the factor (no mT × mT matrix): what the page's views project Σ′ with.
    pub fn covariance_times(&self, v: &[f64]) -> Vec<f64> {
        let n = self.dim();
        match &self.factor {
            Factor::Diagonal(s) => s.iter().zip(v).map(|(s, v)| s * s * v).collect(),
            Factor::LowRank { std, vectors } => {
                let mut out: Vec<f64> = std.iter().zip(v).map(|(s, v)| s * s * v).collect();
                for u in vectors.chunks_exact(n) {
                    let dot: f64 = u.iter().zip(v).map(|(a, b)| a * b).sum();
                    out.iter_mut().zip(u).for_each(|(o, u)| *o += dot * u);
                }
                out
            }
            Factor::Dense(a) => {
                // w = Aᵀ v, then A w; row i of A is packed at i(i+1)/2.
                let mut w = vec![0.0; n];
                for i in 0..n {
                    let row = &a[i * (i + 1) / 2..i * (i + 1) / 2 + i + 1];
                    w[..=i].iter_mut().zip(row).for_each(|(w, a)| *w += a * v[i]);
                }
                (0..n)
                    .map(|i| a[i * (i + 1) / 2..i * (i + 1) / 2 + i + 1].iter().zip(&w).map(|(a, w)| a * w).sum())
                    .collect()
            }
        }
    }

    /// The diagonal of Σ′ (each element's variance), from the factor without the dense matrix:
    /// what the page's spread chart shows of each batch.
    pub fn variances(&self) -> Vec<f64> {
        let n = self.dim();
        match &self.factor {
            Factor::Diagonal(s) => s.iter().map(|s| s * s).collect(),
            Factor::LowRank { std, vectors } => {
                let mut out: Vec<f64> = std.iter().map(|s| s * s).collect();
                for v in vectors.chunks_exact(n) {
                    out.iter_mut().zip(v).for_each(|(o, v)| *o += v * v);
                }
                out
            }
            Factor::Dense(a) => {
                (0..n).map(|i| a[i * (i + 1) / 2..i * (i + 1) / 2 + i + 1].iter().map(|x| x * x).sum()).collect()
            }
        }
    }

    /// Σ′ as a dense matrix (A Aᵀ), for inspection and tests.
    pub fn covariance(&self) -> DMatrix<f64> {
        let n = self.dim();
        match &self.factor {
            Factor::Diagonal(s) => {
                DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, s.iter().map(|x| x * x)))
            }
            Factor::Dense(a) => {
                let row = |i: usize| &a[i * (i + 1) / 2..i * (i + 1) / 2 + i + 1];
                DMatrix::from_fn(n, n, |i, j| {
                    let (ri, rj) = (row(i), row(j));
                    (0..=i.min(j)).map(|k| ri[k] * rj[k]).sum()
                })
            }
            Factor::LowRank { std, vectors } => {
                let mut c = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, std.iter().map(|x| x * x)));
                for v in vectors.chunks_exact(n) {
                    for i in 0..n {
                        for j in 0..n {
                            c[(i, j)] += v[i] * v[j];
                        }
                    }
                }
                c
            }
        }
    }
}

/// The lower Cholesky factor L (Σ = L Lᵀ) of the column-major n × n matrix `a`, in place (the
/// lower triangle; the upper one is used as scratch); false when Σ is not positive definite. The
/// arithmetic of nalgebra's `Cholesky::new` (left-looking by columns: L_ij = (Σ_ij + Σ_k
/// (−L_jk) L_ik in the order of k) / L_jj, L_jj the square root of that sum at i = j), so the
/// bits are the same (tested), but each column is summed in registers over tiles of rows.
pub fn cholesky_in_place(a: &mut [f64], n: usize) -> bool {
    assert_eq!(a.len(), n * n, "an n × n matrix");
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F, checked just above.
            return unsafe { cholesky_avx512(a, n) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { cholesky_avx2(a, n) };
        }
    }
    cholesky_lanes::<8>(a, n)
}

/// Columns of L formed together: their sums over the earlier columns share every load.
const CHOLESKY_BLOCK: usize = 4;

#[inline(always)]
fn cholesky_lanes<const W: usize>(a: &mut [f64], n: usize) -> bool {
    const B: usize = CHOLESKY_BLOCK;
    for j in (0..n).step_by(B) {
        let bw = B.min(n - j);
        // 1. Every column j + b of the block (b < bw), rows i ≥ j, gets its terms k < j, in the
        //    order of k. Rows above a column's diagonal are computed too and never read.
        let mut i = j;
        while i + W <= n {
            let mut acc = [Lanes::<W>::splat(0.0); B];
            for (b, acc) in acc.iter_mut().enumerate().take(bw) {
                *acc = Lanes::from_slice(&a[(j + b) * n + i..]);
            }
            for k in 0..j {
                let x = Lanes::<W>::from_slice(&a[k * n + i..]);
                for (b, acc) in acc.iter_mut().enumerate().take(bw) {
                    *acc = *acc + Lanes::splat(-a[k * n + j + b]) * x;
                }
            }
            for (b, acc) in acc.iter().enumerate().take(bw) {
                acc.write_to(&mut a[(j + b) * n + i..]);
            }
            i += W;
        }
        for i in i..n {
            for b in 0..bw {
                let mut acc = a[(j + b) * n + i];
                for k in 0..j {
                    acc += -a[k * n + j + b] * a[k * n + i];
                }
                a[(j + b) * n + i] = acc;
            }
        }
        // 2. Within the block, column by column: the terms of the block's earlier columns (in
        //    order, after all k < j), then the pivot and the division.
        for col in j..j + bw {
            for kk in j..col {
                let f = -a[kk * n + col];
                let (done, rest) = a.split_at_mut(col * n);
                rest[col..n].iter_mut().zip(&done[kk * n + col..kk * n + n]).for_each(|(y, x)| *y += f * x);
            }
            let diag = a[col * n + col];
            // nalgebra's test: a zero, negative or NaN pivot has no real non-zero square root.
            if diag.is_nan() || diag <= 0.0 {
                return false;
            }
            let denom = diag.sqrt();
            a[col * n + col] = denom;
            a[col * n + col + 1..(col + 1) * n].iter_mut().for_each(|x| *x /= denom);
        }
    }
    true
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn cholesky_avx512(a: &mut [f64], n: usize) -> bool {
    cholesky_lanes::<16>(a, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn cholesky_avx2(a: &mut [f64], n: usize) -> bool {
    cholesky_lanes::<8>(a, n)
}

/// ε = A z for every row of `rows`, W samples at a time (A packed lower-triangular by rows).
#[inline(always)]
fn dense_lanes<const W: usize>(a: &[f64], n: usize, rows: &mut [f64]) {
    let count = rows.len() / n;
    let mut zt = vec![Lanes::<W>::splat(0.0); n];
    for group in (0..count).step_by(W) {
        let used = W.min(count - group);
        for (j, z) in zt.iter_mut().enumerate() {
            for l in 0..used {
                z.0[l] = rows[(group + l) * n + j];
            }
        }
        // Two rows of A at a time share every load of z; each row sums in the order of j.
        let mut i = 0;
        while i + 2 <= n {
            let (ra, rb) = (&a[i * (i + 1) / 2..][..i + 1], &a[(i + 1) * (i + 2) / 2..][..i + 2]);
            let (mut acc_a, mut acc_b) = (Lanes::<W>::splat(0.0), Lanes::<W>::splat(0.0));
            for ((&aij, &bij), &zj) in ra.iter().zip(rb).zip(&zt) {
                acc_a = acc_a + Lanes::splat(aij) * zj;
                acc_b = acc_b + Lanes::splat(bij) * zj;
            }
            acc_b = acc_b + Lanes::splat(rb[i + 1]) * zt[i + 1];
            for l in 0..used {
                rows[(group + l) * n + i] = acc_a.0[l];
                rows[(group + l) * n + i + 1] = acc_b.0[l];
            }
            i += 2;
        }
        if i < n {
            let mut acc = Lanes::<W>::splat(0.0);
            for (&aij, &zj) in a[i * (i + 1) / 2..][..i + 1].iter().zip(&zt) {
                acc = acc + Lanes::splat(aij) * zj;
            }
            for l in 0..used {
                rows[(group + l) * n + i] = acc.0[l];
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn dense_avx512(a: &[f64], n: usize, rows: &mut [f64]) {
    dense_lanes::<32>(a, n, rows)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dense_avx2(a: &[f64], n: usize, rows: &mut [f64]) {
    dense_lanes::<16>(a, n, rows)
}

/// ε = √D ∘ z + Σ_j ζ_j v_j for every row z of `rows` with its ζ in `extra`. Each element is
/// z·√D then plus ζ_j v_j in the order of j, whatever the blocking: two rows and `TILE`
/// elements at a time, the sums held in registers, so each v_j is read once per pair of rows.
#[inline(always)]
fn low_rank(std: &[f64], vectors: &[f64], rows: &mut [f64], extra: &[f64]) {
    const TILE: usize = 8;
    let n = std.len();
    let r = vectors.len() / n;
    let full = n - n % TILE;
    let last_row = (rows.len() / n).saturating_sub(1);
    let mut pairs = rows.chunks_exact_mut(2 * n);
    for (p, pair) in pairs.by_ref().enumerate() {
        let (a, b) = pair.split_at_mut(n);
        let (za, zb) = (&extra[2 * p * r..(2 * p + 1) * r], &extra[(2 * p + 1) * r..(2 * p + 2) * r]);
        for i in (0..full).step_by(TILE) {
            let s = Lanes::<TILE>::from_slice(&std[i..]);
            let mut ea = Lanes::<TILE>::from_slice(&a[i..]) * s;
            let mut eb = Lanes::<TILE>::from_slice(&b[i..]) * s;
            for (j, (&ca, &cb)) in za.iter().zip(zb).enumerate() {
                let v = Lanes::<TILE>::from_slice(&vectors[j * n + i..]);
                ea = ea + Lanes::splat(ca) * v;
                eb = eb + Lanes::splat(cb) * v;
            }
            ea.write_to(&mut a[i..]);
            eb.write_to(&mut b[i..]);
        }
        for (row, zeta) in [(a, za), (b, zb)] {
            low_rank_tail(std, vectors, row, zeta, full);
        }
    }
    let last = pairs.into_remainder();
    if !last.is_empty() {
        low_rank_tail(std, vectors, last, &extra[last_row * r..(last_row + 1) * r], 0);
    }
}

/// Elements `from..` of one row of [`low_rank`], one at a time (same order of operations).
#[inline(always)]
fn low_rank_tail(std: &[f64], vectors: &[f64], row: &mut [f64], zeta: &[f64], from: usize) {
    let n = std.len();
    row[from..].iter_mut().zip(&std[from..]).for_each(|(e, s)| *e *= s);
    for (v, &z) in vectors.chunks_exact(n).zip(zeta) {
        row[from..].iter_mut().zip(&v[from..]).for_each(|(e, vi)| *e += z * vi);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn low_rank_avx512(std: &[f64], vectors: &[f64], rows: &mut [f64], extra: &[f64]) {
    low_rank(std, vectors, rows, extra)
}

/// A⁻¹ v for every row of `rows` by forward substitution, W rows at a time: y_i =
/// (v_i − Σ_{j<i} A[i][j] y_j) / A[i][i], the sum from −0 in the order of j.
#[inline(always)]
fn whiten_lanes<const W: usize>(a: &[f64], n: usize, rows: &mut [f64]) {
    let count = rows.len() / n;
    let mut yt = vec![Lanes::<W>::splat(0.0); n];
    for group in (0..count).step_by(W) {
        let used = W.min(count - group);
        for (j, y) in yt.iter_mut().enumerate() {
            for l in 0..W {
                // Unused lanes whiten a copy of the last row (finite, discarded).
                y.0[l] = rows[(group + l.min(used - 1)) * n + j];
            }
        }
        // Two rows at a time: both sums over j < i share the loads of y; row i + 1 then adds
        // its term in y_i, so each sum keeps the order of j.
        let mut i = 0;
        while i < n {
            let ra = &a[i * (i + 1) / 2..][..i + 1];
            let mut acc_a = Lanes::<W>::splat(-0.0);
            if i + 1 < n {
                let rb = &a[(i + 1) * (i + 2) / 2..][..i + 2];
                let mut acc_b = Lanes::<W>::splat(-0.0);
                for ((&aij, &bij), &yj) in ra[..i].iter().zip(rb).zip(&yt[..i]) {
                    acc_a = acc_a + Lanes::splat(aij) * yj;
                    acc_b = acc_b + Lanes::splat(bij) * yj;
                }
                yt[i] = (yt[i] - acc_a) / Lanes::splat(ra[i]);
                acc_b = acc_b + Lanes::splat(rb[i]) * yt[i];
                yt[i + 1] = (yt[i + 1] - acc_b) / Lanes::splat(rb[i + 1]);
                i += 2;
            } else {
                for (&aij, &yj) in ra[..i].iter().zip(&yt[..i]) {
                    acc_a = acc_a + Lanes::splat(aij) * yj;
                }
                yt[i] = (yt[i] - acc_a) / Lanes::splat(ra[i]);
                i += 1;
            }
        }
        for (j, y) in yt.iter().enumerate() {
            for l in 0..used {
                rows[(group + l) * n + j] = y.0[l];
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn whiten_avx512(a: &[f64], n: usize, rows: &mut [f64]) {
    whiten_lanes::<32>(a, n, rows)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn whiten_avx2(a: &[f64], n: usize, rows: &mut [f64]) {
    whiten_lanes::<16>(a, n, rows)
}
