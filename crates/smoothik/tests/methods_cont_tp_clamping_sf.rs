//! `cont_tp_clamping_sf` (sections 5.4.1 and 5.3.9): convergence; mid-range
//! it is `smooth_filter`; a joint beyond its limit follows the limit task.

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::Options;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "cont_tp_clamping_sf",
        20,
        0.2,
        &o,
    );
    assert_all_converge(
        &robots::wam(),
        TaskSpace::Pose,
        "cont_tp_clamping_sf",
        20,
        0.05,
        &o,
    );
}

/// Out of every band the continuous inverse of `Ĵ` is `Ĵ^†`: the step equals
/// `smooth_filter`'s, including at the singular start `q = 0`.
#[test]
fn mid_range_is_smooth_filter() {
    let arm = robots::planar4r();
    for q0 in [[0.3, 0.4, -0.2, 0.5], [0.0; 4]] {
        let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.2));
        let (dq, _) = one_step(&arm, &goal, "cont_tp_clamping_sf", &q0, &[]);
        let (want, _) = one_step(&arm, &goal, "smooth_filter", &q0, &[]);
        assert_close(&dq, &want, 1e-9, "step");
    }
}

/// A joint beyond its limit moves by exactly `α (-λ_jl (θ - θ_mid))`.
#[test]
fn joint_beyond_limit_is_pushed_back() {
    let arm = robots::planar4r();
    let q0 = [-1.65, 0.2, -0.3, 0.1];
    let goal = Goal::PlanarPosition(Vector2::new(0.3, -0.6));
    let (dq, _) = one_step(
        &arm,
        &goal,
        "cont_tp_clamping_sf",
        &q0,
        &[("lambda_jl", 0.3)],
    );
    assert!((dq[0] - (-0.3 * -1.65)).abs() < 1e-12, "dq0 = {}", dq[0]);
}
