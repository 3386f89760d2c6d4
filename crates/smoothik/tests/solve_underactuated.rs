//! Full-pose goals on a chain with fewer than 6 variables (a 5R arm like the
//! SO-101: base yaw, three pitches, wrist roll): solved in the weighted
//! least-squares sense. Reachable poses (FK of random configurations) are
//! met by `auto`; unreachable ones (a reachable pose turned off the arm's
//! 5-D set of poses) come back `converged = false` with a state at least as
//! close as a known one; every method answers without an error and never
//! claims a pose that FK does not confirm.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Rotation3, Unit, Vector3};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;

use smoothik::model::dh::{from_dh, Convention, DhRow};
use smoothik::model::{Model, Transform};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{registry, solve, Options, Status};

/// A 5R arm (standard DH, m): yaw, shoulder, elbow and wrist pitch, wrist roll.
fn arm5() -> Model {
    let r = |a, alpha, d| DhRow::revolute(a, alpha, d, 0.0, -2.5, 2.5);
    let rows = [
        r(0.0, FRAC_PI_2, 0.1),
        r(0.2, 0.0, 0.0),
        r(0.2, 0.0, 0.0),
        r(0.0, FRAC_PI_2, 0.0),
        r(0.0, 0.0, 0.1),
    ];
    from_dh(
        "arm5",
        Convention::Standard,
        &rows,
        &[],
        Transform::identity(),
        Transform::identity(),
    )
    .unwrap()
}

/// `count` (goal pose, generating configuration) pairs.
fn reachable(model: &Model, count: usize, seed: u64) -> Vec<(Transform, Vec<f64>)> {
    let mut rng = SplitMix64::new(seed);
    let mut q = vec![0.0; model.dof()];
    (0..count)
        .map(|_| {
            rng.configuration(model, &mut q);
            (tool_pose(model, &q), q.clone())
        })
        .collect()
}

#[test]
fn auto_meets_reachable_poses_on_a_5r_arm() {
    let model = arm5();
    let cases = reachable(&model, 100, 3);
    let opts = Options::default();
    let mut solved = 0;
    for (pose, _) in &cases {
        let goal = Goal::Pose(*pose);
        let r = solve(&model, &goal, "auto", &model.middle(), &opts).unwrap();
        let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
        if r.converged {
            assert!(dp <= opts.tol_position && dr <= opts.tol_orientation);
            assert!(r.within_limits);
            solved += 1;
        }
    }
    assert!(solved >= 99, "auto met {solved} of 100 reachable 5R poses");
}

#[test]
fn unreachable_poses_give_the_best_reachable_and_converged_false() {
    let model = arm5();
    let mut rng = SplitMix64::new(5);
    for (pose, q_true) in reachable(&model, 20, 4) {
        // Turn the goal by 0.3 rad about an axis across the wrist: off the
        // arm's 5-D pose set; q_true still meets its position.
        let axis = Vector3::new(
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
        );
        let turn = Rotation3::from_axis_angle(&Unit::new_normalize(axis), 0.3);
        let mut goal_pose = pose;
        goal_pose.rotation = turn * pose.rotation;
        let goal = Goal::Pose(goal_pose);
        let r = solve(&model, &goal, "auto", &model.middle(), &Options::default()).unwrap();
        let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
        assert_eq!((dp, dr), (r.position_error, r.orientation_error));
        let (kp, kr) = goal_distance(&goal, &tool_pose(&model, &q_true));
        if r.converged {
            // Only if the turned pose happens to be reachable after all.
            assert!(dp <= 1e-5 && dr <= 1e-4);
            continue;
        }
        assert_eq!(r.status, Status::Budget);
        assert!(r.within_limits);
        let (best, known) = (dp * dp + dr * dr, kp * kp + kr * kr);
        assert!(best <= known * (1.0 + 1e-6), "{best} vs the known {known}");
    }
}

#[test]
fn every_method_answers_a_5r_pose_goal_honestly() {
    let model = arm5();
    let cases = reachable(&model, 5, 6);
    let opts = Options {
        max_iter: 200,
        ..Options::default()
    };
    for id in registry::ids() {
        for (pose, _) in &cases {
            let goal = Goal::Pose(*pose);
            let Ok(r) = solve(&model, &goal, id, &model.middle(), &opts) else {
                // Only a method tied to one robot or family (the closed forms) may refuse.
                assert!(
                    id.starts_with("wam") || id.ends_with("analytic"),
                    "{id} refused a 5R pose goal"
                );
                continue;
            };
            assert_eq!(r.q.len(), 5);
            let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
            if r.converged {
                assert!(
                    dp <= opts.tol_position && dr <= opts.tol_orientation,
                    "{id}"
                );
            }
        }
    }
}
