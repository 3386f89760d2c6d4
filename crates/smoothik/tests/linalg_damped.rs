//! The damped pseudoinverse (section 5.3.3) against its closed form
//! `J^T (J J^T + λ² I)^{-1}`.

mod common;

use common::{dense_inv, task_matrix};

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::linalg::{damped_pseudoinverse, pseudoinverse, InverseMatrix, Svd, TaskMatrix};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The SVD form equals `J^T (J J^T + λ² I)^{-1}` for `λ > 0`.
    #[test]
    fn equals_closed_form(m in 1usize..=6, extra in 0usize..=4, lambda in 1e-3f64..1.0,
                          v in prop::collection::vec(-2.0f64..2.0, 60)) {
        let n = m + extra;
        let a = task_matrix(m, n, &v);
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut d = InverseMatrix::default();
        damped_pseudoinverse(&svd, lambda, &mut d);
        let j = DMatrix::from_fn(m, n, |i, k| a[(i, k)]);
        let gram = &j * j.transpose() + DMatrix::identity(m, m) * (lambda * lambda);
        let want = j.transpose() * gram.try_inverse().unwrap();
        prop_assert!((dense_inv(&d) - &want).norm() < 1e-9 * (1.0 + want.norm()));
    }

    /// Damping bounds every gain by `1 / (2λ)` (section 5.4.1: the maximum of
    /// `σ/(σ² + λ²)` is at `σ = λ`).
    #[test]
    fn gains_bounded(m in 1usize..=6, lambda in 1e-3f64..1.0,
                     v in prop::collection::vec(-2.0f64..2.0, 36)) {
        let a = task_matrix(m, 6, &v);
        let mut svd = Svd::new();
        svd.compute(&a);
        for g in smoothik::linalg::damped_gains(&svd, lambda).as_slice() {
            prop_assert!(*g <= 1.0 / (2.0 * lambda) + 1e-12);
        }
    }
}

/// `λ = 0` gives the pseudoinverse.
#[test]
fn zero_damping_is_pseudoinverse() {
    let a = TaskMatrix::from_rows(&[&[1.0, 2.0, 0.5], &[0.0, 1.0, -1.0]]);
    let mut svd = Svd::new();
    svd.compute(&a);
    let (mut d, mut p) = (InverseMatrix::default(), InverseMatrix::default());
    damped_pseudoinverse(&svd, 0.0, &mut d);
    pseudoinverse(&svd, &mut p);
    assert!((dense_inv(&d) - dense_inv(&p)).norm() < 1e-14);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The Cholesky route of `PseudoInverse::apply_damped` (or its SVD
    /// fallback) equals the SVD form applied to a vector.
    #[test]
    fn cholesky_route_equals_svd(m in 1usize..=6, extra in 0usize..=4, lambda in 0.0f64..0.5,
                                 v in prop::collection::vec(-2.0f64..2.0, 60),
                                 e in prop::collection::vec(-1.0f64..1.0, 6)) {
        let n = m + extra;
        let a = task_matrix(m, n, &v);
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut want = vec![0.0; n];
        smoothik::linalg::damped_gains(&svd, lambda).apply(&svd, &e[..m], &mut want);
        let mut got = vec![0.0; n];
        smoothik::linalg::PseudoInverse::new().apply_damped(&a, lambda, &e[..m], &mut got);
        let scale = 1.0 + want.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for (g, w) in got.iter().zip(&want) {
            prop_assert!((g - w).abs() < 1e-9 * scale, "{g} vs {w}");
        }
    }
}
