//! `clamping` (section 5.3.8, eqs. (27)-(28)): convergence; mid-range it is
//! `pinv`; a joint at or beyond its limit is blocked (and never pushed back).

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
    let arm = robots::planar4r();
    let q0 = [0.3, 0.4, -0.2, 0.5];
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.6));
    let (dq, _) = one_step(&arm, &goal, "clamping", &q0, &[]);
    assert_close(&dq, &pinv_step(&arm, &goal, &q0), 1e-10, "clamping step");
}

/// A joint beyond its limit has `1 - h = 0`: it does not move, whatever the
/// goal, for as long as the solve runs (the thesis's Figure 31).
#[test]
fn joint_beyond_limit_stays_blocked() {
    let arm = robots::planar4r();
    let q0 = [1.6, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.6, 0.3));
    let o = Options {
        trace: true,
        max_iter: 50,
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
