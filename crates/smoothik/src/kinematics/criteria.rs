//! Redundancy criteria of thesis section 3.3: manipulability, the joint-limit
//! potential of eq. (6), and joint-centring, each with its gradient.

use nalgebra::DMatrix;

use super::jacobian::jacobian_derivative;
use super::task::{fill_task_jacobian, TaskSpace, TaskWeights};
use super::workspace::Workspace;
use crate::error::{Error, Result};
use crate::linalg::{Svd, TaskMatrix, MAX_DOF, MAX_TASK};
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
/// [`super::compute_jacobian`]: builds the weighted task Jacobian, takes its
/// allocation-free SVD and applies [`manipulability_gradient_svd`].
///
/// Errors: [`Error::TaskMismatch`] for more than [`MAX_DOF`] variables (the
/// SVD's capacity).
pub fn manipulability_gradient(
    model: &Model,
    ws: &mut Workspace,
    task: TaskSpace,
    weights: &TaskWeights,
    out: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    if n > MAX_DOF {
        return Err(Error::TaskMismatch {
            reason: format!("the manipulability gradient handles at most {MAX_DOF} variables, the robot has {n}"),
        });
    }
    let mut j = TaskMatrix::default();
    fill_task_jacobian(task, weights, &ws.jacobian, &mut j);
    let mut svd = Svd::new();
    svd.compute(&j);
    manipulability_gradient_svd(model, ws, task, weights, &svd, out);
    Ok(())
}

/// Gradient of the manipulability `M = Π_i σ_i` of the weighted task
/// Jacobian, written to `out` (`n` entries), without allocating:
/// `∂M/∂q_k = Σ_i (Π_{j≠i} σ_j) u_i^T (∂J/∂q_k) v_i`, from the SVD `svd` of
/// `J` and the frames in `kin` (the SVD is of the weighted task Jacobian of `task`). At a
/// simple singularity it is one of the one-sided slopes of `M`, non-zero, so
/// the secondary motion can leave the singular configuration (Figure 27).
pub fn manipulability_gradient_svd(
    model: &Model,
    kin: &mut Workspace,
    task: TaskSpace,
    weights: &TaskWeights,
    svd: &Svd,
    out: &mut [f64],
) {
    let sigma = svd.singular_values();
    let m = sigma.len();
    let mut others = [0.0; MAX_TASK];
    for (i, o) in others[..m].iter_mut().enumerate() {
        *o = (0..m).filter(|&k| k != i).map(|k| sigma[k]).product();
    }
    let rows = task.rows();
    for (k, g) in out.iter_mut().enumerate() {
        jacobian_derivative(model, kin, k);
        let dj = &kin.djacobian;
        let mut sum = 0.0;
        for i in (0..m).filter(|&i| others[i] != 0.0) {
            let (u, v) = (svd.u(i), svd.v(i));
            let mut uv = 0.0;
            for (r, &row) in rows.iter().enumerate() {
                let w = if task.is_orientation_row(r) {
                    weights.orientation
                } else {
                    weights.position
                };
                let djv: f64 = v.iter().enumerate().map(|(c, &vc)| dj[(row, c)] * vc).sum();
                uv += u[r] * w * djv;
            }
            sum += others[i] * uv;
        }
        *g = sum;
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
