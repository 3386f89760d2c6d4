//! The WAM's -0.24 m step in z of issue 25 item 5, from a start near both
//! the shoulder singularity (`q2 = 0.123`, joints 1 and 3 nearly aligned,
//! and `q2` crosses 0 on the way) and the wrist one (`q6 = 0.067`):
//!
//! - the greedy trajectory tracks it through analytic projections without
//!   reconfiguration, every tracked step under the checked fraction of the
//!   bound, and without zigzag along the self-motion (joints 1 and 3 move
//!   by little more than their net change: before the projection descended
//!   over `theta1` near the shoulder singularity, joint 1 went 0.05 ->
//!   -0.64 -> -0.49 -> -0.70 -> -0.29, about four times its net change);
//! - path mode gives one continuous step (confirmed by dense re-solving)
//!   whose joint cost is below the 3.84 of the zigzagging tracked step;
//! - near the shoulder singularity the analytic projection of a seed lands
//!   about as near the seed as a known solution of the pose.

mod path_common;

use path_common::check_continuous_steps;
use smoothik::analytic::closed_form_for;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Transform, LIMIT_TOLERANCE};
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::trajectory::{
    largest_jump, solve_trajectory_with, CHECKED_FRACTION, DEFAULT_MAX_JUMP,
};
use smoothik::solve::Options;

const ISSUE_Q0: [f64; 7] = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];

fn step_goals() -> Vec<Goal> {
    let wam = robots::wam();
    let t0 = tool_pose(&wam, &ISSUE_Q0);
    let v = t0.translation.vector + nalgebra::Vector3::new(0.0, 0.0, -0.24);
    vec![
        Goal::Pose(t0),
        Goal::Pose(Transform::from_parts(v.into(), t0.rotation)),
    ]
}

fn l2(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_step_is_tracked_without_zigzag_along_the_self_motion() {
    let wam = robots::wam();
    let goals = step_goals();
    let o = Options::default();
    let run = solve_trajectory_with(&wam, &goals, &ISSUE_Q0, "auto", &o, None, false).unwrap();
    run.ended.unwrap();
    assert!(run.result.switches.is_empty(), "{:?}", run.result.switches);
    assert!(run.result.converged.iter().all(|&c| c));
    let points = &run.continuations[1];
    assert!(
        points.len() > 2,
        "the step is tracked: {} points",
        points.len()
    );
    assert_eq!(points[0].1, ISSUE_Q0.to_vec());
    assert_eq!(points.last().unwrap().1, run.result.q[1]);
    for w in points.windows(2) {
        let (goal, q) = (&w[1], &w[1].1);
        assert!(goal.0 > w[0].0, "fractions in order");
        let jump = largest_jump(q, &w[0].1);
        assert!(
            jump <= CHECKED_FRACTION * DEFAULT_MAX_JUMP + 1e-12,
            "a tracked step of {jump} rad at t = {}",
            goal.0
        );
        assert!(wam.within_limits(q, LIMIT_TOLERANCE));
    }
    for j in [0, 2] {
        let travel: f64 = points
            .windows(2)
            .map(|w| (w[1].1[j] - w[0].1[j]).abs())
            .sum();
        let net = (points.last().unwrap().1[j] - ISSUE_Q0[j]).abs();
        assert!(
            travel <= 1.5 * net + 0.05,
            "joint {} travels {travel} rad for a net change of {net}",
            j + 1
        );
    }
}

#[test]
fn the_step_path_is_one_continuous_step_cheaper_than_the_zigzag() {
    let wam = robots::wam();
    let goals = step_goals();
    let p = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    let r = solve_path(&wam, &goals, Some(&ISSUE_Q0), &Options::default(), &p).unwrap();
    assert!(r.complete && r.reconfigurations.is_empty());
    assert!(r.reached.iter().all(|&x| x));
    assert!(r.steps.iter().all(|s| s.continuous));
    check_continuous_steps(&wam, &ISSUE_Q0, &r, "wam step");
    let mut cost = 0.0;
    let mut prev = ISSUE_Q0.to_vec();
    for q in &r.q {
        cost += l2(&prev, q);
        prev.clone_from(q);
    }
    assert!(cost < 3.84, "joint cost {cost}");
}

#[test]
fn the_projection_near_the_shoulder_singularity_is_near_the_seed() {
    let wam = robots::wam();
    let family = closed_form_for(&wam).unwrap();
    let mut rng = SplitMix64::new(25);
    let (mut q, mut out) = (vec![0.0; 7], vec![0.0; 7]);
    let (mut checked, mut near) = (0, 0);
    while checked < 200 {
        rng.configuration(&wam, &mut q);
        // `q2` within 0.1 rad of the singularity, `q6` away from the wrist's.
        q[1] = 0.2 * (rng.next_f64() - 0.5);
        if q[5].sin().abs() < 0.3 {
            continue;
        }
        let seed: Vec<f64> = q.iter().map(|x| x + 0.1 * (rng.next_f64() - 0.5)).collect();
        if !wam.within_limits(&seed, LIMIT_TOLERANCE) || !wam.within_limits(&q, 0.0) {
            continue;
        }
        let goal = Goal::Pose(tool_pose(&wam, &q));
        family.project_exact(&goal, &seed, 0.0, &mut out);
        let (dp, dr) = goal_distance(&goal, &tool_pose(&wam, &out));
        assert!(dp < 1e-9 && dr < 1e-9, "off by {dp} m, {dr} rad");
        // `q` solves the pose: the nearest solution is at most that far (a
        // local descent of two steps: nearly always about that near).
        let (known, got) = (l2(&seed, &q), l2(&seed, &out));
        assert!(
            got <= 2.0 * known + 0.01,
            "{seed:?}: {got} away, a solution {known}"
        );
        near += usize::from(got <= known + 0.01);
        checked += 1;
    }
    eprintln!("{near} of {checked} as near as the known solution");
    assert!(
        near >= 190,
        "{near} of {checked} as near as the known solution"
    );
}
