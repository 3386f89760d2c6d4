//! The continuous inverse `J^{H⊕}` of eq. (31): enumeration of the joints in
//! transition against the brute-force sum over all `2^n` subsets, continuity
//! in `H`, and equality with Moore-Penrose for binary `H`.

mod common;

use common::{dense_inv, task_matrix};

use nalgebra::linalg::SymmetricEigen;
use nalgebra::{DMatrix, Dyn};
use proptest::prelude::*;
use smoothik::linalg::{ContinuousInverse, InverseMatrix, TaskMatrix};

/// Eigenvalues of `A^T A` below this fraction of the largest are zero
/// singular values (`sigma < 1e-6 sigma_max`): the eigenvalues carry an
/// absolute error of about `eps lambda_max`, and the random test matrices
/// have no singular value between this and the crate's rank tolerance
/// except exact zeros (the zero columns proptest shrinks toward).
const RANK_ZERO: f64 = 1e-12;

/// `(J H_Q)^†` computed independently of the crate's SVD: from the
/// symmetric eigen-decomposition of `(J H_Q)^T (J H_Q)`, so that a
/// rank-deficient `J H_Q` is inverted as Moore-Penrose asks (nalgebra's
/// SVD of the second regression case of this file returned right singular
/// vectors 2 % off, and the normal equations used before have no inverse
/// there).
fn masked_pinv(j: &DMatrix<f64>, q: u32) -> DMatrix<f64> {
    // A^† = sum over the eigenpairs (lambda_i, v_i) of A^T A with lambda_i
    // above rounding: v_i v_i^T A^T / lambda_i.
    let (a, eig) = masked_gram_eigen(j, q);
    let top = eig.eigenvalues.max().max(0.0);
    let mut out = DMatrix::zeros(j.ncols(), j.nrows());
    for (i, &lambda) in eig.eigenvalues.iter().enumerate() {
        if lambda > RANK_ZERO * top {
            let v = eig.eigenvectors.column(i);
            out += v * (v.transpose() * a.transpose()) / lambda;
        }
    }
    out
}

/// The squared condition number of `J H_Q` over its non-zero singular
/// values (`lambda_max / lambda_min` of `(J H_Q)^T (J H_Q)`; 1 for `Q`
/// empty): the normal equations of the crate's Cholesky path and of
/// [`masked_pinv`] lose about `eps` times this, relative.
fn condition2(j: &DMatrix<f64>, q: u32) -> f64 {
    let eig = masked_gram_eigen(j, q).1;
    let top = eig.eigenvalues.max();
    let kept = eig.eigenvalues.iter().filter(|&&l| l > RANK_ZERO * top);
    kept.fold(1.0, |k: f64, &l| k.max(top / l))
}

/// `A = J H_Q` (the columns outside `Q` zeroed) and the symmetric
/// eigen-decomposition of `A^T A`.
fn masked_gram_eigen(j: &DMatrix<f64>, q: u32) -> (DMatrix<f64>, SymmetricEigen<f64, Dyn>) {
    let mut a = j.clone();
    for c in (0..j.ncols()).filter(|c| q & (1 << c) == 0) {
        a.column_mut(c).fill(0.0);
    }
    let eig = (a.transpose() * &a).symmetric_eigen();
    (a, eig)
}

/// Eq. (31) literally: the sum over every subset `Q` of the `n` joints.
fn brute_force(j: &DMatrix<f64>, h: &[f64]) -> DMatrix<f64> {
    let (m, n) = (j.nrows(), j.ncols());
    let mut out = DMatrix::zeros(n, m);
    for q in 0..(1u32 << n) {
        let w: f64 = (0..n)
            .map(|i| if q & (1 << i) != 0 { h[i] } else { 1.0 - h[i] })
            .product();
        if w != 0.0 {
            out += masked_pinv(j, q) * w;
        }
    }
    out
}

/// Activations with some joints fully active (1), blocked (0) or in transition.
fn activations(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![Just(0.0), Just(1.0), 0.01f64..0.99, 0.01f64..0.99],
        n,
    )
}

fn case() -> impl Strategy<Value = (TaskMatrix, Vec<f64>)> {
    (1usize..=3, 1usize..=7).prop_flat_map(|(m, n)| {
        (prop::collection::vec(-1.0f64..1.0, m * n), activations(n))
            .prop_map(move |(v, h)| (task_matrix(m, n, &v), h))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// Enumerating only the joints in transition equals the full sum of eq. (31).
    #[test]
    fn equals_brute_force((a, h) in case()) {
        let mut ci = ContinuousInverse::new();
        let mut out = InverseMatrix::default();
        let terms = ci.compute(&a, &h, &mut out);
        let k = h.iter().filter(|&&x| x > 0.0 && x < 1.0).count();
        prop_assert_eq!(terms, 1 << k);
        let j = DMatrix::from_fn(a.rows(), a.cols(), |i, c| a[(i, c)]);
        let want = brute_force(&j, &h);
        // Both sides solve normal equations: allow eps times the worst
        // squared condition number of the subsets summed (x100), relative.
        let kappa2 = (0..(1u32 << j.ncols())).map(|q| condition2(&j, q)).fold(1.0, f64::max);
        let tol = 1e-9 * (1.0 + want.norm()) + 100.0 * f64::EPSILON * kappa2 * want.norm();
        prop_assert!((dense_inv(&out) - &want).norm() < tol);
    }

    /// With binary `H` it is the Moore-Penrose pseudoinverse of `J H`.
    #[test]
    fn binary_is_moore_penrose((a, h) in case()) {
        let hb: Vec<f64> = h.iter().map(|&x| if x >= 0.5 { 1.0 } else { 0.0 }).collect();
        let mut ci = ContinuousInverse::new();
        let mut out = InverseMatrix::default();
        prop_assert_eq!(ci.compute(&a, &hb, &mut out), 1);
        let j = DMatrix::from_fn(a.rows(), a.cols(), |i, c| a[(i, c)]);
        let q = hb.iter().enumerate().fold(0u32, |acc, (i, &x)| if x == 1.0 { acc | 1 << i } else { acc });
        let want = masked_pinv(&j, q);
        let tol = 1e-9 * (1.0 + want.norm()) + 100.0 * f64::EPSILON * condition2(&j, q) * want.norm();
        prop_assert!((dense_inv(&out) - &want).norm() < tol);
    }

    /// Continuity in `H`: eq. (31) is multilinear in `h`, so changing one
    /// `h_k` by `δ` changes `J^{H⊕}` by at most `2 |δ| max_Q |(J H_Q)^†|`,
    /// including from `h_k = 0` or `1` into the transition band, where the
    /// pseudoinverse of `J H` jumps.
    #[test]
    fn continuous_in_h((a, h) in case(), k in 0usize..7, delta in -1e-4f64..1e-4) {
        let n = a.cols();
        let k = k % n;
        let mut h2 = h.clone();
        h2[k] = (h[k] + delta).clamp(0.0, 1.0);
        let real_delta = (h2[k] - h[k]).abs();
        let mut ci = ContinuousInverse::new();
        let (mut k1, mut k2) = (InverseMatrix::default(), InverseMatrix::default());
        ci.compute(&a, &h, &mut k1);
        ci.compute(&a, &h2, &mut k2);
        let j = DMatrix::from_fn(a.rows(), n, |i, c| a[(i, c)]);
        let bound = (0..(1u32 << n)).map(|q| masked_pinv(&j, q).norm()).fold(0.0, f64::max);
        let change = (dense_inv(&k1) - dense_inv(&k2)).norm();
        prop_assert!(change <= 2.0 * real_delta * bound + 1e-10, "change {change}, bound {}", 2.0 * real_delta * bound);
    }
}

/// The discontinuity the continuous inverse removes (section 5.3.8): for a
/// square `J` and `H = diag(h, 1)`, the clamping operator `H (J H)^†` equals
/// `J^{-1}` for every `h > 0` but has a zero first row at `h = 0`, while
/// `J^{H⊕}` at `h = 1e-9` is within `1e-8` of its value at `h = 0`.
#[test]
fn removes_the_clamping_discontinuity() {
    let a = TaskMatrix::from_rows(&[&[1.0, 0.5], &[0.3, 1.0]]);
    let j = DMatrix::from_fn(2, 2, |i, c| a[(i, c)]);
    let mut ci = ContinuousInverse::new();
    let (mut at0, mut near0) = (InverseMatrix::default(), InverseMatrix::default());
    ci.compute(&a, &[0.0, 1.0], &mut at0);
    ci.compute(&a, &[1e-9, 1.0], &mut near0);
    assert!((dense_inv(&at0) - dense_inv(&near0)).norm() < 1e-8);
    let h = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1e-9, 1.0]));
    let clamp_near0 = &h * (&j * &h).pseudo_inverse(1e-20).unwrap();
    let h0 = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.0, 1.0]));
    let clamp_at0 = &h0 * masked_pinv(&j, 0b10);
    assert!((&clamp_near0 - j.clone().try_inverse().unwrap()).norm() < 1e-6);
    let jump = (clamp_near0 - clamp_at0).norm();
    assert!(jump > 0.5, "H (J H)^+ should jump at h = 0, got {jump}");
}
