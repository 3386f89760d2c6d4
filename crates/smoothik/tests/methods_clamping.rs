//! `clamping` (section 5.3.8, eqs. (27)-(28)): convergence; mid-range it is
//! `pinv`; a joint on its limit is blocked; beyond it, free by default
//! (eq. (28) as printed) and blocked with `beyond = blocked`; the Table 1
//! solve rates from `q = 0` of both readings.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::{solve, Options};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "clamping",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "clamping", 20, 0.05, &o);
}

/// Out of every band (`H = I`) the step is `J^† e`.
#[test]
fn mid_range_is_pinv() {
    assert_mid_range_step_is_pinv("clamping");
}

/// `beyond = blocked`: a joint beyond its limit has `w = 0`: it does not
/// move, whatever the goal, for as long as the solve runs (the thesis's Figure 31).
#[test]
fn blocked_joint_beyond_limit_stays_blocked() {
    let arm = robots::planar4r();
    let q0 = [1.6, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.6, 0.3));
    let o = Options {
        trace: true,
        max_iter: 50,
        params: params(&[("beyond", BLOCKED)]),
        ..Options::default()
    };
    let r = solve(&arm, &goal, "clamping", &q0, &o).unwrap();
    assert!(!r.q0_within_limits);
    let t = r.trace.unwrap();
    for k in 0..t.len() {
        assert_eq!(t.q_at(k)[0], 1.6);
    }
    assert!(t.steps() > 0 && t.activation_at(0)[0] == 1.0);
}

/// Index of `blocked` in the `beyond` choice.
const BLOCKED: f64 = 1.0;

/// Default (`beyond = free`): a joint beyond its limit has `w = 1`, so with
/// every other joint mid-range the step is `J^† e`.
#[test]
fn free_joint_beyond_limit_moves_as_pinv() {
    let arm = robots::planar4r();
    let q0 = [1.6, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.6, 0.3));
    let (dq, _) = one_step(&arm, &goal, "clamping", &q0, &[]);
    assert!(dq[0].abs() > 1e-3);
    assert_close(&dq, &pinv_step(&arm, &goal, &q0), 1e-10, "clamping step");
}

/// A joint exactly on its limit has `w = 0` under both readings: it does not move.
#[test]
fn joint_on_its_limit_is_blocked() {
    let arm = robots::planar4r();
    let q0 = [std::f64::consts::FRAC_PI_2, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.6, 0.3));
    for overrides in [&[][..], &[("beyond", BLOCKED)][..]] {
        let (dq, _) = one_step(&arm, &goal, "clamping", &q0, overrides);
        assert_eq!(dq[0], 0.0);
        assert!(dq[1..].iter().any(|d| d.abs() > 1e-3));
    }
}

/// The thesis's Table 1 has `clamping` solving 95.0 % from `q = 0`: the
/// default reading gets close (95.7 % of 1000 goals), blocking joints beyond
/// their limits does not (31.7 %: all four joints end frozen).
#[test]
fn table1_solve_rates_of_both_readings() {
    let o = Options::default();
    let free = table1_solved("clamping", &[], 100, &o);
    let blocked = table1_solved("clamping", &[("beyond", BLOCKED)], 100, &o);
    assert!(free >= 85.0, "free: {free} %");
    assert!(blocked <= 50.0, "blocked: {blocked} %");
}
