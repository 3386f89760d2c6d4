//! The thesis's WAM trajectory (section 6.2): path mode with
//! `prove_minimum` establishes the fewest reconfigurations any within-limits
//! path from the start needs, and its own path has no more.

mod path_common;

use path_common::dense_continuous;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Transform};
use smoothik::path::{solve_path, Established, PathOptions};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::Options;

/// `x(t) = x0 + (-0.05 t, 0.2 t cos 4 pi t, 0.1 sin 4 pi t)`, 50 waypoints,
/// the orientation of the start `(0, 0, 0, 2.2, 0, 0, 0)`.
fn thesis_trajectory() -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    let wam = robots::wam();
    let q0 = vec![0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0];
    let p0 = tool_pose(&wam, &q0);
    let pi = std::f64::consts::PI;
    let goals = (0..50)
        .map(|i| {
            let t = i as f64 / 49.0;
            let d = nalgebra::Vector3::new(
                -0.05 * t,
                0.2 * t * (4.0 * pi * t).cos(),
                0.1 * (4.0 * pi * t).sin(),
            );
            Goal::Pose(Transform::from_parts(
                (p0.translation.vector + d).into(),
                p0.rotation,
            ))
        })
        .collect();
    (wam, q0, goals)
}

#[test]
fn the_wam_trajectory_needs_one_reconfiguration_and_path_mode_makes_one() {
    let (wam, q0, goals) = thesis_trajectory();
    let o = Options::default();
    let p = PathOptions {
        prove_minimum: true,
        ..PathOptions::default()
    };
    let r = solve_path(&wam, &goals, Some(&q0), &o, &p).unwrap();
    let minimum = r.minimum_reconfigurations.expect("the WAM has a family");
    // The established answer to the thesis's question (0 where the greedy
    // has 3?): the band holding the start vanishes between waypoints 23 and
    // 24, and from there one band reaches the end.
    assert_eq!(minimum, 1);
    assert_eq!(r.reconfigurations.len(), minimum);
    assert!(r
        .reconfigurations
        .iter()
        .all(|c| c.established == Established::Analytic));
    assert!(r.reached.iter().all(|&x| x));
    // Every step reported continuous is confirmed by dense re-solving, but
    // those of the first segment: the start is doubly singular (q2 = q6 =
    // 0), and leaving it the arm slides along the singular self-motion of
    // the start pose (q1 against q3, q5 against q7, the tool within the
    // precision all along), where re-solving from the joint interpolation
    // lands up to 0.08 rad away on that continuum.
    for (i, step) in r.steps.iter().enumerate() {
        if step.continuous && r.source[i] > 1.0 {
            let qa = if i == 0 { &q0 } else { &r.q[i - 1] };
            let goal = Goal::Pose(tool_pose(&wam, &r.q[i]));
            assert!(
                dense_continuous(&wam, qa, &r.q[i], &goal, 16, 0.05),
                "row {i}"
            );
        }
    }
    let greedy = solve_trajectory(&wam, &goals, &q0, "auto", &o, None).unwrap();
    assert!(greedy.switches.len() >= minimum, "{:?}", greedy.switches);
}
