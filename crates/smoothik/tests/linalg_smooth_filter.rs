//! The smooth eigenvalue filter `h_{ν,σ0}` of section 5.4.1 and the
//! filtered Jacobian `Ĵ`.

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::linalg::{
    smooth_filter, smooth_filter_gains, smooth_filtered_matrix, InverseMatrix, Svd, TaskMatrix,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The properties listed in section 5.4.1: `h(0) = σ0`; `h(σ) > σ` with
    /// `h(σ) - σ <= σ0`, so `y = σ` is an asymptote; `h >= σ0` on `σ >= 0`
    /// (for `ν σ0 < 2`); `h` increasing on `σ >= 0`.
    #[test]
    fn filter_properties(sigma in 0.0f64..100.0, nu in 0.1f64..20.0, sigma0 in 1e-4f64..0.05) {
        prop_assert!((smooth_filter(0.0, nu, sigma0) - sigma0).abs() < 1e-15);
        let h = smooth_filter(sigma, nu, sigma0);
        prop_assert!(h > sigma);
        prop_assert!(h - sigma <= sigma0 + 1e-15);
        prop_assert!(h >= sigma0 - 1e-15);
        let h2 = smooth_filter(sigma + 1e-3, nu, sigma0);
        prop_assert!(h2 > h);
    }

    /// `Ĵ` has the singular values `h(σ_i)` and the same singular vectors,
    /// and `Ĵ^†` (gains `1/h`) is its pseudoinverse.
    #[test]
    fn filtered_matrix_spectrum(m in 1usize..=6, extra in 0usize..=3,
                                v in prop::collection::vec(-1.0f64..1.0, 54)) {
        let n = m + extra;
        let mut a = TaskMatrix::zeros(m, n);
        for i in 0..m { for j in 0..n { a[(i, j)] = v[i * n + j]; } }
        let (nu, s0) = (10.0, 0.005);
        let mut svd = Svd::new();
        svd.compute(&a);
        let mut jh = TaskMatrix::default();
        smooth_filtered_matrix(&svd, nu, s0, &mut jh);
        let dj = DMatrix::from_fn(m, n, |i, k| jh[(i, k)]);
        let mut got: Vec<f64> = dj.singular_values().iter().copied().collect();
        got.sort_by(|x, y| y.total_cmp(x));
        for (g, s) in got.iter().zip(svd.singular_values()) {
            prop_assert!((g - smooth_filter(*s, nu, s0)).abs() < 1e-10);
        }
        let mut inv = InverseMatrix::default();
        smooth_filter_gains(&svd, nu, s0).form(&svd, &mut inv);
        let di = DMatrix::from_fn(n, m, |i, k| inv[(i, k)]);
        let want = dj.pseudo_inverse(1e-12).unwrap();
        prop_assert!((di - &want).norm() < 1e-8 * (1.0 + want.norm()));
    }
}

/// At the 4R singular start the filtered inverse moves along the error that
/// lies in the kernel of `J` (gain `1/σ0`), where the pseudoinverse gives 0.
#[test]
fn acts_on_zero_singular_value() {
    let a = TaskMatrix::from_rows(&[&[0.0; 4], &[1.0, 0.6, 0.3, 0.1]]);
    let mut svd = Svd::new();
    svd.compute(&a);
    let g = smooth_filter_gains(&svd, 10.0, 0.005);
    assert!((g.as_slice()[1] - 200.0).abs() < 1e-9);
    let mut dq = [0.0; 4];
    g.apply(&svd, &[0.5, 0.0], &mut dq);
    let norm: f64 = dq.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 100.0).abs() < 1e-9, "|dq| = {norm}");
}
