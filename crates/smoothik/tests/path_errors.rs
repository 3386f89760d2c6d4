//! Path mode's bad inputs, budgets and unreachable waypoints.

use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::Options;
use smoothik::Error;

fn goals(n: usize) -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    let arm = robots::panda();
    let q0 = arm.middle();
    let g = (0..n)
        .map(|i| {
            let mut q = q0.clone();
            q[0] += 0.01 * i as f64;
            Goal::Pose(tool_pose(&arm, &q))
        })
        .collect();
    (arm, q0, g)
}

#[test]
fn too_few_goals_mixed_tasks_and_nan_are_rejected_with_the_index() {
    let (arm, q0, mut g) = goals(5);
    let (o, p) = (Options::default(), PathOptions::default());
    for n in [0, 1] {
        let e = solve_path(&arm, &g[..n], Some(&q0), &o, &p).unwrap_err();
        assert!(matches!(e, Error::InvalidPath { .. }), "{e}");
    }
    let mut mixed = g.clone();
    mixed[3] = Goal::Position(nalgebra::Vector3::new(0.3, 0.0, 0.5));
    let e = solve_path(&arm, &mixed, None, &o, &p).unwrap_err();
    assert!(e.to_string().contains("goals[3]"), "{e}");
    g[2] = Goal::Position(nalgebra::Vector3::new(f64::NAN, 0.0, 0.0));
    let pos: Vec<Goal> = (0..5).map(|_| g[2]).collect();
    let e = solve_path(&arm, &pos, None, &o, &p).unwrap_err();
    assert!(
        matches!(&e, Error::NonFinite { what, .. } if what.starts_with("goals[0]")),
        "{e}"
    );
    let e = solve_path(&arm, &goals(3).2, Some(&[0.0; 3]), &o, &p).unwrap_err();
    assert!(matches!(e, Error::WrongLength { .. }));
}

#[test]
fn memory_and_settings_are_checked_before_work() {
    let (arm, q0, g) = goals(3);
    let o = Options::default();
    let small = PathOptions {
        memory_limit: 100,
        ..PathOptions::default()
    };
    assert!(matches!(
        solve_path(&arm, &g, Some(&q0), &o, &small),
        Err(Error::PathTooLarge { .. })
    ));
    let huge: Vec<Goal> = vec![g[0]; 3];
    let p = PathOptions::default();
    assert!(p.memory_needed(usize::MAX / 2, 7) == usize::MAX);
    assert!(solve_path(&arm, &huge, Some(&q0), &o, &p).is_ok());
    for bad in [
        PathOptions {
            precision_position: 0.0,
            ..PathOptions::default()
        },
        PathOptions {
            max_step: f64::NAN,
            ..PathOptions::default()
        },
        PathOptions {
            max_candidates: 0,
            ..PathOptions::default()
        },
        PathOptions {
            weights: Some(vec![1.0; 3]),
            ..PathOptions::default()
        },
        PathOptions {
            time_budget: -1.0,
            ..PathOptions::default()
        },
    ] {
        assert!(
            solve_path(&arm, &g, Some(&q0), &o, &bad).is_err(),
            "{bad:?}"
        );
    }
}

#[test]
fn a_budget_that_runs_out_returns_a_flagged_complete_length_path() {
    let (arm, q0, g) = goals(15);
    // Steps of about 0.005 rad with sub-steps of at most 0.001 rad and one halving:
    // every reference step breaks, so the full ladder is built and the
    // budgets run out in it.
    let breaking = PathOptions {
        max_step: 0.001,
        max_depth: 1,
        ..PathOptions::default()
    };
    let p = PathOptions {
        candidate_budget: 1,
        ..breaking.clone()
    };
    let r = solve_path(&arm, &g, Some(&q0), &Options::default(), &p).unwrap();
    assert!(!r.complete);
    assert_eq!(r.rows.len(), 15);
    assert!(r.reached.iter().all(|&x| x));
    // A time budget is honoured in every stage (issue 26 E6): one that has
    // run out at the first question stops the greedy trajectory too, and
    // the path holds the start, flagged incomplete.
    for p in [
        PathOptions {
            time_budget: 1e-9,
            ..breaking
        },
        PathOptions {
            time_budget: 1e-9,
            ..PathOptions::default()
        },
    ] {
        let r = solve_path(&arm, &g, Some(&q0), &Options::default(), &p).unwrap();
        assert!(!r.complete);
        assert_eq!(r.rows.len(), 15);
        assert!(r.q.iter().all(|q| q == &q0));
    }
    // One that does not run out changes nothing.
    let p = PathOptions {
        time_budget: 1e6,
        ..PathOptions::default()
    };
    let r = solve_path(&arm, &g, Some(&q0), &Options::default(), &p).unwrap();
    assert!(r.complete && r.reconfigurations.is_empty());
    assert!(r.reached.iter().all(|&x| x));
}

#[test]
fn an_unreachable_waypoint_is_reported_and_the_path_resumes() {
    let (arm, q0, mut g) = goals(10);
    g[4] = Goal::Position(nalgebra::Vector3::new(5.0, 0.0, 0.0));
    let g: Vec<Goal> = g
        .iter()
        .map(|x| match x {
            Goal::Pose(t) => Goal::Position(t.translation.vector),
            other => *other,
        })
        .collect();
    let r = solve_path(
        &arm,
        &g,
        Some(&q0),
        &Options::default(),
        &PathOptions::default(),
    )
    .unwrap();
    assert_eq!(r.unreachable, vec![4]);
    assert!(!r.reached[4]);
    assert!(r.reached.iter().enumerate().all(|(k, &x)| x || k == 4));
    assert!(r.reconfigurations.is_empty(), "{:?}", r.reconfigurations);
}

#[test]
fn the_path_is_the_same_on_any_number_of_threads() {
    let (arm, q0, g) = goals(30);
    let o = Options::default();
    let run = |threads| {
        let p = PathOptions {
            threads: Some(threads),
            ..PathOptions::default()
        };
        solve_path(&arm, &g, Some(&q0), &o, &p).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
    let bad = PathOptions {
        threads: Some(0),
        ..PathOptions::default()
    };
    assert!(matches!(
        solve_path(&arm, &g, Some(&q0), &o, &bad),
        Err(Error::ParameterOutOfRange { .. })
    ));
}
