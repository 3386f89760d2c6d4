//! Path mode on the test bed (circles, squares, lines, a rotation about the
//! tool axis, a figure eight) on the Panda, iiwa, UR5 (with its 6R closed
//! form's candidates) and WAM (its analytic candidates) from several mid-range starts: every step
//! reported continuous re-verified by dense re-solving, never more breaks
//! than the greedy trajectory or a seeded loop of `auto`; also with the
//! tracker's centring off.

mod path_common;

use path_common::{check_continuous_steps, held_densely, reachable_start, TRACES};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::path::edges::Tracker;
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::{solve, Options};

const WAYPOINTS: usize = 40;

/// Random starts per trace.
const STARTS: u64 = 3;

/// Steps of a joint path (from `q0`) that path mode's own verifier does not confirm.
fn unverified(
    model: &Model,
    options: &Options,
    q0: &[f64],
    q: &[Vec<f64>],
    goals: &[Goal],
) -> usize {
    let path = PathOptions::default();
    let mut tracker = Tracker::for_path(model, options, &path).unwrap();
    let mut prev = (q0.to_vec(), Goal::Pose(tool_pose(model, q0)));
    let mut count = 0;
    for (qk, gk) in q.iter().zip(goals) {
        let ok = tracker
            .verify(&prev.0, qk, &prev.1, gk, path.max_depth)
            .unwrap()
            .is_ok();
        count += usize::from(!ok);
        prev = (qk.clone(), *gk);
    }
    count
}

fn seeded_loop(model: &Model, options: &Options, q0: &[f64], goals: &[Goal]) -> Vec<Vec<f64>> {
    let mut prev = q0.to_vec();
    goals
        .iter()
        .map(|g| {
            prev = solve(model, g, "auto", &prev, options).unwrap().q;
            prev.clone()
        })
        .collect()
}

fn run_robot(model: &Model, options: &Options) {
    for kind in TRACES {
        for start in 0..STARTS {
            run_trace(model, options, kind, start);
        }
    }
}

fn run_trace(model: &Model, options: &Options, kind: &str, start: u64) {
    let (q0, goals) = reachable_start(model, kind, WAYPOINTS, start);
    let r = solve_path(model, &goals, Some(&q0), options, &PathOptions::default()).unwrap();
    assert_eq!(r.rows.len(), goals.len());
    assert!(
        r.reached.iter().all(|&x| x),
        "{kind}: a reachable waypoint was not reached"
    );
    for (k, &row) in r.rows.iter().enumerate() {
        assert_eq!(r.source[row], k as f64);
        let (dp, dr) =
            smoothik::kinematics::task::goal_distance(&goals[k], &tool_pose(model, &r.q[row]));
        assert!(dp <= 1e-4 && dr <= 1e-3);
        assert!(model.within_limits(&r.q[row], 1e-9));
    }
    for (i, w) in r.source.windows(2).enumerate() {
        // A self-motion row holds the waypoint of the row before it.
        assert!(w[0] < w[1] || (w[0] == w[1] && r.steps[i + 1].self_motion));
    }
    check_continuous_steps(model, &q0, &r, "");
    for (i, step) in r.steps.iter().enumerate() {
        if step.self_motion {
            let goal = &goals[r.source[i] as usize];
            held_densely(model, &r.q[i - 1], &r.q[i], goal, &PathOptions::default());
        }
    }
    let off = PathOptions {
        self_motion: false,
        ..PathOptions::default()
    };
    let r_off = solve_path(model, &goals, Some(&q0), options, &off).unwrap();
    assert!(
        r.reconfigurations.len() <= r_off.reconfigurations.len(),
        "{} {kind} start {start}: self-motion makes more breaks",
        model.name()
    );
    let breaks = r.steps.iter().filter(|s| !s.continuous).count();
    assert_eq!(breaks, r.reconfigurations.len());
    let greedy = solve_trajectory(model, &goals, &q0, "auto", options, None).unwrap();
    let greedy_breaks = unverified(model, options, &q0, &greedy.q, &goals);
    let looped = seeded_loop(model, options, &q0, &goals);
    let loop_breaks = unverified(model, options, &q0, &looped, &goals);
    assert!(
        r.reconfigurations.len() <= greedy_breaks.min(loop_breaks),
        "{} {kind} start {start}: {} breaks, greedy {greedy_breaks}, loop {loop_breaks}",
        model.name(),
        r.reconfigurations.len()
    );
}

#[test]
fn panda_test_bed() {
    run_robot(&robots::panda(), &Options::default());
}

#[test]
fn iiwa14_test_bed() {
    run_robot(&robots::iiwa14(), &Options::default());
}

#[test]
fn ur5_test_bed() {
    let ur5 = robots::ur5();
    assert!(
        smoothik::analytic::closed_form_for(&ur5).is_some(),
        "the UR5's candidates come from its 6R closed form"
    );
    run_robot(&ur5, &Options::default());
}

/// Without the tracker's centring (the setting under which the midpoint-only
/// verifier reported steps that dense re-solving did not confirm).
#[test]
fn test_bed_without_centring() {
    let options = Options {
        params: vec![("centring".into(), 0.0.into())],
        ..Options::default()
    };
    for model in [robots::ur5(), robots::panda()] {
        run_robot(&model, &options);
    }
}

/// The WAM (its analytic candidates and continuity checks). Profiled: the
/// 8 minutes it once took were the start search of `reachable_start`
/// (the greedy trajectory's analytic continuity check on every waypoint of
/// traces that leave the workspace), now skipped by the closed-form
/// pre-filter, and the continuity graph's per-layer memory and unused cost
/// evaluation; about 11 s at the test profile here.
#[test]
fn wam_test_bed() {
    run_robot(&robots::wam(), &Options::default());
}
