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
            let mut d = w[j][j];
            for k in 0..j {
                d -= w[j][k] * w[j][k];
            }
            let d = d.max(JOINT_WEIGHT).sqrt();
            w[j][j] = d;
            for i in j + 1..n {
                let mut s = w[i][j];
                for k in 0..j {
                    s -= w[i][k] * w[j][k];
                }
                w[i][j] = s / d;
            }
        }
        Metric { l: w, n }
    }

    /// `L⁻¹ a` into `out` (a constraint normal in the new variables).
    pub fn normal(&self, a: &[f64], out: &mut [f64]) {
        for i in 0..self.n {
            let mut s = a[i];
            for k in 0..i {
                s -= self.l[i][k] * out[k];
            }
            out[i] = s / self.l[i][i];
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
            let mut s = y[i];
            for k in i + 1..self.n {
                s -= self.l[k][i] * y[k];
            }
            y[i] = s / self.l[i][i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factor_maps_the_metric_to_the_identity() {
        let mut j = Matrix6xX::zeros(4);
        for (k, x) in j.iter_mut().enumerate() {
            *x = ((k * 37 % 11) as f64 - 5.0) * 0.07;
        }
        let m = Metric::new(&j);
        let (a, b) = ([0.3, -1.0, 0.2, 0.5], [1.1, 0.4, -0.7, 0.05]);
        // aᵀ W⁻¹ b = (L⁻¹ a) . (L⁻¹ b), and L⁻ᵀ Lᵀ x = x.
        let (mut la, mut lb) = ([0.0; 4], [0.0; 4]);
        m.normal(&a, &mut la);
        m.normal(&b, &mut lb);
        let mut w = nalgebra::DMatrix::<f64>::identity(4, 4) * JOINT_WEIGHT;
        for r in 0..6 {
            let s = if r < 3 { 1.0 } else { ANGULAR_LENGTH.powi(2) };
            for c in 0..4 {
                for d in 0..4 {
                    w[(c, d)] += s * j[(r, c)] * j[(r, d)];
                }
            }
        }
        let winv = w.try_inverse().unwrap();
        let exact = (nalgebra::DVector::from_row_slice(&a).transpose()
            * winv
            * nalgebra::DVector::from_row_slice(&b))[0];
        let ours: f64 = la.iter().zip(&lb).map(|(x, y)| x * y).sum();
        assert!(
            (exact - ours).abs() < 1e-9 * (1.0 + exact.abs()),
            "{exact} {ours}"
        );
        let mut y = [0.0; 4];
        m.forward(&a, &mut y);
        m.back(&mut y);
        for (x, y) in a.iter().zip(&y) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
