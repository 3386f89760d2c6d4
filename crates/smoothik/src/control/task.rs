//! Controller tasks (thesis sections 3.2, 3.3 and 5.3.6): what each one asks
//! of the joint velocity, its target and its settings.
//!
//! Two kinds of task:
//!
//! - *Cartesian* tasks ([`Task::Frame`], [`Task::Position`]) have a task
//!   Jacobian `J` (rows of the 6-D geometric Jacobian `[v; w]` of a frame, in
//!   world axes) and an error `e` (eq. (3) for position \[m\], eq. (2) for
//!   orientation \[rad\]); they ask for `J q̇ = gain · e`.
//! - *Joint-space* tasks ([`Task::Posture`], [`Task::Manipulability`],
//!   [`Task::JointCentring`], [`Task::Damping`]) have `J = I` and ask for a
//!   desired joint velocity `v` \[rad/s or m/s\]: a posture error, the
//!   gradient of a criterion of section 3.3 (`h = ±∇H`), or zero.
//!
//! Any mix of tasks may share a level: the level is the weighted
//! least-squares stack of their rows, each task's rows scaled by
//! `sqrt(weight / w_max)` (`w_max` the largest weight of the level; the
//! frame task's `position_weight` and `orientation_weight` scale its rows
//! on top, so a row's least-squares weight is `weight · position_weight²`).
//! Joint-space tasks there add identity rows (`J = I`, error `v dt`); alone
//! in a level, or in a lower level, they act in the null space of the
//! levels above. See [`super::priority`].

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::kinematics::TaskSpace;
use crate::model::Transform;

/// A task's target, changed between ticks by [`crate::control::Controller::set_target`].
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A world pose of the task's frame (for [`Task::Frame`]) \[m, rad\].
    Pose(Transform),
    /// A world position of the task's frame (for [`Task::Position`]) \[m\];
    /// planar tasks use `x` and `y`.
    Position(Vector3<f64>),
    /// A reference configuration, `dof` entries (for [`Task::Posture`]) \[rad or m\].
    Configuration(Vec<f64>),
}

impl Target {
    /// Name of the target's kind, for error messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Target::Pose(_) => "pose",
            Target::Position(_) => "position",
            Target::Configuration(_) => "configuration",
        }
    }
}

/// A frame task: the pose of `frame` follows `target`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameTask {
    /// `tool` or the name of a joint (that joint's frame after its motion).
    pub frame: String,
    /// World pose to reach \[m, rad\].
    pub target: Transform,
    /// Rows used: [`TaskSpace::Pose`] (6) or [`TaskSpace::PlanarPose`] (3).
    pub space: TaskSpace,
    /// Scale on the position rows (dimensionless, `>= 0`).
    pub position_weight: f64,
    /// Scale on the orientation rows \[m/rad, `>= 0`\].
    pub orientation_weight: f64,
    /// Error gain `K` \[1/s, `>= 0`\]: the task asks for `J q̇ = K e`.
    pub gain: f64,
    /// Least-squares weight among the tasks of its level (`>= 0`; its rows
    /// are scaled by `sqrt(weight / w_max)`).
    pub weight: f64,
}

/// A position task: the origin of `frame` follows `target`.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionTask {
    /// `tool` or the name of a joint.
    pub frame: String,
    /// World position to reach \[m\].
    pub target: Vector3<f64>,
    /// [`TaskSpace::Position`] (3 rows) or [`TaskSpace::PlanarPosition`] (2).
    pub space: TaskSpace,
    /// Error gain \[1/s, `>= 0`\].
    pub gain: f64,
    /// Least-squares weight among the tasks of its level (`>= 0`).
    pub weight: f64,
}

/// One task of a priority level.
#[derive(Debug, Clone, PartialEq)]
pub enum Task {
    /// Pose of a frame (position and orientation, eqs. (2)-(3)).
    Frame(FrameTask),
    /// Position of a frame (eq. (3)).
    Position(PositionTask),
    /// `v = gain (q_ref - q)` \[rad/s\]: a reference configuration.
    Posture {
        /// Reference configuration, `dof` entries \[rad or m\].
        target: Vec<f64>,
        /// Gain \[1/s, `>= 0`\].
        gain: f64,
        /// Least-squares weight among the tasks of its level (`>= 0`).
        weight: f64,
    },
    /// `v = gain ∇w(q)`: gradient ascent on Yoshikawa's manipulability
    /// `w = sqrt(det(J J^T))` of the tool's task Jacobian (section 3.3.1).
    Manipulability {
        /// Task space whose Jacobian `J` is measured.
        space: TaskSpace,
        /// Gain \[rad/s per unit of `∇w`, `>= 0`\].
        gain: f64,
        /// Least-squares weight among the tasks of its level (`>= 0`).
        weight: f64,
    },
    /// `v_i = -gain g_i / (1 + |g_i|)` with `g = ∇w` of the joint-limit
    /// potential of eq. (6): descends toward mid-range, saturated at `gain`
    /// \[rad/s\] near the limits (where `g` grows without bound).
    JointCentring {
        /// Largest speed it asks for \[rad/s, `>= 0`\].
        gain: f64,
        /// Least-squares weight among the tasks of its level (`>= 0`).
        weight: f64,
    },
    /// `v = 0`: pulls the remaining motion of its level toward rest.
    Damping {
        /// Least-squares weight among the tasks of its level (`>= 0`).
        weight: f64,
    },
}

impl Task {
    /// A pose task on `frame` toward `target`, unit weights, gain 1/s.
    pub fn frame(frame: &str, target: Transform) -> Task {
        Task::Frame(FrameTask {
            frame: frame.to_string(),
            target,
            space: TaskSpace::Pose,
            position_weight: 1.0,
            orientation_weight: 1.0,
            gain: 1.0,
            weight: 1.0,
        })
    }

    /// A position task on `frame` toward `target`, gain 1/s.
    pub fn position(frame: &str, target: Vector3<f64>) -> Task {
        Task::Position(PositionTask {
            frame: frame.to_string(),
            target,
            space: TaskSpace::Position,
            gain: 1.0,
            weight: 1.0,
        })
    }

    /// A posture task toward `target` with `gain` \[1/s\].
    pub fn posture(target: Vec<f64>, gain: f64) -> Task {
        Task::Posture {
            target,
            gain,
            weight: 1.0,
        }
    }

    /// Whether the task has a task Jacobian (frame and position tasks).
    pub fn is_cartesian(&self) -> bool {
        matches!(self, Task::Frame(_) | Task::Position(_))
    }

    /// The task's weight within its level.
    pub fn weight(&self) -> f64 {
        match self {
            Task::Frame(t) => t.weight,
            Task::Position(t) => t.weight,
            Task::Posture { weight, .. }
            | Task::Manipulability { weight, .. }
            | Task::JointCentring { weight, .. }
            | Task::Damping { weight } => *weight,
        }
    }

    /// Whether the task has a target that [`Task::set_target`] replaces.
    pub fn has_target(&self) -> bool {
        matches!(
            self,
            Task::Frame(_) | Task::Position(_) | Task::Posture { .. }
        )
    }

    /// Replaces the target. `dof` is the robot's number of variables; `field`
    /// names the task in errors. Errors: [`Error::TaskMismatch`] for a target
    /// of the wrong kind or for a task without one, [`Error::WrongLength`]
    /// for a configuration of the wrong length, [`Error::NonFinite`] for NaN.
    pub fn set_target(&mut self, target: Target, dof: usize, field: &str) -> Result<()> {
        check_target(&target, field)?;
        match (self, target) {
            (Task::Frame(t), Target::Pose(p)) => t.target = p,
            (Task::Position(t), Target::Position(p)) => t.target = p,
            (Task::Posture { target, .. }, Target::Configuration(c)) => {
                if c.len() != dof {
                    return Err(Error::WrongLength {
                        what: format!("{field}.target"),
                        expected: dof,
                        got: c.len(),
                    });
                }
                *target = c;
            }
            (task, target) => {
                return Err(Error::TaskMismatch {
                    reason: format!(
                        "{field}: a {} target does not fit a {} task",
                        target.kind(),
                        task.name()
                    ),
                })
            }
        }
        Ok(())
    }

    /// The task's class name: `Frame`, `Position`, `Posture`, ...
    pub fn name(&self) -> &'static str {
        match self {
            Task::Frame(_) => "Frame",
            Task::Position(_) => "Position",
            Task::Posture { .. } => "Posture",
            Task::Manipulability { .. } => "Manipulability",
            Task::JointCentring { .. } => "JointCentring",
            Task::Damping { .. } => "Damping",
        }
    }

    /// Checks gains and weights are finite and `>= 0`, task spaces fit the
    /// task, a posture target has `dof` finite entries; `field` names the task.
    pub fn check(&self, dof: usize, field: &str) -> Result<()> {
        let mut values: Vec<(&str, f64)> = vec![("weight", self.weight())];
        match self {
            Task::Frame(t) => {
                values.extend([
                    ("gain", t.gain),
                    ("position_weight", t.position_weight),
                    ("orientation_weight", t.orientation_weight),
                ]);
                check_space(t.space, &[TaskSpace::Pose, TaskSpace::PlanarPose], field)?;
                check_target(&Target::Pose(t.target), field)?;
            }
            Task::Position(t) => {
                values.push(("gain", t.gain));
                let spaces = [TaskSpace::Position, TaskSpace::PlanarPosition];
                check_space(t.space, &spaces, field)?;
                check_target(&Target::Position(t.target), field)?;
            }
            Task::Posture { target, gain, .. } => {
                values.push(("gain", *gain));
                let mut copy = self.clone();
                copy.set_target(Target::Configuration(target.clone()), dof, field)?;
            }
            Task::Manipulability { gain, .. } | Task::JointCentring { gain, .. } => {
                values.push(("gain", *gain))
            }
            Task::Damping { .. } => {}
        }
        for (name, value) in values {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::ControlParameter {
                    field: format!("{field}.{name}"),
                    value,
                    reason: "must be finite and >= 0".into(),
                });
            }
        }
        Ok(())
    }
}

/// Checks every number of a target is finite.
fn check_target(target: &Target, field: &str) -> Result<()> {
    let what = format!("{field}.target");
    match target {
        Target::Pose(p) => crate::error::check_finite(&what, p.to_homogeneous().as_slice()),
        Target::Position(p) => crate::error::check_finite(&what, p.as_slice()),
        Target::Configuration(c) => crate::error::check_finite(&what, c),
    }
}

fn check_space(space: TaskSpace, allowed: &[TaskSpace], field: &str) -> Result<()> {
    if allowed.contains(&space) {
        Ok(())
    } else {
        Err(Error::TaskMismatch {
            reason: format!(
                "{field}: task space {} does not fit this task",
                space.name()
            ),
        })
    }
}
