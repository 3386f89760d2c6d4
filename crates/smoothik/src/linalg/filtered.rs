//! The numerically filtered pseudoinverse of section 5.3.3, eq. (18):
//! damping only along the smallest singular direction, and only inside the
//! singular region `σ_n < ε`.
//!
//! `J^‡ = J^T (J J^T + λ² u_n u_n^T)^{-1}
//!      = Σ_{i<n} σ_i^{-1} v_i u_i^T + σ_n / (σ_n² + λ²) v_n u_n^T`, with
//! `λ² = 0` if `σ_n >= ε`, `λ² = (1 - (σ_n/ε)²) λ_max` otherwise (eq. (18)
//! as printed: `λ_max` bounds `λ²`). As for the damped pseudoinverse the thesis
//! writes `J (...)^{-1}` for `J^T (...)^{-1}`. Singular values other than the
//! smallest that are numerically zero get gain 0, as in the pseudoinverse
//! ([`filtered_gains`]); the step as printed, `Σ_{i<n} σ_i^{-1} v_i u_i^T e + ...`,
//! inverts them too ([`filtered_gains_as_printed`]): infinite where two
//! singular values are zero, as at the WAM's q = 0.

use super::mat::InverseMatrix;
use super::spectral::Gains;
use super::svd::Svd;

/// Variable damping `λ²` of eq. (18) for the smallest singular value `sigma_n`.
pub fn filter_damping(sigma_n: f64, epsilon: f64, lambda_max: f64) -> f64 {
    if sigma_n >= epsilon {
        0.0
    } else {
        let r = sigma_n / epsilon;
        (1.0 - r * r) * lambda_max
    }
}

/// Gains of `J^‡`: `1/σ_i` for `i < n` (0 below the rank tolerance), and
/// `σ_n / (σ_n² + λ²)` for the smallest.
pub fn filtered_gains(svd: &Svd, epsilon: f64, lambda_max: f64) -> Gains {
    let last = svd.rows().saturating_sub(1);
    let tol = svd.rank_tolerance();
    let l2 = filter_damping(svd.smallest(), epsilon, lambda_max);
    Gains::from_fn(svd, |i, s| {
        if i == last && l2 > 0.0 {
            s / (s * s + l2)
        } else if s > tol {
            1.0 / s
        } else {
            0.0
        }
    })
}

/// Gains of eq. (18)'s step as printed: `1/σ_i` for every `i < n`, with no
/// rank cut (infinite for an exactly zero `σ_i`, about `10^16` for one that
/// rounding leaves at `10^-16 σ_1`), and `σ_n / (σ_n² + λ²)` for the smallest.
pub fn filtered_gains_as_printed(svd: &Svd, epsilon: f64, lambda_max: f64) -> Gains {
    let last = svd.rows().saturating_sub(1);
    let l2 = filter_damping(svd.smallest(), epsilon, lambda_max);
    Gains::from_fn(svd, |i, s| {
        if i == last && l2 > 0.0 {
            s / (s * s + l2)
        } else {
            1.0 / s
        }
    })
}

/// `out = J^‡` (`n x m`) from the SVD of `J`.
pub fn filtered_pseudoinverse(svd: &Svd, epsilon: f64, lambda_max: f64, out: &mut InverseMatrix) {
    filtered_gains(svd, epsilon, lambda_max).form(svd, out);
}
