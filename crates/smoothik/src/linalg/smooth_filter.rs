//! The smooth eigenvalue filter of section 5.4.1.
//!
//! `h_{ν,σ0}(σ) = (σ³ + ν σ² + 2σ + 2σ0) / (σ² + ν σ + 2)
//!             = σ + 2σ0 / (σ² + ν σ + 2)`,
//! so `h(0) = σ0`, `h(σ) > σ` and `h(σ) - σ -> 0` as `σ` grows. The filtered
//! Jacobian is `Ĵ = Σ_i h(σ_i) u_i v_i^T` and its pseudoinverse
//! `Ĵ^† = Σ_i h(σ_i)^{-1} v_i u_i^T`. The thesis sums the latter over
//! `i <= rank(J)` "assuming σ_i > σ_{i+1}"; since `h >= σ0 > 0`, `Ĵ` has full
//! rank `m`, and summing over all `m` triplets (zero singular values
//! included) is what lets the method leave a singular start (its Figure 38).

use super::mat::{axpy, TaskMatrix};
use super::spectral::Gains;
use super::svd::Svd;

/// The filter `h_{ν,σ0}(σ)` of section 5.4.1.
#[inline]
pub fn smooth_filter(sigma: f64, nu: f64, sigma0: f64) -> f64 {
    (sigma * sigma * sigma + nu * sigma * sigma + 2.0 * sigma + 2.0 * sigma0)
        / (sigma * sigma + nu * sigma + 2.0)
}

/// Gains `1 / h(σ_i)` of `Ĵ^†`, for every triplet.
pub fn smooth_filter_gains(svd: &Svd, nu: f64, sigma0: f64) -> Gains {
    Gains::from_fn(svd, |_, s| 1.0 / smooth_filter(s, nu, sigma0))
}

/// `out = Ĵ = Σ_i h(σ_i) u_i v_i^T` (`m x n`) from the SVD of `J`.
pub fn smooth_filtered_matrix(svd: &Svd, nu: f64, sigma0: f64, out: &mut TaskMatrix) {
    let (m, n) = (svd.rows(), svd.cols());
    out.reset(m, n);
    for (i, &s) in svd.singular_values().iter().enumerate() {
        let hs = smooth_filter(s, nu, sigma0);
        for (r, &ur) in svd.u(i).iter().enumerate() {
            axpy(hs * ur, svd.v(i), out.row_mut(r));
        }
    }
}
