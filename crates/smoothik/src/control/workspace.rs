//! Per-thread scratch of a controller step: every buffer a tick needs,
//! sized once, so that [`super::Controller::step_into`] never allocates.

use nalgebra::Matrix6xX;

use crate::error::{check_finite, Error, Result};
use crate::kinematics::Workspace;
use crate::linalg::{InverseMatrix, Mat, Svd, TaskMatrix, MAX_DOF, MAX_TASK};
use crate::methods::base::Step;
use crate::model::Model;

/// What the last step did (for reports and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Uniform factor applied to keep every `|q̇_i| <= v_i` (1: not saturated).
    pub velocity_scale: f64,
    /// Joints whose command the final clamp to the feasible interval changed.
    pub clamped: usize,
    /// Smallest singular value of the first Cartesian level's Jacobian over
    /// its free joints (NaN without a Cartesian level).
    pub sigma_min: f64,
    /// Whether a non-finite intermediate value was replaced by a zero command.
    pub fallback: bool,
    /// Rows of the collision limit (pairs within its influence distance that a joint moves).
    pub collision_rows: usize,
    /// Least signed distance \[m\] of a pair within the collision limit's
    /// influence distance (`inf`: none, or no collision limit).
    pub distance: f64,
    /// Whether the collision rows yielded to the joint box (met in the least-squares sense only).
    pub collision_yielded: bool,
}

impl Default for StepInfo {
    fn default() -> Self {
        StepInfo {
            velocity_scale: 1.0,
            clamped: 0,
            sigma_min: f64::NAN,
            fallback: false,
            collision_rows: 0,
            distance: f64::INFINITY,
            collision_yielded: false,
        }
    }
}

/// Scratch of one controller: kinematics, stacked level matrices, SVDs,
/// the continuous inverse, the null-space projector and the previous command.
#[derive(Debug, Clone)]
pub struct ControlWorkspace {
    pub(super) kin: Workspace,
    pub(super) j6: Matrix6xX<f64>,
    pub(super) jac: TaskMatrix,
    pub(super) projected: TaskMatrix,
    pub(super) filtered: TaskMatrix,
    pub(super) transposed: TaskMatrix,
    pub(super) err: [f64; MAX_TASK],
    pub(super) svd: Svd,
    pub(super) svd2: Svd,
    pub(super) inverse: InverseMatrix,
    pub(super) k: InverseMatrix,
    pub(super) p: Mat<MAX_DOF, MAX_DOF>,
    pub(super) r: Mat<MAX_DOF, MAX_DOF>,
    pub(super) filtered_continuous: super::continuous::FilteredContinuous,
    pub(super) p_identity: bool,
    pub(super) step: Step,
    pub(super) h: [f64; MAX_DOF],
    pub(super) dq: [f64; MAX_DOF],
    pub(super) v: [f64; MAX_DOF],
    pub(super) grad: [f64; MAX_DOF],
    /// The previous command (zero at rest), for the acceleration limit.
    pub(super) prev: [f64; MAX_DOF],
    pub(super) stack: super::stack_scratch::StackScratch,
    /// Each joint's interval of the limits' box, this tick.
    pub(super) bounds: [(f64, f64); MAX_DOF],
    /// Scratch of the collision limit (made on the first step that needs it).
    pub(super) collision: Option<Box<super::collision_limit::CollisionScratch>>,
    /// What the last step did.
    pub info: StepInfo,
}

impl ControlWorkspace {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> ControlWorkspace {
        ControlWorkspace {
            kin: Workspace::new(model),
            j6: Matrix6xX::zeros(model.dof()),
            jac: TaskMatrix::default(),
            projected: TaskMatrix::default(),
            filtered: TaskMatrix::default(),
            transposed: TaskMatrix::default(),
            err: [0.0; MAX_TASK],
            svd: Svd::new(),
            svd2: Svd::new(),
            inverse: InverseMatrix::default(),
            k: InverseMatrix::default(),
            p: Mat::default(),
            r: Mat::default(),
            filtered_continuous: Default::default(),
            p_identity: true,
            step: Step::default(),
            h: [0.0; MAX_DOF],
            dq: [0.0; MAX_DOF],
            v: [0.0; MAX_DOF],
            grad: [0.0; MAX_DOF],
            prev: [0.0; MAX_DOF],
            stack: Default::default(),
            bounds: [(0.0, 0.0); MAX_DOF],
            collision: None,
            info: StepInfo::default(),
        }
    }

    /// Forgets the previous command: the acceleration limit then starts
    /// from rest (a zero previous command), as a new workspace does.
    pub fn reset(&mut self) {
        self.prev = [0.0; MAX_DOF];
    }

    /// The previous command \[rad/s or m/s\] (`n` entries; zero at rest).
    pub fn previous(&self, n: usize) -> &[f64] {
        &self.prev[..n]
    }

    /// Sets the previous command (for the acceleration limit); the other
    /// entries are zero. Errors: [`Error::WrongLength`] for more than
    /// [`MAX_DOF`] entries, [`Error::NonFinite`] for a NaN or infinite one.
    pub fn set_previous(&mut self, dq: &[f64]) -> Result<()> {
        if dq.len() > MAX_DOF {
            return Err(Error::WrongLength {
                what: "previous".into(),
                expected: MAX_DOF,
                got: dq.len(),
            });
        }
        check_finite("previous", dq)?;
        self.reset();
        self.prev[..dq.len()].copy_from_slice(dq);
        Ok(())
    }
}
