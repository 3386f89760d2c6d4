//! Preallocated state of the solver loop, reusable across solves.

use super::collision::CollisionScratch;
use crate::kinematics::Workspace;
use crate::linalg::{TaskMatrix, MAX_DOF, MAX_TASK};
use crate::methods::{Scratch, Step};
use crate::model::Model;

/// Everything the loop writes, allocated once: kinematics workspace, method
/// scratch, task Jacobian, error, state and step. Keep one per thread and
/// pass it to [`super::Solver::solve_with`] so that batch and benchmark
/// callers do not allocate per solve (apart from the returned `q`).
#[derive(Debug, Clone)]
pub struct SolverWorkspace {
    pub(crate) kin: Workspace,
    pub(crate) scratch: Scratch,
    pub(crate) jacobian: TaskMatrix,
    pub(crate) error: [f64; MAX_TASK],
    pub(crate) q: [f64; MAX_DOF],
    pub(crate) step: Step,
    /// Scratch of the collision checks (empty until a solve checks one).
    pub(crate) collision: CollisionScratch,
    joints: usize,
    dof: usize,
}

impl SolverWorkspace {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> SolverWorkspace {
        SolverWorkspace {
            kin: Workspace::new(model),
            scratch: Scratch::new(),
            jacobian: TaskMatrix::default(),
            error: [0.0; MAX_TASK],
            q: [0.0; MAX_DOF],
            step: Step::default(),
            collision: CollisionScratch::new(),
            joints: model.n_joints(),
            dof: model.dof(),
        }
    }

    /// Resizes the kinematics part if `model` differs in size from the one
    /// the workspace was made for (allocates only then).
    pub(crate) fn fit(&mut self, model: &Model) {
        if self.joints != model.n_joints() || self.dof != model.dof() {
            *self = SolverWorkspace::new(model);
        }
    }
}
