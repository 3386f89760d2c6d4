//! The 6R closed forms against answers recorded before a change to their
//! internals (`tests/data/six_r_regression.json`, written by
//! `tests/data/make_six_r_regression.py` from an earlier build): for the
//! UR5, the Puma 560 and the UR5 URDF, every solution of
//! [`SixR::solve`] from the recorded hint, in the same order, to 1e-10,
//! with the same within-limits flags, and `auto`'s answer from the hint
//! with the same status and `q` to 1e-10. The pytest side is
//! `tests/test_analytic_six_r_regression.py`.

mod analytic_common;

use analytic_common::*;
use nalgebra::Matrix4;
use serde_json::Value;
use smoothik::analytic::SixR;
use smoothik::kinematics::Goal;
use smoothik::model::transform::transform_from_matrix;
use smoothik::model::{robots, Model};
use smoothik::solve::{solve, Options};

fn recorded() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/six_r_regression.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("the data file")).expect("JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(floats).collect(),
        x => vec![x.as_f64().expect("a number")],
    }
}

fn model(name: &str) -> Model {
    match name {
        "ur5_urdf" => import("ur5/ur5_robot.urdf", Some("base_link"), Some("tool0")),
        _ => robots::load(name).expect("built-in"),
    }
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-10)
}

#[test]
fn solutions_and_auto_equal_the_recorded_ones() {
    let data = recorded();
    let cases = data.as_object().expect("robots");
    assert_eq!(cases.len(), 3);
    for (name, cases) in cases {
        let m = model(name);
        let solver = SixR::new(&m).unwrap();
        for case in cases.as_array().expect("cases") {
            let pose =
                transform_from_matrix("pose", &Matrix4::from_row_slice(&floats(&case["pose"])))
                    .unwrap();
            let hint = floats(&case["hint"]);
            let found = solver.solve(&pose, Some(&hint)).unwrap();
            let want = floats(&case["solutions_hint"]);
            let got: Vec<f64> = found.solutions.iter().flat_map(|s| s.q.clone()).collect();
            assert!(close(&got, &want), "{name}: {got:?} against {want:?}");
            let within: Vec<bool> = found.solutions.iter().map(|s| s.within_limits).collect();
            let want_within: Vec<bool> = case["within_hint"]
                .as_array()
                .unwrap()
                .iter()
                .map(|w| w.as_bool().unwrap())
                .collect();
            assert_eq!(within, want_within, "{name}");
            let r = solve(&m, &Goal::Pose(pose), "auto", &hint, &Options::default()).unwrap();
            assert_eq!(
                r.status.name(),
                case["ik_status"].as_str().unwrap(),
                "{name}"
            );
            assert!(
                close(&r.q, &floats(&case["ik_q"])),
                "{name}: auto {:?}",
                r.q
            );
        }
    }
}
