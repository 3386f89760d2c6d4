//! Redundancy criteria of thesis section 3.3 and their gradients.

mod common;

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::kinematics::criteria::*;
use smoothik::kinematics::task::task_jacobian;
use smoothik::kinematics::{compute_jacobian, jacobian, update_frames, TaskSpace, TaskWeights};
use smoothik::model::robots;
use smoothik::{Model, Workspace};

fn task_manipulability(model: &Model, q: &[f64], task: TaskSpace) -> f64 {
    let mut j = DMatrix::zeros(task.dim(), model.dof());
    task_jacobian(
        task,
        &TaskWeights::default(),
        &jacobian(model, q).unwrap(),
        &mut j,
    );
    manipulability(&j)
}

fn fd_gradient(f: impl Fn(&[f64]) -> f64, q: &[f64]) -> Vec<f64> {
    let h = 1e-6;
    (0..q.len())
        .map(|k| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[k] += h;
            qm[k] -= h;
            (f(&qp) - f(&qm)) / (2.0 * h)
        })
        .collect()
}

fn inner(model: &Model, q: &[f64]) -> Vec<f64> {
    // Stay 5 % of the range away from each limit, where eq. (6) is smooth.
    model
        .variables()
        .iter()
        .zip(q)
        .map(|(v, &x)| {
            x.clamp(
                v.lower + 0.05 * (v.upper - v.lower),
                v.upper - 0.05 * (v.upper - v.lower),
            )
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// The analytic manipulability gradient matches finite differences away from singularities.
    #[test]
    fn manipulability_gradient_matches_fd((model, q) in common::robot_and_config()) {
        let task = if model.is_planar() { TaskSpace::PlanarPosition } else if model.dof() >= 6 { TaskSpace::Pose } else { TaskSpace::Position };
        let w = task_manipulability(&model, &q, task);
        prop_assume!(w > 1e-3);
        let mut ws = Workspace::new(&model);
        update_frames(&model, &mut ws, &q);
        compute_jacobian(&model, &mut ws);
        let mut g = vec![0.0; model.dof()];
        manipulability_gradient(&model, &mut ws, task, &TaskWeights::default(), &mut g).unwrap();
        let fd = fd_gradient(|x| task_manipulability(&model, x, task), &q);
        for (a, b) in g.iter().zip(&fd) {
            prop_assert!((a - b).abs() < 1e-5 * (1.0 + b.abs()), "{}: {a} vs {b}", model.name());
        }
    }

    /// Eq. (6) and joint centring: gradients match finite differences; the
    /// potential is minimal at mid-range.
    #[test]
    fn joint_limit_criteria_gradients_match_fd((model, q) in common::robot_and_config()) {
        let q = inner(&model, &q);
        let mut g = vec![0.0; model.dof()];
        joint_limit_potential_gradient(&model, &q, &mut g);
        let fd = fd_gradient(|x| joint_limit_potential(&model, x), &q);
        for (a, b) in g.iter().zip(&fd) {
            prop_assert!((a - b).abs() < 1e-4 * (1.0 + b.abs()), "{a} vs {b}");
        }
        joint_centring_gradient(&model, &q, &mut g);
        let fd = fd_gradient(|x| joint_centring(&model, x), &q);
        for (a, b) in g.iter().zip(&fd) {
            prop_assert!((a - b).abs() < 1e-7, "{a} vs {b}");
        }
        let mid = model.middle();
        prop_assert!(joint_limit_potential(&model, &mid) <= joint_limit_potential(&model, &q) + 1e-12);
        prop_assert!(joint_centring(&model, &mid).abs() < 1e-15);
    }
}

#[test]
fn manipulability_is_product_of_singular_values_and_zero_when_stretched() {
    let model = robots::planar4r();
    let q = [0.3, 0.5, -0.4, 0.2];
    let mut j = DMatrix::zeros(2, 4);
    task_jacobian(
        TaskSpace::PlanarPosition,
        &TaskWeights::default(),
        &jacobian(&model, &q).unwrap(),
        &mut j,
    );
    let product: f64 = j.clone().svd(false, false).singular_values.iter().product();
    assert!((manipulability(&j) - product).abs() < 1e-12);
    assert!(task_manipulability(&model, &[0.0; 4], TaskSpace::PlanarPosition) < 1e-12);
}

#[test]
fn manipulability_gradient_escapes_the_stretched_singularity() {
    // At q = 0 the 4R is singular (thesis Figure 16); the gradient is finite
    // and a small step along it increases the manipulability (Figure 27).
    let model = robots::planar4r();
    let q = [0.0; 4];
    let mut ws = Workspace::new(&model);
    update_frames(&model, &mut ws, &q);
    compute_jacobian(&model, &mut ws);
    let mut g = vec![0.0; 4];
    manipulability_gradient(
        &model,
        &mut ws,
        TaskSpace::PlanarPosition,
        &TaskWeights::default(),
        &mut g,
    )
    .unwrap();
    assert!(g.iter().all(|x| x.is_finite()));
    let norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(norm > 1e-3, "gradient {g:?}");
    let step: Vec<f64> = g.iter().map(|x| 1e-2 * x / norm).collect();
    assert!(task_manipulability(&model, &step, TaskSpace::PlanarPosition) > 1e-4);
}

#[test]
fn joint_limit_potential_is_infinite_at_limits() {
    let model = robots::planar4r();
    let mut q = [0.0; 4];
    q[1] = std::f64::consts::FRAC_PI_2;
    assert!(joint_limit_potential(&model, &q).is_infinite());
    let mut g = [0.0; 4];
    joint_limit_potential_gradient(&model, &q, &mut g);
    assert_eq!(g[1], f64::INFINITY);
    assert_eq!(g[0], 0.0);
}
