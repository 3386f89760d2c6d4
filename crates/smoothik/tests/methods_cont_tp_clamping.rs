//! `cont_tp_clamping` (section 5.3.9, eqs. (29)-(34)): convergence; mid-range
//! it is `pinv`; a joint beyond its limit follows the limit task exactly;
//! the step is continuous as a joint enters its band.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::methods::base::joint_limit_error;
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

/// Index of `printed` in the `joint_limit_error` choice.
const PRINTED: f64 = 1.0;

/// A WAM state with joints 4 and 5 beyond their off-centre limits
/// (`[-0.9, 3.1]`, middle 1.1; `[-4.8, 1.3]`, middle -1.75; `h = 1`) and the
/// others mid-range, with a pose goal nearby.
fn wam_beyond_limits() -> (smoothik::model::Model, Goal, [f64; 7]) {
    let wam = robots::wam();
    let q0 = [0.3, 0.2, -0.1, 3.3, 1.4, 0.2, 0.1];
    let qg = [0.4, 0.1, 0.0, 2.9, 1.0, 0.3, 0.2];
    let goal = Goal::of_pose(TaskSpace::Pose, &fk(&wam, &qg).unwrap());
    (wam, goal, q0)
}

/// `e_1` as the option says, per joint: `-λ_jl (θ - θ_mid)` by default and
/// `-λ_jl θ` with `joint_limit_error = "printed"` (eq. (34) as printed).
#[test]
fn joint_limit_error_forms() {
    let (wam, _, q) = wam_beyond_limits();
    let lambda = 0.3;
    let (mut centred, mut printed) = ([0.0; 7], [0.0; 7]);
    joint_limit_error(&wam, &q, lambda, false, &mut centred);
    joint_limit_error(&wam, &q, lambda, true, &mut printed);
    for (i, v) in wam.variables().iter().enumerate() {
        let mid = 0.5 * (v.lower + v.upper);
        assert!(
            (centred[i] + lambda * (q[i] - mid)).abs() < 1e-15,
            "centred {i}"
        );
        assert!((printed[i] + lambda * q[i]).abs() < 1e-15, "printed {i}");
    }
    assert!(
        (centred[3] - printed[3]).abs() > 0.3,
        "joint 4 is off-centre"
    );
}

/// One step from the state above: a joint beyond its limit moves by exactly
/// `α e_1,i`, so the option changes the step of joints 4 and 5 from
/// `-λ_jl (θ - θ_mid)` to the printed `-λ_jl θ`, in both continuous methods.
#[test]
fn printed_joint_limit_error_changes_the_limit_step() {
    let (wam, goal, q0) = wam_beyond_limits();
    let lambda = 0.3;
    let mid = [1.1, -1.75];
    for id in ["cont_tp_clamping", "cont_tp_clamping_sf"] {
        for (form, target) in [(0.0, mid), (PRINTED, [0.0, 0.0])] {
            let (dq, r) = one_step(
                &wam,
                &goal,
                id,
                &q0,
                &[("lambda_jl", lambda), ("joint_limit_error", form)],
            );
            let h = r.trace.unwrap().activation_at(0).to_vec();
            for (k, i) in [3, 4].into_iter().enumerate() {
                assert_eq!(h[i], 1.0, "{id}: joint {i} beyond its limit");
                let want = -lambda * (q0[i] - target[k]);
                assert!(
                    (dq[i] - want).abs() < 1e-12,
                    "{id} form {form}: dq[{i}] = {}, want {want}",
                    dq[i]
                );
            }
        }
    }
}
