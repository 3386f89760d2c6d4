//! The 4R scenarios of thesis section 5 and Figure 45, read from
//! `tests/data/thesis_scenarios.json` (shared with the Python tests).
//!
//! Every expectation is asserted from the returned trace and the final error
//! is re-checked by independent FK. Expectations marked `"reproduced": false`
//! state what the thesis (or the issue) claims and what this implementation
//! observes instead; the test asserts the observation and prints the numbers
//! (`cargo test --test thesis_scenarios -- --nocapture`).

mod methods_common;

use methods_common::*;
use nalgebra::Vector2;
use serde_json::Value;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::{fk, Goal};
use smoothik::methods::{base::activation, ParamValue};
use smoothik::model::{robots, Model};
use smoothik::solve::{solve, IkResult, Options, Solver, SolverWorkspace, Status};

fn data() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/thesis_scenarios.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("scenario file"))
        .expect("valid JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn options(doc: &Value, expect: &Value) -> Options {
    let params = expect
        .get("params")
        .and_then(Value::as_object)
        .map(|m| {
            m.iter()
                .map(|(k, v)| (k.clone(), ParamValue::Number(v.as_f64().unwrap())))
                .collect()
        })
        .unwrap_or_default();
    Options {
        tol_position: doc["tol_position"].as_f64().unwrap(),
        max_iter: doc["max_iter"].as_u64().unwrap() as usize,
        trace: true,
        params,
        ..Options::default()
    }
}

/// Runs one expectation and asserts every key it has.
fn check(arm: &Model, doc: &Value, scenario: &str, q0: &[f64], goal_xy: &[f64], expect: &Value) {
    let id = expect["method"].as_str().unwrap();
    let o = options(doc, expect);
    let goal = Goal::PlanarPosition(Vector2::new(goal_xy[0], goal_xy[1]));
    let r = solve(arm, &goal, id, q0, &o).unwrap();
    let t = r.trace.as_ref().unwrap();
    let (fk_error, _) = goal_distance(&goal, &fk(arm, &r.q).unwrap());
    let last_error = *t.error.last().unwrap();
    let violation = max_violation(arm, &r);
    let label = format!(
        "{scenario} {goal_xy:?} {id} {}",
        o.params.first().map_or(String::new(), |p| format!("{p:?}"))
    );
    println!(
        "{label}: {} after {} iterations, FK error {fk_error:.4} m, max violation {violation:.3} rad, q = {:?}",
        r.status.name(),
        r.iterations,
        r.q
    );
    check_by_fk(arm, &goal, &r, &o);
    assert!(
        (last_error - fk_error).abs() < 1e-12,
        "{label}: trace error vs FK"
    );
    if let Some(want) = expect.get("converged").and_then(Value::as_bool) {
        let reached = r.status == Status::Converged && fk_error <= o.tol_position;
        assert_eq!(reached, want, "{label}: converged");
        assert_eq!(
            last_error <= o.tol_position,
            want,
            "{label}: last trace error {last_error}"
        );
    }
    if let Some(want) = expect.get("within_limits").and_then(Value::as_bool) {
        assert_eq!(
            violation_at_end(arm, &r) == 0.0,
            want,
            "{label}: final within limits"
        );
    }
    if let Some(want) = expect
        .get("within_limits_throughout")
        .and_then(Value::as_bool)
    {
        assert_eq!(
            violation <= 1e-9,
            want,
            "{label}: max violation {violation}"
        );
    }
    if let Some(false) = expect.get("moves").and_then(Value::as_bool) {
        for k in 0..t.len() {
            assert_eq!(t.q_at(k), q0, "{label}: state {k} moved");
            assert_eq!(t.error[k], t.error[0], "{label}: error changed");
        }
    }
    if let Some(n) = expect.get("max_iterations").and_then(Value::as_u64) {
        assert!(
            r.iterations <= n as usize,
            "{label}: {} iterations",
            r.iterations
        );
    }
    if let Some(min) = expect.get("min_error").and_then(Value::as_f64) {
        assert!(fk_error >= min, "{label}: error {fk_error} below {min}");
    }
    if let Some(true) = expect.get("at_limit").and_then(Value::as_bool) {
        let h = arm
            .variables()
            .iter()
            .zip(&r.q)
            .map(|(v, &x)| activation(x, v.lower, v.upper, 0.1))
            .fold(0.0, f64::max);
        assert!(h >= 0.5, "{label}: largest final activation {h}");
    }
    if let Some(true) = expect.get("first_joint_increases").and_then(Value::as_bool) {
        assert!(
            t.q_at(t.len() - 1)[0] > q0[0],
            "{label}: joint 1 did not turn counterclockwise"
        );
    }
}

fn violation_at_end(arm: &Model, r: &IkResult) -> f64 {
    violation(arm, &r.q)
}

fn run_scenario(name: &str) {
    let doc = data();
    let arm = robots::load(doc["robot"].as_str().unwrap()).unwrap();
    assert_eq!(doc["task"], "planar_position");
    let scenario = doc["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("scenario {name}"));
    let q0 = floats(&scenario["q0"]);
    for goal in scenario["goals"].as_array().unwrap() {
        for expect in scenario["expect"].as_array().unwrap() {
            check(&arm, &doc, name, &q0, &floats(goal), expect);
        }
    }
}

/// Goal `(0, 1)`, the stretched arm pointing up, from `q = 0`: `pinv`, `dls`
/// and `smooth_filter` converge (Figures 14, 20, 37).
#[test]
fn vertical_singular_goal() {
    run_scenario("vertical_singular_goal");
}

/// Goal `(0, 0.1)`, unreachable within the limits: `pinv` reaches it by
/// leaving them (Figure 15); `smooth` keeps them at every step (Figure 43).
#[test]
fn joint_limit_forcing() {
    run_scenario("joint_limit_forcing");
}

/// Goals on the x axis from the singular start `q = 0`: the error lies in
/// the kernel of every plain or damped inverse (Figure 16); the smooth
/// filter leaves the singularity and converges in a few iterations
/// (Figure 38, the thesis reports 6; here 3 and 9); `smooth` converges
/// within the limits (Figure 44).
#[test]
fn horizontal_from_singular_start() {
    run_scenario("horizontal_from_singular_start");
}

/// Figure 45: `smooth` turns counterclockwise and stops against a joint
/// limit far from the goal; `cont_tp_clamping_sf` with `α = 1` reaches it
/// by big, almost random steps (Figure 46).
#[test]
fn figure_45() {
    run_scenario("figure_45");
}

/// The seeded generator of the `table_1` entry.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The statistics of Table 1 (1000 reachable goals from `q = 0`): solved and
/// solved-within-limits percentages within the bands of the JSON file,
/// around the thesis's numbers.
#[test]
fn table_1() {
    let doc = data();
    let table = &doc["table_1"];
    let arm = robots::planar4r();
    let mut rng = Lcg(table["seed"].as_u64().unwrap());
    let count = table["goals"].as_u64().unwrap() as usize;
    let goals: Vec<Goal> = (0..count)
        .map(|_| {
            let q: Vec<f64> = arm
                .variables()
                .iter()
                .map(|v| v.lower + (v.upper - v.lower) * rng.next())
                .collect();
            let p = fk(&arm, &q).unwrap().translation.vector;
            Goal::PlanarPosition(Vector2::new(p.x, p.y))
        })
        .collect();
    let o = Options {
        tol_position: 0.01,
        max_iter: 1000,
        stall_window: 0,
        ..Options::default()
    };
    let mut ws = SolverWorkspace::new(&arm);
    for row in table["rows"].as_array().unwrap() {
        let id = row["method"].as_str().unwrap();
        let solver = Solver::new(id).unwrap();
        let (mut solved, mut within) = (0usize, 0usize);
        for g in &goals {
            let r = solver.solve_with(&arm, g, &[0.0; 4], &o, &mut ws).unwrap();
            if r.converged {
                solved += 1;
                within += usize::from(r.within_limits);
            }
        }
        let (solved, within) = (
            100.0 * solved as f64 / count as f64,
            100.0 * within as f64 / count as f64,
        );
        println!(
            "{id}: solved {solved:.1} % (thesis {}), within limits {within:.1} % (thesis {})",
            row["solved"], row["within_limits"]
        );
        let range = floats(&row["within_limits_range"]);
        assert!(
            solved >= row["min_solved"].as_f64().unwrap(),
            "{id}: solved {solved}"
        );
        assert!(
            within >= range[0] && within <= range[1],
            "{id}: within limits {within}"
        );
    }
}
