//! Helpers shared by the `analytic_*` tests: random configurations within
//! limits, the pose check and a tiny damped-least-squares refinement.

#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use smoothik::kinematics::{fk, jacobian, task::orientation_error};
use smoothik::{Model, Transform};

/// Tolerance on every analytic answer: position [m] and rotation [rad].
pub const POSE_TOLERANCE: f64 = 1e-9;

/// A strategy for `n` numbers in `[0, 1]`, to be mapped onto joint limits.
pub fn unit_vector(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0..=1.0f64, n)
}

/// Maps `u in [0, 1]^n` onto the model's limits, shrunk by `margin` [rad or m] each side.
pub fn within_limits(model: &Model, u: &[f64], margin: f64) -> Vec<f64> {
    model
        .variables()
        .iter()
        .zip(u)
        .map(|(v, t)| v.lower + margin + t * (v.upper - v.lower - 2.0 * margin))
        .collect()
}

/// `(position error [m], rotation error [rad])` of `q` against `goal`.
pub fn pose_error(model: &Model, q: &[f64], goal: &Transform) -> (f64, f64) {
    let pose = fk(model, q).unwrap();
    (
        (pose.translation.vector - goal.translation.vector).norm(),
        rotation_angle(&pose, goal),
    )
}

/// The angle of the rotation between two poses [rad], as
/// `atan2(|vee(M - M^T)| / 2, (tr M - 1) / 2)` with `M = R_a^T R_b`: accurate
/// near zero, where `acos((tr M - 1) / 2)` (nalgebra's `angle_to`) only
/// resolves about `1e-8` rad.
pub fn rotation_angle(a: &Transform, b: &Transform) -> f64 {
    let m = a.rotation.matrix().transpose() * b.rotation.matrix();
    let v = nalgebra::Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    );
    (0.5 * v.norm()).atan2(0.5 * (m.trace() - 1.0))
}

/// Asserts that `q` reaches `goal` within [`POSE_TOLERANCE`] and has no NaN.
pub fn assert_reaches(model: &Model, q: &[f64], goal: &Transform) {
    assert!(q.iter().all(|x| x.is_finite()), "NaN in {q:?}");
    let (dp, dr) = pose_error(model, q, goal);
    assert!(
        dp < POSE_TOLERANCE && dr < POSE_TOLERANCE,
        "q = {q:?} misses the goal by {dp:.3e} m, {dr:.3e} rad"
    );
}

/// Largest entry of `a - b`.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Damped least squares on the full pose (eqs. (2)-(3)) from `q0`:
/// `dq = J^T (J J^T + lambda² I)^-1 e`, `iterations` steps.
pub fn dls(
    model: &Model,
    goal: &Transform,
    q0: &[f64],
    iterations: usize,
    lambda: f64,
) -> Vec<f64> {
    let mut q = q0.to_vec();
    for _ in 0..iterations {
        let pose = fk(model, &q).unwrap();
        let ep = goal.translation.vector - pose.translation.vector;
        let eo = orientation_error(pose.rotation.matrix(), goal.rotation.matrix());
        let e = DVector::from_iterator(6, ep.iter().chain(eo.iter()).copied());
        let j = jacobian(model, &q).unwrap();
        let j = DMatrix::from_iterator(6, model.dof(), j.iter().copied());
        let a = &j * j.transpose() + DMatrix::identity(6, 6) * (lambda * lambda);
        let dq = j.transpose() * a.lu().solve(&e).unwrap();
        for (x, d) in q.iter_mut().zip(dq.iter()) {
            *x += d;
        }
    }
    q
}
