//! The SVD pseudoinverse against closed forms and the Penrose conditions.
//!
//! The reference is a rank factorisation `J = C R` with `R` of full row rank
//! and `C` of full column rank, `J^† = R^T (R R^T)^{-1} (C^T C)^{-1} C^T`,
//! computed with nalgebra's inverse (nalgebra's own `pseudo_inverse` loses
//! about 1e-3 on rank-deficient matrices, so it is not used as the reference).

mod common;

use common::{dense_inv, dense_task};

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::linalg::{pseudoinverse, InverseMatrix, PseudoInverse, Svd, TaskMatrix};

/// Rows of `a` that repeat row 0 (made by [`matrices`]).
fn deficient_rows(a: &TaskMatrix) -> usize {
    let m = a.rows();
    usize::from(m > 1 && a.row(m - 1) == a.row(0))
}

/// `J^†` from `J = C R`, where the last `dup` rows of `J` repeat row 0.
fn rank_factorisation_pinv(j: &DMatrix<f64>, dup: usize) -> DMatrix<f64> {
    let (m, n) = (j.nrows(), j.ncols());
    let r = j.rows(0, m - dup).into_owned();
    let mut c = DMatrix::zeros(m, m - dup);
    for i in 0..m - dup {
        c[(i, i)] = 1.0;
    }
    if dup == 1 {
        c[(m - 1, 0)] = 1.0;
    }
    let rows_full = r.nrows() <= n;
    assert!(rows_full, "test matrices have m <= n");
    let rp = r.transpose() * (&r * r.transpose()).try_inverse().unwrap();
    let cp = (c.transpose() * &c).try_inverse().unwrap() * c.transpose();
    rp * cp
}

fn matrices() -> impl Strategy<Value = TaskMatrix> {
    (1usize..=6, 0usize..=6, any::<bool>()).prop_flat_map(|(m, extra, deficient)| {
        let n = (m + extra).min(12);
        prop::collection::vec(-2.0f64..2.0, m * n).prop_map(move |v| {
            let mut a = TaskMatrix::zeros(m, n);
            for i in 0..m {
                for j in 0..n {
                    a[(i, j)] = v[i * n + j];
                }
            }
            if deficient && m > 1 {
                // Row m-1 repeats row 0: rank drops by one.
                for j in 0..n {
                    a[(m - 1, j)] = a[(0, j)];
                }
            }
            a
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// `J^†` satisfies the four Penrose conditions and matches the rank
    /// factorisation formula, also on rank-deficient `J` (a repeated row).
    #[test]
    fn penrose_conditions(a in matrices()) {
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut p = InverseMatrix::default();
        pseudoinverse(&svd, &mut p);
        let (j, jp) = (dense_task(&a), dense_inv(&p));
        let tol = 1e-8 * (1.0 + jp.norm()).powi(2);
        prop_assert!((&j * &jp * &j - &j).norm() < tol);
        prop_assert!((&jp * &j * &jp - &jp).norm() < tol);
        prop_assert!(((&j * &jp).transpose() - &j * &jp).norm() < tol);
        prop_assert!(((&jp * &j).transpose() - &jp * &j).norm() < tol);
        // The closed form is only a fair reference when the non-deficient
        // part is well conditioned: random square matrices can be nearly
        // singular, and then any truncation threshold changes the answer.
        let dup = deficient_rows(&a);
        let mut sv: Vec<f64> = j.clone().svd(false, false).singular_values.iter().copied().collect();
        sv.sort_by(|x, y| y.total_cmp(x));
        prop_assume!(sv[a.rows() - dup - 1] > 1e-3 * sv[0]);
        let want = rank_factorisation_pinv(&j, dup);
        prop_assert!((jp - &want).norm() < 1e-9 * (1.0 + want.norm()));
    }
}

/// The 4R arm at `q = 0`: `J = [0; v]`, and `J^† e = 0` for `e` along x
/// (thesis section 5.3.1, "horizontal end position").
#[test]
fn horizontal_error_lies_in_the_kernel() {
    let a = TaskMatrix::from_rows(&[&[0.0; 4], &[1.0, 0.6, 0.3, 0.1]]);
    let mut svd = Svd::new();
    svd.compute(&a);
    let mut p = InverseMatrix::default();
    pseudoinverse(&svd, &mut p);
    let mut dq = [0.0; 4];
    p.mul_vec(&[0.5, 0.0], &mut dq);
    assert_eq!(dq, [0.0; 4]);
}

/// Matrices with some columns zeroed (masked joints), of either shape.
fn masked() -> impl Strategy<Value = TaskMatrix> {
    (
        1usize..=6,
        1usize..=9,
        prop::collection::vec(any::<bool>(), 9),
    )
        .prop_flat_map(|(m, n, keep)| {
            prop::collection::vec(-2.0f64..2.0, m * n).prop_map(move |v| {
                let mut a = TaskMatrix::zeros(m, n);
                for i in 0..m {
                    for j in 0..n {
                        a[(i, j)] = if keep[j] { v[i * n + j] } else { 0.0 };
                    }
                }
                a
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The Cholesky paths (by rows, or by the non-zero columns) and the SVD
    /// fallback of [`PseudoInverse`] all equal the SVD pseudoinverse, in
    /// matrix form and applied to a vector.
    #[test]
    fn fast_path_equals_svd(a in masked(), e in prop::collection::vec(-1.0f64..1.0, 6)) {
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut want = InverseMatrix::default();
        pseudoinverse(&svd, &mut want);
        let mut fast = PseudoInverse::new();
        let mut got = InverseMatrix::default();
        fast.form(&a, &mut got);
        let scale = 1.0 + dense_inv(&want).norm();
        prop_assert!((dense_inv(&got) - dense_inv(&want)).norm() < 1e-9 * scale,
            "used_svd = {}", fast.used_svd());
        let (m, n) = (a.rows(), a.cols());
        let mut x = vec![0.0; n];
        fast.apply(&a, &e[..m], &mut x);
        let mut y = vec![0.0; n];
        want.mul_vec(&e[..m], &mut y);
        for (p, q) in x.iter().zip(&y) {
            prop_assert!((p - q).abs() < 1e-9 * scale);
        }
    }
}

/// A well-conditioned wide matrix takes the Cholesky path; a rank-deficient
/// one falls back to the SVD; a tall one with independent columns takes the
/// column path.
#[test]
fn path_selection() {
    let mut fast = PseudoInverse::new();
    let mut out = InverseMatrix::default();
    fast.form(
        &TaskMatrix::from_rows(&[&[1.0, 0.2, 0.0], &[0.1, 1.0, 0.3]]),
        &mut out,
    );
    assert!(!fast.used_svd());
    fast.form(
        &TaskMatrix::from_rows(&[&[1.0, 2.0, 0.0], &[0.5, 1.0, 0.0]]),
        &mut out,
    );
    assert!(fast.used_svd());
    fast.form(
        &TaskMatrix::from_rows(&[&[1.0, 0.0, 0.0], &[0.0, 0.0, 1.0], &[0.2, 0.0, 0.1]]),
        &mut out,
    );
    assert!(!fast.used_svd());
    assert_eq!(out.row(1), &[0.0, 0.0, 0.0]);
}
