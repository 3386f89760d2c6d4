//! Every method of the registry runs on imported URDF robots as on the
//! built-in ones: on the Panda's URDF and its DH twin, from the same start
//! to the same nearby goal, each method gives the same outcome and a
//! configuration with the same FK; mimic and continuous joints solve too.

mod model_urdf_common;

use model_urdf_common::read_data;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::model::{robots, urdf};
use smoothik::solve::{registry, solve, Options};

fn panda_urdf() -> smoothik::Model {
    urdf::from_urdf_str(
        &read_data("panda/panda.urdf"),
        Some("panda_link0"),
        Some("panda_link8"),
    )
    .unwrap()
}

/// A goal a short way from `q0`, reachable without leaving the limits.
fn nearby_goal(model: &smoothik::Model, q0: &[f64], task: TaskSpace) -> Goal {
    let q: Vec<f64> = q0
        .iter()
        .enumerate()
        .map(|(i, x)| x + 0.05 * ((i % 3) as f64 - 1.0))
        .collect();
    Goal::of_pose(task, &fk(model, &q).unwrap())
}

#[test]
fn every_iterative_method_agrees_on_imported_and_built_in_panda() {
    let (imported, built_in) = (panda_urdf(), robots::panda());
    let q0 = built_in.middle();
    let goal = nearby_goal(&built_in, &q0, TaskSpace::Pose);
    let options = Options::default();
    for info in registry::all().filter(|m| m.iterative) {
        let a = solve(&imported, &goal, info.id, &q0, &options).unwrap();
        let b = solve(&built_in, &goal, info.id, &q0, &options).unwrap();
        assert_eq!(a.converged, b.converged, "{}: {a:?} vs {b:?}", info.id);
        if a.converged {
            let (dp, dr) =
                smoothik::kinematics::task::goal_distance(&goal, &fk(&imported, &a.q).unwrap());
            assert!(
                dp <= options.tol_position && dr <= options.tol_orientation,
                "{}",
                info.id
            );
            let fa = fk(&built_in, &a.q).unwrap();
            let fb = fk(&built_in, &b.q).unwrap();
            let (dp, dr) = smoothik::kinematics::task::goal_distance(&Goal::Pose(fa), &fb);
            assert!(
                dp < 2e-4 && dr < 2e-3,
                "{}: answers differ by {dp} m, {dr} rad",
                info.id
            );
        }
    }
}

#[test]
fn mimic_and_continuous_robots_solve_position_goals() {
    for file in ["small/mimic.urdf", "small/continuous.urdf"] {
        let model = urdf::from_urdf_str(&read_data(file), None, None).unwrap();
        let q0 = vec![0.1; model.dof()];
        let task = if model.dof() >= 3 {
            TaskSpace::Position
        } else {
            TaskSpace::PlanarPosition
        };
        let goal = nearby_goal(&model, &q0, task);
        for id in ["pinv", "dls", "sdls", "smooth_filter", "smooth"] {
            let r = solve(&model, &goal, id, &q0, &Options::default()).unwrap();
            assert!(r.converged, "{file} {id}: {r:?}");
            let (dp, _) =
                smoothik::kinematics::task::goal_distance(&goal, &fk(&model, &r.q).unwrap());
            assert!(dp <= 1e-4, "{file} {id}: {dp}");
        }
    }
}
