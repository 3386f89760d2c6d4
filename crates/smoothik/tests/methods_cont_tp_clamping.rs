//! `cont_tp_clamping` (section 5.3.9, eqs. (29)-(34)): convergence; mid-range
//! it is `pinv`; a joint beyond its limit follows the limit task exactly;
//! the step is continuous as a joint enters its band.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::Options;
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "cont_tp_clamping",
        20,
        0.2,
        &o,
    );
    assert_all_converge(
        &robots::wam(),
        TaskSpace::Pose,
        "cont_tp_clamping",
        20,
        0.05,
        &o,
    );
}

/// Out of every band (`H = 0`) the continuous inverse is `J^†` and `Δθ = J^† e`.
#[test]
fn mid_range_is_pinv() {
    assert_mid_range_step_is_pinv("cont_tp_clamping");
}

/// A joint beyond its limit (`h = 1`) is not available to the goal
/// (activation `1 - h = 0` in `J^{(I-H)⊕}`) and moves by exactly
/// `α (-λ_jl (θ - θ_mid))`: it is pushed back toward mid-range.
#[test]
fn joint_beyond_limit_is_pushed_back() {
    let arm = robots::planar4r();
    let q0 = [1.7, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.3, 0.7));
    for (alpha, lambda) in [(1.0, 0.5), (0.5, 0.2)] {
        let (dq, _) = one_step(
            &arm,
            &goal,
            "cont_tp_clamping",
            &q0,
            &[("alpha", alpha), ("lambda_jl", lambda)],
        );
        assert!(
            (dq[0] - alpha * (-lambda * 1.7)).abs() < 1e-12,
            "dq0 = {}",
            dq[0]
        );
    }
}

/// Entering the band changes the step continuously: 0.02 rad inside the band
/// (`h ≈ 4e-13`) the step is still the `pinv` step up to `O(h)`, while
/// `tp_clamping`'s binary kernel has already taken the joint away from the
/// goal (a jump of O(1), see `methods_tp_clamping.rs`).
#[test]
fn entering_the_band_is_continuous() {
    let arm = robots::planar4r();
    let edge = FRAC_PI_2 - 0.1 * PI;
    let p = fk(&arm, &[edge + 0.4, 0.1, 0.1, 0.1])
        .unwrap()
        .translation
        .vector;
    let goal = Goal::PlanarPosition(Vector2::new(p.x, p.y));
    let q = [edge + 0.02, 0.1, 0.1, 0.1];
    let (cont, r) = one_step(&arm, &goal, "cont_tp_clamping", &q, &[]);
    let h = r.trace.unwrap().activation_at(0)[0];
    assert!(h > 0.0 && h < 1e-10, "h = {h}");
    let (tp, _) = one_step(&arm, &goal, "tp_clamping", &q, &[]);
    let pinv = pinv_step(&arm, &goal, &q);
    assert_close(&cont, &pinv, 1e-9, "cont_tp_clamping at h ~ 4e-13");
    assert!(
        (tp[0] - pinv[0]).abs() > 0.1,
        "tp_clamping jumps: {} vs {}",
        tp[0],
        pinv[0]
    );
}
