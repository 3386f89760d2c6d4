//! `sdls` (section 5.3.4, Buss and Kim): convergence, every step bounded by
//! `γ_max`, the recorded `γ_i` bounded by `γ_max`, and without active clamps
//! the step is the pseudoinverse step.

mod methods_common;

use methods_common::*;
use smoothik::kinematics::TaskSpace;
use smoothik::model::robots;
use smoothik::solve::{solve, Options};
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
    let wam = robots::wam();
    for gamma_max in [FRAC_PI_4, 0.1] {
        let o = Options {
            trace: true,
            params: params(&[("gamma_max", gamma_max)]),
            ..Options::default()
        };
        for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 5, 1.0, 8) {
            let r = solve(&wam, &goal, "sdls", &q0, &o).unwrap();
            let t = r.trace.as_ref().unwrap();
            assert_eq!(t.step_width, 6);
            for k in 0..t.steps() {
                let step = t
                    .q_at(k + 1)
                    .iter()
                    .zip(t.q_at(k))
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(step <= gamma_max + 1e-12, "step {k}: {step}");
                assert!(t
                    .step_at(k)
                    .iter()
                    .all(|&g| (0.0..=gamma_max + 1e-15).contains(&g)));
            }
        }
    }
    assert_eq!(
        smoothik::methods::info("sdls").unwrap().params[0].default,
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
