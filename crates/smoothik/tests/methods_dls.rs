//! `dls` (section 5.3.3): convergence, the step equals
//! `α J^T (J J^T + λ² I)^{-1} e`, and damping bounds the gain by `1/(2λ)`.

mod methods_common;

use methods_common::*;
use nalgebra::{DMatrix, DVector, Vector2};
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::Options;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "dls",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "dls", 20, 0.1, &o);
    let strong = Options {
        params: params(&[("lambda", 0.05)]),
        ..Options::default()
    };
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "dls", 10, 0.1, &strong);
}

/// The step is the closed form `J^T (J J^T + λ² I)^{-1} e` (the thesis's
/// `J (...)^{-1}` with its typo fixed).
#[test]
fn step_is_damped_closed_form() {
    let wam = robots::wam();
    for lambda in [2e-4, 0.05, 0.5] {
        for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 3, 0.2, 4) {
            let (dq, _) = one_step(&wam, &goal, "dls", &q0, &[("lambda", lambda)]);
            let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
            let e = DVector::from_vec(error_at(&wam, &goal, &q0));
            let gram = &j * j.transpose() + DMatrix::identity(6, 6) * lambda * lambda;
            let want = j.transpose() * gram.try_inverse().unwrap() * e;
            assert_close(&dq, want.as_slice(), 1e-9, "dls step");
        }
    }
}

/// Damping bounds the joint change: `|Δθ| <= |e| / (2λ)` even at the exact
/// singularity of the stretched 4R (section 5.4.1: `max σ/(σ²+λ²) = 1/(2λ)`).
#[test]
fn damping_bounds_the_step() {
    let arm = robots::planar4r();
    let lambda = 0.05;
    for goal in [(0.0, 1.0), (0.3, 0.5), (0.99, 0.01)] {
        let goal = Goal::PlanarPosition(Vector2::new(goal.0, goal.1));
        for q0 in [[0.0; 4], [1e-4, 0.0, 0.0, 0.0]] {
            let (dq, _) = one_step(&arm, &goal, "dls", &q0, &[("lambda", lambda)]);
            let e = error_at(&arm, &goal, &q0);
            let bound = e.iter().map(|x| x * x).sum::<f64>().sqrt() / (2.0 * lambda);
            let size = dq.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(size <= bound + 1e-12, "|dq| = {size} > {bound}");
        }
    }
}
