//! The point of a box and half-spaces nearest a command: the least-squares
//! projection `min ½ |x - v|²` subject to `n_jᵀ x >= b_j`, by the dual
//! active-set method of Goldfarb and Idnani ("A numerically stable dual
//! method for solving strictly convex quadratic programs", Math.
//! Programming 27, 1983) for the identity Hessian.
//!
//! The method starts at the unconstrained minimum `x = v` and adds the most
//! violated constraint at a time, dropping active ones whose multiplier
//! would turn negative, so that every iterate is optimal for the active
//! set and the objective only grows; it ends after finitely many steps at
//! the exact projection, or proves the constraints infeasible. With the
//! identity Hessian the primal direction of a new constraint `n` is its
//! part orthogonal to the active normals, `z = n - Q Qᵀ n`, and the dual
//! direction `r = R⁻¹ Qᵀ n` (`N = Q R` the Gram-Schmidt factors of the
//! active normals, rebuilt per step: the sets here have a handful of rows).
//!
//! Used by the controller to join the rows `G q̇ <= h` of a collision limit
//! to the per-joint box of the other limits ([`super::collision_limit`]).

/// Scratch and constraints of one projection; every buffer keeps its
/// capacity, so a reused value does not allocate.
#[derive(Debug, Clone, Default)]
pub struct NearestPoint {
    dim: usize,
    normals: Vec<f64>,
    bounds: Vec<f64>,
    active: Vec<usize>,
    multipliers: Vec<f64>,
    q: Vec<f64>,
    r: Vec<f64>,
    d: Vec<f64>,
    dual: Vec<f64>,
    z: Vec<f64>,
}

/// How a projection ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// `x` is the nearest point of the constraints' intersection.
    Solved,
    /// The constraints have no common point (`x` is left where the method stopped).
    Infeasible,
}

impl NearestPoint {
    /// Forgets the constraints and sets the number of variables.
    pub fn clear(&mut self, dim: usize) {
        self.dim = dim;
        self.normals.clear();
        self.bounds.clear();
    }

    /// Number of constraints.
    pub fn len(&self) -> usize {
        self.bounds.len()
    }

    /// Whether there is no constraint.
    pub fn is_empty(&self) -> bool {
        self.bounds.is_empty()
    }

    /// Adds `normal . x >= bound` (`normal` of the set dimension).
    pub fn push(&mut self, normal: &[f64], bound: f64) {
        debug_assert_eq!(normal.len(), self.dim);
        self.normals.extend_from_slice(normal);
        self.bounds.push(bound);
    }

    /// Adds `sign * x_i >= bound` (a side of a box).
    pub fn push_axis(&mut self, i: usize, sign: f64, bound: f64) {
        let start = self.normals.len();
        self.normals.resize(start + self.dim, 0.0);
        self.normals[start + i] = sign;
        self.bounds.push(bound);
    }

    fn normal(&self, j: usize) -> &[f64] {
        &self.normals[j * self.dim..(j + 1) * self.dim]
    }

    fn slack(&self, j: usize, x: &[f64]) -> f64 {
        dot(self.normal(j), x) - self.bounds[j]
    }

    /// Projects `x` (the command `v` on entry, `dim` entries) onto the
    /// constraints. A constraint counts as met within `1e-12 (1 + |b_j|)`.
    pub fn solve(&mut self, x: &mut [f64]) -> Projection {
        self.active.clear();
        self.multipliers.clear();
        // Each full step adds a constraint and the objective grows strictly,
        // so no active set repeats; the cap only guards against rounding.
        let cap = 20 * (self.len() + self.dim) + 20;
        for _ in 0..cap {
            let Some(p) = self.most_violated(x) else {
                return Projection::Solved;
            };
            if !self.add(p, x) {
                return Projection::Infeasible;
            }
        }
        Projection::Infeasible
    }

    fn most_violated(&self, x: &[f64]) -> Option<usize> {
        let mut worst: Option<(usize, f64)> = None;
        for j in 0..self.len() {
            if self.active.contains(&j) {
                continue;
            }
            let s = self.slack(j, x);
            if s < -1e-12 * (1.0 + self.bounds[j].abs()) && worst.map_or(true, |(_, w)| s < w) {
                worst = Some((j, s));
            }
        }
        worst.map(|(j, _)| j)
    }

    /// Steps toward meeting constraint `p` until it is active (true) or
    /// proven unreachable together with the active set (false).
    fn add(&mut self, p: usize, x: &mut [f64]) -> bool {
        let mut up = 0.0;
        loop {
            self.directions(p);
            let (mut t1, mut k) = (f64::INFINITY, usize::MAX);
            for (j, (&r, &u)) in self.dual.iter().zip(&self.multipliers).enumerate() {
                if r > 1e-14 && u / r < t1 {
                    t1 = u / r;
                    k = j;
                }
            }
            let zz = dot(&self.z, &self.z);
            let t2 = if zz > 1e-20 * (1.0 + dot(self.normal(p), self.normal(p))) {
                -self.slack(p, x) / zz
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if t == f64::INFINITY {
                return false;
            }
            for (u, r) in self.multipliers.iter_mut().zip(&self.dual) {
                *u -= t * r;
            }
            up += t;
            if t2.is_finite() {
                for (xi, zi) in x.iter_mut().zip(&self.z) {
                    *xi += t * zi;
                }
            }
            if t2 <= t1 {
                self.active.push(p);
                self.multipliers.push(up);
                return true;
            }
            self.active.remove(k);
            self.multipliers.remove(k);
        }
    }

    /// `z` (the primal direction) and `dual` (`r`) of constraint `p` for
    /// the active set, from the Gram-Schmidt factors of the active normals.
    fn directions(&mut self, p: usize) {
        let (n, q) = (self.dim, self.active.len());
        self.q.clear();
        self.r.clear();
        self.r.resize(q * q, 0.0);
        for c in 0..q {
            let start = self.active[c] * n;
            self.q.extend_from_slice(&self.normals[start..start + n]);
            for b in 0..c {
                let proj = dot(&self.q[b * n..(b + 1) * n], &self.q[c * n..(c + 1) * n]);
                self.r[b * q + c] = proj;
                for i in 0..n {
                    self.q[c * n + i] -= proj * self.q[b * n + i];
                }
            }
            let norm = dot(&self.q[c * n..(c + 1) * n], &self.q[c * n..(c + 1) * n]).sqrt();
            self.r[c * q + c] = norm;
            for i in 0..n {
                self.q[c * n + i] /= norm;
            }
        }
        self.z.clear();
        self.z.extend_from_slice(&self.normals[p * n..(p + 1) * n]);
        self.d.clear();
        for c in 0..q {
            let dc = dot(
                &self.q[c * n..(c + 1) * n],
                &self.normals[p * n..(p + 1) * n],
            );
            self.d.push(dc);
            for i in 0..n {
                self.z[i] -= dc * self.q[c * n + i];
            }
        }
        self.dual.clear();
        self.dual.resize(q, 0.0);
        for c in (0..q).rev() {
            let mut s = self.d[c];
            for b in c + 1..q {
                s -= self.r[c * q + b] * self.dual[b];
            }
            self.dual[c] = s / self.r[c * q + c];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
