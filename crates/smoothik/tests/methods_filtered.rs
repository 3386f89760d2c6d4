//! `filtered` (section 5.3.3, eq. (18)): convergence, the step outside the
//! singular region is the pseudoinverse step, inside it the closed form
//! `J^T (J J^T + λ² u_n u_n^T)^{-1} e`.

mod methods_common;

use methods_common::*;
use nalgebra::DVector;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::linalg::filter_damping;
use smoothik::methods::ParamValue;
use smoothik::model::{robots, Model};
use smoothik::solve::{solve, IkResult, Options, Status};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "filtered",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "filtered", 20, 0.1, &o);
}

/// Outside the singular region (`σ_n >= ε`) the step is `J^† e`; inside, it
/// is damped along `u_n` only, with `λ²` of eq. (18).
#[test]
fn step_matches_eq_18() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 4, 0.2, 6) {
        let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
        let svd = j.clone().svd(true, false);
        let (k, sn) = svd.singular_values.argmin();
        let e = DVector::from_vec(error_at(&wam, &goal, &q0));
        // ε below σ_n: the plain pseudoinverse.
        let (dq, _) = one_step(&wam, &goal, "filtered", &q0, &[("epsilon", 0.5 * sn)]);
        assert_close(
            &dq,
            &pinv_step(&wam, &goal, &q0),
            1e-9,
            "outside the region",
        );
        // ε above σ_n: damping along u_n.
        let (eps, lmax) = (2.0 * sn, 0.01);
        let (dq, _) = one_step(
            &wam,
            &goal,
            "filtered",
            &q0,
            &[("epsilon", eps), ("lambda_max", lmax)],
        );
        let un = svd.u.as_ref().unwrap().column(k).into_owned();
        let l2 = filter_damping(sn, eps, lmax);
        let gram = &j * j.transpose() + &un * un.transpose() * l2;
        let want = j.transpose() * gram.try_inverse().unwrap() * e;
        assert_close(&dq, want.as_slice(), 1e-9, "inside the region");
    }
}

/// One solve of `filtered` from `q0` with `small_sigma = choice`.
fn solve_with_choice(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    choice: &str,
    max_iter: usize,
) -> IkResult {
    let options = Options {
        max_iter,
        stall_window: 0,
        params: vec![("small_sigma".into(), ParamValue::from(choice))],
        ..Options::default()
    };
    solve(model, goal, "filtered", q0, &options).unwrap()
}

/// The WAM at q = 0 has two zero singular values for the pose task; eq. (18)
/// damps only the smallest, so the printed step (`small_sigma = "inverse"`)
/// divides by the other: no finite step, while the default cuts it and
/// converges (the thesis's Table 3 gap, 4.7 % against our ~100 %).
#[test]
fn wam_zero_start_needs_the_rank_cut() {
    let wam = robots::wam();
    let q0 = vec![0.0; wam.dof()];
    let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
    let zeros = j.singular_values().iter().filter(|&&s| s < 1e-12).count();
    assert!(zeros >= 2, "expected two zero singular values, got {zeros}");
    let mut rng = Lcg(3);
    for _ in 0..5 {
        let q: Vec<f64> = wam
            .variables()
            .iter()
            .map(|v| v.lower + (v.upper - v.lower) * rng.next())
            .collect();
        let goal = Goal::Pose(tool_pose(&wam, &q));
        let printed = solve_with_choice(&wam, &goal, &q0, "inverse", 1000);
        assert_eq!(printed.status, Status::NonFinite, "printed step");
        let cut = solve_with_choice(&wam, &goal, &q0, "cut", 1000);
        assert!(cut.converged, "cut: {}", cut.status.name());
        let (dp, dr) = goal_distance(&goal, &tool_pose(&wam, &cut.q));
        assert!(
            dp <= 1e-4 && dr <= 1e-3,
            "FK misses the goal by {dp} m, {dr} rad"
        );
    }
}

/// The 4R at q = 0 has a single zero singular value, which eq. (18) damps:
/// both readings take the same steps and converge (Table 1: 100 %).
#[test]
fn planar_zero_start_is_the_same_in_both_readings() {
    let arm = robots::planar4r();
    let q0 = vec![0.0; arm.dof()];
    for (_, goal) in nearby_cases(&arm, TaskSpace::PlanarPosition, 5, 0.8, 11) {
        let cut = solve_with_choice(&arm, &goal, &q0, "cut", 1000);
        let printed = solve_with_choice(&arm, &goal, &q0, "inverse", 1000);
        assert!(printed.converged, "printed: {}", printed.status.name());
        let (dp, _) = goal_distance(&goal, &tool_pose(&arm, &printed.q));
        assert!(dp <= 1e-4, "FK misses the goal by {dp} m");
        assert_close(&printed.q, &cut.q, 1e-9, "same steps");
    }
}
