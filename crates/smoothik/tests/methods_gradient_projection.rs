//! `gradient_projection` (section 5.3.5, eq. (20)): convergence, the
//! secondary motion lies in the kernel of `J`, `μ = 0` is `pinv`, the
//! manipulability gradient against finite differences, joint centring moves
//! toward mid-range.

mod methods_common;

use methods_common::*;
use nalgebra::{DMatrix, DVector, Vector2};
use smoothik::kinematics::criteria::manipulability_gradient_svd;
use smoothik::kinematics::{self, Goal, TaskSpace, TaskWeights, Workspace};
use smoothik::linalg::{Svd, TaskMatrix};
use smoothik::methods::ParamValue;
use smoothik::model::{robots, Model};
use smoothik::solve::iterate::fill_task_jacobian;
use smoothik::solve::{solve, Options};

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "gradient_projection",
        20,
        0.2,
        &o,
    );
    assert_all_converge(
        &robots::wam(),
        TaskSpace::Pose,
        "gradient_projection",
        20,
        0.1,
        &o,
    );
    let centring = Options {
        params: vec![("secondary".into(), ParamValue::from("joint_centring"))],
        ..Options::default()
    };
    assert_all_converge(
        &robots::wam(),
        TaskSpace::Pose,
        "gradient_projection",
        10,
        0.1,
        &centring,
    );
}

/// The step minus `α J^† e` is in the kernel of `J`: it does not change the
/// linearised task (section 5.3.5); with `μ = 0` the method is `pinv`.
#[test]
fn secondary_motion_in_kernel() {
    let arm = robots::planar4r();
    for (q0, goal) in nearby_cases(&arm, TaskSpace::PlanarPosition, 6, 0.3, 12) {
        let primary = pinv_step(&arm, &goal, &q0);
        let (dq, _) = one_step(&arm, &goal, "gradient_projection", &q0, &[("mu", 5.0)]);
        let j = task_jacobian(&arm, TaskSpace::PlanarPosition, &q0);
        let extra = DVector::from_iterator(4, dq.iter().zip(&primary).map(|(a, b)| a - b));
        assert!((&j * &extra).norm() < 1e-10 * (1.0 + extra.norm()));
        assert!(extra.norm() > 1e-6, "the secondary motion is not zero");
        let (dq0, _) = one_step(&arm, &goal, "gradient_projection", &q0, &[("mu", 0.0)]);
        assert_close(&dq0, &primary, 1e-10, "mu = 0");
    }
}

fn manipulability(model: &Model, task: TaskSpace, q: &[f64]) -> f64 {
    let j = task_jacobian(model, task, q);
    DMatrix::from(j).singular_values().iter().product()
}

/// `∂M/∂q` of [`manipulability_gradient`] against central differences of
/// `M = Π σ_i`, on the 4R (planar position) and the WAM (pose).
#[test]
fn manipulability_gradient_matches_finite_differences() {
    for (model, task) in [
        (robots::planar4r(), TaskSpace::PlanarPosition),
        (robots::wam(), TaskSpace::Pose),
    ] {
        for (q, _) in nearby_cases(&model, task, 5, 0.0, 21) {
            let mut kin = Workspace::new(&model);
            kinematics::update_frames(&model, &mut kin, &q);
            kinematics::compute_jacobian(&model, &mut kin);
            let mut j = TaskMatrix::default();
            fill_task_jacobian(task, &TaskWeights::default(), &kin.jacobian, &mut j);
            let mut svd = Svd::new();
            svd.compute(&j);
            let mut g = vec![0.0; model.dof()];
            manipulability_gradient_svd(
                &model,
                &mut kin,
                task,
                &TaskWeights::default(),
                &svd,
                &mut g,
            );
            let h = 1e-6;
            for k in 0..model.dof() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[k] += h;
                qm[k] -= h;
                let fd = (manipulability(&model, task, &qp) - manipulability(&model, task, &qm))
                    / (2.0 * h);
                assert!(
                    (g[k] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{} dM/dq{k}: {} vs {fd}",
                    model.name(),
                    g[k]
                );
            }
        }
    }
}

/// At the singular start of the horizontal 4R goal the manipulability
/// gradient moves the arm out of the singularity where `pinv` is stuck
/// (the thesis's Figure 27).
#[test]
fn manipulability_leaves_singularity() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.0));
    let (dq, _) = one_step(&arm, &goal, "gradient_projection", &[0.0; 4], &[]);
    assert!(dq.iter().any(|x| x.abs() > 1e-3), "dq = {dq:?}");
    let o = Options {
        tol_position: 0.01,
        ..Options::default()
    };
    let r = solve(&arm, &goal, "gradient_projection", &[0.0; 4], &o).unwrap();
    assert!(r.converged);
}

/// The joint-centring secondary `-(q - q_mid)`, projected on the kernel,
/// never points away from mid-range: `<P (q_mid - q), q_mid - q> >= 0`.
#[test]
fn joint_centring_points_to_middle() {
    let wam = robots::wam();
    let mid = wam.middle();
    let o = Options {
        max_iter: 1,
        tol_position: 1e-15,
        stall_window: 0,
        trace: true,
        params: vec![
            ("secondary".into(), ParamValue::from("joint_centring")),
            ("alpha".into(), ParamValue::Number(1e-12)),
        ],
        ..Options::default()
    };
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 6, 0.1, 31) {
        let r = solve(&wam, &goal, "gradient_projection", &q0, &o).unwrap();
        let t = r.trace.unwrap();
        let dq: Vec<f64> = t
            .q_at(1)
            .iter()
            .zip(t.q_at(0))
            .map(|(a, b)| a - b)
            .collect();
        let to_mid: f64 = dq
            .iter()
            .zip(&q0)
            .zip(&mid)
            .map(|((d, q), c)| d * (c - q))
            .sum();
        assert!(to_mid >= -1e-12, "moves away from mid-range: {to_mid}");
    }
}
