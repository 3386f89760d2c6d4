//! The continuous inverse of eq. (31) with the smooth filter of section
//! 5.4.1 inside every term:
//!
//! `K = Σ_Q (Π_{i∈Q} f_i) (Π_{i∉Q} (1 - f_i)) (Ĵ_Q)^†`, `Ĵ_Q` the smoothly
//! filtered Jacobian of the joints in `Q` only (`f_i = 1 - h_i` the freedom
//! of joint `i`), and its companion `R = Σ_Q (...) (Ĵ_Q)^† Ĵ_Q` (`n x n`),
//! so that `I - R` is the continuous null-space projector of the level.
//!
//! Filtering each term, rather than filtering `J` and then removing blocked
//! columns (whose remainder may be singular: three blocked joints of the
//! laparoscopic arm leave its free part rank-deficient), keeps every term's
//! gains at most `1/σ0`, so `K` stays continuous in `q` also when joints at
//! their limits leave the rest of the arm singular. Each term decomposes
//! only the free columns (`m x |Q|`), so blocked joints never move.

use crate::linalg::{
    active_columns, smooth_filter_gains, ActivationSubsets, InverseMatrix, Mat, Svd, TaskMatrix,
    MAX_DOF,
};

/// Scratch for [`FilteredContinuous::compute`] (no allocation per call).
#[derive(Debug, Clone, Default)]
pub struct FilteredContinuous {
    /// Smallest singular value of the first term's `J_Q` (the joints fully free).
    pub sigma_min: f64,
    /// Whether the last `K` was a single term over every joint (no joint in
    /// its limit band): then `K = Σ_i g_i v_i u_iᵀ` on [`FilteredContinuous::svd`]'s
    /// triplets with `g_i = 1/h(σ_i)`, an SVD of `K` itself.
    pub whole: bool,
    svd: Svd,
    compact: TaskMatrix,
    term: InverseMatrix,
}

impl FilteredContinuous {
    /// Writes `K` (`n x m`) into `k` and `R` (`n x n`) into `r` for `J`
    /// (`m x n`) and the freedoms `free` (`n` values in `[0, 1]`), with the
    /// filter's shape `nu` and floor `sigma0`.
    pub fn compute(
        &mut self,
        j: &TaskMatrix,
        free: &[f64],
        nu: f64,
        sigma0: f64,
        k: &mut InverseMatrix,
        r: &mut Mat<MAX_DOF, MAX_DOF>,
    ) {
        let (m, n) = (j.rows(), j.cols());
        let subsets = ActivationSubsets::new(&free[..n]);
        k.reset(n, m);
        r.reset(n, n);
        self.sigma_min = f64::NAN;
        self.whole = subsets.whole();
        for (weight, active) in subsets {
            self.add_term(j, &active[..n], weight, nu, sigma0, k, r);
        }
    }

    /// The decomposition of the last term's `J_Q` (all of `J` when [`FilteredContinuous::whole`]).
    pub fn svd(&self) -> &Svd {
        &self.svd
    }

    /// `K += w (Ĵ_Q)^†`, `R += w (Ĵ_Q)^† Ĵ_Q`, scattered to the joints of `Q`.
    #[allow(clippy::too_many_arguments)]
    fn add_term(
        &mut self,
        j: &TaskMatrix,
        active: &[bool],
        weight: f64,
        nu: f64,
        sigma0: f64,
        k: &mut InverseMatrix,
        r: &mut Mat<MAX_DOF, MAX_DOF>,
    ) {
        let m = j.rows();
        let (cols, q) = active_columns(active);
        if q == 0 {
            return;
        }
        self.compact.reset(m, q);
        for row in 0..m {
            for (a, &c) in cols[..q].iter().enumerate() {
                self.compact[(row, a)] = j[(row, c)];
            }
        }
        self.svd.compute(&self.compact);
        if self.sigma_min.is_nan() {
            self.sigma_min = self.svd.smallest();
        }
        let gains = smooth_filter_gains(&self.svd, nu, sigma0);
        gains.form(&self.svd, &mut self.term);
        for (a, &c) in cols[..q].iter().enumerate() {
            for row in 0..m {
                k[(c, row)] += weight * self.term[(a, row)];
            }
        }
        // (Ĵ_Q)^† Ĵ_Q = Σ_i v_i v_i^T over the triplets with a non-zero v.
        for i in 0..self.svd.singular_values().len() {
            let v = self.svd.v(i);
            for (a, &ca) in cols[..q].iter().enumerate() {
                for (b, &cb) in cols[..q].iter().enumerate() {
                    r[(ca, cb)] += weight * v[a] * v[b];
                }
            }
        }
    }
}
