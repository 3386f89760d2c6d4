//! Shared by the path_* tests: the test bed of traces and an independent
//! dense continuity check.
#![allow(dead_code)]

use std::f64::consts::PI;

use nalgebra::{Rotation3, Vector3};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{Model, Transform};
use smoothik::path::interpolate::goal_between;
use smoothik::path::{PathOptions, PathResult};
use smoothik::solve::options::{DEFAULT_TOL_ORIENTATION, DEFAULT_TOL_POSITION};
use smoothik::solve::{Options, Solver, SolverWorkspace, LIMIT_TOLERANCE};

/// The kinds of trace of the test bed.
pub const TRACES: [&str; 5] = ["circle", "square", "line", "rotation", "eight"];

/// A start in the middle of the ranges, moved by up to `spread` of each
/// half-range by a deterministic draw from `seed`.
pub fn mid_range_start(model: &Model, seed: u64, spread: f64) -> Vec<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    model
        .lower()
        .zip(model.upper())
        .map(|(lo, hi)| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (-PI, PI) };
            0.5 * (lo + hi) + u * spread * 0.5 * (hi - lo)
        })
        .collect()
}

/// `n` poses of trace `kind` starting at the tool pose of `q`.
pub fn trace(model: &Model, q: &[f64], kind: &str, n: usize) -> Vec<Goal> {
    let p0 = tool_pose(model, q);
    let r = 0.05;
    (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            let pose = match kind {
                "circle" => {
                    let a = 2.0 * PI * s;
                    shifted(&p0, Vector3::new(r * (a.cos() - 1.0), r * a.sin(), 0.0))
                }
                "square" => {
                    let side = 0.08;
                    let (e, f) = (
                        (4.0 * s).floor().min(3.0),
                        (4.0 * s) - (4.0 * s).floor().min(3.0),
                    );
                    let corners = [
                        (0.0, 0.0),
                        (side, 0.0),
                        (side, side),
                        (0.0, side),
                        (0.0, 0.0),
                    ];
                    let (a, b) = (corners[e as usize], corners[e as usize + 1]);
                    shifted(
                        &p0,
                        Vector3::new(a.0 + f * (b.0 - a.0), 0.0, a.1 + f * (b.1 - a.1)),
                    )
                }
                "line" => shifted(&p0, Vector3::new(0.0, 0.15 * s, -0.06 * s)),
                "rotation" => {
                    let spin =
                        Rotation3::from_axis_angle(&Vector3::z_axis(), 150f64.to_radians() * s);
                    Transform::from_parts(p0.translation, p0.rotation * spin)
                }
                _ => {
                    let a = 2.0 * PI * s;
                    shifted(
                        &p0,
                        Vector3::new(0.0, r * a.sin(), 0.5 * r * (2.0 * a).sin()),
                    )
                }
            };

            Goal::Pose(pose)
        })
        .collect()
}

fn shifted(p0: &Transform, d: Vector3<f64>) -> Transform {
    Transform::from_parts((p0.translation.vector + d).into(), p0.rotation)
}

/// Independent check of one step from `qa` to `qb` (reaching `goal_b`):
/// `sub` goals along the task-space segment from the goal `qa` reaches
/// (the task of `goal_b`; poses by slerp) are each
/// solved afresh (`auto`, one local solve) seeded at the matching point of
/// the joint interpolation; each must converge within limits within
/// `close` (largest joint change) of that point, and consecutive solutions
/// must differ by at most twice the interpolation's own change per
/// sub-step plus `close / sub`: a continuous curve of solutions that
/// follows the step. The first solution, compared with `qa` itself, may
/// differ by the interpolation's change plus `close`: seeded off the
/// self-motion, a redundant arm's local solve lands anywhere within
/// `close` along it (the iiwa near its shoulder limit, `path_properties`,
/// whose first solve lands 0.010 rad from its seed, and whose later
/// solves' offsets from their seeds change by at most 0.003 rad per
/// sub-step).
///
/// "Converge" is to 1e-6 m and 1e-5 rad, or to the default solve
/// tolerances (1e-5 m, 1e-4 rad) where no solution is closer: the
/// straight segment between two poses of a stretched arm bulges out of the
/// workspace by a few micrometres (the wrist centre moves on a chord while
/// the tool axis turns on an arc), so its sub-goals there have no exact
/// solution although the joint motion follows the segment far within
/// path mode's precision (the iiwa from its stretched start,
/// `path_properties`).
pub fn dense_continuous(
    model: &Model,
    qa: &[f64],
    qb: &[f64],
    goal_b: &Goal,
    sub: usize,
    close: f64,
) -> bool {
    let goal_a = Goal::of_pose(goal_b.task(), &tool_pose(model, qa));
    let solver = Solver::with_params("auto", &[("max_restarts".into(), 0.0.into())]).unwrap();
    let opts = Options {
        tol_position: 1e-6,
        tol_orientation: 1e-5,
        ..Options::default()
    };
    let mut ws = SolverWorkspace::new(model);
    let span = qa
        .iter()
        .zip(qb)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let mut prev = qa.to_vec();
    for s in 1..=sub {
        let t = s as f64 / sub as f64;
        let seed: Vec<f64> = qa.iter().zip(qb).map(|(a, b)| a + t * (b - a)).collect();
        let goal = goal_between(&goal_a, goal_b, t);
        let r = solver
            .solve_with(model, &goal, &seed, &opts, &mut ws)
            .unwrap();
        let off =
            r.q.iter()
                .zip(&seed)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        let step =
            r.q.iter()
                .zip(&prev)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        let reached = r.converged
            || (r.position_error <= DEFAULT_TOL_POSITION
                && r.orientation_error <= DEFAULT_TOL_ORIENTATION);
        // The first solve may land anywhere within `close` of its seed (a
        // redundant arm's local solve projects along its self-motion), as
        // every later one may: its step from `qa` is bounded by that.
        let most = match s {
            1 => span / sub as f64 + close,
            _ => 2.0 * span / sub as f64 + close / sub as f64,
        };
        if !reached || !model.within_limits(&r.q, LIMIT_TOLERANCE) || off > close || step > most {
            return false;
        }
        prev = r.q;
    }
    true
}

/// The largest joint change of each step of a joint path.
pub fn jumps(q: &[Vec<f64>]) -> Vec<f64> {
    q.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Samples per turn of each redundant parameter of the closed-form
/// pre-filter of [`reachable_start`].
pub const PREFILTER_SAMPLES: usize = 72;

/// The `index`-th start (drawn from seeds `1000 * index ..`, spread 0.5)
/// from which the greedy trajectory reaches every waypoint of trace `kind`
/// (`n` poses): the test bed's traces lie inside the reachable workspace.
/// The middle of the ranges is a stretched singular arm on the iiwa and
/// the UR5, which many traces leave.
///
/// Where the model has a closed form, a trace with a waypoint that has no
/// within-limits solution at [`PREFILTER_SAMPLES`] samples per turn is
/// skipped before the greedy trajectory runs: the greedy trajectory could
/// not reach it either, and on the WAM each unreachable waypoint costs it
/// a full analytic continuity check (the WAM bed spent over 2 minutes in
/// this search alone without the filter).
pub fn reachable_start(model: &Model, kind: &str, n: usize, index: u64) -> (Vec<f64>, Vec<Goal>) {
    let family = smoothik::analytic::closed_form_for(model);
    let hint = model.middle();
    let mut found = Vec::new();
    for s in 0..200 {
        let q0 = mid_range_start(model, 1000 * index + s, 0.5);
        let goals = trace(model, &q0, kind, n);
        if let Some(f) = &family {
            let unreachable = goals.iter().any(|g| {
                f.solves(g) && {
                    found.clear();
                    f.candidates(g, &hint, PREFILTER_SAMPLES, &mut found)
                        .unwrap();
                    found.is_empty()
                }
            });
            if unreachable {
                continue;
            }
        }
        let g = smoothik::solve::trajectory::solve_trajectory(
            model,
            &goals,
            &q0,
            "auto",
            &Options::default(),
            None,
        )
        .unwrap();
        if g.converged.iter().all(|&c| c) {
            return (q0, goals);
        }
    }
    panic!("no start reaches the whole {kind} trace");
}

/// A self-motion step from `qa` to `qb` holds `goal`: at 33 fractions of
/// the joint interpolation the tool is within the precision of `p` of the
/// goal (by FK) and the joints within limits.
pub fn held_densely(model: &Model, qa: &[f64], qb: &[f64], goal: &Goal, p: &PathOptions) {
    for s in 0..=32 {
        let t = s as f64 / 32.0;
        let q: Vec<f64> = qa.iter().zip(qb).map(|(a, b)| a + t * (b - a)).collect();
        let (dp, dr) = smoothik::kinematics::task::goal_distance(goal, &tool_pose(model, &q));
        assert!(
            dp <= p.precision_position && dr <= p.precision_orientation,
            "{t}: {dp} {dr}"
        );
        assert!(model.within_limits(&q, 1e-9), "{t}");
    }
}

/// Every step of `r` (from `q0`) reported continuous, confirmed by
/// [`dense_continuous`] (16 sub-steps, 0.05 rad) and within path mode's
/// default `max_step`; `what` names the case in a failure.
pub fn check_continuous_steps(model: &Model, q0: &[f64], r: &PathResult, what: &str) {
    for (i, step) in r.steps.iter().enumerate() {
        if !step.continuous {
            continue;
        }
        let qa = if i == 0 { q0 } else { &r.q[i - 1] };
        let goal = Goal::Pose(tool_pose(model, &r.q[i]));
        assert!(
            dense_continuous(model, qa, &r.q[i], &goal, 16, 0.05),
            "{what}: row {i} reported continuous but dense re-solving does not confirm it"
        );
        assert!(
            step.largest_step <= PathOptions::default().max_step + 1e-12,
            "{what}: row {i}"
        );
    }
}
