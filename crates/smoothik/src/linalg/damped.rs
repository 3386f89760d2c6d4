//! The damped pseudoinverse, section 5.3.3:
//! `J^T (J J^T + λ² I)^{-1} = Σ_i σ_i / (σ_i² + λ²) v_i u_i^T`.
//!
//! The thesis writes `J (J J^T + λ² I)^{-1}`, which does not even have the
//! right shape (`m x m`); the intended operator is the one with `J^T`, which
//! is also what its own SVD expansion on the same line equals.

use super::mat::InverseMatrix;
use super::spectral::Gains;
use super::svd::Svd;

/// Gains `σ_i / (σ_i² + λ²)` (0 where both `σ_i` and `λ` are 0).
pub fn damped_gains(svd: &Svd, lambda: f64) -> Gains {
    let l2 = lambda * lambda;
    Gains::from_fn(svd, |_, s| {
        let d = s * s + l2;
        if d > 0.0 {
            s / d
        } else {
            0.0
        }
    })
}

/// `out = J^T (J J^T + λ² I)^{-1}` (`n x m`) from the SVD of `J`.
pub fn damped_pseudoinverse(svd: &Svd, lambda: f64, out: &mut InverseMatrix) {
    damped_gains(svd, lambda).form(svd, out);
}
