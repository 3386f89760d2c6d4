//! Allocation-free singular value decomposition of a small `m x n` matrix
//! (thesis eq. (16): `J = U Σ V^T = Σ_i σ_i u_i v_i^T`).
//!
//! One-sided (Hestenes) Jacobi on the rows of `A`: plane rotations `U^T A = W`
//! make the rows of `W` mutually orthogonal; then `σ_i = |w_i|`,
//! `v_i = w_i / σ_i` and `A = Σ_i σ_i u_i v_i^T`. Accurate to working
//! precision also for tiny singular values, and everything lives in fixed
//! arrays, so repeated decompositions in a solver loop do not allocate
//! (nalgebra's dynamic SVD does).
//!
//! The decomposition is thin: `m` triplets, singular values sorted
//! descending. A right vector whose singular value is exactly zero (a zero
//! row of `W`, e.g. the 4R arm stretched along x, where the x row of `J` is
//! zero) is completed to a unit vector orthogonal to the others by
//! Gram-Schmidt on the coordinate axes, so that filters acting on zero
//! singular values (section 5.4.1) have a direction to act along. When
//! `m > n` no such completion exists for the surplus triplets and their `v` is zero.
//! Rows whose norm is rounding noise (`|w_i| <= eps |A|_F`) count as exact zeros.

use super::mat::{axpy, dot, norm, TaskMatrix, MAX_DOF, MAX_TASK};

/// Sweeps after which Jacobi stops even if not converged (never reached in
/// practice: convergence is quadratic, a few sweeps suffice).
const MAX_SWEEPS: usize = 40;
/// Rotate a pair of rows while `|w_p . w_q| > TOL * |w_p| |w_q|`.
const TOL: f64 = 1e-15;

/// The thin SVD of an `m x n` matrix, `m <= 6`, `n <= 16`.
#[derive(Debug, Clone)]
pub struct Svd {
    m: usize,
    n: usize,
    sigma: [f64; MAX_TASK],
    /// `u[i]`: the i-th left singular vector (length `m`).
    u: [[f64; MAX_TASK]; MAX_TASK],
    /// `v[i]`: the i-th right singular vector (length `n`).
    v: [[f64; MAX_DOF]; MAX_TASK],
    sweeps: usize,
}

impl Default for Svd {
    fn default() -> Self {
        Svd::new()
    }
}

impl Svd {
    /// An empty decomposition (fill it with [`Svd::compute`]).
    pub fn new() -> Svd {
        Svd {
            m: 0,
            n: 0,
            sigma: [0.0; MAX_TASK],
            u: [[0.0; MAX_TASK]; MAX_TASK],
            v: [[0.0; MAX_DOF]; MAX_TASK],
            sweeps: 0,
        }
    }

    /// Decomposes `a` (`m x n`), overwriting the previous decomposition.
    pub fn compute(&mut self, a: &TaskMatrix) {
        let (m, n) = (a.rows(), a.cols());
        self.m = m;
        self.n = n;
        for i in 0..m {
            self.v[i] = [0.0; MAX_DOF];
            self.v[i][..n].copy_from_slice(a.row(i));
            self.u[i] = [0.0; MAX_TASK];
            self.u[i][i] = 1.0;
        }
        let total: f64 = (0..m).map(|i| dot(a.row(i), a.row(i))).sum();
        let negligible = (f64::EPSILON * f64::EPSILON) * total;
        // Rows are zero-padded: fixed-width loops let the compiler unroll them.
        self.sweeps = if n <= 8 {
            self.rotate_until_orthogonal::<8>(negligible)
        } else {
            self.rotate_until_orthogonal::<MAX_DOF>(negligible)
        };
        self.normalise_and_sort(negligible);
        self.complete_null_vectors();
    }

    /// Rows `m` of the decomposed matrix.
    #[inline]
    pub fn rows(&self) -> usize {
        self.m
    }

    /// Columns `n` of the decomposed matrix.
    #[inline]
    pub fn cols(&self) -> usize {
        self.n
    }

    /// The `m` singular values, descending.
    #[inline]
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma[..self.m]
    }

    /// Left singular vector `u_i` (length `m`, task space).
    #[inline]
    pub fn u(&self, i: usize) -> &[f64] {
        &self.u[i][..self.m]
    }

    /// Right singular vector `v_i` (length `n`, joint space).
    #[inline]
    pub fn v(&self, i: usize) -> &[f64] {
        &self.v[i][..self.n]
    }

    /// Largest singular value (0 for an empty matrix).
    pub fn largest(&self) -> f64 {
        if self.m == 0 {
            0.0
        } else {
            self.sigma[0]
        }
    }

    /// Smallest of the `m` singular values (0 for an empty matrix).
    pub fn smallest(&self) -> f64 {
        if self.m == 0 {
            0.0
        } else {
            self.sigma[self.m - 1]
        }
    }

    /// Singular values at or below this count as zero:
    /// `max(m, n) * eps * σ_1`, as numpy's `pinv` and `matrix_rank`.
    pub fn rank_tolerance(&self) -> f64 {
        self.m.max(self.n) as f64 * f64::EPSILON * self.largest()
    }

    /// Numerical rank: singular values above [`Svd::rank_tolerance`].
    pub fn rank(&self) -> usize {
        let tol = self.rank_tolerance();
        self.singular_values().iter().filter(|&&s| s > tol).count()
    }

    /// Jacobi sweeps used by the last [`Svd::compute`].
    pub fn sweeps(&self) -> usize {
        self.sweeps
    }

    /// Cyclic Jacobi sweeps over all row pairs; returns the sweeps done.
    ///
    /// Row norms are recomputed at the start of each sweep and updated after
    /// each rotation (`|w_p|² -= t γ`, `|w_q|² += t γ`, Hestenes), so a pair
    /// costs one dot product. Rows whose squared norm is below
    /// `(eps |A|_F)²` count as zero and are never rotated (rotating rounding
    /// noise would never converge).
    fn rotate_until_orthogonal<const W: usize>(&mut self, negligible: f64) -> usize {
        let m = self.m;
        let mut norms = [0.0; MAX_TASK];
        let rounds = tournament(m);
        for sweep in 0..MAX_SWEEPS {
            for (nrm, row) in norms[..m].iter_mut().zip(&self.v) {
                let r = head::<W>(row);
                *nrm = dot(r, r);
            }
            let mut rotated = false;
            for &round in rounds {
                for &(p, q) in round {
                    if q < m {
                        rotated |= self.rotate_pair::<W>(p, q, &mut norms, negligible);
                    }
                }
            }
            if !rotated {
                return sweep;
            }
        }
        MAX_SWEEPS
    }

    /// Orthogonalises rows `p` and `q` of `W` by one plane rotation (and
    /// columns `p`, `q` of `U` alike). Returns whether it rotated.
    #[inline]
    fn rotate_pair<const W: usize>(
        &mut self,
        p: usize,
        q: usize,
        norms: &mut [f64; MAX_TASK],
        negligible: f64,
    ) -> bool {
        let (alpha, beta) = (norms[p], norms[q]);
        if alpha <= negligible || beta <= negligible {
            return false;
        }
        let gamma = dot(head::<W>(&self.v[p]), head::<W>(&self.v[q]));
        if gamma * gamma <= TOL * TOL * alpha * beta {
            return false;
        }
        let zeta = (beta - alpha) / (2.0 * gamma);
        let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
        let c = 1.0 / (1.0 + t * t).sqrt();
        let s = c * t;
        rotate::<MAX_DOF, W>(&mut self.v, p, q, c, s);
        rotate::<MAX_TASK, MAX_TASK>(&mut self.u, p, q, c, s);
        norms[p] = alpha - t * gamma;
        norms[q] = beta + t * gamma;
        true
    }

    /// `σ_i = |w_i|`, `v_i = w_i / σ_i`, then sorts the triplets by `σ`
    /// descending. Rows of negligible norm (rounding noise of a rank
    /// deficiency, `|w_i|² <= negligible`) become exact zero singular values.
    fn normalise_and_sort(&mut self, negligible: f64) {
        let (m, n) = (self.m, self.n);
        normalise_right_vectors(&mut self.sigma[..m], &mut self.v[..m], n, negligible);
        for i in 0..m {
            let best = (i..m)
                .max_by(|&a, &b| self.sigma[a].total_cmp(&self.sigma[b]))
                .unwrap_or(i);
            if best != i {
                self.sigma.swap(i, best);
                self.u.swap(i, best);
                self.v.swap(i, best);
            }
        }
    }

    /// Gives every exactly-zero singular value a unit right vector orthogonal
    /// to the others (Gram-Schmidt on the coordinate axis with the largest
    /// residual), when `n` leaves room for one.
    fn complete_null_vectors(&mut self) {
        let (m, n) = (self.m, self.n);
        complete_null_vectors(&self.sigma[..m], &mut self.v[..m], n, m);
    }
}

/// `σ_i = |w_i|`, `v_i = w_i / σ_i` for the rows `w_i` (length `n`) held
/// in `v`, one a singular value of `sigma`; a row of negligible norm
/// (`|w_i|² <= negligible`, rounding noise of a rank deficiency) becomes an
/// exact zero: `σ_i = 0`, `v_i = 0`. Shared by [`Svd`] and the controller's
/// stacked SVD.
#[inline]
pub(crate) fn normalise_right_vectors(
    sigma: &mut [f64],
    v: &mut [[f64; MAX_DOF]],
    n: usize,
    negligible: f64,
) {
    for (si, vi) in sigma.iter_mut().zip(v.iter_mut()) {
        let s = norm(&vi[..n]);
        if s * s > negligible && s > 0.0 {
            *si = s;
            vi[..n].iter_mut().for_each(|x| *x /= s);
        } else {
            *si = 0.0;
            *vi = [0.0; MAX_DOF];
        }
    }
}

/// Gives each of the first `count` triplets whose singular value in `sigma`
/// is exactly zero a unit right vector (length `n`, in `v`) orthogonal to
/// the right vectors of the nonzero ones and of the zero ones before it:
/// Gram-Schmidt (twice) on the coordinate axis with the largest residual;
/// `v_i = 0` when none is left (residual under `1e-8`). Shared by
/// [`Svd`] and the controller's stacked SVD; no allocation.
#[inline]
pub(crate) fn complete_null_vectors(
    sigma: &[f64],
    v: &mut [[f64; MAX_DOF]],
    n: usize,
    count: usize,
) {
    let m = sigma.len();
    for i in 0..count {
        if sigma[i] > 0.0 {
            continue;
        }
        let mut best = [0.0; MAX_DOF];
        let mut best_norm = 0.0;
        for k in 0..n {
            let mut cand = [0.0; MAX_DOF];
            cand[k] = 1.0;
            // Twice: classical Gram-Schmidt, re-orthogonalised.
            for _ in 0..2 {
                for j in (0..m).filter(|&j| j != i && (sigma[j] > 0.0 || j < i)) {
                    let vj = &v[j][..n];
                    let c = dot(&cand[..n], vj);
                    axpy(-c, vj, &mut cand[..n]);
                }
            }
            let r = norm(&cand[..n]);
            if r > best_norm + 1e-12 {
                best_norm = r;
                best = cand;
            }
        }
        v[i] = [0.0; MAX_DOF];
        if best_norm > 1e-8 {
            for (dst, &b) in v[i][..n].iter_mut().zip(&best[..n]) {
                *dst = b / best_norm;
            }
        }
    }
}

/// Round-robin (tournament) order of the row pairs: each round holds
/// disjoint pairs, whose rotations are independent and overlap in the CPU.
/// Indices `>= m` (the padding of an odd or small `m`) are skipped.
type Rounds = &'static [&'static [(usize, usize)]];

/// The tournament for `m` rows (`m <= 6`): 6 players for `m` in 5..=6, 4 for
/// 3..=4, 2 for 1..=2; pairs are `(p, q)` with `p < q`.
fn tournament(m: usize) -> Rounds {
    const SIX: Rounds = &[
        &[(0, 5), (1, 4), (2, 3)],
        &[(0, 4), (3, 5), (1, 2)],
        &[(0, 3), (2, 4), (1, 5)],
        &[(0, 2), (1, 3), (4, 5)],
        &[(0, 1), (2, 5), (3, 4)],
    ];
    const FOUR: Rounds = &[&[(0, 3), (1, 2)], &[(0, 2), (1, 3)], &[(0, 1), (2, 3)]];
    const TWO: Rounds = &[&[(0, 1)]];
    match m {
        0..=2 => TWO,
        3..=4 => FOUR,
        _ => SIX,
    }
}

/// The first `W` entries of a padded row, as a fixed-size array.
#[inline]
fn head<const W: usize>(row: &[f64; MAX_DOF]) -> &[f64; W] {
    row.first_chunk::<W>().expect("W <= MAX_DOF")
}

/// Rotates entries `p` and `q` of an array of zero-padded vectors:
/// `x_p <- c x_p - s x_q`, `x_q <- s x_p + c x_q` on the first `W` entries.
#[inline]
fn rotate<const L: usize, const W: usize>(
    x: &mut [[f64; L]; MAX_TASK],
    p: usize,
    q: usize,
    c: f64,
    s: f64,
) {
    let (lo, hi) = x.split_at_mut(q);
    let xp = lo[p].first_chunk_mut::<W>().expect("W <= L");
    let xq = hi[0].first_chunk_mut::<W>().expect("W <= L");
    for (a, b) in xp.iter_mut().zip(xq.iter_mut()) {
        let (u, v) = (*a, *b);
        *a = c * u - s * v;
        *b = s * u + c * v;
    }
}
