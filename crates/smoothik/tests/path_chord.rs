//! The chord bound of path mode's verified edges (`path/chord.rs`, items 1
//! and 2 of `path/edges.rs`): the interpolation margin bounds a smooth
//! function between its samples, and every continuous row of a path
//! follows its Cartesian segment within the precision *everywhere*, checked
//! by independent FK at 64 points of each row's joint interpolation (the
//! verifier samples the joint midpoint, then quarters).

mod path_common;

use proptest::prelude::*;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model, Transform};
use smoothik::path::chord::{interpolation_margin, CHORD_INTERVALS};
use smoothik::path::interpolate::goal_between;
use smoothik::path::{solve_path, PathOptions, PathResult};
use smoothik::solve::Options;

/// Samples of each row's joint interpolation checked against its segment.
const DENSE: usize = 64;

fn shifted(p: &Transform, d: [f64; 3]) -> Transform {
    let v = p.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
    Transform::from_parts(v.into(), p.rotation)
}

/// The largest position \[m\] and orientation \[rad\] deviation, over
/// `DENSE` points of every continuous row that is not a self-motion, of
/// the tool from the Cartesian segment between the goals of the row's ends
/// (the goal at each row's fraction of its waypoint interval, `q0`'s pose
/// before waypoint 0).
fn dense_deviation(model: &Model, goals: &[Goal], q0: &[f64], r: &PathResult) -> (f64, f64) {
    let start = Goal::Pose(tool_pose(model, q0));
    let goal_at = |k: isize| if k < 0 { start } else { goals[k as usize] };
    let (mut worst_p, mut worst_r) = (0.0f64, 0.0f64);
    for (i, step) in r.steps.iter().enumerate() {
        if !step.continuous || step.self_motion {
            continue;
        }
        let (qa, sa) = if i == 0 {
            (q0, -1.0)
        } else {
            (r.q[i - 1].as_slice(), r.source[i - 1])
        };
        let sb = r.source[i];
        // The waypoint interval k .. k + 1 holding the row's end.
        let k = sb.ceil() as isize - 1;
        let (ta, tb) = (sa - k as f64, sb - k as f64);
        let (ga, gb) = (goal_at(k), goal_at(k + 1));
        let mut q = vec![0.0; qa.len()];
        for j in 0..=DENSE {
            let s = j as f64 / DENSE as f64;
            for ((x, a), b) in q.iter_mut().zip(qa).zip(&r.q[i]) {
                *x = a + s * (b - a);
            }
            let goal = goal_between(&ga, &gb, ta + s * (tb - ta));
            let (dp, dr) = goal_distance(&goal, &tool_pose(model, &q));
            (worst_p, worst_r) = (worst_p.max(dp), worst_r.max(dr));
        }
    }
    (worst_p, worst_r)
}

/// Solves the path and checks every continuous row densely.
fn check(model: &Model, goals: &[Goal], q0: &[f64], what: &str) -> PathResult {
    let p = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    check_with(model, goals, q0, what, &p)
}

/// [`check`] with path options `p`.
fn check_with(
    model: &Model,
    goals: &[Goal],
    q0: &[f64],
    what: &str,
    p: &PathOptions,
) -> PathResult {
    let r = solve_path(model, goals, Some(q0), &Options::default(), p).unwrap();
    let (dp, dr) = dense_deviation(model, goals, q0, &r);
    assert!(
        dp <= p.precision_position + 1e-9 && dr <= p.precision_orientation + 1e-9,
        "{what}: a continuous row leaves its segment by {dp:.3e} m / {dr:.3e} rad"
    );
    if p.max_step == PathOptions::default().max_step {
        path_common::check_continuous_steps(model, q0, &r, what);
    }
    r
}

/// The issue 25 item 5 start of the WAM.
fn wam_start() -> (Model, Vec<f64>, Transform) {
    let wam = robots::wam();
    let q0 = vec![0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];
    let t0 = tool_pose(&wam, &q0);
    (wam, q0, t0)
}

#[test]
fn wam_step_near_the_wrist_singularity_stays_on_its_segment() {
    let (wam, q0, t0) = wam_start();
    let goals = [Goal::Pose(t0), Goal::Pose(shifted(&t0, [0.0, 0.0, -0.24]))];
    let r = check(&wam, &goals, &q0, "wam step");
    assert!(r.reached.iter().all(|&x| x) && r.reconfigurations.is_empty());
}

#[test]
fn wam_circle_partly_out_of_reach_stays_on_its_segments() {
    let (wam, q0, t0) = wam_start();
    let n = 40;
    let goals: Vec<Goal> = (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            Goal::Pose(shifted(&t0, [0.0, 0.12 * a.cos() - 0.12, 0.12 * a.sin()]))
        })
        .collect();
    let r = check(&wam, &goals, &q0, "wam circle");
    assert!(r.reached.iter().filter(|&&x| x).count() >= n / 2);
}

#[test]
fn panda_and_iiwa_traces_stay_on_their_segments() {
    for (name, model) in [("panda", robots::panda()), ("iiwa14", robots::iiwa14())] {
        for (s, kind) in path_common::TRACES.iter().enumerate() {
            let q0 = path_common::mid_range_start(&model, s as u64, 0.3);
            let goals = path_common::trace(&model, &q0, kind, 24);
            check(&model, &goals, &q0, &format!("{name} {kind}"));
        }
    }
}

/// A precision ten times finer and steps twice as long as the defaults:
/// sub-steps accepted near the bound, where the margin between samples
/// decides.
#[test]
fn tight_precision_paths_stay_on_their_segments() {
    let p = PathOptions {
        threads: Some(1),
        precision_position: 1e-4,
        precision_orientation: 1e-3,
        max_step: 0.5,
        max_depth: 10,
        ..PathOptions::default()
    };
    let (wam, q0, t0) = wam_start();
    let goals = [Goal::Pose(t0), Goal::Pose(shifted(&t0, [0.0, 0.0, -0.24]))];
    check_with(&wam, &goals, &q0, "tight wam step", &p);
    for (name, model) in [("panda", robots::panda()), ("iiwa14", robots::iiwa14())] {
        for (s, kind) in path_common::TRACES.iter().enumerate() {
            let q0 = path_common::mid_range_start(&model, 10 + s as u64, 0.3);
            let goals = path_common::trace(&model, &q0, kind, 6);
            check_with(&model, &goals, &q0, &format!("tight {name} {kind}"), &p);
        }
    }
}

proptest! {
    /// `f(s) = A sin(w s + p)`, `|f''| <= A w^2`: nowhere on `[0, 1]` above
    /// its largest sample `1 / n` apart plus the margin, for every sampling
    /// the verifier uses.
    #[test]
    fn margin_bounds_a_smooth_function_between_samples(
        a in 0.01f64..2.0, w in 0.1f64..20.0, p in -3.2f64..3.2,
    ) {
        let f = |s: f64| a * (w * s + p).sin();
        let mut n = 2;
        while n <= CHORD_INTERVALS {
            let sampled = (0..=n).map(|i| f(i as f64 / n as f64).abs()).fold(0.0, f64::max);
            let bound = sampled + interpolation_margin(a * w * w, n);
            for j in 0..=1000 {
                let s = j as f64 / 1000.0;
                prop_assert!(f(s).abs() <= bound + 1e-12, "n {n}, s {s}");
            }
            n *= 2;
        }
    }
}
