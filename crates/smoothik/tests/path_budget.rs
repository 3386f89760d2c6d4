//! Path mode's time budget and cancellation (issue 26 E6, E12): every
//! stage asks one hook (`path::budget`), the caller's cancellation hook is
//! asked with it every time, so a counting hook counts the questions, a
//! proxy for the work done. No wall-clock limit is asserted: a budget of
//! the smallest positive number of seconds has run out at the first
//! question, whatever the load.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use smoothik::analytic::{closed_form_for, Resolution, Wam};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model, Transform};
use smoothik::path::{solve_path, PathOptions, PathResult};
use smoothik::solve::options::Cancel;
use smoothik::solve::{solve, Options};
use smoothik::Error;

const Q0: [f64; 7] = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];

fn shifted(p: &Transform, d: [f64; 3]) -> Transform {
    let v = p.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
    Transform::from_parts(v.into(), p.rotation)
}

/// Issue 26 E6: 13 waypoints along a line from `Q0`'s pose, those in `far`
/// moved 5 m away (out of reach).
fn line_with_far(model: &Model, far: &[usize]) -> Vec<Goal> {
    let t0 = tool_pose(model, &Q0);
    (0..13)
        .map(|k| {
            let x = if far.contains(&k) { 5.0 } else { 0.0 };
            Goal::Pose(shifted(&t0, [x, 0.01 * k as f64, -0.01 * k as f64]))
        })
        .collect()
}

/// Options whose cancellation hook counts its questions and answers true
/// from the `stop_at`-th on.
fn counting(stop_at: usize) -> (Options, Arc<AtomicUsize>) {
    let asked = Arc::new(AtomicUsize::new(0));
    let seen = Arc::clone(&asked);
    let cancel = Cancel::new(move || seen.fetch_add(1, Ordering::Relaxed) + 1 >= stop_at);
    (
        Options {
            cancel,
            ..Options::default()
        },
        asked,
    )
}

fn run(goals: &[Goal], options: &Options, budget: f64) -> smoothik::Result<PathResult> {
    let path = PathOptions {
        time_budget: budget,
        threads: Some(1),
        ..PathOptions::default()
    };
    solve_path(&robots::wam(), goals, Some(&Q0), options, &path)
}

#[test]
fn without_a_budget_the_far_waypoints_are_unreachable_and_the_path_complete() {
    let wam = robots::wam();
    let goals = line_with_far(&wam, &[3, 7, 10]);
    let r = run(&goals, &Options::default(), f64::INFINITY).unwrap();
    assert!(r.complete);
    assert_eq!(r.unreachable, vec![3, 7, 10]);
    for (k, &reached) in r.reached.iter().enumerate() {
        assert_eq!(reached, ![3, 7, 10].contains(&k), "waypoint {k}");
    }
}

#[test]
fn a_spent_budget_stops_the_work_at_once_and_says_incomplete() {
    let wam = robots::wam();
    for far in [&[3, 7, 10][..], &[1, 3, 5, 7, 9, 11]] {
        let goals = line_with_far(&wam, far);
        let (options, full) = counting(usize::MAX);
        let whole = run(&goals, &options, f64::INFINITY).unwrap();
        assert!(whole.complete);
        let (options, cut) = counting(usize::MAX);
        let r = run(&goals, &options, f64::MIN_POSITIVE).unwrap();
        assert!(!r.complete, "a spent budget must say incomplete");
        let (asked, all) = (cut.load(Ordering::Relaxed), full.load(Ordering::Relaxed));
        // Each stage asks once and stops: a handful of questions, against
        // every solve and graph of the whole run.
        assert!(asked <= 8, "{asked} questions after the budget ran out");
        assert!(all > 10 * asked, "{all} questions in the whole run");
        // Nothing was solved: the path holds the start, which reaches
        // waypoint 0 (its own pose) and no other; the rows still map the
        // input.
        assert_eq!(r.rows.len(), goals.len());
        assert!(r.reached[0] && r.reached[1..].iter().all(|&x| !x));
    }
}

#[test]
fn cancelling_part_way_stops_at_the_next_question() {
    let wam = robots::wam();
    let goals = line_with_far(&wam, &[3, 7, 10]);
    let (options, full) = counting(usize::MAX);
    run(&goals, &options, f64::INFINITY).unwrap();
    let all = full.load(Ordering::Relaxed);
    for stop_at in [1, all / 3, all / 2, all - 1] {
        let (options, asked) = counting(stop_at);
        let r = run(&goals, &options, f64::INFINITY);
        assert!(
            matches!(r, Err(Error::Cancelled)),
            "stop at {stop_at}: {r:?}"
        );
        // The question that said stop is the last one.
        assert_eq!(asked.load(Ordering::Relaxed), stop_at);
    }
}

#[test]
fn prove_minimum_and_the_continuity_graph_stop_at_the_next_question() {
    let wam_model = robots::wam();
    let t0 = tool_pose(&wam_model, &Q0);
    let goals: Vec<Goal> = (0..6)
        .map(|k| Goal::Pose(shifted(&t0, [0.0, -0.04 * k as f64, -0.03 * k as f64])))
        .collect();
    let path = PathOptions {
        prove_minimum: true,
        threads: Some(1),
        ..PathOptions::default()
    };
    let (options, full) = counting(usize::MAX);
    let whole = solve_path(&wam_model, &goals, Some(&Q0), &options, &path).unwrap();
    assert!(whole.minimum_reconfigurations.is_some());
    let all = full.load(Ordering::Relaxed);
    let (options, asked) = counting(all / 2);
    let r = solve_path(&wam_model, &goals, Some(&Q0), &options, &path);
    assert!(matches!(r, Err(Error::Cancelled)));
    assert_eq!(asked.load(Ordering::Relaxed), all / 2);
    // The graph alone: a long exhaustive flood asks its hook again and
    // again, and stops at the first true answer.
    let wam = Wam::new(&wam_model).unwrap();
    let end = shifted(&t0, [0.0, -0.3, -0.2]);
    let count = AtomicUsize::new(0);
    let hook = || {
        count.fetch_add(1, Ordering::Relaxed);
        false
    };
    let pieces = wam
        .reached_pieces_until(&Q0, &end, 100, 1440, &hook)
        .unwrap();
    let asks = count.load(Ordering::Relaxed);
    assert!(
        asks >= 10,
        "{asks} questions over a whole flood ({} pieces)",
        pieces.len()
    );
    let count = AtomicUsize::new(0);
    let hook = || count.fetch_add(1, Ordering::Relaxed) + 1 >= asks / 2;
    let cut = wam.reached_pieces_until(&Q0, &end, 100, 1440, &hook);
    assert!(matches!(cut, Err(Error::Cancelled)));
    assert_eq!(count.load(Ordering::Relaxed), asks / 2);
    // The family's check through the generic trait asks the same hook.
    let family = closed_form_for(&wam_model).unwrap();
    let resolution = Resolution {
        sub_poses: 100,
        samples: 1440,
    };
    let never = || false;
    let start_goal = Goal::Pose(end);
    assert!(family
        .reached_pieces_until(&Q0, &start_goal, resolution, &never)
        .unwrap()
        .is_some());
    let at_once = || true;
    assert!(matches!(
        family.continuity_until(&Q0, &start_goal, resolution, &at_once),
        Err(Error::Cancelled)
    ));
}

/// Issue 25 item 5: an unreachable waypoint costs path mode about what a
/// failing `ik` costs, counted in questions to the hook (every solve asks
/// at its start and every restart).
#[test]
fn an_unreachable_waypoint_costs_about_a_failing_solve() {
    let wam = robots::wam();
    let t0 = tool_pose(&wam, &Q0);
    let far = Goal::Pose(shifted(&t0, [3.0, 0.0, 0.0]));
    let (options, single) = counting(usize::MAX);
    let alone = solve(&wam, &far, "auto", &wam.middle(), &options).unwrap();
    assert!(!alone.converged);
    let failing = single.load(Ordering::Relaxed);
    let (options, asked) = counting(usize::MAX);
    let r = run(&[Goal::Pose(t0), far], &options, f64::INFINITY).unwrap();
    assert_eq!(r.unreachable, vec![1]);
    let (options, reachable) = counting(usize::MAX);
    run(&[Goal::Pose(t0), Goal::Pose(t0)], &options, f64::INFINITY).unwrap();
    let extra = asked.load(Ordering::Relaxed) as f64 - reachable.load(Ordering::Relaxed) as f64;
    // The greedy solves it once; the seeded loop does not solve again a
    // waypoint the greedy's solve proved unreachable.
    assert!(
        extra <= failing as f64,
        "{extra} questions for the unreachable waypoint, {failing} for a failing ik"
    );
}
