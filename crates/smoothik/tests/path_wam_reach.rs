//! The WAM's paths where a step is large or waypoints are out of reach
//! (issue 25 item 5), harder than the issue's: circles of radius 0.06,
//! 0.12 and 0.2 m in the three world planes through the start's pose, from
//! the issue's start and mid-range ones, most of them partly out of reach,
//! and two-waypoint steps of 0.1 to 0.35 m along the axes. On each:
//!
//! - a waypoint is reached exactly when a single `ik` from the middle of
//!   the ranges reaches it, and `unreachable` lists the others;
//! - every step reported continuous is confirmed by dense re-solving;
//! - the path is complete (no budget).
//!
//! Their speed is measured, not asserted: `benchmarks/path_bench.py
//! --issue25` and docs/path.md.

mod path_common;

use path_common::{check_continuous_steps, mid_range_start};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model, Transform};
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::{solve, Options};

const ISSUE_Q0: [f64; 7] = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];

fn moved(p: &Transform, d: [f64; 3]) -> Goal {
    let v = p.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
    Goal::Pose(Transform::from_parts(v.into(), p.rotation))
}

/// `n` poses on a circle of radius `r` through `p` in the plane of the
/// world axes `(a, b)`.
fn circle(p: &Transform, r: f64, (a, b): (usize, usize), n: usize) -> Vec<Goal> {
    (0..n)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let mut d = [0.0; 3];
            d[a] = r * (t.cos() - 1.0);
            d[b] = r * t.sin();
            moved(p, d)
        })
        .collect()
}

/// Solves the path from `q0` and checks it (see the module); the number of
/// reachable waypoints.
fn check(model: &Model, q0: &[f64], goals: &[Goal], what: &str) -> usize {
    let options = Options::default();
    let reachable: Vec<bool> = goals
        .iter()
        .map(|g| {
            solve(model, g, "auto", &model.middle(), &options)
                .unwrap()
                .converged
        })
        .collect();
    let path = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    let r = solve_path(model, goals, Some(q0), &options, &path).unwrap();
    assert!(r.complete, "{what}");
    assert_eq!(
        r.reached, reachable,
        "{what}: reached as single solves reach"
    );
    let unreachable: Vec<usize> = (0..goals.len()).filter(|&k| !reachable[k]).collect();
    assert_eq!(r.unreachable, unreachable, "{what}");
    check_continuous_steps(model, q0, &r, what);
    reachable.iter().filter(|&&x| x).count()
}

fn starts(model: &Model) -> Vec<Vec<f64>> {
    let mut out = vec![ISSUE_Q0.to_vec()];
    out.extend((0..2).map(|s| mid_range_start(model, 7 + s, 0.5)));
    out
}

#[test]
fn circles_in_three_planes_partly_out_of_reach() {
    let wam = robots::wam();
    let (mut total, mut reached, mut partial) = (0, 0, 0);
    for (s, q0) in starts(&wam).iter().enumerate() {
        let p0 = tool_pose(&wam, q0);
        for r in [0.06, 0.12, 0.2] {
            for plane in [(0, 1), (1, 2), (0, 2)] {
                let goals = circle(&p0, r, plane, 40);
                let what = format!("start {s}, radius {r}, plane {plane:?}");
                let n = check(&wam, q0, &goals, &what);
                total += goals.len();
                reached += n;
                partial += usize::from(n < goals.len());
            }
        }
    }
    // The bed is harder than the issue's single circle: many circles leave
    // the workspace part way.
    assert!(partial >= 5, "{partial} partly reachable circles");
    assert!(
        reached < total && reached > total / 3,
        "{reached} of {total}"
    );
}

#[test]
fn large_steps_along_the_axes() {
    let wam = robots::wam();
    for (s, q0) in starts(&wam).iter().enumerate() {
        let p0 = tool_pose(&wam, q0);
        for d in [0.1, 0.24, 0.35] {
            for axis in 0..3 {
                for sign in [1.0, -1.0] {
                    let mut v = [0.0; 3];
                    v[axis] = sign * d;
                    let goals = vec![Goal::Pose(p0), moved(&p0, v)];
                    check(&wam, q0, &goals, &format!("start {s}, step {v:?}"));
                }
            }
        }
    }
}

#[test]
fn the_issues_paths() {
    let wam = robots::wam();
    let p0 = tool_pose(&wam, &ISSUE_Q0);
    let step = vec![Goal::Pose(p0), moved(&p0, [0.0, 0.0, -0.24])];
    assert_eq!(check(&wam, &ISSUE_Q0, &step, "step -0.24 m"), 2);
    let far = vec![Goal::Pose(p0), moved(&p0, [3.0, 0.0, 0.0])];
    assert_eq!(check(&wam, &ISSUE_Q0, &far, "far +3 m"), 1);
    let c = circle(&p0, 0.12, (1, 2), 40);
    let n = check(&wam, &ISSUE_Q0, &c, "circle 0.12 m, y-z");
    assert!(
        (20..=28).contains(&n),
        "{n} of 40 reachable (the issue: 60 %)"
    );
}
