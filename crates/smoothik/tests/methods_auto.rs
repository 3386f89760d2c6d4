//! Method `auto`: random reachable goals (FK of uniform random configurations
//! within limits) on the Panda, iiwa14, UR5 and WAM, from the middle of the
//! ranges and from random seeds; every answer within limits and confirmed by
//! independent FK; every built-in robot in its natural task; determinism;
//! speed and distance modes; position-only goals; unreachable goals, NaN and
//! zero budgets.

use nalgebra::Vector3;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::{Goal, TaskWeights};
use smoothik::methods::ParamValue;
use smoothik::model::transform::translation;
use smoothik::model::{robots, Model};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{solve, IkResult, Options, Status, LIMIT_TOLERANCE};
use smoothik::Error;

const ROBOTS: [&str; 4] = ["panda", "iiwa14", "ur5", "wam"];

/// Options with `auto` parameter overrides; a generous time cap so that the
/// deterministic budget (restarts) is what ends every search here.
fn options(pairs: &[(&str, ParamValue)]) -> Options {
    let mut params = vec![("time_budget".to_string(), ParamValue::Number(60.0))];
    params.extend(pairs.iter().map(|(k, v)| (k.to_string(), v.clone())));
    Options {
        params,
        ..Options::default()
    }
}

/// `count` goals made by FK of random configurations, with random seeds.
fn cases(model: &Model, count: usize, seed: u64) -> Vec<(Goal, Vec<f64>)> {
    let mut rng = SplitMix64::new(seed);
    let mut q = vec![0.0; model.dof()];
    (0..count)
        .map(|_| {
            rng.configuration(model, &mut q);
            let goal = Goal::Pose(tool_pose(model, &q));
            rng.configuration(model, &mut q);
            (goal, q.clone())
        })
        .collect()
}

/// The answer is valid by independent FK (1e-5 m, 1e-4 rad) and within
/// limits, and the reported errors are those of FK.
fn assert_valid(model: &Model, goal: &Goal, r: &IkResult) {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, &r.q));
    assert!(
        r.converged && r.status == Status::Converged,
        "{:?}",
        r.status
    );
    assert!(dp <= 1e-5 && dr <= 1e-4, "FK: {dp} m, {dr} rad");
    assert_eq!((dp, dr), (r.position_error, r.orientation_error));
    assert!(model.within_limits(&r.q, LIMIT_TOLERANCE) && r.within_limits);
}

#[test]
fn solves_random_reachable_goals_from_the_middle_and_from_random_seeds() {
    for name in ROBOTS {
        let model = robots::load(name).unwrap();
        let middle = model.middle();
        for (goal, seed) in cases(&model, 60, 7) {
            for q0 in [&middle, &seed] {
                let r = solve(&model, &goal, "auto", q0, &options(&[])).unwrap();
                assert_valid(&model, &goal, &r);
            }
        }
    }
}

#[test]
fn same_inputs_give_bit_identical_answers_on_any_thread() {
    let model = robots::panda();
    let goals = cases(&model, 20, 11);
    let opts = options(&[("seed", 42.0.into())]);
    let first: Vec<IkResult> = goals
        .iter()
        .map(|(g, q0)| solve(&model, g, "auto", q0, &opts).unwrap())
        .collect();
    let again = std::thread::scope(|s| {
        s.spawn(|| {
            goals
                .iter()
                .map(|(g, q0)| solve(&model, g, "auto", q0, &opts).unwrap())
                .collect::<Vec<_>>()
        })
        .join()
        .unwrap()
    });
    for (a, b) in first.iter().zip(&again) {
        let bits = |r: &IkResult| r.q.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b));
        assert_eq!(a.iterations, b.iterations);
    }
}

#[test]
fn distance_mode_is_never_farther_from_q0_than_speed_mode() {
    let dist = |a: &[f64], b: &[f64]| -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>()
    };
    for name in ["panda", "ur5"] {
        let model = robots::load(name).unwrap();
        for (goal, q0) in cases(&model, 15, 3) {
            let speed = solve(&model, &goal, "auto", &q0, &options(&[])).unwrap();
            let opts = options(&[("mode", "distance".into()), ("max_restarts", 30.0.into())]);
            let closest = solve(&model, &goal, "auto", &q0, &opts).unwrap();
            assert_valid(&model, &goal, &speed);
            assert_valid(&model, &goal, &closest);
            assert!(dist(&closest.q, &q0) <= dist(&speed.q, &q0) + 1e-12);
        }
    }
}

#[test]
fn position_only_goals_are_solved() {
    for name in ROBOTS {
        let model = robots::load(name).unwrap();
        for (goal, q0) in cases(&model, 20, 5) {
            let Goal::Pose(pose) = goal else {
                unreachable!()
            };
            let target = Goal::Position(pose.translation.vector);
            let r = solve(&model, &target, "auto", &q0, &options(&[])).unwrap();
            assert_valid(&model, &target, &r);
            assert_eq!(r.orientation_error, 0.0);
        }
    }
}

#[test]
fn orientation_weight_changes_the_path_not_the_tolerance() {
    let model = robots::iiwa14();
    for (goal, q0) in cases(&model, 20, 9) {
        let mut opts = options(&[]);
        opts.weights = TaskWeights {
            position: 1.0,
            orientation: 0.2,
        };
        let r = solve(&model, &goal, "auto", &q0, &opts).unwrap();
        assert_valid(&model, &goal, &r);
    }
}

/// The tolerance passed is the tolerance used: a looser one is met (and
/// stops the search earlier: fewer iterations in all), a tighter one too.
/// The numeric search on the UR5 (`analytic = "seeds"`: its closed form,
/// which answers first by default, is exact whatever the tolerance).
#[test]
fn the_tolerance_passed_is_the_tolerance_used() {
    let model = robots::ur5();
    let numeric = || options(&[("analytic", "seeds".into())]);
    let loose = Options {
        tol_position: 1e-2,
        tol_orientation: 1e-1,
        ..numeric()
    };
    let tight = Options {
        tol_position: 1e-9,
        tol_orientation: 1e-8,
        ..numeric()
    };
    let (mut loose_iter, mut default_iter) = (0, 0);
    let mut looser_than_default = 0;
    for (goal, q0) in cases(&model, 10, 13) {
        let r = solve(&model, &goal, "auto", &q0, &loose).unwrap();
        let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
        assert!(r.converged && r.within_limits && dp <= 1e-2 && dr <= 1e-1);
        looser_than_default += usize::from(dp > 1e-5 || dr > 1e-4);
        loose_iter += r.iterations;
        default_iter += solve(&model, &goal, "auto", &q0, &numeric())
            .unwrap()
            .iterations;
        let r = solve(&model, &goal, "auto", &q0, &tight).unwrap();
        let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
        assert!(r.converged && dp <= 1e-9 && dr <= 1e-8, "{dp} m, {dr} rad");
    }
    assert!(looser_than_default > 0, "a loose tolerance was never used");
    assert!(loose_iter < default_iter, "{loose_iter} vs {default_iter}");
}

#[test]
fn a_start_outside_the_limits_still_gives_an_answer_within_them() {
    let model = robots::panda();
    let (goal, _) = cases(&model, 1, 17).remove(0);
    let q0: Vec<f64> = model.upper().map(|u| u + 0.5).collect();
    let r = solve(&model, &goal, "auto", &q0, &options(&[])).unwrap();
    assert!(!r.q0_within_limits);
    assert_valid(&model, &goal, &r);
}

#[test]
fn unreachable_goals_end_within_the_restart_budget_with_an_honest_status() {
    let far = Goal::Pose(translation(3.0, 0.0, 0.5));
    let opts = options(&[("max_restarts", 20.0.into())]);
    for name in ROBOTS {
        let model = robots::load(name).unwrap();
        let r = solve(&model, &far, "auto", &model.middle(), &opts).unwrap();
        assert!(!r.converged);
        // The closed forms of the WAM, the iiwa, the Panda and the UR5 (6R
        // family) prove it.
        let want = if matches!(name, "wam" | "iiwa14" | "panda" | "ur5") {
            Status::Unreachable
        } else {
            Status::Budget
        };
        assert_eq!(r.status, want, "{name}");
        assert!(r.iterations <= 21 * 30, "{} iterations", r.iterations);
        assert!(r.within_limits);
        // The best state found is closer than the start.
        let start = goal_distance(&far, &tool_pose(&model, &model.middle())).0;
        assert!(r.position_error < start);
    }
    let model = robots::panda();
    let out_of_reach = Goal::Position(Vector3::new(0.0, 0.0, 5.0));
    let r = solve(&model, &out_of_reach, "auto", &model.middle(), &opts).unwrap();
    assert_eq!(r.status, Status::Budget);
}

#[test]
fn zero_budgets_are_errors_or_one_local_solve() {
    let model = robots::panda();
    let (goal, q0) = cases(&model, 1, 19).remove(0);
    for (name, value) in [
        ("time_budget", -1.0),
        ("local_iter", 0.0),
        ("max_restarts", 2.5),
    ] {
        let err = solve(
            &model,
            &goal,
            "auto",
            &q0,
            &options(&[(name, value.into())]),
        );
        assert!(
            matches!(err, Err(Error::ParameterOutOfRange { .. })),
            "{name}"
        );
    }
    let one = options(&[("max_restarts", 0.0.into()), ("local_iter", 3.0.into())]);
    let r = solve(&model, &goal, "auto", &q0, &one).unwrap();
    assert!(r.iterations <= 3);
    assert_eq!(r.converged, r.status == Status::Converged);
    if !r.converged {
        assert_eq!(r.status, Status::Budget);
    }
}

#[test]
fn non_finite_inputs_are_errors() {
    let model = robots::wam();
    let (goal, q0) = cases(&model, 1, 23).remove(0);
    let mut bad = q0.clone();
    bad[2] = f64::NAN;
    let r = solve(&model, &goal, "auto", &bad, &options(&[]));
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    let nan_goal = Goal::Position(Vector3::new(0.1, f64::NAN, 0.2));
    let r = solve(&model, &nan_goal, "auto", &q0, &options(&[]));
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    let r = solve(
        &model,
        &goal,
        "auto",
        &q0,
        &options(&[("mode", "fastest".into())]),
    );
    assert!(matches!(r, Err(Error::ParameterOutOfRange { .. })));
}

#[test]
fn an_explicit_time_budget_caps_a_long_search() {
    // A million restarts on an unreachable goal: a 5 ms cap, when asked for,
    // ends it (a position goal: the UR5's 6R closed form proves far poses
    // unreachable at once, but takes no position goals).
    let model = robots::ur5();
    let far = Goal::Position(Vector3::new(3.0, 0.0, 0.5));
    let opts = Options {
        params: vec![
            ("max_restarts".into(), 1e6.into()),
            ("time_budget".into(), 5e-3.into()),
        ],
        ..Options::default()
    };
    let r = solve(&model, &far, "auto", &model.middle(), &opts).unwrap();
    assert_eq!(r.status, Status::Budget);
    assert!(r.iterations < 1_000_000 * 30);
}

/// The task a robot's goals are given in: the full pose for spatial arms
/// with six or more variables, the position for fewer, the planar position
/// for planar arms.
fn natural_goal(model: &Model, q: &[f64]) -> Goal {
    let pose = tool_pose(model, q);
    let p = pose.translation.vector;
    if model.is_planar() {
        Goal::PlanarPosition(p.xy())
    } else if model.dof() >= 6 {
        Goal::Pose(pose)
    } else {
        Goal::Position(p)
    }
}

#[test]
fn every_built_in_robot_reaches_goals_in_its_natural_task() {
    for model in robots::all() {
        let mut rng = SplitMix64::new(11);
        let (mut q, mut seed) = (vec![0.0; model.dof()], vec![0.0; model.dof()]);
        for _ in 0..40 {
            rng.configuration(&model, &mut q);
            rng.configuration(&model, &mut seed);
            let goal = natural_goal(&model, &q);
            let r = solve(&model, &goal, "auto", &seed, &options(&[])).unwrap();
            let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &r.q));
            assert!(
                r.converged && dp <= 1e-5 && dr <= 1e-4 && r.within_limits,
                "{}: {goal:?} from {seed:?}: {r:?}",
                model.name()
            );
        }
    }
}

/// The hardest goals seen (`tests/data/auto_hard_goals.json`, shared with
/// the Python tests): every one reached within limits, confirmed by FK.
#[test]
fn recorded_hard_goals_are_reached() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/auto_hard_goals.json"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let numbers = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 32);
    for case in cases {
        let model = robots::load(case["robot"].as_str().unwrap()).unwrap();
        let goal = Goal::Pose(tool_pose(&model, &numbers(&case["q_goal"])));
        let r = solve(&model, &goal, "auto", &numbers(&case["q0"]), &options(&[])).unwrap();
        assert_valid(&model, &goal, &r);
    }
}
