//! The thin SVD of a stacked level (`m x n`, `m` up to the level's row
//! count, possibly above 6 and above `n`): `A = Σ_i σ_i u_i v_i^T` (eq. (16)).
//!
//! The same one-sided (Hestenes) Jacobi on the rows of `A` as
//! [`crate::linalg::Svd`], with the row capacity chosen when the controller
//! is built instead of the fixed 6, so that a step never allocates. `m`
//! triplets, sorted descending; a zero singular value gets a unit right
//! vector orthogonal to the others while `n` leaves room (the smooth filter
//! acts along it, as in `linalg`). Past the first `n` (a tall matrix) the
//! triplets are surplus, `σ = 0` and `v = 0`, and contribute nothing. Rows
//! whose norm is rounding noise count as exact zeros.

use crate::linalg::mat::dot;
use crate::linalg::svd::{complete_null_vectors, normalise_right_vectors};
use crate::linalg::MAX_DOF;

const MAX_SWEEPS: usize = 60;
const TOL: f64 = 1e-15;

/// A row of a stacked matrix (the first `n` entries used).
pub type Row = [f64; MAX_DOF];

/// Scratch and result of one decomposition, `rows_cap` rows at most.
#[derive(Debug, Clone, Default)]
pub struct StackSvd {
    m: usize,
    n: usize,
    cap: usize,
    sigma: Vec<f64>,
    /// Rows of `W = U^T A`, then the right vectors `v_i`.
    v: Vec<Row>,
    /// `u_i = u[i * cap .. i * cap + m]`.
    u: Vec<f64>,
    norms: Vec<f64>,
}

impl StackSvd {
    /// Scratch for up to `rows` rows (allocates; call once per workspace).
    pub fn with_capacity(rows: usize) -> StackSvd {
        StackSvd {
            m: 0,
            n: 0,
            cap: rows,
            sigma: vec![0.0; rows],
            v: vec![[0.0; MAX_DOF]; rows],
            u: vec![0.0; rows * rows],
            norms: vec![0.0; rows],
        }
    }

    /// Row capacity.
    pub fn capacity(&self) -> usize {
        self.cap
    }

    /// Decomposes the `m = a.len()` rows of `a` (first `n` entries each).
    pub fn compute(&mut self, a: &[Row], n: usize) {
        let m = a.len();
        assert!(
            m <= self.cap && n <= MAX_DOF,
            "{m} rows exceed {}",
            self.cap
        );
        self.m = m;
        self.n = n;
        let mut total = 0.0;
        for (i, row) in a.iter().enumerate() {
            self.v[i] = [0.0; MAX_DOF];
            self.v[i][..n].copy_from_slice(&row[..n]);
            total += dot(&row[..n], &row[..n]);
            let u = &mut self.u[i * self.cap..i * self.cap + m];
            u.fill(0.0);
            u[i] = 1.0;
        }
        let negligible = (f64::EPSILON * f64::EPSILON) * total;
        self.rotate_until_orthogonal(negligible);
        self.normalise_and_sort(negligible);
        self.complete_null_vectors();
    }

    /// The `m` singular values, descending.
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma[..self.m]
    }

    /// Left vector `u_i` (`m` entries).
    pub fn u(&self, i: usize) -> &[f64] {
        &self.u[i * self.cap..i * self.cap + self.m]
    }

    /// Right vector `v_i` (`n` entries; zero for a surplus zero triplet).
    pub fn v(&self, i: usize) -> &[f64] {
        &self.v[i][..self.n]
    }

    /// Smallest of the first `min(m, n)` singular values (0 for an empty matrix).
    pub fn smallest(&self) -> f64 {
        let k = self.m.min(self.n);
        if k == 0 {
            0.0
        } else {
            self.sigma[k - 1]
        }
    }

    /// `max(m, n) eps σ_1`: singular values at or below it count as zero.
    pub fn rank_tolerance(&self) -> f64 {
        let largest = self.singular_values().first().copied().unwrap_or(0.0);
        self.m.max(self.n) as f64 * f64::EPSILON * largest
    }

    fn rotate_until_orthogonal(&mut self, negligible: f64) {
        let (m, n) = (self.m, self.n);
        for _ in 0..MAX_SWEEPS {
            for i in 0..m {
                self.norms[i] = dot(&self.v[i][..n], &self.v[i][..n]);
            }
            let mut rotated = false;
            for p in 0..m {
                for q in p + 1..m {
                    rotated |= self.rotate_pair(p, q, negligible);
                }
            }
            if !rotated {
                return;
            }
        }
    }

    fn rotate_pair(&mut self, p: usize, q: usize, negligible: f64) -> bool {
        let (alpha, beta) = (self.norms[p], self.norms[q]);
        if alpha <= negligible || beta <= negligible {
            return false;
        }
        let n = self.n;
        let gamma = dot(&self.v[p][..n], &self.v[q][..n]);
        if gamma * gamma <= TOL * TOL * alpha * beta {
            return false;
        }
        let zeta = (beta - alpha) / (2.0 * gamma);
        let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
        let c = 1.0 / (1.0 + t * t).sqrt();
        let s = c * t;
        let (lo, hi) = self.v.split_at_mut(q);
        rotate(&mut lo[p][..n], &mut hi[0][..n], c, s);
        let (cap, m) = (self.cap, self.m);
        let (lo, hi) = self.u.split_at_mut(q * cap);
        rotate(&mut lo[p * cap..p * cap + m], &mut hi[..m], c, s);
        self.norms[p] = alpha - t * gamma;
        self.norms[q] = beta + t * gamma;
        true
    }

    fn normalise_and_sort(&mut self, negligible: f64) {
        let (m, n, cap) = (self.m, self.n, self.cap);
        normalise_right_vectors(&mut self.sigma[..m], &mut self.v[..m], n, negligible);
        for i in 0..m {
            let best = (i..m)
                .max_by(|&a, &b| self.sigma[a].total_cmp(&self.sigma[b]))
                .unwrap_or(i);
            if best != i {
                self.sigma.swap(i, best);
                self.v.swap(i, best);
                for k in 0..m {
                    self.u.swap(i * cap + k, best * cap + k);
                }
            }
        }
    }

    /// Completes the zero singular values' right vectors; past the first
    /// `n` triplets (a tall matrix) the triplets are surplus: `σ = 0`, `v = 0`
    /// (rounding leaves them tiny values along arbitrary directions, which a
    /// filter must not amplify).
    fn complete_null_vectors(&mut self) {
        let (m, n) = (self.m, self.n);
        for i in n.min(m)..m {
            self.sigma[i] = 0.0;
            self.v[i] = [0.0; MAX_DOF];
        }
        complete_null_vectors(&self.sigma[..m], &mut self.v[..m], n, m.min(n));
    }
}

fn rotate(xp: &mut [f64], xq: &mut [f64], c: f64, s: f64) {
    for (a, b) in xp.iter_mut().zip(xq.iter_mut()) {
        let (u, v) = (*a, *b);
        *a = c * u - s * v;
        *b = s * u + c * v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Σ σ_i u_i v_i^T` rebuilds `A`, the `u` are orthonormal, for tall and wide `A`.
    #[test]
    fn reconstructs_tall_and_wide_matrices() {
        for (m, n) in [(13, 7), (4, 7), (9, 9), (12, 16)] {
            let a: Vec<Row> = (0..m)
                .map(|i| {
                    let mut r = [0.0; MAX_DOF];
                    for (j, x) in r[..n].iter_mut().enumerate() {
                        *x = ((i * 7 + j * 3) as f64 * 0.37).sin();
                    }
                    r
                })
                .collect();
            let mut svd = StackSvd::with_capacity(m);
            svd.compute(&a, n);
            for (i, row) in a.iter().enumerate() {
                for (j, &x) in row[..n].iter().enumerate() {
                    let back: f64 = (0..m)
                        .map(|k| svd.singular_values()[k] * svd.u(k)[i] * svd.v(k)[j])
                        .sum();
                    assert!((back - x).abs() < 1e-12, "{m}x{n} ({i},{j})");
                }
            }
            for k in 0..m {
                for l in 0..m {
                    let d = dot(svd.u(k), svd.u(l));
                    assert!((d - f64::from(u8::from(k == l))).abs() < 1e-12);
                }
            }
            let s = svd.singular_values();
            assert!(s.windows(2).all(|w| w[0] >= w[1]));
        }
    }
}
