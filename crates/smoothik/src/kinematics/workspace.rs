//! Per-thread scratch space for kinematics (Pinocchio's `Data`).

use nalgebra::Matrix6xX;

use crate::model::{Model, Transform};

/// Scratch space sized for one model: joint frames, tool pose and Jacobian.
///
/// Create one per thread with [`Workspace::new`]; the kinematics functions
/// fill it without allocating.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// `frames[0]`: the base (chain root) in the world; `frames[i]`, `i = 1..=n_joints`:
    /// joint `i`'s frame after its motion, in the world. Shape `n_joints + 1`.
    pub frames: Vec<Transform>,
    /// World pose of the tool frame (after flange and tool transforms).
    pub tool: Transform,
    /// Geometric Jacobian of the tool frame, `6 x dof`, rows `[v; w]` in world axes.
    pub jacobian: Matrix6xX<f64>,
    /// Scratch for Jacobian derivatives, `6 x dof`.
    pub djacobian: Matrix6xX<f64>,
}

impl Workspace {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Workspace {
        Workspace {
            frames: vec![Transform::identity(); model.n_joints() + 1],
            tool: Transform::identity(),
            jacobian: Matrix6xX::zeros(model.dof()),
            djacobian: Matrix6xX::zeros(model.dof()),
        }
    }
}
