//! `sdls` (section 5.3.4, Buss and Kim): convergence, every step bounded by
//! `γ_max`, the recorded `γ_i` bounded by `γ_max`, and without active clamps
//! the step is the pseudoinverse step.

mod methods_common;

use methods_common::*;
use smoothik::kinematics::TaskSpace;
use smoothik::model::robots;
use smoothik::solve::Options;
use std::f64::consts::FRAC_PI_4;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "sdls",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "sdls", 20, 0.1, &o);
}

/// Every joint changes by at most `γ_max` per step, and each recorded
/// `γ_i = min(1, 1/M_i) γ_max` is at most `γ_max` (one per task direction).
#[test]
fn steps_bounded_by_gamma_max() {
    assert_steps_bounded("sdls", &[FRAC_PI_4, 0.1], 5, 8);
    assert_eq!(
        smoothik::solve::registry::info("sdls").unwrap().params[0].default,
        FRAC_PI_4
    );
}

/// With `γ_max` so large that no clamp acts, `Δθ = Σ_i w_i = J^† e`.
#[test]
fn unclamped_is_pseudoinverse() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 4, 0.1, 2) {
        let (dq, _) = one_step(&wam, &goal, "sdls", &q0, &[("gamma_max", 1e6)]);
        assert_close(&dq, &pinv_step(&wam, &goal, &q0), 1e-9, "unclamped sdls");
    }
}
