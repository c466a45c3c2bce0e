//! The joint Gaussian proposal N(U′, Σ′) over the whole control sequence (length mT).
//!
//! Σ′ is kept with its Cholesky factor A (Σ′ = A Aᵀ) so that a sample is ε = A z with
//! z ~ N(0, I). A diagonal Σ′ (plain MPPI, μ-AIS, the first batch) is stored as per-element
//! standard deviations, so sampling costs O(mT); a dense Σ′ costs O((mT)²) per sample.

use nalgebra::DMatrix;

#[derive(Clone, Debug)]
enum Factor {
    /// Σ′ = diag(std²).
    Diagonal(Vec<f64>),
    /// Lower-triangular A, packed by rows: row i holds A[i][0..=i] at offset i(i+1)/2.
    Dense(Vec<f64>),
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
            Factor::Dense(_) => self.factor = Factor::Diagonal(variances.iter().map(|v| v.sqrt()).collect()),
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
        let chol = nalgebra::Cholesky::new(cov.clone()).ok_or("covariance is not positive definite")?;
        let l = chol.l_dirty();
        let mut packed = match std::mem::replace(&mut self.factor, Factor::Dense(Vec::new())) {
            Factor::Dense(mut p) => {
                p.clear();
                p
            }
            Factor::Diagonal(_) => Vec::with_capacity(n * (n + 1) / 2),
        };
        for i in 0..n {
            for j in 0..=i {
                packed.push(l[(i, j)]);
            }
        }
        self.factor = Factor::Dense(packed);
        Ok(())
    }

    /// Writes ε = A z: a draw from N(0, Σ′) given standard normals `z`.
    pub fn correlate(&self, z: &[f64], eps: &mut [f64]) {
        match &self.factor {
            Factor::Diagonal(s) => {
                for ((e, &zi), &si) in eps.iter_mut().zip(z).zip(s) {
                    *e = si * zi;
                }
            }
            Factor::Dense(a) => {
                let mut off = 0;
                for (i, e) in eps.iter_mut().enumerate() {
                    let row = &a[off..off + i + 1];
                    *e = row.iter().zip(z).map(|(aij, zj)| aij * zj).sum();
                    off += i + 1;
                }
            }
        }
    }

    /// Writes y = A⁻¹ v (forward substitution): whitens a vector drawn from N(0, Σ′).
    pub fn whiten(&self, v: &[f64], y: &mut [f64]) {
        match &self.factor {
            Factor::Diagonal(s) => {
                for ((yi, &vi), &si) in y.iter_mut().zip(v).zip(s) {
                    *yi = vi / si;
                }
            }
            Factor::Dense(a) => {
                let mut off = 0;
                for i in 0..v.len() {
                    let row = &a[off..off + i + 1];
                    let partial: f64 = row[..i].iter().zip(&y[..i]).map(|(aij, yj)| aij * yj).sum();
                    y[i] = (v[i] - partial) / row[i];
                    off += i + 1;
                }
            }
        }
    }

    /// Σ′ as a dense matrix (A Aᵀ), for inspection and tests.
    pub fn covariance(&self) -> DMatrix<f64> {
        let n = self.dim();
        match &self.factor {
            Factor::Diagonal(s) => DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, s.iter().map(|x| x * x))),
            Factor::Dense(a) => {
                let row = |i: usize| &a[i * (i + 1) / 2..i * (i + 1) / 2 + i + 1];
                DMatrix::from_fn(n, n, |i, j| {
                    let (ri, rj) = (row(i), row(j));
                    (0..=i.min(j)).map(|k| ri[k] * rj[k]).sum()
                })
            }
        }
    }
}
