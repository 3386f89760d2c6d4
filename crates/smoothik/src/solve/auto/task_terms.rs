//! The task terms of `auto`'s local step: the weighted error with the
//! distances it implies, and the weighted task Jacobian, with a direct path
//! for the full pose (the common case) that skips the general 6-D Jacobian.

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::jacobian::joint_column;
use crate::kinematics::task::{goal_distance, task_error};
use crate::kinematics::{compute_jacobian, Goal, TaskWeights, Workspace};
use crate::linalg::TaskMatrix;
use crate::model::{Model, Transform};
use crate::solve::iterate::fill_task_jacobian;

/// The weighted task error at `pose` into `out` (`m` entries), and the
/// position (m) and orientation (rad) distances to the goal.
///
/// [`task_error`] for every task but the full pose, whose orientation part is
/// the rotation vector `angle * axis` of `R_d R^T` (world axes) rather than
/// eq. (2)'s `sin(angle) * axis`, whose norm decreases beyond 90° and
/// vanishes at 180° (a false minimum that would stall the local solve). For
/// the full pose the distances come from the same computation (`|p_d - p|`
/// and `angle`); for other tasks from [`goal_distance`]. Either way the
/// answer `auto` returns is checked again by independent FK.
pub(crate) fn error(goal: &Goal, pose: &Transform, w: &TaskWeights, out: &mut [f64]) -> (f64, f64) {
    let Goal::Pose(d) = goal else {
        task_error(goal, pose, w, out);
        return goal_distance(goal, pose);
    };
    let p = d.translation.vector - pose.translation.vector;
    let (r, angle) = rotation_vector(&(d.rotation.matrix() * pose.rotation.matrix().transpose()));
    for i in 0..3 {
        out[i] = w.position * p[i];
        out[i + 3] = w.orientation * r[i];
    }
    (p.norm(), angle)
}

/// The weighted task Jacobian (`m x dof`) at the frames in `kin` (up to date
/// for the state) into `jac`. For the full pose it is built straight from
/// the joints' columns (thesis section 3.1), rows scaled by the weights,
/// mimic joints added to their leader's column; other tasks go through
/// [`compute_jacobian`] and [`fill_task_jacobian`].
pub(crate) fn jacobian(
    model: &Model,
    goal: &Goal,
    w: &TaskWeights,
    kin: &mut Workspace,
    jac: &mut TaskMatrix,
) {
    if !matches!(goal, Goal::Pose(_)) {
        compute_jacobian(model, kin);
        return fill_task_jacobian(goal.task(), w, &kin.jacobian, jac);
    }
    jac.reset(6, model.dof());
    for (i, joint) in model.joints().iter().enumerate() {
        let (lin, ang) = joint_column(model, kin, i);
        let (kp, ko) = (
            joint.multiplier * w.position,
            joint.multiplier * w.orientation,
        );
        let c = joint.variable;
        for r in 0..3 {
            jac[(r, c)] += kp * lin[r];
            jac[(r + 3, c)] += ko * ang[r];
        }
    }
}

/// `angle * axis` of the rotation `r` and `angle` (in `[0, pi]`, rad).
fn rotation_vector(r: &Matrix3<f64>) -> (Vector3<f64>, f64) {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = 0.5 * v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let angle = s.atan2(c);
    if s > 1e-6 {
        return (v * (0.5 * angle / s), angle);
    }
    if c > 0.0 {
        return (0.5 * v, angle);
    }
    // Near pi: the axis is the column of `(R + I) / 2 = a a^T` of largest diagonal.
    let k = (0..3)
        .max_by(|&i, &j| r[(i, i)].total_cmp(&r[(j, j)]))
        .unwrap_or(0);
    let mut a = Vector3::new(r[(0, k)], r[(1, k)], r[(2, k)]);
    a[k] += 1.0;
    let n = a.norm();
    if n == 0.0 || !n.is_finite() {
        return (Vector3::zeros(), angle);
    }
    let mut a = a / n;
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    (a * angle, angle)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Unit, Vector3};

    use crate::kinematics::task::goal_distance;
    use crate::kinematics::{
        compute_jacobian, update_frames, Goal, TaskSpace, TaskWeights, Workspace,
    };
    use crate::linalg::TaskMatrix;
    use crate::model::robots;
    use crate::solve::iterate::fill_task_jacobian;

    #[test]
    fn rotation_vector_is_angle_times_axis_up_to_pi() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        for angle in [0.0, 1e-9, 0.4, 2.0, 3.1, std::f64::consts::PI - 1e-9] {
            let r = Rotation3::from_axis_angle(&axis, angle);
            let (v, a) = super::rotation_vector(r.matrix());
            assert!(
                (v - axis.into_inner() * angle).norm() < 1e-7,
                "{angle}: {v}"
            );
            assert!((a - angle).abs() < 1e-12, "{angle}: {a}");
        }
    }

    #[test]
    fn pose_terms_match_the_general_ones_on_every_built_in_robot() {
        let w = TaskWeights {
            position: 1.3,
            orientation: 0.7,
        };
        for model in robots::all() {
            let mut kin = Workspace::new(&model);
            let q: Vec<f64> = (0..model.dof()).map(|i| 0.3 + 0.2 * i as f64).collect();
            let goal_q: Vec<f64> = q.iter().map(|x| x - 0.1).collect();
            let goal = Goal::Pose(crate::kinematics::fk::tool_pose(&model, &goal_q));
            update_frames(&model, &mut kin, &q);
            let mut jac = TaskMatrix::default();
            super::jacobian(&model, &goal, &w, &mut kin, &mut jac);
            compute_jacobian(&model, &mut kin);
            let mut general = TaskMatrix::default();
            fill_task_jacobian(TaskSpace::Pose, &w, &kin.jacobian, &mut general);
            for r in 0..6 {
                for c in 0..model.dof() {
                    assert!(
                        (jac[(r, c)] - general[(r, c)]).abs() < 1e-12,
                        "{}",
                        model.name()
                    );
                }
            }
            let mut e = [0.0; 6];
            let (dp, dr) = super::error(&goal, &kin.tool, &w, &mut e);
            let (gp, gr) = goal_distance(&goal, &kin.tool);
            assert!(
                (dp - gp).abs() < 1e-12 && (dr - gr).abs() < 1e-12,
                "{}",
                model.name()
            );
        }
    }
}
