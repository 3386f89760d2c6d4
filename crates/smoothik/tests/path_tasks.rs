//! Path mode on every task kind (position, planar position, planar pose),
//! with an independent check of what the result says: every waypoint's FK
//! meets its goal, every inserted row solves the goal at its fraction of
//! the segment, `path_length` is the sum of the rows' Euclidean steps, and
//! every step reported continuous is confirmed by dense re-solving; and a
//! given `q0` is the start of a continuous first step to a first goal away
//! from its pose.

mod path_common;

use nalgebra::{Vector2, Vector3};
use path_common::dense_continuous;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::path::interpolate::goal_between;
use smoothik::path::{solve_path, CostKind, PathOptions, PathResult};
use smoothik::solve::{Options, LIMIT_TOLERANCE};

/// The checks of the module on one result.
fn check(model: &Model, q0: &[f64], goals: &[Goal], r: &PathResult, options: &Options) {
    assert_eq!(r.rows.len(), goals.len());
    assert!(r.reached.iter().all(|&x| x), "{:?}", r.unreachable);
    let start_goal = Goal::of_pose(goals[0].task(), &tool_pose(model, q0));
    let mut length = 0.0;
    let mut prev = q0.to_vec();
    for (row, q) in r.q.iter().enumerate() {
        let s = r.source[row];
        let k = s.floor();
        let t = s - k;
        let goal = if t == 0.0 {
            assert_eq!(r.rows[k as usize], row);
            goals[k as usize]
        } else if k < 0.0 {
            goal_between(&start_goal, &goals[0], t)
        } else {
            goal_between(&goals[k as usize], &goals[k as usize + 1], t)
        };
        let (dp, dr) = goal_distance(&goal, &tool_pose(model, q));
        assert!(
            dp <= options.tol_position * 1.01 && dr <= options.tol_orientation * 1.01,
            "row {row} (source {s}): {dp} m, {dr} rad off its goal"
        );
        assert!(model.within_limits(q, LIMIT_TOLERANCE));
        length += q
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        if r.steps[row].continuous {
            assert!(
                dense_continuous(model, &prev, q, &goal, 16, 0.05),
                "row {row} reported continuous, not confirmed"
            );
        }
        prev.clone_from(q);
    }
    assert!((length - r.path_length).abs() <= 1e-9 * length.max(1.0));
    assert_eq!(
        r.steps.iter().filter(|s| !s.continuous).count(),
        r.reconfigurations.len()
    );
}

#[test]
fn a_position_circle_on_the_panda() {
    let arm = robots::panda();
    let q0 = arm.middle();
    let p0 = tool_pose(&arm, &q0).translation.vector;
    let goals: Vec<Goal> = (0..40)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / 39.0;
            Goal::Position(p0 + Vector3::new(0.05 * (a.cos() - 1.0), 0.05 * a.sin(), 0.02))
        })
        .collect();
    let o = Options::default();
    for cost in [CostKind::PathLength, CostKind::LargestStep] {
        let p = PathOptions {
            cost,
            weights: Some(vec![2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5]),
            ..PathOptions::default()
        };
        let r = solve_path(&arm, &goals, Some(&q0), &o, &p).unwrap();
        check(&arm, &q0, &goals, &r, &o);
        assert!(r.reconfigurations.is_empty());
    }
}

#[test]
fn planar_position_and_pose_paths_on_the_planar_arms() {
    let o = Options::default();
    for arm in [robots::planar3r(), robots::planar4r()] {
        let q0: Vec<f64> = (0..arm.dof()).map(|i| 0.3 + 0.2 * i as f64).collect();
        let p = tool_pose(&arm, &q0);
        let (x, y) = (p.translation.x, p.translation.y);
        let phi = p.rotation.matrix()[(1, 0)].atan2(p.rotation.matrix()[(0, 0)]);
        let line = |i: usize| Vector2::new(x - 0.01 * i as f64, y + 0.005 * i as f64);
        let position: Vec<Goal> = (0..30).map(|i| Goal::PlanarPosition(line(i))).collect();
        let pose: Vec<Goal> = (0..30)
            .map(|i| Goal::PlanarPose(line(i), phi + 0.01 * i as f64))
            .collect();
        for goals in [position, pose] {
            let r = solve_path(&arm, &goals, Some(&q0), &o, &PathOptions::default()).unwrap();
            check(&arm, &q0, &goals, &r, &o);
            assert!(r.reconfigurations.is_empty(), "{:?}", r.reconfigurations);
        }
    }
}

/// The first goal 8 cm from `q0`'s pose: the first step is continuous from
/// `q0` (checked densely), the inserted points before waypoint 0 map to
/// `t - 1`.
#[test]
fn the_first_step_is_continuous_from_q0() {
    let arm = robots::panda();
    let q0 = arm.middle();
    let p0 = tool_pose(&arm, &q0);
    let goals: Vec<Goal> = (0..10)
        .map(|i| {
            let d = Vector3::new(0.08 + 0.005 * i as f64, 0.0, 0.0);
            Goal::Pose(smoothik::model::Transform::from_parts(
                (p0.translation.vector + d).into(),
                p0.rotation,
            ))
        })
        .collect();
    let o = Options::default();
    let r = solve_path(&arm, &goals, Some(&q0), &o, &PathOptions::default()).unwrap();
    check(&arm, &q0, &goals, &r, &o);
    assert!(r.steps[0].continuous && r.reconfigurations.is_empty());
    // The 8 cm first step needs inserted points (a 3 cm one no longer
    // does, its chord sampled at quarters), mapped before waypoint 0.
    assert!(r.rows[0] > 0, "{:?}", r.source);
    assert!(r.source[..r.rows[0]]
        .iter()
        .all(|&s| (-1.0..0.0).contains(&s)));
}
