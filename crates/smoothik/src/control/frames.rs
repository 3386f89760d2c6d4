//! The frames a controller task can follow: the tool frame (`tool`) and the
//! frame of each joint after its motion (named as the joint), with their
//! world poses and geometric Jacobians (thesis section 3.1).

use nalgebra::{Matrix6xX, Vector3};

use crate::error::{Error, Result};
use crate::kinematics::Workspace;
use crate::model::{JointKind, Model, Transform};

/// A resolved frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameRef {
    /// The tool frame (after flange and tool transforms).
    Tool,
    /// Joint `i`'s frame after its motion (0-based joint index).
    Joint(usize),
}

/// Every frame name of `model`: `tool`, then the joint names in chain order.
pub fn frame_names(model: &Model) -> Vec<String> {
    std::iter::once("tool".to_string())
        .chain(model.joints().iter().map(|j| j.name.clone()))
        .collect()
}

/// Resolves `name`; [`Error::UnknownFrame`] (naming `field`) lists the valid names.
pub fn resolve(model: &Model, name: &str, field: &str) -> Result<FrameRef> {
    if name == "tool" {
        return Ok(FrameRef::Tool);
    }
    match model.joints().iter().position(|j| j.name == name) {
        Some(i) => Ok(FrameRef::Joint(i)),
        None => Err(Error::UnknownFrame {
            field: field.to_string(),
            name: name.to_string(),
            valid: frame_names(model),
        }),
    }
}

/// World pose of `frame` from the frames of the last `update_frames`.
pub fn pose(kin: &Workspace, frame: FrameRef) -> Transform {
    match frame {
        FrameRef::Tool => kin.tool,
        FrameRef::Joint(i) => kin.frames[i + 1],
    }
}

/// Writes the geometric Jacobian of `frame` (`6 x dof`, rows `[v; w]` in
/// world axes, linear part at the frame origin) into `out`, from the frames
/// of the last `update_frames` and, for the tool, the Jacobian of the last
/// `compute_jacobian`. Joints after a joint frame give zero columns.
pub fn jacobian(model: &Model, kin: &Workspace, frame: FrameRef, out: &mut Matrix6xX<f64>) {
    let last = match frame {
        FrameRef::Tool => {
            out.copy_from(&kin.jacobian);
            return;
        }
        FrameRef::Joint(i) => i,
    };
    out.fill(0.0);
    let origin = kin.frames[last + 1].translation.vector;
    for (i, joint) in model.joints().iter().enumerate().take(last + 1) {
        let f = &kin.frames[i + 1];
        let z = f.rotation * joint.axis.into_inner();
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (z.cross(&(origin - f.translation.vector)), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        let mut col = out.column_mut(joint.variable);
        for r in 0..3 {
            col[r] += joint.multiplier * lin[r];
            col[r + 3] += joint.multiplier * ang[r];
        }
    }
}
