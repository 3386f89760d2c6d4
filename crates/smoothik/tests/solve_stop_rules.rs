//! The loop's stop rules: converged, iteration_limit, stalled (zero step and
//! no-progress window), non_finite; never a NaN state.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::{solve, Options, Status};

/// Converged: the FK errors at the returned `q` are within both tolerances.
#[test]
fn converged() {
    let wam = robots::wam();
    let o = Options {
        tol_position: 1e-6,
        tol_orientation: 1e-6,
        ..Options::default()
    };
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 5, 0.1, 1) {
        let r = solve(&wam, &goal, "pinv", &q0, &o).unwrap();
        assert_eq!(r.status, Status::Converged);
        assert!(r.converged && r.status.name() == "converged");
        check_by_fk(&wam, &goal, &r, &o);
        assert!(r.position_error <= 1e-6 && r.orientation_error <= 1e-6);
    }
}

/// A start that already meets the goal converges with zero iterations.
#[test]
fn converged_at_start() {
    let arm = robots::planar4r();
    let q0 = [0.1, 0.2, 0.3, 0.4];
    let goal = Goal::of_pose(TaskSpace::PlanarPosition, &fk(&arm, &q0).unwrap());
    let r = solve(&arm, &goal, "smooth", &q0, &Options::default()).unwrap();
    assert_eq!((r.status, r.iterations), (Status::Converged, 0));
    assert_eq!(r.q, q0);
}

/// Iteration limit: exactly `max_iter` steps, not converged.
#[test]
fn iteration_limit() {
    let wam = robots::wam();
    let (q0, goal) = nearby_cases(&wam, TaskSpace::Pose, 1, 0.5, 2).remove(0);
    for max_iter in [0, 1, 3] {
        let o = Options {
            max_iter,
            trace: true,
            ..Options::default()
        };
        let r = solve(&wam, &goal, "transpose", &q0, &o).unwrap();
        assert_eq!(r.status, Status::IterationLimit);
        assert_eq!(r.iterations, max_iter);
        assert_eq!(r.trace.unwrap().len(), max_iter + 1);
        assert!(!r.converged);
    }
}

/// Stalled, zero step: the error lies in the kernel of `J^†` (the 4R
/// stretched along x with a goal on the x axis): one zero step, then stop.
#[test]
fn stalled_on_zero_step() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.0));
    let r = solve(&arm, &goal, "pinv", &[0.0; 4], &Options::default()).unwrap();
    assert_eq!(r.status, Status::Stalled);
    assert_eq!(r.iterations, 1);
    assert_eq!(r.q, vec![0.0; 4]);
}

/// Stalled, no progress: an unreachable goal (2 m away, the arm is 1 m
/// long) leaves the error stuck at its minimum; the solve stops after the
/// stall window instead of running to `max_iter`. With the window disabled
/// it runs to the limit.
#[test]
fn stalled_without_progress() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(2.0, 0.5));
    let o = Options {
        stall_window: 30,
        max_iter: 1000,
        min_step: 0.0,
        ..Options::default()
    };
    let r = solve(&arm, &goal, "dls", &[0.3, 0.2, 0.1, 0.1], &o).unwrap();
    assert_eq!(r.status, Status::Stalled);
    assert!(r.iterations < 1000, "{}", r.iterations);
    let o = Options {
        stall_window: 0,
        max_iter: 300,
        min_step: 0.0,
        ..Options::default()
    };
    let r = solve(&arm, &goal, "dls", &[0.3, 0.2, 0.1, 0.1], &o).unwrap();
    assert_eq!(r.status, Status::IterationLimit);
}

/// Non-finite: a step so large that `q + Δθ` overflows stops the solve at
/// once; the returned `q` is the last finite state and nothing is NaN.
#[test]
fn non_finite_stops_and_keeps_last_finite_state() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.5));
    let q0 = [0.3, 0.2, 0.1, 0.1];
    let o = Options {
        params: params(&[("alpha", 1e308)]),
        trace: true,
        ..Options::default()
    };
    let r = solve(&arm, &goal, "pinv", &q0, &o).unwrap();
    assert_eq!(r.status, Status::NonFinite);
    assert!(r.q.iter().all(|x| x.is_finite()));
    assert_eq!(r.q, q0);
    assert!(r.position_error.is_finite());
    let t = r.trace.unwrap();
    assert!(t.q.iter().chain(&t.error).all(|x| x.is_finite()));
}
