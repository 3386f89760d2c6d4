//! `pinv` (section 5.3.1): convergence on nearby goals, and the step is the
//! minimum-norm solution of `J Δθ = e` scaled by `α`.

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
        "pinv",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "pinv", 20, 0.1, &o);
}

/// With `α = 1` the step solves the linearised task exactly (`J Δθ = e`) and
/// lies in the row space of `J` (minimum norm), on the WAM's full pose.
#[test]
fn step_is_minimum_norm_solution() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 5, 0.1, 3) {
        let (dq, _) = one_step(&wam, &goal, "pinv", &q0, &[]);
        let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
        let e = error_at(&wam, &goal, &q0);
        let dq = DVector::from_vec(dq);
        assert_close((&j * &dq).as_slice(), &e, 1e-10, "J dq");
        let proj = j.transpose() * (&j * j.transpose()).try_inverse().unwrap() * &j;
        let row_part = &proj * &dq;
        assert_close(row_part.as_slice(), dq.as_slice(), 1e-10, "row-space part");
    }
}

/// `α` scales the step linearly, and the trace records it.
#[test]
fn alpha_scales_the_step() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.5));
    let q0 = [0.3, 0.4, -0.2, 0.5];
    let (full, _) = one_step(&arm, &goal, "pinv", &q0, &[]);
    let (half, r) = one_step(&arm, &goal, "pinv", &q0, &[("alpha", 0.5)]);
    let want: Vec<f64> = full.iter().map(|x| 0.5 * x).collect();
    assert_close(&half, &want, 1e-12, "half step");
    assert_close(&full, &pinv_step(&arm, &goal, &q0), 1e-10, "pinv step");
    assert_eq!(r.trace.unwrap().step_at(0), &[0.5]);
    assert_eq!(r.params.get("alpha"), Some(0.5));
}

/// Near a singularity the step is large: the gain is `1/σ_min`
/// (section 5.3.1), recorded as the condition number.
#[test]
fn gain_grows_near_singularity() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.9, 0.1));
    let (dq, r) = one_step(&arm, &goal, "pinv", &[1e-3, 1e-3, 1e-3, 1e-3], &[]);
    let t = r.trace.unwrap();
    let j = task_jacobian(&arm, TaskSpace::PlanarPosition, &[1e-3; 4]);
    let s: Vec<f64> = DMatrix::from(j).singular_values().iter().copied().collect();
    let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
    let smax = s.iter().copied().fold(0.0, f64::max);
    assert!((t.sigma_min[0] - smin).abs() < 1e-12);
    assert!((t.condition[0] - smax / smin).abs() < 1e-6 * smax / smin);
    assert!(
        dq.iter().map(|x| x.abs()).fold(0.0, f64::max) > 1.0,
        "a big leap from near the singularity"
    );
}
