//! Inverse operators diagonal in a matrix's SVD basis:
//! `K = Σ_i g_i v_i u_i^T` (`n x m`), one gain `g_i` per singular triplet.
//!
//! The pseudoinverse (`g = 1/σ`), the damped pseudoinverse
//! (`g = σ/(σ² + λ²)`), the filtered one of eq. (18) and the smooth filter of
//! section 5.4.1 (`g = 1/h(σ)`) are all of this form; [`Gains`] applies them
//! to a vector without forming the matrix, or forms it when a method needs it.

use super::mat::{axpy, dot, InverseMatrix, MAX_TASK};
use super::svd::Svd;

/// The gains `g_i` of an operator `K = Σ g_i v_i u_i^T` over an [`Svd`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    g: [f64; MAX_TASK],
    len: usize,
}

impl Gains {
    /// Gains `g_i = f(i, σ_i)` for the singular values of `svd`.
    pub fn from_fn(svd: &Svd, mut f: impl FnMut(usize, f64) -> f64) -> Gains {
        let mut g = [0.0; MAX_TASK];
        for (i, &s) in svd.singular_values().iter().enumerate() {
            g[i] = f(i, s);
        }
        Gains { g, len: svd.rows() }
    }

    /// The gains, one per singular triplet (singular values descending).
    pub fn as_slice(&self) -> &[f64] {
        &self.g[..self.len]
    }

    /// `out = K e = Σ g_i (u_i . e) v_i`; `e` has `m` entries, `out` has `n`.
    pub fn apply(&self, svd: &Svd, e: &[f64], out: &mut [f64]) {
        let n = svd.cols();
        out[..n].fill(0.0);
        for (i, &g) in self.as_slice().iter().enumerate() {
            if g != 0.0 {
                let c = g * dot(svd.u(i), e);
                axpy(c, svd.v(i), &mut out[..n]);
            }
        }
    }

    /// Forms `K` (`n x m`) into `out`.
    pub fn form(&self, svd: &Svd, out: &mut InverseMatrix) {
        let (m, n) = (svd.rows(), svd.cols());
        out.reset(n, m);
        for (i, &g) in self.as_slice().iter().enumerate() {
            if g == 0.0 {
                continue;
            }
            let (u, v) = (svd.u(i), svd.v(i));
            for (r, &vr) in v.iter().enumerate() {
                axpy(g * vr, u, out.row_mut(r));
            }
        }
    }

    /// Condition number of `K`: the ratio of its largest to its smallest
    /// non-zero singular value `|g_i|` over triplets with a non-zero right
    /// vector (1 for the zero operator).
    pub fn condition(&self, svd: &Svd) -> f64 {
        let mut lo = f64::INFINITY;
        let mut hi = 0.0_f64;
        for (i, &g) in self.as_slice().iter().enumerate() {
            let has_v = svd.v(i).iter().any(|&x| x != 0.0);
            if g != 0.0 && has_v {
                lo = lo.min(g.abs());
                hi = hi.max(g.abs());
            }
        }
        if hi == 0.0 {
            1.0
        } else {
            hi / lo
        }
    }
}
