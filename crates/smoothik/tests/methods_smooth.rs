//! `smooth` (section 5.4.2, eqs. (35)-(38)): convergence; every step bounded
//! by `γ_max` and each `γ_s` too; unclamped and mid-range it is the smooth
//! filter step; a joint beyond its limit is pushed back.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::Options;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "smooth",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "smooth", 20, 0.1, &o);
    let fast = Options {
        params: params(&[("gamma_max", 0.5)]),
        ..Options::default()
    };
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "smooth", 10, 0.1, &fast);
}

/// Eq. (38): no joint changes by more than `γ_max` in a step; eq. (37): every
/// `γ_s = min(1, 1/M_s) γ_max` is at most `γ_max`; one `γ_s` per task direction.
#[test]
fn steps_bounded_by_gamma_max() {
    assert_steps_bounded("smooth", &[0.2, 0.05], 4, 19);
}

/// With no joint in a band and `γ_max` too large to clamp, eq. (35) reduces
/// to `Δθ = Ĵ^† e`: the `smooth_filter` step.
#[test]
fn unclamped_mid_range_is_smooth_filter() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 4, 0.1, 23) {
        let (dq, r) = one_step(&wam, &goal, "smooth", &q0, &[("gamma_max", 1e6)]);
        if r.trace.unwrap().activation_at(0).iter().any(|&h| h > 0.0) {
            continue;
        }
        let (want, _) = one_step(&wam, &goal, "smooth_filter", &q0, &[]);
        assert_close(&dq, &want, 1e-8, "step");
    }
}

/// A joint beyond its limit is unavailable to the goal and moves toward
/// mid-range (the final clamp of eq. (38) only scales the step).
#[test]
fn joint_beyond_limit_moves_back() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.4, 0.5));
    for q0 in [[1.7, 0.1, 0.2, -0.1], [0.2, -1.62, 0.3, 0.3]] {
        let (dq, _) = one_step(&arm, &goal, "smooth", &q0, &[]);
        let k = q0
            .iter()
            .position(|x| x.abs() > std::f64::consts::FRAC_PI_2)
            .unwrap();
        assert!(
            dq[k] * q0[k] < 0.0,
            "joint {k} moves toward the middle: {}",
            dq[k]
        );
    }
}

/// Index of `printed` in the `joint_limit_error` choice.
const PRINTED: f64 = 1.0;

/// `joint_limit_error` changes `e_1` of eq. (35): on the WAM with joints 4
/// and 5 beyond their off-centre limits (`h = 1`, no goal motion on them,
/// `γ_max` too large to clamp) each moves by exactly `e_1,i`, i.e.
/// `-λ_jl (θ - θ_mid)` by default and `-λ_jl θ` as printed.
#[test]
fn printed_joint_limit_error_changes_the_limit_step() {
    let wam = robots::wam();
    let q0 = [0.3, 0.2, -0.1, 3.3, 1.4, 0.2, 0.1];
    let qg = [0.4, 0.1, 0.0, 2.9, 1.0, 0.3, 0.2];
    let goal = Goal::of_pose(TaskSpace::Pose, &fk(&wam, &qg).unwrap());
    let lambda = 0.3;
    for (form, target) in [(0.0, [1.1, -1.75]), (PRINTED, [0.0, 0.0])] {
        let (dq, _) = one_step(
            &wam,
            &goal,
            "smooth",
            &q0,
            &[
                ("gamma_max", 1e6),
                ("lambda_jl", lambda),
                ("joint_limit_error", form),
            ],
        );
        for (k, i) in [3, 4].into_iter().enumerate() {
            let want = -lambda * (q0[i] - target[k]);
            assert!(
                (dq[i] - want).abs() < 1e-12,
                "form {form}: dq[{i}] = {}, want {want}",
                dq[i]
            );
        }
    }
}
