//! The Moore-Penrose pseudoinverse, section 5.3.1:
//! `J^† = V Σ^† U^T = Σ_{i <= r} σ_i^{-1} v_i u_i^T`, `r = rank(J)`, which is
//! `J^T (J J^T)^{-1}` when `J J^T` is invertible.
//!
//! [`PseudoInverse`] computes it without an SVD when it can: ignoring the
//! exactly-zero columns (joints masked out), with `k` non-zero columns `A_S`,
//! it uses `A_S^T (A_S A_S^T)^{-1}` if `k >= m` and `(A_S^T A_S)^{-1} A_S^T` if
//! `k < m`, through a Cholesky factorisation of the Gram matrix, provided
//! every pivot is above [`PIVOT_RATIO`] times its largest diagonal entry
//! (`A_S` of full rank and `cond(A_S)` below about 100, so the result is within
//! ~1e-11 relative of the SVD form). Otherwise it uses the SVD. Both give the
//! same operator; the first is several times faster, which matters in the
//! solver loop and in the continuous inverse.

use super::mat::{dot, InverseMatrix, TaskMatrix, MAX_DOF};
use super::spectral::Gains;
use super::svd::Svd;

/// Smallest accepted Cholesky pivot of `J J^T`, relative to its largest
/// diagonal entry; below it the SVD is used.
pub const PIVOT_RATIO: f64 = 1e-4;

/// Gains `1/σ_i` for `σ_i` above [`Svd::rank_tolerance`], 0 otherwise.
pub fn pseudoinverse_gains(svd: &Svd) -> Gains {
    let tol = svd.rank_tolerance();
    Gains::from_fn(svd, |_, s| if s > tol { 1.0 / s } else { 0.0 })
}

/// `out = J^†` (`n x m`) from the SVD of `J`.
pub fn pseudoinverse(svd: &Svd, out: &mut InverseMatrix) {
    pseudoinverse_gains(svd).form(svd, out);
}

/// `out = a^†` (`n x m`), decomposing `a` into `svd` (scratch).
pub fn pseudoinverse_of(a: &TaskMatrix, svd: &mut Svd, out: &mut InverseMatrix) {
    svd.compute(a);
    pseudoinverse(svd, out);
}

/// Scratch for the pseudoinverse by Cholesky with SVD fallback.
#[derive(Debug, Clone, Default)]
pub struct PseudoInverse {
    /// Lower Cholesky factor of the Gram matrix (row-major, `g x g`).
    chol: [[f64; MAX_DOF]; MAX_DOF],
    /// The non-zero columns of the last matrix.
    columns: [usize; MAX_DOF],
    n_columns: usize,
    /// Whether the last factorisation was of `A A^T` (rows) or `A_S^T A_S`.
    by_rows: bool,
    /// SVD used when the Cholesky path is refused.
    svd: Svd,
    used_svd: bool,
}

impl PseudoInverse {
    /// Fresh scratch.
    pub fn new() -> PseudoInverse {
        PseudoInverse::default()
    }

    /// Whether the last call fell back to the SVD.
    pub fn used_svd(&self) -> bool {
        self.used_svd
    }

    /// The SVD of the last fallback (valid only when [`PseudoInverse::used_svd`]).
    pub fn svd(&self) -> &Svd {
        &self.svd
    }

    /// `out = a^† e` (`e` has `m` entries, `out` has `n`).
    pub fn apply(&mut self, a: &TaskMatrix, e: &[f64], out: &mut [f64]) {
        if self.factor(a) {
            self.apply_factored(a, &e[..a.rows()], &mut out[..a.cols()]);
        } else {
            self.svd.compute(a);
            pseudoinverse_gains(&self.svd).apply(&self.svd, e, out);
        }
    }

    /// `out = a^T (a a^T + λ² I)^{-1} e`, the damped pseudoinverse of
    /// section 5.3.3, by Cholesky when well conditioned, else by the SVD.
    pub fn apply_damped(&mut self, a: &TaskMatrix, lambda: f64, e: &[f64], out: &mut [f64]) {
        let m = a.rows();
        for i in 0..m {
            for j in 0..=i {
                self.chol[i][j] = dot(a.row(i), a.row(j));
            }
            self.chol[i][i] += lambda * lambda;
        }
        self.by_rows = true;
        self.used_svd = !self.cholesky(m);
        if self.used_svd {
            self.svd.compute(a);
            super::damped::damped_gains(&self.svd, lambda).apply(&self.svd, e, out);
        } else {
            self.apply_factored(a, &e[..m], &mut out[..a.cols()]);
        }
    }

    /// `out = a^†` (`n x m`).
    pub fn form(&mut self, a: &TaskMatrix, out: &mut InverseMatrix) {
        let (m, n) = (a.rows(), a.cols());
        if !self.factor(a) {
            self.svd.compute(a);
            pseudoinverse(&self.svd, out);
            return;
        }
        out.reset(n, m);
        let g = if self.by_rows { m } else { self.n_columns };
        // Rows of the inverse Gram matrix, G^{-1} (symmetric).
        let mut ginv = [[0.0; MAX_DOF]; MAX_DOF];
        for (k, row) in ginv[..g].iter_mut().enumerate() {
            row[k] = 1.0;
            self.solve(&mut row[..g]);
        }
        if self.by_rows {
            // a^T G^{-1}: row r is Σ_i a[i][r] G^{-1}[i][..]
            for r in 0..n {
                let dst = out.row_mut(r);
                for (i, gi) in ginv[..m].iter().enumerate() {
                    let air = a[(i, r)];
                    if air != 0.0 {
                        for (d, &x) in dst.iter_mut().zip(&gi[..m]) {
                            *d += air * x;
                        }
                    }
                }
            }
        } else {
            // (a_S^T a_S)^{-1} a_S^T: row c_k is Σ_j G^{-1}[k][j] a[..][c_j]
            for (gk, &ck) in ginv[..g].iter().zip(&self.columns[..g]) {
                for (&w, &cj) in gk[..g].iter().zip(&self.columns[..g]) {
                    for i in 0..m {
                        out[(ck, i)] += w * a[(i, cj)];
                    }
                }
            }
        }
    }

    /// `out = a^† e` with the factorisation already done.
    fn apply_factored(&self, a: &TaskMatrix, e: &[f64], out: &mut [f64]) {
        let m = a.rows();
        if self.by_rows {
            let mut y = [0.0; MAX_DOF];
            y[..m].copy_from_slice(e);
            self.solve(&mut y[..m]);
            a.tr_mul_vec(&y[..m], out);
        } else {
            let k = self.n_columns;
            let mut y = [0.0; MAX_DOF];
            for (yc, &c) in y[..k].iter_mut().zip(&self.columns) {
                *yc = (0..m).map(|i| a[(i, c)] * e[i]).sum();
            }
            self.solve(&mut y[..k]);
            out.fill(0.0);
            for (&yc, &c) in y[..k].iter().zip(&self.columns) {
                out[c] = yc;
            }
        }
    }

    /// Cholesky-factors the Gram matrix of `a` (rows or non-zero columns);
    /// false if the matrix is not well conditioned enough.
    fn factor(&mut self, a: &TaskMatrix) -> bool {
        let (m, n) = (a.rows(), a.cols());
        self.n_columns = 0;
        for c in 0..n {
            if (0..m).any(|i| a[(i, c)] != 0.0) {
                self.columns[self.n_columns] = c;
                self.n_columns += 1;
            }
        }
        let k = self.n_columns;
        self.by_rows = k >= m;
        let g = if self.by_rows { m } else { k };
        if self.by_rows {
            for i in 0..m {
                for j in 0..=i {
                    self.chol[i][j] = dot(a.row(i), a.row(j));
                }
            }
        } else {
            for i in 0..k {
                for j in 0..=i {
                    let (ci, cj) = (self.columns[i], self.columns[j]);
                    self.chol[i][j] = (0..m).map(|r| a[(r, ci)] * a[(r, cj)]).sum();
                }
            }
        }
        self.used_svd = !self.cholesky(g);
        !self.used_svd
    }

    /// In-place Cholesky of the `g x g` lower triangle; false if a pivot is
    /// at most [`PIVOT_RATIO`] times the largest diagonal entry.
    fn cholesky(&mut self, g: usize) -> bool {
        let max_diag = (0..g).map(|i| self.chol[i][i]).fold(0.0, f64::max);
        if g == 0 || !(max_diag > 0.0 && max_diag.is_finite()) {
            return false;
        }
        let floor = PIVOT_RATIO * max_diag;
        for j in 0..g {
            let mut d = self.chol[j][j];
            for k in 0..j {
                d -= self.chol[j][k] * self.chol[j][k];
            }
            if d.is_nan() || d <= floor {
                return false;
            }
            let l = d.sqrt();
            self.chol[j][j] = l;
            for i in j + 1..g {
                let mut s = self.chol[i][j];
                for k in 0..j {
                    s -= self.chol[i][k] * self.chol[j][k];
                }
                self.chol[i][j] = s / l;
            }
        }
        true
    }

    /// Solves `L L^T y = b` in place (`y.len()` = the Gram size).
    fn solve(&self, y: &mut [f64]) {
        let g = y.len();
        for i in 0..g {
            let s: f64 = (0..i).map(|k| self.chol[i][k] * y[k]).sum();
            y[i] = (y[i] - s) / self.chol[i][i];
        }
        for i in (0..g).rev() {
            let s: f64 = (i + 1..g).map(|k| self.chol[k][i] * y[k]).sum();
            y[i] = (y[i] - s) / self.chol[i][i];
        }
    }
}
