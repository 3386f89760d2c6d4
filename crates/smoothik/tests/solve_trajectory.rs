//! `solve_trajectory`: the thesis's WAM trajectory of section 6.2 (all
//! waypoints reached within limits; every listed switch proven unavoidable
//! and every large unlisted jump proven continuous by the WAM's analytic
//! check), the flagging of an unavoidable jump, and bad input.

use std::f64::consts::PI;

use nalgebra::Vector3;
use smoothik::analytic::wam::continuity::{
    Continuity, WAM_CONTINUITY_SAMPLES, WAM_CONTINUITY_SUB_POSES,
};
use smoothik::analytic::Wam;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::model::transform::translation;
use smoothik::solve::trajectory::{largest_jump, solve_trajectory, SwitchReason, CHECKED_FRACTION};
use smoothik::solve::{Options, LIMIT_TOLERANCE};
use smoothik::Error;

const Q0: [f64; 7] = [0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0];

/// Thesis section 6.2: `x(t) = x0 + (-0.05 t, 0.2 t cos 4 pi t, 0.1 sin 4 pi t)`,
/// `x0 = f(0, 0, 0, 2.2, 0, 0, 0)`, orientation held, `t` in 50 equidistant steps of [0, 1].
fn thesis_trajectory() -> Vec<Goal> {
    let x0 = tool_pose(&robots::wam(), &Q0);
    (0..50)
        .map(|k| {
            let t = k as f64 / 49.0;
            let d = Vector3::new(
                -0.05 * t,
                0.2 * t * (4.0 * PI * t).cos(),
                0.1 * (4.0 * PI * t).sin(),
            );
            let mut pose = x0;
            pose.translation.vector += d;
            Goal::Pose(pose)
        })
        .collect()
}

#[test]
fn the_thesis_wam_trajectory_is_followed_within_limits_without_leaps() {
    let model = robots::wam();
    let poses = thesis_trajectory();
    // A generous time cap: the restart budget (deterministic) ends every search.
    let opts = Options {
        params: vec![("time_budget".into(), 60.0.into())],
        ..Options::default()
    };
    let traj = solve_trajectory(&model, &poses, &Q0, "auto", &opts, None).unwrap();
    assert_eq!(traj.q.len(), 50);
    assert!(traj.converged.iter().all(|&c| c), "{:?}", traj.converged);
    // A large jump along a continuous path, near a singularity, is not a
    // switch; every listed switch is proven below, and the thesis's three
    // band changes (24, 0.33 rad, under the bound; 37 and 47, joint 5 at its
    // limit) are all found.
    let checked = CHECKED_FRACTION * traj.max_jump;
    assert_eq!(traj.switches, vec![24, 37, 47]);
    let mut prev = Q0.to_vec();
    for (k, q) in traj.q.iter().enumerate() {
        assert!(model.within_limits(q, LIMIT_TOLERANCE));
        let (dp, dr) = goal_distance(&poses[k], &tool_pose(&model, q));
        assert!(dp <= 1e-5 && dr <= 1e-4);
        assert_eq!(
            (dp, dr),
            (traj.position_errors[k], traj.orientation_errors[k])
        );
        assert_eq!(traj.jumps[k], largest_jump(q, &prev));
        prev.clone_from(q);
    }
    // Waypoints a few cm apart: most steps move every joint by little.
    let mut sorted = traj.jumps.clone();
    sorted.sort_by(f64::total_cmp);
    assert!(sorted[25] < 0.2, "median jump {}", sorted[25]);
    assert_eq!(traj.switch_reasons.len(), traj.switches.len());
    let wam = Wam::new(&model).unwrap();
    let (sub, samples) = (WAM_CONTINUITY_SUB_POSES, WAM_CONTINUITY_SAMPLES);
    for (k, goal) in poses.iter().enumerate().skip(1) {
        let Goal::Pose(pose) = *goal else {
            unreachable!()
        };
        let prev = &traj.q[k - 1];
        if let Some(i) = traj.switches.iter().position(|&s| s == k) {
            // Listed: the check confirms that no continuous path exists.
            let check = wam.continuity(prev, &pose, sub, samples).unwrap();
            let Continuity::Vanishes { fraction, .. } = check else {
                panic!("switch at {k} but a continuous path exists");
            };
            assert_eq!(
                traj.switch_reasons[i],
                SwitchReason::NoContinuousPath { fraction }
            );
        } else if traj.jumps[k] > checked {
            // Unlisted and large: a continuous path within limits (fast
            // self-motion), confirmed by the check.
            let joined = wam.continuous_between(prev, &traj.q[k], sub, samples);
            assert!(joined.unwrap(), "jump {} at {k}", traj.jumps[k]);
        }
    }
}

#[test]
fn other_methods_follow_the_same_api() {
    let model = robots::wam();
    let poses = thesis_trajectory();
    let traj = solve_trajectory(
        &model,
        &poses,
        &Q0,
        "smooth",
        &Options::default(),
        Some(1.0),
    )
    .unwrap();
    assert_eq!(traj.q.len(), poses.len());
    assert_eq!(traj.max_jump, 1.0);
    // Without continuation (not `auto`), every jump above the bound is
    // flagged, and a smaller one above the checked fraction when it changes
    // band; on the WAM, checked whenever the previous configuration is
    // within limits.
    for (k, &j) in traj.jumps.iter().enumerate() {
        if j > 1.0 {
            assert!(traj.switches.contains(&k), "{k}: {j}");
        } else if traj.switches.contains(&k) {
            assert!(j > CHECKED_FRACTION, "{k}: {j}");
        }
    }
    for (&k, reason) in traj.switches.iter().zip(&traj.switch_reasons) {
        // Solved from the last reached configuration; after a waypoint not
        // reached, once and unchecked (no segment leads to it).
        let prev = (0..k)
            .rev()
            .find(|&i| traj.converged[i])
            .map_or(Q0.to_vec(), |i| traj.q[i].clone());
        assert_eq!(traj.jumps[k], largest_jump(&traj.q[k], &prev));
        let after_gap = k > 0 && !traj.converged[k - 1];
        let checked = !after_gap && model.within_limits(&prev, LIMIT_TOLERANCE);
        assert_eq!(
            checked,
            *reason != SwitchReason::Unchecked,
            "{k}: {reason:?}"
        );
        if checked {
            let Goal::Pose(pose) = poses[k] else {
                unreachable!()
            };
            let check = Wam::new(&model)
                .unwrap()
                .continuity(
                    &prev,
                    &pose,
                    WAM_CONTINUITY_SUB_POSES,
                    WAM_CONTINUITY_SAMPLES,
                )
                .unwrap();
            assert_eq!(check.is_path(), *reason == SwitchReason::Avoidable);
        }
    }
}

#[test]
fn a_jump_that_no_continuous_solution_avoids_is_flagged() {
    let model = robots::panda();
    let a = tool_pose(&model, &model.middle());
    let mut q_far = model.middle();
    q_far[0] += 2.0;
    q_far[3] = -0.3;
    let b = tool_pose(&model, &q_far);
    let poses = [Goal::Pose(a), Goal::Pose(b)];
    let traj = solve_trajectory(
        &model,
        &poses,
        &model.middle(),
        "auto",
        &Options::default(),
        Some(0.05),
    )
    .unwrap();
    assert!(traj.converged.iter().all(|&c| c));
    assert_eq!(traj.switches, vec![1]);
    assert!(traj.jumps[1] > 0.05);
    // No analytic check for the Panda.
    assert_eq!(traj.switch_reasons, vec![SwitchReason::Unchecked]);
}

/// Issue 25 item 5: a waypoint out of reach costs its failed solve, and
/// the waypoint after it is solved from the last reached configuration
/// (the answer of one `solve` seeded there), not from the failed attempt,
/// and not tracked along a segment from the attempt's pose.
#[test]
fn the_waypoint_after_one_out_of_reach_starts_from_the_last_reached() {
    let model = robots::wam();
    let q0 = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];
    let t0 = tool_pose(&model, &q0);
    let moved = |x, y, z| Goal::Pose(translation(x, y, z) * t0);
    let poses = [
        moved(0.0, 0.0, 0.0),
        moved(3.0, 0.0, 0.0),
        moved(3.0, 1.0, 0.0),
        moved(0.0, 0.0, -0.02),
    ];
    let traj = solve_trajectory(&model, &poses, &q0, "auto", &Options::default(), None).unwrap();
    assert_eq!(traj.converged, vec![true, false, false, true]);
    assert_eq!(traj.switches[..2], [1, 2]);
    for k in 1..4 {
        assert_eq!(traj.jumps[k], largest_jump(&traj.q[k], &traj.q[0]));
    }
    // Solved once from the last reached configuration: a seeded `auto` solve.
    let params = vec![("centring".into(), 0.1.into())];
    let once = smoothik::solve::solve(
        &model,
        &poses[3],
        "auto",
        &traj.q[0],
        &Options {
            params,
            ..Options::default()
        },
    )
    .unwrap();
    assert_eq!(traj.q[3], once.q);
    let (dp, dr) = goal_distance(&poses[3], &tool_pose(&model, &traj.q[3]));
    assert!(dp <= 1e-5 && dr <= 1e-4);
}

#[test]
fn bad_trajectories_are_errors() {
    let model = robots::wam();
    let poses = [Goal::Pose(translation(0.3, 0.0, 0.5))];
    let opts = Options::default();
    for bound in [0.0, -1.0, f64::NAN] {
        let r = solve_trajectory(&model, &poses, &Q0, "auto", &opts, Some(bound));
        assert!(matches!(r, Err(Error::ParameterOutOfRange { .. })));
    }
    let r = solve_trajectory(&model, &poses, &Q0[..3], "auto", &opts, None);
    assert!(matches!(r, Err(Error::WrongLength { .. })));
    let r = solve_trajectory(&model, &poses, &Q0, "unknown", &opts, None);
    assert!(matches!(r, Err(Error::UnknownMethod { .. })));
}
