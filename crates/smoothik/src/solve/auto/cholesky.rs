//! The small dense kernels of `auto`'s local step: the Gram matrix `J J^T`
//! and a Cholesky factorisation and solve of an `m x m` (`m <= 6`) symmetric
//! positive definite matrix, allocation-free.

use crate::linalg::TaskMatrix;

/// Lower triangle of `J J^T` (`m x m`, row-major) for `J` (`m x n`),
/// accumulated column by column (independent sums, which pipeline well).
pub(crate) fn gram(j: &TaskMatrix, out: &mut [f64]) {
    let (m, n) = (j.rows(), j.cols());
    out[..m * m].fill(0.0);
    for c in 0..n {
        for r in 0..m {
            let jr = j[(r, c)];
            for k in 0..=r {
                out[r * m + k] += jr * j[(k, c)];
            }
        }
    }
}

/// Solves `A x = b` in place (`b` becomes `x`) for a symmetric positive
/// definite `m x m` matrix given by its lower triangle (row-major);
/// `A` is overwritten by its Cholesky factor (diagonal stored inverted).
/// False on a pivot that is not finite and positive.
pub(crate) fn cholesky_solve(a: &mut [f64], m: usize, b: &mut [f64]) -> bool {
    if !cholesky_factor(a, m) {
        return false;
    }
    cholesky_substitute(a, m, b);
    true
}

/// The Cholesky factor `L` of `A = L L^T` in place (lower triangle, the
/// diagonal holding `1 / L_ii`); false on a pivot that is not finite and positive.
fn cholesky_factor(a: &mut [f64], m: usize) -> bool {
    for r in 0..m {
        for c in 0..=r {
            let mut s = a[r * m + c];
            for k in 0..c {
                s -= a[r * m + k] * a[c * m + k];
            }
            if r == c {
                if !(s > 0.0 && s.is_finite()) {
                    return false;
                }
                a[r * m + r] = 1.0 / s.sqrt();
            } else {
                a[r * m + c] = s * a[c * m + c];
            }
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor of [`cholesky_factor`].
pub(crate) fn cholesky_substitute(a: &[f64], m: usize, b: &mut [f64]) {
    for r in 0..m {
        let mut s = b[r];
        for k in 0..r {
            s -= a[r * m + k] * b[k];
        }
        b[r] = s * a[r * m + r];
    }
    for r in (0..m).rev() {
        let mut s = b[r];
        for k in r + 1..m {
            s -= a[k * m + r] * b[k];
        }
        b[r] = s * a[r * m + r];
    }
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve;

    #[test]
    fn cholesky_solves_a_spd_system() {
        // A = [[4, 2], [2, 3]], b = A [1, -2] = [0, -4].
        let mut a = [4.0, 0.0, 2.0, 3.0];
        let mut b = [0.0, -4.0];
        assert!(cholesky_solve(&mut a, 2, &mut b));
        assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] + 2.0).abs() < 1e-14);
        let mut singular = [0.0, 0.0, 0.0, 1.0];
        assert!(!cholesky_solve(&mut singular, 2, &mut [1.0, 1.0]));
    }
}
