//! The filtered pseudoinverse of eq. (18) against its closed form
//! `J^T (J J^T + λ² u_n u_n^T)^{-1}`.

mod common;

use common::dense_inv;

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use smoothik::linalg::{
    filter_damping, filtered_pseudoinverse, pseudoinverse, InverseMatrix, Svd, TaskMatrix,
};

/// A `2 x 4` matrix with singular values `s1`, `s2` (random orthonormal frames).
fn with_singular_values(s1: f64, s2: f64, angle: f64, w: &[f64]) -> TaskMatrix {
    let (c, s) = (angle.cos(), angle.sin());
    let u = [[c, -s], [s, c]];
    let mut v = DMatrix::from_column_slice(4, 2, w);
    v = v.qr().q();
    let mut a = TaskMatrix::zeros(2, 4);
    for i in 0..2 {
        for j in 0..4 {
            a[(i, j)] = s1 * u[i][0] * v[(j, 0)] + s2 * u[i][1] * v[(j, 1)];
        }
    }
    a
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Inside the singular region the SVD form equals
    /// `J^T (J J^T + λ² u_n u_n^T)^{-1}` with `λ²` of eq. (18).
    #[test]
    fn equals_closed_form(s2 in 1e-4f64..0.1, angle in 0.0f64..6.0,
                          w in prop::collection::vec(-1.0f64..1.0, 8)) {
        let (eps, lmax) = (0.1, 1e-3);
        let a = with_singular_values(1.0, s2, angle, &w);
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut f = InverseMatrix::default();
        filtered_pseudoinverse(&svd, eps, lmax, &mut f);
        let j = DMatrix::from_fn(2, 4, |i, k| a[(i, k)]);
        let un = DVector::from_column_slice(svd.u(1));
        let l2 = filter_damping(svd.smallest(), eps, lmax);
        prop_assert!(l2 > 0.0);
        let gram = &j * j.transpose() + &un * un.transpose() * l2;
        let want = j.transpose() * gram.try_inverse().unwrap();
        prop_assert!((dense_inv(&f) - &want).norm() < 1e-8 * (1.0 + want.norm()));
    }
}

/// Outside the singular region (`σ_n >= ε`) it is the plain pseudoinverse,
/// and the damping of eq. (18) is continuous at `σ_n = ε`.
#[test]
fn outside_region_is_pseudoinverse() {
    let a = with_singular_values(1.0, 0.3, 0.4, &[0.3, -0.1, 0.7, 0.2, 0.5, 0.4, -0.6, 0.1]);
    let mut svd = Svd::new();
    svd.compute(&a);
    let (mut f, mut p) = (InverseMatrix::default(), InverseMatrix::default());
    filtered_pseudoinverse(&svd, 0.1, 1e-3, &mut f);
    pseudoinverse(&svd, &mut p);
    assert!((dense_inv(&f) - dense_inv(&p)).norm() < 1e-12);
    assert_eq!(filter_damping(0.1, 0.1, 1e-3), 0.0);
    assert!(filter_damping(0.1 - 1e-9, 0.1, 1e-3) < 1e-10);
    assert_eq!(filter_damping(0.0, 0.1, 1e-3), 1e-3);
}

/// At an exact singularity the smallest direction gets gain 0
/// (`σ_n / (σ_n² + λ²) = 0`): the horizontal 4R case does not move.
#[test]
fn exact_singularity_has_zero_gain() {
    let a = TaskMatrix::from_rows(&[&[0.0; 4], &[1.0, 0.6, 0.3, 0.1]]);
    let mut svd = Svd::new();
    svd.compute(&a);
    let g = smoothik::linalg::filtered_gains(&svd, 0.1, 1e-3);
    assert_eq!(g.as_slice()[1], 0.0);
}
