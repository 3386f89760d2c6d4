//! The collision constraints of `auto`'s local step: a velocity damper on
//! every checked pair closer than the influence distance (Faverjon and
//! Tournassoud 1987; Kanehiro, Lamiraux and Kanoun 2008), kept inside the
//! damped-least-squares step rather than checked only afterwards.
//!
//! For each pair `k` at signed distance `d_k < d_i` (the margin plus
//! `influence`), with gradient `g_k = d d_k / d q` (`n^T (J_a - J_b)` at the
//! witness points, [`crate::collision::Checker::contact_gradient`]), the
//! step `Δq` must satisfy
//!
//! ```text
//! g_k^T Δq >= -ξ (d_k - d_s) / (d_i - d_s),   ξ = DAMPER (d_i - d_s),
//! ```
//!
//! i.e. `g_k^T Δq >= -DAMPER (d_k - d_s)`: a step closes at most the
//! fraction [`DAMPER`] of the gap to the safety distance `d_s = margin +
//! SAFETY`, and from inside it (`d_k < d_s`) must open it. Pairs farther
//! than `d_i` are not constrained (the damper is active only near contact).
//!
//! The distances and gradients are the proxies' (the closed forms), not the
//! exact meshes' where the collision model keeps them: the damper is the
//! search's heuristic, conservative (a proxy distance is at most the mesh
//! distance), and acceptance is decided by the check with its exact narrow
//! phase (`solve/collision.rs`). A pair whose covers overlap while its
//! meshes are apart is pushed apart by the damper all the same.
//!
//! The step is the damped least-squares problem with these rows,
//!
//! ```text
//! min |J Δq - e|² + λ² |Δq|²   s.t.  G Δq >= h,
//! ```
//!
//! which is `min (Δq - Δq₀)^T H (Δq - Δq₀)`, `H = J^T J + λ² I`, around the
//! unconstrained step `Δq₀` (joints locked at a limit keep their column
//! removed). It is solved exactly on its dual: `Δq = Δq₀ + H^{-1} G^T μ`,
//! `μ >= 0` the solution of the linear complementarity problem
//! `S μ - r >= 0`, `μ ⊥ (S μ - r)`, `S = G H^{-1} G^T`, `r = h - G Δq₀`,
//! by the active-set method of Lawson and Hanson (non-negative least
//! squares) on at most `MAX_ROWS` rows. `H^{-1} g` costs no `n x n`
//! factorisation: by the push-through identity
//! `H^{-1} g = (g - J^T (J J^T + λ² I)^{-1} J g) / λ²` with the Cholesky
//! factor of the step already computed. Nothing here allocates (the
//! contact list keeps its capacity).

// Index loops read as the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::cholesky::{cholesky_substitute, Sym};
use crate::collision::{CollisionWorkspace, PairContact};
use crate::linalg::{TaskMatrix, MAX_DOF, MAX_TASK};
use crate::solve::collision::{CollisionCheck, SAFETY};

/// The most constrained pairs per step (the nearest ones).
pub(crate) const MAX_ROWS: usize = 8;

/// The damper's gain as a fraction of the gap to the safety distance that
/// one step may close (`ξ / (d_i - d_s)`, see the module documentation).
pub const DAMPER: f64 = 0.5;

/// The largest joint change \[rad or m\] the constraints may add to a step:
/// a pair whose gradient barely leaves the task's range would otherwise ask
/// for a huge self-motion; the error-decrease check and the next step take
/// it from there.
const MAX_CORRECTION: f64 = 0.3;

/// The constraint rows at the current state and their scratch.
#[derive(Debug, Clone)]
pub(crate) struct Damper {
    contacts: Vec<PairContact>,
    g: [[f64; MAX_DOF]; MAX_ROWS],
    h: [f64; MAX_ROWS],
    u: [[f64; MAX_DOF]; MAX_ROWS],
    rows: usize,
    /// Least signed distance (m, not padded) among the pairs within the
    /// influence distance at the sensed state; `inf` when none.
    pub nearest: f64,
    /// The margin of the sensed check (m).
    pub margin: f64,
}

impl Default for Damper {
    fn default() -> Damper {
        Damper {
            contacts: Vec::new(),
            g: [[0.0; MAX_DOF]; MAX_ROWS],
            h: [0.0; MAX_ROWS],
            u: [[0.0; MAX_DOF]; MAX_ROWS],
            rows: 0,
            nearest: f64::INFINITY,
            margin: 0.0,
        }
    }
}

impl Damper {
    /// Senses the pairs closer than the margin plus `influence` (m) at `q`
    /// (`dof` finite values): the rows of the nearest [`MAX_ROWS`] and the
    /// least distance.
    pub fn sense(
        &mut self,
        check: &CollisionCheck,
        ws: &mut CollisionWorkspace,
        q: &[f64],
        influence: f64,
    ) {
        let n = q.len();
        let margin = check.margin();
        let checker = check.checker();
        checker.contacts_unchecked(ws, check.base(), q, margin + influence, &mut self.contacts);
        self.contacts
            .sort_unstable_by(|a, b| a.contact.distance.total_cmp(&b.contact.distance));
        self.margin = margin;
        self.nearest = self
            .contacts
            .first()
            .map_or(f64::INFINITY, |c| c.contact.distance);
        self.rows = 0;
        let safety = margin + SAFETY;
        for (k, pair) in self.contacts.iter().take(MAX_ROWS).enumerate() {
            if checker
                .contact_gradient(ws, pair, &mut self.g[k][..n])
                .is_err()
            {
                break;
            }
            self.h[k] = -DAMPER * (pair.contact.distance - safety);
            self.rows = k + 1;
        }
    }

    /// Forgets the rows (a solve without collision checks).
    pub fn clear(&mut self) {
        self.rows = 0;
        self.nearest = f64::INFINITY;
    }

    /// Whether the sensed state is collision-free (no pair closer than the margin).
    pub fn free(&self) -> bool {
        self.nearest >= self.margin
    }

    /// Whether some sensed pair lies inside the safety distance: the step
    /// must open it, whatever it does to the task error.
    pub fn restoring(&self) -> bool {
        self.rows > 0 && self.nearest < self.margin + SAFETY
    }

    /// Whether any row constrains the step.
    pub fn active(&self) -> bool {
        self.rows > 0
    }

    /// Corrects the unconstrained step `dq` (`n` entries) to the exact
    /// solution of the constrained problem (module documentation), given
    /// the task Jacobian `jac` (`m x n`), the Cholesky factor `factor` of
    /// `J_f J_f^T + λ² I` (`J_f`: the columns of `locked` joints removed)
    /// and `lambda2`. Locked joints stay unmoved.
    pub fn correct(
        &mut self,
        jac: &TaskMatrix,
        factor: &Sym,
        lambda2: f64,
        locked: &[bool],
        dq: &mut [f64],
    ) {
        let (m, n, k) = (jac.rows(), dq.len(), self.rows);
        if k == 0 {
            return;
        }
        let mut w = [0.0; MAX_TASK];
        let mut t = [0.0; MAX_DOF];
        for r in 0..k {
            // u_r = H_f^{-1} g_r by the push-through identity.
            let mut gf = self.g[r];
            for i in 0..n {
                if locked[i] {
                    gf[i] = 0.0;
                }
            }
            jac.mul_vec(&gf[..n], &mut w[..m]);
            cholesky_substitute(factor, m, &mut w);
            jac.tr_mul_vec(&w[..m], &mut t[..n]);
            for i in 0..n {
                self.u[r][i] = if locked[i] {
                    0.0
                } else {
                    (gf[i] - t[i]) / lambda2
                };
            }
        }
        let mut s = [[0.0; MAX_ROWS]; MAX_ROWS];
        let mut rhs = [0.0; MAX_ROWS];
        for a in 0..k {
            for b in 0..=a {
                let v = dot(&self.g[b][..n], &self.u[a][..n]);
                s[a][b] = v;
                s[b][a] = v;
            }
            rhs[a] = self.h[a] - dot(&self.g[a][..n], &dq[..n]);
        }
        let mut mu = [0.0; MAX_ROWS];
        nnls(&s, &rhs, k, &mut mu);
        let mut add = [0.0; MAX_DOF];
        for r in 0..k {
            for i in 0..n {
                add[i] += mu[r] * self.u[r][i];
            }
        }
        let largest = add[..n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let scale = if largest > MAX_CORRECTION {
            MAX_CORRECTION / largest
        } else {
            1.0
        };
        for i in 0..n {
            dq[i] += scale * add[i];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Residuals below this (m) count as met.
const TOL: f64 = 1e-12;

/// `μ >= 0` with `S μ - r >= 0` and `μ ⊥ (S μ - r)` (the first `k` rows;
/// `S` symmetric positive semidefinite): the minimiser of `½ μ^T S μ -
/// r^T μ` over `μ >= 0`, by Lawson and Hanson's active-set method (each
/// passive set solved by Cholesky with a relative ridge of `1e-12`).
/// Allocation-free; at most `3 k` outer steps.
pub(crate) fn nnls(
    s: &[[f64; MAX_ROWS]; MAX_ROWS],
    r: &[f64; MAX_ROWS],
    k: usize,
    mu: &mut [f64; MAX_ROWS],
) {
    *mu = [0.0; MAX_ROWS];
    let mut passive = [false; MAX_ROWS];
    for _ in 0..3 * k {
        // The most violated row not yet in the passive set.
        let mut best: Option<(usize, f64)> = None;
        for j in 0..k {
            if passive[j] {
                continue;
            }
            let w = r[j] - (0..k).map(|l| s[j][l] * mu[l]).sum::<f64>();
            if w > TOL && best.map_or(true, |(_, b)| w > b) {
                best = Some((j, w));
            }
        }
        let Some((j, _)) = best else {
            return;
        };
        passive[j] = true;
        for _ in 0..3 * k {
            let mut z = [0.0; MAX_ROWS];
            if !solve_passive(s, r, k, &passive, &mut z) {
                return;
            }
            if (0..k).all(|i| !passive[i] || z[i] > 0.0) {
                *mu = z;
                break;
            }
            // Step from mu toward z until the first passive entry reaches 0.
            let mut alpha = 1.0f64;
            for i in 0..k {
                if passive[i] && z[i] <= 0.0 {
                    let d = mu[i] - z[i];
                    if d > 0.0 {
                        alpha = alpha.min(mu[i] / d);
                    } else {
                        alpha = 0.0;
                    }
                }
            }
            for i in 0..k {
                mu[i] += alpha * (z[i] - mu[i]);
                if passive[i] && mu[i] <= 0.0 {
                    passive[i] = false;
                    mu[i] = 0.0;
                }
            }
            if !passive.iter().take(k).any(|&p| p) {
                break;
            }
        }
    }
}

/// Solves `S_PP z_P = r_P` on the passive rows (`z` zero elsewhere) by
/// Cholesky with a ridge of `1e-12` times the largest diagonal entry;
/// false on a pivot that is not finite and positive.
fn solve_passive(
    s: &[[f64; MAX_ROWS]; MAX_ROWS],
    r: &[f64; MAX_ROWS],
    k: usize,
    passive: &[bool; MAX_ROWS],
    z: &mut [f64; MAX_ROWS],
) -> bool {
    let mut idx = [0usize; MAX_ROWS];
    let mut p = 0;
    for i in 0..k {
        if passive[i] {
            idx[p] = i;
            p += 1;
        }
    }
    let ridge = 1e-12 * (0..p).map(|a| s[idx[a]][idx[a]]).fold(0.0, f64::max);
    let mut l = [[0.0; MAX_ROWS]; MAX_ROWS];
    for a in 0..p {
        for b in 0..=a {
            let mut v = s[idx[a]][idx[b]] + if a == b { ridge } else { 0.0 };
            for c in 0..b {
                v -= l[a][c] * l[b][c];
            }
            if a == b {
                if !(v > 0.0 && v.is_finite()) {
                    return false;
                }
                l[a][a] = v.sqrt();
            } else {
                l[a][b] = v / l[b][b];
            }
        }
    }
    let mut y = [0.0; MAX_ROWS];
    for a in 0..p {
        let mut v = r[idx[a]];
        for c in 0..a {
            v -= l[a][c] * y[c];
        }
        y[a] = v / l[a][a];
    }
    for a in (0..p).rev() {
        let mut v = y[a];
        for c in a + 1..p {
            v -= l[c][a] * y[c];
        }
        y[a] = v / l[a][a];
    }
    *z = [0.0; MAX_ROWS];
    for a in 0..p {
        z[idx[a]] = y[a];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::{nnls, MAX_ROWS};
    use crate::solve::auto::seeds::SplitMix64;

    /// The LCP conditions on random positive definite systems: `μ >= 0`,
    /// `S μ - r >= 0` and complementarity, to rounding.
    #[test]
    fn nnls_meets_the_complementarity_conditions() {
        let mut rng = SplitMix64::new(3);
        for trial in 0..2000 {
            let k = 1 + trial % MAX_ROWS;
            let mut g = [[0.0; MAX_ROWS]; MAX_ROWS];
            for row in g.iter_mut().take(k) {
                for x in row.iter_mut().take(k) {
                    *x = rng.next_f64() * 2.0 - 1.0;
                }
            }
            let mut s = [[0.0; MAX_ROWS]; MAX_ROWS];
            for a in 0..k {
                for b in 0..k {
                    s[a][b] = (0..k).map(|c| g[a][c] * g[b][c]).sum::<f64>()
                        + if a == b { 1e-3 } else { 0.0 };
                }
            }
            let mut r = [0.0; MAX_ROWS];
            for x in r.iter_mut().take(k) {
                *x = rng.next_f64() * 2.0 - 1.0;
            }
            let mut mu = [0.0; MAX_ROWS];
            nnls(&s, &r, k, &mut mu);
            for a in 0..k {
                let w = (0..k).map(|b| s[a][b] * mu[b]).sum::<f64>() - r[a];
                assert!(mu[a] >= 0.0, "{trial}: mu {mu:?}");
                // To rounding relative to the multiplier's size.
                let scale = 1.0 + mu[a];
                assert!(w >= -1e-8, "{trial}: w {w}");
                assert!((mu[a] * w).abs() < 1e-8 * scale, "{trial}: {} {w}", mu[a]);
            }
        }
    }
}
