//! `auto` answers in closed form first on an arm whose analytic family has
//! finitely many, all known solutions (the 6R families): on the UR5 (built
//! in, the real URDF, in other frames) and the PUMA 560 its answer to a
//! random reachable goal from a random start is the within-limits solution
//! of `analytic::six_r` nearest the start (squared joint distance), with no
//! numeric iteration; no numeric search in mode `distance` finds a nearer
//! valid one; a singular pose and `analytic = "seeds"` fall back to the
//! numeric search and still converge.

mod analytic_common;

use analytic_common::*;
use smoothik::analytic::six_r;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::methods::ParamValue;
use smoothik::model::{robots, Model};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{solve, IkResult, Options};

fn options(pairs: &[(&str, ParamValue)]) -> Options {
    Options {
        params: pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
        ..Options::default()
    }
}

fn arms() -> Vec<Model> {
    let mut out = in_other_frames(robots::ur5());
    out.push(import(
        "ur5/ur5_robot.urdf",
        Some("base_link"),
        Some("tool0"),
    ));
    out.push(robots::puma560());
    out
}

fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Converged, within limits and FK within the default tolerances.
fn assert_valid(model: &Model, goal: &Goal, r: &IkResult) {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, &r.q));
    assert!(r.converged && r.within_limits, "{}: {r:?}", model.name());
    assert!(
        dp <= 1e-5 && dr <= 1e-4,
        "{}: {dp:e} m {dr:e} rad",
        model.name()
    );
}

#[test]
fn auto_answers_with_the_nearest_within_limits_closed_form_solution() {
    for model in arms() {
        let mut rng = SplitMix64::new(5);
        let (mut q, mut q0) = (vec![0.0; 6], vec![0.0; 6]);
        let mut answered = 0;
        for _ in 0..40 {
            rng.configuration(&model, &mut q);
            rng.configuration(&model, &mut q0);
            let pose = tool_pose(&model, &q);
            let goal = Goal::Pose(pose);
            let r = solve(&model, &goal, "auto", &q0, &options(&[])).unwrap();
            assert_valid(&model, &goal, &r);
            let all = six_r(&model, &pose, Some(&q0)).unwrap();
            if all.singular {
                continue;
            }
            let nearest = all
                .solutions
                .iter()
                .filter(|s| s.within_limits)
                .min_by(|a, b| distance2(&a.q, &q0).total_cmp(&distance2(&b.q, &q0)))
                .expect("the goal's own configuration is within limits");
            assert!(
                same_angles(&r.q, &nearest.q, 1e-12) && distance2(&r.q, &nearest.q) < 1e-20,
                "{}: auto {:?} vs nearest {:?}",
                model.name(),
                r.q,
                nearest.q
            );
            assert_eq!(r.iterations, 0, "{}: answered in closed form", model.name());
            answered += 1;
        }
        assert!(answered >= 35, "{}: {answered} of 40", model.name());
    }
}

#[test]
fn no_numeric_search_finds_a_nearer_valid_solution() {
    let model = robots::ur5();
    let numeric = options(&[
        ("analytic", "seeds".into()),
        ("mode", "distance".into()),
        ("max_restarts", 40.0.into()),
    ]);
    let mut rng = SplitMix64::new(8);
    let (mut q, mut q0) = (vec![0.0; 6], vec![0.0; 6]);
    for _ in 0..10 {
        rng.configuration(&model, &mut q);
        rng.configuration(&model, &mut q0);
        let goal = Goal::Pose(tool_pose(&model, &q));
        let exact = solve(&model, &goal, "auto", &q0, &options(&[])).unwrap();
        let searched = solve(&model, &goal, "auto", &q0, &numeric).unwrap();
        assert_valid(&model, &goal, &exact);
        assert_valid(&model, &goal, &searched);
        assert!(searched.iterations > 0);
        // The numeric answer meets the tolerance only: it may sit 1e-5 nearer.
        assert!(
            distance2(&exact.q, &q0).sqrt() <= distance2(&searched.q, &q0).sqrt() + 1e-4,
            "closed form {:?} farther than numeric {:?}",
            exact.q,
            searched.q
        );
    }
}

#[test]
fn singular_poses_and_seeds_only_fall_back_to_the_numeric_search() {
    let model = robots::ur5();
    let mut rng = SplitMix64::new(9);
    let (mut q, mut q0) = (vec![0.0; 6], vec![0.0; 6]);
    for _ in 0..10 {
        rng.configuration(&model, &mut q);
        rng.configuration(&model, &mut q0);
        q[4] = 0.0; // the wrist singularity: a continuum of solutions
        let goal = Goal::Pose(tool_pose(&model, &q));
        let r = solve(&model, &goal, "auto", &q0, &options(&[])).unwrap();
        assert_valid(&model, &goal, &r);
        assert!(r.iterations > 0, "a singular pose is searched numerically");
        let goal = Goal::Pose(tool_pose(&model, &q0));
        let seeds = options(&[("analytic", "seeds".into())]);
        let r = solve(&model, &goal, "auto", &q, &seeds).unwrap();
        assert_valid(&model, &goal, &r);
    }
}
