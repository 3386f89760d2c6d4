//! `weighting` (section 5.3.7, eqs. (24)-(26)): convergence; the step is the
//! weighted least-norm solution `W^{-1} J^T (J W^{-1} J^T)^{-1} e`; the
//! weights are direction aware (a joint moving away from its limit is not
//! penalised).

mod methods_common;

use methods_common::*;
use nalgebra::{DMatrix, DVector, Vector2};
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::methods::weighting::limit_gradient_magnitudes;
use smoothik::model::robots;
use smoothik::solve::{solve, Options};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "weighting",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "weighting", 20, 0.1, &o);
}

/// First iteration: `ω_i = 1 + |∂H/∂θ_i|` (the gradient printed in section
/// 5.3.7) and the step is `W^{-1} J^T (J W^{-1} J^T)^{-1} e`, which solves the
/// linearised task with the least `|Δθ|_W`.
#[test]
fn step_is_weighted_least_norm() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 5, 0.1, 14) {
        let (dq, _) = one_step(&wam, &goal, "weighting", &q0, &[]);
        let mut g = vec![0.0; 7];
        limit_gradient_magnitudes(&wam, &q0, &mut g);
        let winv = DMatrix::from_diagonal(&DVector::from_iterator(
            7,
            g.iter().map(|x| 1.0 / (1.0 + x)),
        ));
        let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
        let e = DVector::from_vec(error_at(&wam, &goal, &q0));
        let want = &winv * j.transpose() * (&j * &winv * j.transpose()).try_inverse().unwrap() * &e;
        assert_close(&dq, want.as_slice(), 1e-9, "weighted step");
    }
}

/// The printed gradient: `(θmax - θmin)² (2θ - θmax - θmin) / (2m (θmax - θ)² (θ - θmin)²)`,
/// zero at mid-range, growing toward either limit.
#[test]
fn gradient_of_section_5_3_7() {
    let arm = robots::planar4r();
    let mut g = vec![0.0; 4];
    limit_gradient_magnitudes(&arm, &[0.0, 0.5, -1.0, 1.5], &mut g);
    let pi = std::f64::consts::PI;
    let want = |x: f64| {
        let (l, u) = (-pi / 2.0, pi / 2.0);
        ((u - l).powi(2) * (2.0 * x - u - l) / (2.0 * 4.0 * (u - x).powi(2) * (x - l).powi(2)))
            .abs()
    };
    for (k, x) in [0.0, 0.5, -1.0, 1.5].into_iter().enumerate() {
        assert!((g[k] - want(x)).abs() < 1e-12 * (1.0 + want(x)));
    }
    assert_eq!(g[0], 0.0);
    assert!(g[3] > g[2] && g[2] > g[1]);
}

/// A joint near its limit that moves away from it has `|∂H/∂θ|` shrinking:
/// from the second iteration on it gets `ω = 1` (trace activation
/// `1 - 1/ω = 0`), while on the first it was penalised.
#[test]
fn weights_are_direction_aware() {
    let arm = robots::planar4r();
    let q0 = [1.4, 0.2, 0.1, 0.1];
    let p = fk(&arm, &[1.0, 0.2, 0.1, 0.1]).unwrap().translation.vector;
    let goal = Goal::PlanarPosition(Vector2::new(p.x, p.y));
    let o = Options {
        max_iter: 2,
        tol_position: 1e-15,
        stall_window: 0,
        trace: true,
        ..Options::default()
    };
    let r = solve(&arm, &goal, "weighting", &q0, &o).unwrap();
    let t = r.trace.unwrap();
    assert_eq!(t.steps(), 2);
    assert!(
        t.q_at(1)[0] < q0[0],
        "joint 1 moves away from its upper limit"
    );
    assert!(
        t.activation_at(0)[0] > 0.5,
        "penalised at first: {}",
        t.activation_at(0)[0]
    );
    assert_eq!(t.activation_at(1)[0], 0.0);
}
