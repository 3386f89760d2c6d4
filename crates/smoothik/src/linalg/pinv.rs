//! The Moore-Penrose pseudoinverse, section 5.3.1:
//! `J^† = V Σ^† U^T = Σ_{i <= r} σ_i^{-1} v_i u_i^T`, `r = rank(J)`.

use super::mat::{InverseMatrix, TaskMatrix};
use super::spectral::Gains;
use super::svd::Svd;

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
