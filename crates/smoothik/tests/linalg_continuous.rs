//! The continuous inverse `J^{H⊕}` of eq. (31): enumeration of the joints in
//! transition against the brute-force sum over all `2^n` subsets, continuity
//! in `H`, and equality with Moore-Penrose for binary `H`.

mod common;

use common::{dense_inv, task_matrix};

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::linalg::{ContinuousInverse, InverseMatrix, TaskMatrix};

/// `(J H_Q)^†` computed independently of the crate's SVD: the active columns
/// `A` of `J` have full rank for the random test matrices, so
/// `A^† = A^T (A A^T)^{-1}` or `(A^T A)^{-1} A^T`, placed back in the rows of `Q`.
fn masked_pinv(j: &DMatrix<f64>, q: u32) -> DMatrix<f64> {
    let (m, n) = (j.nrows(), j.ncols());
    let cols: Vec<usize> = (0..n).filter(|c| q & (1 << c) != 0).collect();
    let mut out = DMatrix::zeros(n, m);
    if cols.is_empty() {
        return out;
    }
    let a = j.select_columns(&cols);
    let ap = if cols.len() >= m {
        a.transpose() * (&a * a.transpose()).try_inverse().expect("full row rank")
    } else {
        (a.transpose() * &a)
            .try_inverse()
            .expect("full column rank")
            * a.transpose()
    };
    for (k, &c) in cols.iter().enumerate() {
        out.row_mut(c).copy_from(&ap.row(k));
    }
    out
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
        prop_assert!((dense_inv(&out) - &want).norm() < 1e-9 * (1.0 + want.norm()));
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
        prop_assert!((dense_inv(&out) - &want).norm() < 1e-9 * (1.0 + want.norm()));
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
