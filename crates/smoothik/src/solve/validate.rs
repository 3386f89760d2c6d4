//! Input checks done once before a solve (never inside the loop).

use super::options::Options;
use crate::error::{Error, Result};
use crate::kinematics::task::check_goal;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::Model;

/// Checks the model size, `q0`, the goal and the options.
///
/// A robot with fewer variables than the task has dimensions (a full pose
/// on a 5-DOF arm) is accepted: the methods then solve in the (weighted)
/// least-squares sense, converge where FK meets the tolerances and
/// otherwise return their best state with `converged = false`.
///
/// Errors: [`Error::TaskMismatch`] for a robot with more than [`MAX_DOF`]
/// variables or a `planar_pose` goal on a spatial robot ([`check_task_fits`]);
/// [`Error::WrongLength`] / [`Error::NonFinite`] for `q0`;
/// [`Error::NonFinite`] for the goal; [`Error::ParameterOutOfRange`] for options.
pub fn check_inputs(model: &Model, goal: &Goal, q0: &[f64], options: &Options) -> Result<()> {
    let n = model.dof();
    if n > MAX_DOF {
        return Err(Error::TaskMismatch {
            reason: format!(
                "robot {} has {n} variables; the iterative methods support at most {MAX_DOF}",
                model.name()
            ),
        });
    }
    model.check_q(q0)?;
    check_goal(goal)?;
    check_task_fits(model, goal)?;
    options.check()?;
    check_collision_fits(model, options)
}

/// [`Error::CollisionModelMismatch`] when `options.collision` was compiled
/// for another model ([`Model::identity`]: a clone matches).
pub fn check_collision_fits(model: &Model, options: &Options) -> Result<()> {
    match &options.collision {
        Some(check) if check.checker().model().identity() != model.identity() => {
            Err(Error::CollisionModelMismatch {
                robot: model.name().to_string(),
                reason: format!(
                    "the collision check was compiled for robot {:?}, not this model",
                    check.checker().model().name()
                ),
            })
        }
        _ => Ok(()),
    }
}

/// [`Error::TaskMismatch`] for a `planar_pose` goal on a robot that is not
/// planar ([`Model::is_planar`]: every joint moves in the x-y plane of the
/// world): the planar angle of a tilted tool is not defined. A
/// `planar_position` goal (the tool's x and y, any height) is well defined
/// on any robot and stays allowed.
pub fn check_task_fits(model: &Model, goal: &Goal) -> Result<()> {
    if !matches!(goal, Goal::PlanarPose(..)) || model.is_planar() {
        return Ok(());
    }
    Err(Error::TaskMismatch {
        reason: format!(
            "task planar_pose is for planar robots (every joint moving in the world's x-y \
             plane); {} is spatial: give a (4, 4) pose, or planar_position for x and y alone",
            model.name()
        ),
    })
}
