//! `tp_clamping` (section 5.3.6, eqs. (21)-(23)): convergence; far from the
//! limits it is `pinv`; a joint in the activation band is driven by the
//! joint-limit task only (`e_1,i / h_i` by default, `h_i e_1,i` with
//! `limit_step = scaled`); the binary kernel makes the step jump as a joint
//! enters the band (the discontinuity of the thesis's Figure 28).

mod methods_common;

use methods_common::*;
use nalgebra::{DVector, Vector2};
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::methods::base::activation;
use smoothik::model::robots;
use smoothik::solve::Options;
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "tp_clamping",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "tp_clamping", 20, 0.05, &o);
}

/// With every joint out of its band (`H_m = 0`, `P_1 = I`) the step is `J^† e`.
#[test]
fn mid_range_is_pinv() {
    let r = assert_mid_range_step_is_pinv("tp_clamping");
    assert!(r.trace.unwrap().activation_at(0).iter().all(|&h| h == 0.0));
}

/// Index of `scaled` in the `limit_step` choice.
const SCALED: f64 = 1.0;

/// A joint inside its band moves by `α e_1,i / h_i` (default, `J_1^† e_1`)
/// or `α h_i e_1,i` (`scaled`, `J_1 e_1`) only (`e_1 = -λ_jl (θ - θ_mid)`),
/// and the other joints solve the rest of the task:
/// `J_free Δθ_free = e - J_i Δθ_i`.
#[test]
fn joint_in_band_follows_limit_task() {
    let arm = robots::planar4r();
    let q0 = [1.45, 0.3, -0.4, 0.2];
    let goal = Goal::PlanarPosition(Vector2::new(0.2, 0.8));
    let h0 = activation(1.45, -FRAC_PI_2, FRAC_PI_2, 0.1);
    assert!(h0 > 0.0 && h0 < 1.0);
    let e1 = -0.5 * 1.45;
    for (limit_step, want) in [(0.0, e1 / h0), (SCALED, h0 * e1)] {
        let (dq, r) = one_step(
            &arm,
            &goal,
            "tp_clamping",
            &q0,
            &[
                ("lambda_jl", 0.5),
                ("beta", 0.1),
                ("limit_step", limit_step),
            ],
        );
        assert_eq!(r.trace.unwrap().activation_at(0)[0], h0);
        assert!((dq[0] - want).abs() < 1e-12 * want.abs().max(1.0));
        let j = task_jacobian(&arm, TaskSpace::PlanarPosition, &q0);
        let e = DVector::from_vec(error_at(&arm, &goal, &q0));
        let lin = &j * DVector::from_vec(dq);
        assert_close(lin.as_slice(), e.as_slice(), 1e-9, "J dq = e");
    }
}

/// Entering the band switches a joint from the goal to the limit task at
/// once: at the band edge (`h = 0`) joint 1 moves as in `pinv`, 0.02 rad
/// inside (`h ≈ 4e-13`) it hardly moves with `scaled` and leaps by
/// `e_1 / h` by default. `cont_tp_clamping` changes only a little over the
/// same 0.02 rad (see `methods_cont_tp_clamping.rs`).
#[test]
fn kernel_switch_is_discontinuous() {
    let arm = robots::planar4r();
    let edge = FRAC_PI_2 - 0.1 * PI;
    let goal_q = [edge + 0.4, 0.1, 0.1, 0.1];
    let p = fk(&arm, &goal_q).unwrap().translation.vector;
    let goal = Goal::PlanarPosition(Vector2::new(p.x, p.y));
    let (at_edge, _) = one_step(&arm, &goal, "tp_clamping", &[edge, 0.1, 0.1, 0.1], &[]);
    let (inside, r) = one_step(
        &arm,
        &goal,
        "tp_clamping",
        &[edge + 0.02, 0.1, 0.1, 0.1],
        &[("limit_step", SCALED)],
    );
    let (leap, _) = one_step(
        &arm,
        &goal,
        "tp_clamping",
        &[edge + 0.02, 0.1, 0.1, 0.1],
        &[],
    );
    let h = r.trace.unwrap().activation_at(0)[0];
    assert!(h > 0.0 && h < 1e-10, "h = {h}");
    assert!(
        at_edge[0].abs() > 0.1,
        "pinv-like motion at the edge: {}",
        at_edge[0]
    );
    assert!(inside[0].abs() < 1e-9, "blocked inside: {}", inside[0]);
    let e1 = -0.5 * (edge + 0.02);
    assert!(
        (leap[0] - e1 / h).abs() < 1e-9 * leap[0].abs(),
        "leap: {}",
        leap[0]
    );
}

/// The thesis's Table 1 has `tp_clamping` solving 93.7 % from `q = 0` in
/// 1000 iterations with no stall rule: the default `J_1^† e_1` gets close
/// (90.9 % of 1000 goals), eq. (23)'s printed `J_1 e_1` does not (75.5 %).
#[test]
fn table1_solve_rates_of_both_readings() {
    let o = Options {
        stall_window: 0,
        min_step: 0.0,
        ..Options::default()
    };
    let pinv = table1_solved("tp_clamping", &[], 100, &o);
    let scaled = table1_solved("tp_clamping", &[("limit_step", SCALED)], 100, &o);
    assert!(pinv >= 85.0, "pinv: {pinv} %");
    assert!(scaled < pinv, "scaled: {scaled} %");
}

/// Index of `printed` in the `joint_limit_error` choice.
const PRINTED: f64 = 1.0;

/// `joint_limit_error = "printed"` takes `e_1 = -λ_jl θ` (thesis line 1002):
/// on the WAM, joint 4 beyond its off-centre limit (`[-0.9, 3.1]`, `h = 1`)
/// moves by `-λ_jl (θ - 1.1)` by default and by `-λ_jl θ` as printed.
#[test]
fn printed_joint_limit_error_changes_the_limit_step() {
    let wam = robots::wam();
    let q0 = [0.3, 0.2, -0.1, 3.3, -0.5, 0.2, 0.1];
    let qg = [0.4, 0.1, 0.0, 2.9, -0.4, 0.3, 0.2];
    let goal = Goal::of_pose(TaskSpace::Pose, &fk(&wam, &qg).unwrap());
    for (form, target) in [(0.0, 1.1), (PRINTED, 0.0)] {
        let (dq, _) = one_step(
            &wam,
            &goal,
            "tp_clamping",
            &q0,
            &[("lambda_jl", 0.3), ("joint_limit_error", form)],
        );
        let want = -0.3 * (q0[3] - target);
        assert!(
            (dq[3] - want).abs() < 1e-12,
            "form {form}: dq[3] = {}, want {want}",
            dq[3]
        );
    }
}
