//! The allocation-free Jacobi SVD against nalgebra's SVD, on random and
//! rank-deficient matrices up to 6 x 12.

mod common;

use common::{dense_task, task_matrix};

use proptest::prelude::*;
use smoothik::linalg::{Svd, TaskMatrix};

/// Random `m x n` matrices with `m <= 6`, `m <= n <= 12`, some with repeated
/// or zeroed rows (rank-deficient).
fn matrices() -> impl Strategy<Value = TaskMatrix> {
    (1usize..=6, 0usize..=6, 0usize..3).prop_flat_map(|(m, extra, defect)| {
        let n = (m + extra).min(12);
        prop::collection::vec(-2.0f64..2.0, m * n).prop_map(move |v| {
            let mut a = task_matrix(m, n, &v);
            if defect == 1 && m > 1 {
                let r0: Vec<f64> = a.row(0).to_vec();
                a.row_mut(m - 1).copy_from_slice(&r0);
            } else if defect == 2 {
                a.row_mut(0).fill(0.0);
            }
            a
        })
    })
}

/// Checks `A = Σ σ_i u_i v_i^T`, orthonormal `u` and `v`, descending `σ`.
fn check_decomposition(a: &TaskMatrix, svd: &Svd) {
    let (m, n) = (a.rows(), a.cols());
    let scale = 1.0 + a.norm();
    for i in 0..m {
        for j in 0..n {
            let r: f64 = (0..m)
                .map(|k| svd.singular_values()[k] * svd.u(k)[i] * svd.v(k)[j])
                .sum();
            assert!(
                (r - a[(i, j)]).abs() < 1e-12 * scale,
                "reconstruction ({i},{j}): {r} vs {}",
                a[(i, j)]
            );
        }
    }
    for p in 0..m {
        for q in 0..m {
            let want = if p == q { 1.0 } else { 0.0 };
            let uu: f64 = (0..m).map(|k| svd.u(p)[k] * svd.u(q)[k]).sum();
            assert!((uu - want).abs() < 1e-12, "u orthonormality {p},{q}: {uu}");
            if m <= n {
                let vv: f64 = (0..n).map(|k| svd.v(p)[k] * svd.v(q)[k]).sum();
                assert!((vv - want).abs() < 1e-10, "v orthonormality {p},{q}: {vv}");
            }
        }
    }
    let s = svd.singular_values();
    assert!(s.windows(2).all(|w| w[0] >= w[1]), "not descending: {s:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Singular values agree with nalgebra's; the factors reconstruct the
    /// matrix and are orthonormal, also for rank-deficient matrices.
    #[test]
    fn agrees_with_nalgebra(a in matrices()) {
        let mut svd = Svd::new();
        svd.compute(&a);
        check_decomposition(&a, &svd);
        let mut want: Vec<f64> = dense_task(&a).singular_values().iter().copied().collect();
        want.sort_by(|x, y| y.total_cmp(x));
        let scale = 1.0 + a.norm();
        for (got, want) in svd.singular_values().iter().zip(&want) {
            prop_assert!((got - want).abs() < 1e-12 * scale, "σ {got} vs nalgebra {want}");
        }
    }
}

/// The 4R arm stretched along x has a zero first Jacobian row: the zero
/// singular value still gets a unit right vector orthogonal to the other.
#[test]
fn zero_row_gets_completed_null_vector() {
    let a = TaskMatrix::from_rows(&[&[0.0, 0.0, 0.0, 0.0], &[1.0, 0.6, 0.3, 0.1]]);
    let mut svd = Svd::new();
    svd.compute(&a);
    check_decomposition(&a, &svd);
    assert_eq!(svd.rank(), 1);
    assert_eq!(svd.smallest(), 0.0);
    let v1 = svd.v(1);
    let norm: f64 = v1.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-12);
    assert_eq!(
        svd.u(1).iter().map(|x| x.abs()).collect::<Vec<_>>(),
        vec![1.0, 0.0]
    );
}

/// A zero matrix: all singular values zero, rank 0, finite factors.
#[test]
fn zero_matrix() {
    let a = TaskMatrix::zeros(3, 5);
    let mut svd = Svd::new();
    svd.compute(&a);
    assert_eq!(svd.rank(), 0);
    assert!(svd.singular_values().iter().all(|&s| s == 0.0));
    check_decomposition(&a, &svd);
}

/// More rows than columns (a 6-D task on a 4-variable arm): values agree
/// with nalgebra and the surplus singular values are zero.
#[test]
fn tall_matrix() {
    let v: Vec<f64> = (0..24).map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0).collect();
    let a = task_matrix(6, 4, &v);
    let mut svd = Svd::new();
    svd.compute(&a);
    let want = dense_task(&a).singular_values();
    let mut want: Vec<f64> = want.iter().copied().collect();
    want.sort_by(|x, y| y.total_cmp(x));
    for (got, want) in svd.singular_values().iter().zip(&want).take(4) {
        assert!((got - want).abs() < 1e-12);
    }
    assert!(svd.singular_values()[4..].iter().all(|&s| s < 1e-12));
    check_decomposition(&a, &svd);
}
