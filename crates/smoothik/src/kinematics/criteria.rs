//! Redundancy criteria of thesis section 3.3: manipulability, the joint-limit
//! potential of eq. (6), and joint-centring, each with its gradient.

use nalgebra::DMatrix;

use super::jacobian::jacobian_derivative;
use super::task::{task_jacobian, TaskSpace, TaskWeights};
use super::workspace::Workspace;
use crate::model::Model;

/// Yoshikawa's manipulability of a task Jacobian `j` (`m x n`), section 3.3.1:
/// `w = sqrt(|det(J J^T)|)`, the product of the singular values of `J`.
pub fn manipulability(j: &DMatrix<f64>) -> f64 {
    let a = j * j.transpose();
    a.determinant().abs().sqrt()
}

/// Gradient of the manipulability of the task Jacobian with respect to `q`,
/// written to `out` (length dof), from the frames of the last
/// [`super::update_frames`] and the Jacobian of the last
/// [`super::compute_jacobian`].
///
/// With `J = U S V^T` and `w = prod(sigma_i)`:
/// `dw/dq_k = sum_i (prod_{j != i} sigma_j) u_i^T (dJ/dq_k) v_i`, which stays
/// finite and non-zero at a simple singularity (there `w = |sigma_m|` has a
/// kink and the formula gives one of its one-sided slopes), so a gradient
/// step can leave the singular configuration (thesis Figure 27). Uses an SVD
/// and allocates: meant for gradient-projection steps, not inner loops.
pub fn manipulability_gradient(
    model: &Model,
    ws: &mut Workspace,
    task: TaskSpace,
    weights: &TaskWeights,
    out: &mut [f64],
) {
    let (m, n) = (task.dim(), model.dof());
    let mut j = DMatrix::zeros(m, n);
    task_jacobian(task, weights, &ws.jacobian, &mut j);
    let r = m.min(n);
    let svd = j.svd(true, true);
    let (u, vt) = (svd.u.expect("u requested"), svd.v_t.expect("v_t requested"));
    let sigma = svd.singular_values;
    let others: Vec<f64> = (0..r)
        .map(|i| (0..r).filter(|&k| k != i).map(|k| sigma[k]).product())
        .collect();
    let mut dj = DMatrix::zeros(m, n);
    for (k, g) in out.iter_mut().enumerate() {
        jacobian_derivative(model, ws, k);
        task_jacobian(task, weights, &ws.djacobian, &mut dj);
        *g = (0..r)
            .map(|i| others[i] * (u.column(i).transpose() * &dj * vt.row(i).transpose())[0])
            .sum();
    }
}

/// Joint-limit potential of eq. (6):
/// `w(q) = 1/(2m) sum_i (q_i^max - q_i^min) / ((q_i^max - q_i)(q_i - q_i^min))`,
/// summed over the bounded variables, `m` = dof. Minimal (`2/range` per
/// joint, divided by `2m`) at mid-range; `+inf` at or beyond a limit.
pub fn joint_limit_potential(model: &Model, q: &[f64]) -> f64 {
    let m = model.dof() as f64;
    let mut sum = 0.0;
    for (v, &x) in model.variables().iter().zip(q) {
        if !v.is_bounded() {
            continue;
        }
        let denom = (v.upper - x) * (x - v.lower);
        if denom <= 0.0 {
            return f64::INFINITY;
        }
        sum += (v.upper - v.lower) / denom;
    }
    sum / (2.0 * m)
}

/// Gradient of [`joint_limit_potential`], written to `out` (length dof):
/// `dw/dq_i = (u - l)(2 q_i - u - l) / (2m ((u - q_i)(q_i - l))^2)`.
/// At or beyond a limit the entry is `±inf`, signed away from mid-range; 0
/// for unbounded variables.
pub fn joint_limit_potential_gradient(model: &Model, q: &[f64], out: &mut [f64]) {
    let m = model.dof() as f64;
    for ((v, &x), g) in model.variables().iter().zip(q).zip(out.iter_mut()) {
        if !v.is_bounded() {
            *g = 0.0;
            continue;
        }
        let (l, u) = (v.lower, v.upper);
        let denom = (u - x) * (x - l);
        *g = if denom > 0.0 {
            (u - l) * (2.0 * x - u - l) / (2.0 * m * denom * denom)
        } else {
            f64::INFINITY.copysign(2.0 * x - u - l)
        };
    }
}

/// Joint-centring cost `H(q) = 1/2 sum_i ((q_i - c_i) / (u_i - l_i))^2` with
/// `c_i` the middle of each range, over the bounded variables (dimensionless).
pub fn joint_centring(model: &Model, q: &[f64]) -> f64 {
    model
        .variables()
        .iter()
        .zip(q)
        .filter(|(v, _)| v.is_bounded())
        .map(|(v, &x)| {
            let s = (x - v.middle()) / (v.upper - v.lower);
            0.5 * s * s
        })
        .sum()
}

/// Gradient of [`joint_centring`], written to `out` (length dof):
/// `(q_i - c_i) / (u_i - l_i)^2`, 0 for unbounded variables.
pub fn joint_centring_gradient(model: &Model, q: &[f64], out: &mut [f64]) {
    for ((v, &x), g) in model.variables().iter().zip(q).zip(out.iter_mut()) {
        *g = if v.is_bounded() {
            let range = v.upper - v.lower;
            (x - v.middle()) / (range * range)
        } else {
            0.0
        };
    }
}
