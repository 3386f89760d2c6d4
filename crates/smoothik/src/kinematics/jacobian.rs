//! The geometric Jacobian of thesis section 3.1 and its derivative with
//! respect to each variable (the kinematic Hessian).

use nalgebra::{Matrix6xX, Vector3};

use super::fk::update_frames;
use super::workspace::Workspace;
use crate::error::Result;
use crate::model::{JointKind, Model};

/// World axis and origin of joint `i` (0-based), read from `ws.frames`.
#[inline]
fn axis_and_origin(model: &Model, ws: &Workspace, i: usize) -> (Vector3<f64>, Vector3<f64>) {
    let frame = &ws.frames[i + 1];
    let axis = frame.rotation * model.joints()[i].axis.into_inner();
    (axis, frame.translation.vector)
}

/// Fills `ws.jacobian` (6 x dof) from the frames of the last [`update_frames`].
///
/// Column of a revolute joint: `[z × (p_e - p); z]`; of a prismatic joint:
/// `[z; 0]` (thesis section 3.1), with `z` the joint axis and `p` its origin in
/// world coordinates and `p_e` the tool origin. A mimic joint adds
/// `multiplier ×` its column to its leader's variable.
pub fn compute_jacobian(model: &Model, ws: &mut Workspace) {
    ws.jacobian.fill(0.0);
    for (i, joint) in model.joints().iter().enumerate() {
        let (lin, ang) = joint_column(model, ws, i);
        let mut col = ws.jacobian.column_mut(joint.variable);
        let k = joint.multiplier;
        for r in 0..3 {
            col[r] += k * lin[r];
            col[r + 3] += k * ang[r];
        }
    }
}

/// Joint `i`'s own Jacobian column `(linear, angular)` from the frames of the
/// last [`update_frames`]: `[z × (p_e - p); z]` for a revolute joint, `[z; 0]`
/// for a prismatic one (world axes). A mimic joint's column is added,
/// times its multiplier, to its leader's variable by the caller.
#[inline]
pub(crate) fn joint_column(
    model: &Model,
    ws: &Workspace,
    i: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let (z, p) = axis_and_origin(model, ws, i);
    match model.joints()[i].kind {
        JointKind::Revolute => (z.cross(&(ws.tool.translation.vector - p)), z),
        JointKind::Prismatic => (z, Vector3::zeros()),
    }
}

/// Geometric Jacobian of the tool frame at `q`: `6 x dof`, rows `[v; w]` in
/// world axes, linear part at the tool origin [m/rad or 1 for prismatic].
pub fn jacobian(model: &Model, q: &[f64]) -> Result<Matrix6xX<f64>> {
    model.check_q(q)?;
    let mut ws = Workspace::new(model);
    update_frames(model, &mut ws, q);
    compute_jacobian(model, &mut ws);
    Ok(ws.jacobian)
}

/// Derivative of joint `i`'s Jacobian column with respect to joint `j`'s value,
/// as `(d lin, d ang)`.
fn column_derivative(
    model: &Model,
    ws: &Workspace,
    i: usize,
    j: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let joints = model.joints();
    let pe = ws.tool.translation.vector;
    let (zi, pi) = axis_and_origin(model, ws, i);
    let (zj, pj) = axis_and_origin(model, ws, j);
    let zero = Vector3::zeros();
    match (joints[j].kind, joints[i].kind, j < i) {
        // Joint j moves joint i's frame: rotate both axis and lever arm.
        (JointKind::Revolute, JointKind::Revolute, true) => {
            let dz = zj.cross(&zi);
            let arm = pe - pi;
            (dz.cross(&arm) + zi.cross(&zj.cross(&arm)), dz)
        }
        (JointKind::Revolute, JointKind::Prismatic, true) => (zj.cross(&zi), zero),
        // Joint j at or after joint i only moves the tool point.
        (JointKind::Revolute, JointKind::Revolute, false) => {
            (zi.cross(&zj.cross(&(pe - pj))), zero)
        }
        (JointKind::Prismatic, JointKind::Revolute, false) if j != i => (zi.cross(&zj), zero),
        _ => (zero, zero),
    }
}

/// Fills `ws.djacobian` with `dJ/dq_k`, the derivative of the Jacobian with
/// respect to variable `k` (6 x dof), from the frames of the last
/// [`update_frames`]. Used by the manipulability gradient.
pub fn jacobian_derivative(model: &Model, ws: &mut Workspace, k: usize) {
    ws.djacobian.fill(0.0);
    let joints = model.joints();
    for (j, jj) in joints.iter().enumerate() {
        if jj.variable != k {
            continue;
        }
        for (i, ji) in joints.iter().enumerate() {
            let (dl, da) = column_derivative(model, ws, i, j);
            let scale = jj.multiplier * ji.multiplier;
            let mut col = ws.djacobian.column_mut(ji.variable);
            for r in 0..3 {
                col[r] += scale * dl[r];
                col[r + 3] += scale * da[r];
            }
        }
    }
}
