//! `transpose` (section 5.3.2): convergence, and the step `α J^T e` with the
//! `α` of eq. (17).

mod methods_common;

use methods_common::*;
use nalgebra::{DVector, Vector2};
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::Options;

/// The transpose method chatters and needs many iterations (the thesis's
/// Table 3: 60 % of WAM goals within 1000 iterations); with goals close by,
/// a looser tolerance and more iterations it converges.
#[test]
fn converges_on_nearby_goals() {
    let o = Options {
        tol_position: 1e-3,
        tol_orientation: 1e-2,
        max_iter: 20_000,
        stall_window: 0,
        ..Options::default()
    };
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "transpose",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "transpose", 10, 0.05, &o);
}

/// The step is `α J^T e` with `α = <J J^T e, e> / <J J^T e, J J^T e>`
/// (eq. (17)), and the trace records that `α`.
#[test]
fn step_follows_eq_17() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 5, 0.2, 5) {
        let (dq, r) = one_step(&wam, &goal, "transpose", &q0, &[]);
        let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
        let e = DVector::from_vec(error_at(&wam, &goal, &q0));
        let jte = j.transpose() * &e;
        let jjte = &j * &jte;
        let alpha = jjte.dot(&e) / jjte.dot(&jjte);
        assert_close(&dq, (alpha * &jte).as_slice(), 1e-10, "dq");
        let recorded = r.trace.unwrap().step_at(0)[0];
        assert!((recorded - alpha).abs() < 1e-10 * alpha.abs().max(1.0));
    }
}

/// With the step of eq. (17) the linearised error never grows:
/// `|e - α J J^T e| <= |e|` (it is the projection of `e` on `J J^T e`'s complement).
#[test]
fn linearised_error_decreases() {
    let arm = robots::planar4r();
    for (q0, goal) in nearby_cases(&arm, TaskSpace::PlanarPosition, 20, 0.5, 9) {
        let (dq, _) = one_step(&arm, &goal, "transpose", &q0, &[]);
        let j = task_jacobian(&arm, TaskSpace::PlanarPosition, &q0);
        let e = DVector::from_vec(error_at(&arm, &goal, &q0));
        let residual = &e - &j * DVector::from_vec(dq);
        assert!(residual.norm() <= e.norm() + 1e-12);
    }
}

/// At the stretched 4R (`q = 0`) a horizontal error lies in the kernel of
/// `J^T`: `J^T e = 0`, `α = 0`, no motion (section 5.3.2).
#[test]
fn horizontal_error_gives_no_motion() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.0));
    let (dq, _) = one_step(&arm, &goal, "transpose", &[0.0; 4], &[]);
    assert!(dq.iter().all(|&x| x == 0.0));
}
