//! `smooth` with `secondary = manipulability` (the thesis's future work,
//! section 7): on the 4R and the WAM it reaches the same goals, confirmed by
//! FK, at configurations of higher manipulability than the plain method;
//! `joint_centring` ends nearer mid-range. The registry validates the choice.

use smoothik::kinematics::{self, criteria, Goal, TaskSpace, TaskWeights};
use smoothik::methods::ParamValue;
use smoothik::model::{robots, Model};
use smoothik::solve::{Options, Solver};

/// Secondary gain `μ` of these tests.
const MU: f64 = 1.0;

fn manipulability(model: &Model, task: TaskSpace, q: &[f64]) -> f64 {
    let j6 = kinematics::jacobian(model, q).unwrap();
    let mut j = nalgebra::DMatrix::zeros(task.dim(), model.dof());
    kinematics::task::task_jacobian(task, &TaskWeights::default(), &j6, &mut j);
    criteria::manipulability(&j)
}

/// Mean manipulability (and mean joint-centring cost) of the converged
/// answers of `smooth` with `overrides`, over goals from a fixed set of
/// configurations; every answer checked by FK through `converged`.
fn reached(model: &Model, task: TaskSpace, secondary: Option<(&str, f64)>) -> (f64, f64, usize) {
    let params: Vec<(String, ParamValue)> = match secondary {
        None => vec![],
        Some((name, mu)) => vec![
            ("secondary".into(), ParamValue::from(name)),
            ("mu".into(), ParamValue::from(mu)),
        ],
    };
    let solver = Solver::with_params("smooth", &params).unwrap();
    let n = model.dof();
    let q0 = model.middle();
    let options = Options {
        max_iter: 3000,
        ..Options::default()
    };
    let (mut w, mut c, mut k) = (0.0, 0.0, 0);
    for i in 0..12 {
        let target: Vec<f64> = (0..n)
            .map(|j| q0[j] + 0.6 * (((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0))
            .collect();
        let goal = Goal::of_pose(task, &kinematics::fk(model, &target).unwrap());
        let r = solver.solve(model, &goal, &q0, &options).unwrap();
        if r.converged {
            w += manipulability(model, task, &r.q);
            c += criteria::joint_centring(model, &r.q);
            k += 1;
        }
    }
    (w / k as f64, c / k as f64, k)
}

#[test]
fn manipulability_secondary_reaches_higher_manipulability_on_the_4r_and_the_wam() {
    for (model, task) in [
        (robots::planar4r(), TaskSpace::PlanarPosition),
        (robots::wam(), TaskSpace::Pose),
    ] {
        let (plain, _, k0) = reached(&model, task, None);
        let (better, _, k1) = reached(&model, task, Some(("manipulability", MU)));
        println!(
            "{}: plain {plain:.4} ({k0} solved), secondary {better:.4} ({k1} solved)",
            model.name()
        );
        assert!(
            k0 >= 8 && k1 >= 8,
            "{}: {k0} and {k1} of 12 solved",
            model.name()
        );
        assert!(better > plain, "{}: {better} vs {plain}", model.name());
    }
}

#[test]
fn joint_centring_secondary_ends_nearer_mid_range() {
    let model = robots::planar4r();
    let (_, plain, _) = reached(&model, TaskSpace::PlanarPosition, None);
    let (_, centred, _) = reached(
        &model,
        TaskSpace::PlanarPosition,
        Some(("joint_centring", 0.2)),
    );
    assert!(centred < plain, "{centred} vs {plain}");
}

#[test]
fn an_unknown_secondary_is_rejected_by_the_registry() {
    let e = Solver::with_params(
        "smooth",
        &[("secondary".into(), ParamValue::from("comfort"))],
    )
    .unwrap_err();
    assert!(e.to_string().contains("manipulability"), "{e}");
}
