//! The metric in which the collision limit's projection measures the
//! distance to the tasks' command: `W = Jᵀ S J + μ I`, `J` the tip's 6 x n
//! Jacobian, `S = diag(1, 1, 1, ℓ², ℓ², ℓ²)` (angular rows as the motion of
//! a point [`ANGULAR_LENGTH`] away), `μ` = [`JOINT_WEIGHT`].
//!
//! In the identity metric the nearest command to the tasks' that keeps a
//! row slides joints that move the tool: held at a margin with its target
//! inside it, the Panda's tool drifted 9 cm from its target over 20 s. In
//! `W` the command gives up as little tool motion as it can (the joint
//! space's part `μ` keeps `W` positive definite and picks among the
//! motions the tool does not see). The projection `min (x - v)ᵀ W (x - v)`
//! subject to `n_jᵀ x >= b_j` becomes the identity one in `y = Lᵀ x`
//! (`W = L Lᵀ`, Cholesky): normals `L⁻¹ n_j`.

use nalgebra::Matrix6xX;

use crate::linalg::MAX_DOF;

/// `ℓ` \[m\]: an angular row's weight, as the speed of a point this far away.
pub const ANGULAR_LENGTH: f64 = 0.1;
/// `μ` \[m²/rad²\]: the weight of joint speed itself (a joint deviation of
/// 1 rad/s weighs as much as a tool deviation of 3.2 cm/s).
pub const JOINT_WEIGHT: f64 = 1e-3;

/// The Cholesky factor `L` of `W` (lower triangular, `n x n`).
#[derive(Debug, Clone)]
pub struct Metric {
    l: [[f64; MAX_DOF]; MAX_DOF],
    n: usize,
}

impl Metric {
    /// The identity metric of `n` variables.
    pub fn identity(n: usize) -> Metric {
        let mut l = [[0.0; MAX_DOF]; MAX_DOF];
        (0..n).for_each(|i| l[i][i] = 1.0);
        Metric { l, n }
    }

    /// `W`'s factor for the tip Jacobian `jacobian` (6 x n, `n <= MAX_DOF`).
    pub fn new(jacobian: &Matrix6xX<f64>) -> Metric {
        let n = jacobian.ncols();
        let mut w = [[0.0; MAX_DOF]; MAX_DOF];
        for (i, row) in w.iter_mut().enumerate().take(n) {
            for (j, x) in row.iter_mut().enumerate().take(i + 1) {
                let mut sum = if i == j { JOINT_WEIGHT } else { 0.0 };
                for r in 0..6 {
                    let s = if r < 3 {
                        1.0
                    } else {
                        ANGULAR_LENGTH * ANGULAR_LENGTH
                    };
                    sum += s * jacobian[(r, i)] * jacobian[(r, j)];
                }
                *x = sum;
            }
        }
        // In place: W's lower triangle becomes L.
        for j in 0..n {
            let d = (w[j][j] - dot(&w[j][..j], &w[j][..j]))
                .max(JOINT_WEIGHT)
                .sqrt();
            w[j][j] = d;
            for i in j + 1..n {
                w[i][j] = (w[i][j] - dot(&w[i][..j], &w[j][..j])) / d;
            }
        }
        Metric { l: w, n }
    }

    /// `L⁻¹ a` into `out` (a constraint normal in the new variables).
    pub fn normal(&self, a: &[f64], out: &mut [f64]) {
        for i in 0..self.n {
            out[i] = (a[i] - dot(&self.l[i][..i], &out[..i])) / self.l[i][i];
        }
    }

    /// `Lᵀ x` into `out` (a command in the new variables).
    pub fn forward(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate().take(self.n) {
            *o = (i..self.n).map(|k| self.l[k][i] * x[k]).sum();
        }
    }

    /// `L⁻ᵀ y` in place (back to a command).
    pub fn back(&self, y: &mut [f64]) {
        for i in (0..self.n).rev() {
            let below: f64 = (i + 1..self.n).map(|k| self.l[k][i] * y[k]).sum();
            y[i] = (y[i] - below) / self.l[i][i];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
