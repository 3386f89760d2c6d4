//! The geometric Jacobian (thesis section 3.1) against central finite
//! differences of FK, and its derivative against finite differences of the
//! Jacobian, over random configurations of every built-in robot.

mod common;

use nalgebra::{Matrix6xX, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::{compute_jacobian, fk, jacobian, jacobian_derivative, update_frames};
use smoothik::{Model, Workspace};

const H: f64 = 1e-6;

/// Finite-difference twist of the tool: linear velocity and the angular
/// velocity `vee(dR R^T)`, both in world axes.
fn fd_jacobian(model: &Model, q: &[f64]) -> Matrix6xX<f64> {
    let mut j = Matrix6xX::zeros(model.dof());
    for k in 0..model.dof() {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += H;
        qm[k] -= H;
        let (tp, tm) = (fk(model, &qp).unwrap(), fk(model, &qm).unwrap());
        let v = (tp.translation.vector - tm.translation.vector) / (2.0 * H);
        let r = fk(model, q).unwrap().rotation.matrix().clone_owned();
        let dr = (tp.rotation.matrix() - tm.rotation.matrix()) / (2.0 * H);
        let w = dr * r.transpose();
        let w = Vector3::new(
            w[(2, 1)] - w[(1, 2)],
            w[(0, 2)] - w[(2, 0)],
            w[(1, 0)] - w[(0, 1)],
        ) * 0.5;
        for r in 0..3 {
            j[(r, k)] = v[r];
            j[(r + 3, k)] = w[r];
        }
    }
    j
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Every column matches central differences of FK to 1e-6.
    #[test]
    fn jacobian_matches_finite_differences((model, q) in common::robot_and_config()) {
        let j = jacobian(&model, &q).unwrap();
        let fd = fd_jacobian(&model, &q);
        let err = (j - fd).abs().max();
        prop_assert!(err < 1e-6, "{}: error {err}", model.name());
    }

    /// `dJ/dq_k` matches central differences of the Jacobian to 1e-6.
    #[test]
    fn jacobian_derivative_matches_finite_differences((model, q) in common::robot_and_config()) {
        let mut ws = Workspace::new(&model);
        update_frames(&model, &mut ws, &q);
        compute_jacobian(&model, &mut ws);
        for k in 0..model.dof() {
            jacobian_derivative(&model, &mut ws, k);
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += H;
            qm[k] -= H;
            let fd = (jacobian(&model, &qp).unwrap() - jacobian(&model, &qm).unwrap()) / (2.0 * H);
            let err = (&ws.djacobian - fd).abs().max();
            prop_assert!(err < 1e-6, "{} dJ/dq{k}: error {err}", model.name());
        }
    }
}

#[test]
fn prismatic_column_is_the_axis() {
    let model = smoothik::model::robots::laparoscopic();
    let q = vec![0.0; model.dof()];
    let j = jacobian(&model, &q).unwrap();
    // Joint 1 is prismatic along world z, so its column is [0, 0, 1, 0, 0, 0].
    let col: Vec<f64> = j.column(0).iter().copied().collect();
    assert!(col
        .iter()
        .zip([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        .all(|(a, b)| (a - b).abs() < 1e-12));
}
