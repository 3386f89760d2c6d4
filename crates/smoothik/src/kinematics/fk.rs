//! Forward kinematics (thesis section 2.2: `T_ee^b = T_0^b T_1^0 ... T_m^{m-1} T_ee^m`).

use super::workspace::Workspace;
use crate::error::Result;
use crate::model::{Model, Transform};

/// Fills `ws.frames` and `ws.tool` for configuration `q` (no checks, no allocation).
///
/// `q` must have [`Model::dof`] entries (checked in debug builds only).
pub fn update_frames(model: &Model, ws: &mut Workspace, q: &[f64]) {
    update_frames_from(model, ws, model.base(), q);
}

/// [`update_frames`] with the chain's root placed at `base` in the world
/// instead of [`Model::base`] (a per-query base, as batches with one base
/// per row need), without building another model.
pub fn update_frames_from(model: &Model, ws: &mut Workspace, base: &Transform, q: &[f64]) {
    debug_assert_eq!(q.len(), model.dof());
    let mut pose = *base;
    ws.frames[0] = pose;
    for (i, joint) in model.joints().iter().enumerate() {
        pose = joint.child_pose(&pose, joint.value(q));
        ws.frames[i + 1] = pose;
    }
    ws.tool = model.tool_pose_from(&pose);
}

/// World pose of the tool frame at `q` [m, rad].
///
/// Errors: [`crate::Error::WrongLength`] or [`crate::Error::NonFinite`] for a bad `q`.
pub fn fk(model: &Model, q: &[f64]) -> Result<Transform> {
    model.check_q(q)?;
    Ok(tool_pose(model, q))
}

/// World pose of the tool at `q` without checks or allocation (`q.len() == dof`).
pub fn tool_pose(model: &Model, q: &[f64]) -> Transform {
    let mut pose = *model.base();
    for joint in model.joints() {
        pose = joint.child_pose(&pose, joint.value(q));
    }
    model.tool_pose_from(&pose)
}

/// World poses of the base and of every joint frame after its motion:
/// `n_joints + 1` transforms, as [`Workspace::frames`]. The tool pose is [`fk`].
pub fn fk_frames(model: &Model, q: &[f64]) -> Result<Vec<Transform>> {
    model.check_q(q)?;
    let mut ws = Workspace::new(model);
    update_frames(model, &mut ws, q);
    Ok(ws.frames)
}
