//! Task errors of thesis section 3.2 (eqs. (2) and (3)) and task Jacobians.

mod common;

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::task::{
    goal_distance, orientation_error, rotation_angle, task_error, task_jacobian, wrap_angle,
};
use smoothik::kinematics::{fk, jacobian, Goal, TaskSpace, TaskWeights};
use smoothik::model::robots;
use smoothik::{Error, Transform};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Eq. (2) equals `sin(angle) * axis` of the rotation from current to desired, in world axes.
    #[test]
    fn orientation_error_is_sine_times_axis(
        axis in proptest::collection::vec(-1.0f64..1.0, 3),
        angle in 0.01f64..3.0,
        base in proptest::collection::vec(-3.0f64..3.0, 3),
    ) {
        let axis = Vector3::new(axis[0], axis[1], axis[2]);
        prop_assume!(axis.norm() > 0.1);
        let axis = nalgebra::Unit::new_normalize(axis);
        let current = Rotation3::from_euler_angles(base[0], base[1], base[2]);
        let desired = Rotation3::from_axis_angle(&axis, angle) * current;
        let e = orientation_error(current.matrix(), desired.matrix());
        prop_assert!((e - axis.into_inner() * angle.sin()).norm() < 1e-12);
        prop_assert!((rotation_angle(current.matrix(), desired.matrix()) - angle).abs() < 1e-12);
    }

    /// For every task, the weighted task Jacobian predicts the change of the
    /// weighted task error to first order: `e(q + dq) ≈ e(q) - J dq`.
    #[test]
    fn task_jacobian_predicts_error_change(q in common::config_within_limits(&robots::wam()), dq in proptest::collection::vec(-1e-4f64..1e-4, 7)) {
        let model = robots::wam();
        let weights = TaskWeights { position: 2.0, orientation: 0.5 };
        let goal_pose = fk(&model, &[0.3; 7]).unwrap();
        let q2: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
        for task in [TaskSpace::Position, TaskSpace::Pose] {
            let goal = Goal::of_pose(task, &goal_pose);
            let m = task.dim();
            let (mut e1, mut e2) = (vec![0.0; m], vec![0.0; m]);
            task_error(&goal, &fk(&model, &q).unwrap(), &weights, &mut e1);
            task_error(&goal, &fk(&model, &q2).unwrap(), &weights, &mut e2);
            let mut j = DMatrix::zeros(m, 7);
            task_jacobian(task, &weights, &jacobian(&model, &q).unwrap(), &mut j);
            // The orientation rows of eq. (2) have derivative -L J_O with L close to identity only
            // near the goal, so compare only position rows in general and all rows at the goal.
            let pred = DVector::from_vec(e1.clone()) - &j * DVector::from_vec(dq.clone());
            for r in 0..3 {
                prop_assert!((pred[r] - e2[r]).abs() < 1e-7, "{task:?} row {r}");
            }
        }
    }
}

#[test]
fn orientation_rows_are_exact_at_the_goal() {
    let model = robots::wam();
    let q = vec![0.2, -0.3, 0.4, 1.0, 0.1, 0.5, -0.2];
    let pose = fk(&model, &q).unwrap();
    let goal = Goal::Pose(pose);
    let weights = TaskWeights::default();
    let dq = [1e-6, -2e-6, 1e-6, 3e-6, -1e-6, 2e-6, 1e-6];
    let q2: Vec<f64> = q.iter().zip(dq).map(|(a, b)| a + b).collect();
    let mut e = vec![0.0; 6];
    task_error(&goal, &fk(&model, &q2).unwrap(), &weights, &mut e);
    let j = jacobian(&model, &q).unwrap();
    let pred = -(j * DVector::from_column_slice(&dq));
    for r in 0..6 {
        assert!(
            (pred[r] - e[r]).abs() < 1e-10,
            "row {r}: {} vs {}",
            pred[r],
            e[r]
        );
    }
}

#[test]
fn planar_tasks_read_xy_and_heading() {
    let model = robots::planar4r();
    let q = [0.3, -0.2, 0.5, 0.1];
    let pose = fk(&model, &q).unwrap();
    let phi = q.iter().sum::<f64>();
    let goal = Goal::from_coordinates(
        TaskSpace::PlanarPose,
        &[pose.translation.x, pose.translation.y, phi + 0.1],
    )
    .unwrap();
    let mut e = [0.0; 3];
    task_error(&goal, &pose, &TaskWeights::default(), &mut e);
    assert!(e[0].abs() < 1e-12 && e[1].abs() < 1e-12 && (e[2] - 0.1).abs() < 1e-12);
    let (dp, dr) = goal_distance(&goal, &pose);
    assert!(dp < 1e-12 && (dr - 0.1).abs() < 1e-12);
    assert!(model.is_planar() && !robots::wam().is_planar());
}

#[test]
fn wrap_angle_maps_into_half_open_interval() {
    for (a, w) in [
        (0.0, 0.0),
        (3.5, 3.5 - 2.0 * std::f64::consts::PI),
        (-std::f64::consts::PI, std::f64::consts::PI),
        (7.0, 7.0 - 2.0 * std::f64::consts::PI),
    ] {
        assert!(
            (wrap_angle(a) - w).abs() < 1e-12,
            "{a} -> {}",
            wrap_angle(a)
        );
    }
}

#[test]
fn goals_of_wrong_dimension_or_nan_are_rejected() {
    assert!(matches!(
        Goal::from_coordinates(TaskSpace::PlanarPosition, &[1.0, 2.0, 3.0]),
        Err(Error::TaskMismatch { .. })
    ));
    assert!(matches!(
        Goal::from_coordinates(TaskSpace::Position, &[1.0, f64::NAN, 3.0]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        TaskSpace::from_name("orientation"),
        Err(Error::UnknownTask { .. })
    ));
    let bad = TaskWeights {
        position: 1.0,
        orientation: -1.0,
    };
    assert!(matches!(
        bad.check(),
        Err(Error::ParameterOutOfRange { .. })
    ));
    let _ = Transform::identity();
}
