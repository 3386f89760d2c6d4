//! The small dense kernels of `auto`'s local step: the Gram matrix `J J^T`
//! and a Cholesky factorisation and solve of an `m x m` (`m <= 6`) symmetric
//! positive definite matrix, allocation-free.
//!
//! Matrices are `Sym`: fixed `6 x 6` arrays of which the leading `m x m`
//! lower triangle is used, so that every index is provably in bounds and the
//! loops compile without checks.

// Index loops read as the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use crate::linalg::mat::dot;
use crate::linalg::{TaskMatrix, MAX_TASK};

/// A symmetric `m x m` matrix (`m <= 6`) by its lower triangle, row-major:
/// entry `(r, c)`, `c <= r`, is `a[r][c]`.
pub(crate) type Sym = [[f64; MAX_TASK]; MAX_TASK];

/// Lower triangle of `J J^T` (`m x m`) for `J` (`m x n`): dot products of rows.
pub(crate) fn gram(j: &TaskMatrix, out: &mut Sym) {
    let m = j.rows().min(MAX_TASK);
    for r in 0..m {
        let jr = j.row(r);
        for k in 0..=r {
            out[r][k] = dot(jr, j.row(k));
        }
    }
}

/// Solves `A x = b` in place (`b`, `m` entries, becomes `x`) for a symmetric
/// positive definite `m x m` matrix `A` given by its lower triangle; `A` is
/// overwritten by its Cholesky factor (diagonal stored inverted). False on a
/// pivot that is not finite and positive.
pub(crate) fn cholesky_solve(a: &mut Sym, m: usize, b: &mut [f64; MAX_TASK]) -> bool {
    match m {
        6 => solve_sized::<6>(a, b),
        3 => solve_sized::<3>(a, b),
        2 => solve_sized::<2>(a, b),
        1 => solve_sized::<1>(a, b),
        4 => solve_sized::<4>(a, b),
        _ => solve_sized::<5>(a, b),
    }
}

/// [`cholesky_solve`] for a size known at compile time (unrolled loops).
fn solve_sized<const M: usize>(a: &mut Sym, b: &mut [f64; MAX_TASK]) -> bool {
    if !cholesky_factor(a, M) {
        return false;
    }
    cholesky_substitute(a, M, b);
    true
}

/// The Cholesky factor `L` of `A = L L^T` in place (lower triangle, the
/// diagonal holding `1 / L_ii`); false on a pivot that is not finite and positive.
#[inline(always)]
fn cholesky_factor(a: &mut Sym, m: usize) -> bool {
    let m = m.min(MAX_TASK);
    for r in 0..m {
        for c in 0..=r {
            let mut s = a[r][c];
            for k in 0..c {
                s -= a[r][k] * a[c][k];
            }
            if r == c {
                if !(s > 0.0 && s.is_finite()) {
                    return false;
                }
                a[r][r] = 1.0 / s.sqrt();
            } else {
                a[r][c] = s * a[c][c];
            }
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor of [`cholesky_factor`].
#[inline(always)]
pub(crate) fn cholesky_substitute(a: &Sym, m: usize, b: &mut [f64; MAX_TASK]) {
    let m = m.min(MAX_TASK);
    for r in 0..m {
        let mut s = b[r];
        for k in 0..r {
            s -= a[r][k] * b[k];
        }
        b[r] = s * a[r][r];
    }
    for r in (0..m).rev() {
        let mut s = b[r];
        for k in r + 1..m {
            s -= a[k][r] * b[k];
        }
        b[r] = s * a[r][r];
    }
}

#[cfg(test)]
mod tests {
    use super::{cholesky_solve, Sym};

    #[test]
    fn cholesky_solves_a_spd_system() {
        // A = [[4, 2], [2, 3]], b = A [1, -2] = [0, -4].
        let mut a: Sym = Default::default();
        a[0][0] = 4.0;
        a[1][0] = 2.0;
        a[1][1] = 3.0;
        let mut b = [0.0, -4.0, 0.0, 0.0, 0.0, 0.0];
        assert!(cholesky_solve(&mut a, 2, &mut b));
        assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] + 2.0).abs() < 1e-14);
        let mut singular: Sym = Default::default();
        singular[1][1] = 1.0;
        assert!(!cholesky_solve(&mut singular, 2, &mut [1.0; 6]));
    }
}
