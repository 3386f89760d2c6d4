//! The thesis's WAM trajectory (section 6.2): the fewest reconfigurations
//! any within-limits path from the start needs is 0, shown by a path whose
//! every link is re-solved densely; path mode makes 0 too, moving along a
//! waypoint's self-motion where its piece ends (and 1 with `self_motion`
//! off, its steps then following the Cartesian segments only); the greedy
//! `auto` makes more. And a break every path needs is confirmed at four times the
//! resolution.

mod path_common;

use path_common::{dense_continuous, held_densely};
use smoothik::analytic::{Cost, Resolution, Wam, NEVER};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Transform};
use smoothik::path::minimum::fewest_reconfigurations;
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::Options;

/// `x(t) = x0 + (-0.05 t, 0.2 t cos 4 pi t, 0.1 sin 4 pi t)`, 50 waypoints,
/// the orientation of the start `(0, 0, 0, 2.2, 0, 0, 0)`.
fn thesis_trajectory() -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    let wam = robots::wam();
    let q0 = vec![0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0];
    let p0 = tool_pose(&wam, &q0);
    let pi = std::f64::consts::PI;
    let goals = (0..50)
        .map(|i| {
            let t = i as f64 / 49.0;
            let d = nalgebra::Vector3::new(
                -0.05 * t,
                0.2 * t * (4.0 * pi * t).cos(),
                0.1 * (4.0 * pi * t).sin(),
            );
            Goal::Pose(Transform::from_parts(
                (p0.translation.vector + d).into(),
                p0.rotation,
            ))
        })
        .collect();
    (wam, q0, goals)
}

#[test]
fn the_wam_trajectory_needs_no_reconfiguration_and_path_mode_makes_none() {
    let (wam, q0, goals) = thesis_trajectory();
    let o = Options::default();
    let p = PathOptions {
        prove_minimum: true,
        ..PathOptions::default()
    };
    let r = solve_path(&wam, &goals, Some(&q0), &o, &p).unwrap();
    let minimum = r.minimum_reconfigurations.expect("the WAM has a family");
    // The answer to the thesis's question (0 where the greedy has 3?):
    // yes, 0, once every piece of the solution set the start reaches is
    // followed (the band holding the piece path mode follows vanishes
    // between waypoints 23 and 24; another piece reached earlier goes on).
    assert_eq!(minimum, 0);
    assert!(r.reconfigurations.is_empty(), "{:?}", r.reconfigurations);
    assert!(r.reached.iter().all(|&x| x));
    assert!(r.steps.iter().any(|s| s.self_motion), "a pose is held");
    // Every step reported continuous is confirmed by dense re-solving, but
    // those of the first segment: the start is doubly singular (q2 = q6 =
    // 0), and leaving it the arm slides along the singular self-motion of
    // the start pose (q1 against q3, q5 against q7, the tool within the
    // precision all along), where re-solving from the joint interpolation
    // lands up to 0.08 rad away on that continuum.
    for (i, step) in r.steps.iter().enumerate() {
        assert!(step.continuous, "row {i}");
        if r.source[i] > 1.0 {
            let qa = if i == 0 { &q0 } else { &r.q[i - 1] };
            let goal = Goal::Pose(tool_pose(&wam, &r.q[i]));
            assert!(
                dense_continuous(&wam, qa, &r.q[i], &goal, 16, 0.05),
                "row {i}"
            );
        }
        if step.self_motion {
            held_densely(&wam, &r.q[i - 1], &r.q[i], &goals[r.source[i] as usize], &p);
        }
    }
    // Without self-motion, path mode's steps follow the Cartesian segments
    // only: 1 reconfiguration, where the band of its piece vanishes.
    let off = PathOptions {
        self_motion: false,
        ..PathOptions::default()
    };
    let r1 = solve_path(&wam, &goals, Some(&q0), &o, &off).unwrap();
    assert_eq!(r1.reconfigurations.len(), 1);
    assert_eq!(r1.reconfigurations[0].waypoint, 24);
    assert!(!r1.reconfigurations[0].self_motion);
    assert!(r1.steps.iter().all(|s| !s.self_motion));
    let greedy = solve_trajectory(&wam, &goals, &q0, "auto", &o, None).unwrap();
    assert!(
        greedy.switches.len() >= r.reconfigurations.len(),
        "{:?}",
        greedy.switches
    );
}

/// The minimum's 0-break path, built link by link from the continuity
/// graph (`Wam::graph_path` between consecutive waypoints' followed
/// configurations), re-solved densely link by link (16 sub-steps, 0.02 rad):
/// a continuous within-limits motion through all 50 waypoints that holds
/// some poses while it moves along their self-motion (which path mode's
/// steps do not do).
#[test]
fn the_zero_break_path_is_confirmed_link_by_link() {
    let (wam, q0, goals) = thesis_trajectory();
    let family = smoothik::analytic::closed_form_for(&wam).unwrap();
    let resolution = Resolution {
        sub_poses: 20,
        samples: 360,
    };
    let m = fewest_reconfigurations(family.as_ref(), &goals, Some(&q0), 360, resolution, NEVER)
        .unwrap()
        .unwrap();
    assert_eq!((m.breaks, m.pieces.clone()), (0, vec![(0, 49)]));
    assert!(m.confirmed.is_empty());
    let arm = Wam::new(&wam).unwrap();
    let (mut links, mut held, mut unconfirmed) = (0, 0, Vec::new());
    let mut prev = q0.clone();
    for (k, q) in m.path.iter().enumerate() {
        let Goal::Pose(end) = goals[k] else {
            unreachable!("pose goals")
        };
        assert!(wam.within_limits(q, 1e-9));
        let target: [f64; 7] = q.as_slice().try_into().unwrap();
        let mut nodes = arm
            .graph_path(
                &prev,
                &end,
                &target,
                resolution.sub_poses,
                resolution.samples,
            )
            .unwrap()
            .expect("each followed configuration is reached from the one before");
        // The graph starts at the samples around the start: the link to
        // them is checked too.
        let from: [f64; 7] = prev.as_slice().try_into().unwrap();
        nodes.insert(0, (0, from));
        for pair in nodes.windows(2) {
            let ((ia, a), (ib, b)) = (pair[0], pair[1]);
            links += 1;
            held += usize::from(ia == ib);
            if !dense_continuous(&wam, &a, &b, &Goal::Pose(tool_pose(&wam, &b)), 16, 0.02) {
                unconfirmed.push((k, ia));
            }
        }
        prev = q.clone();
    }
    // Only the first link off the doubly singular start, leaving waypoint
    // 0 for 1 (see above).
    assert_eq!(
        unconfirmed,
        vec![(1, 0)],
        "{links} links, {held} along a self-motion"
    );
    assert!(held > 0, "some poses are held");
}

/// A segment that takes the elbow past its limit: every path needs a
/// break, confirmed at four times the base resolution.
#[test]
fn a_break_every_path_needs_is_confirmed_at_four_times_the_resolution() {
    let wam = robots::wam();
    let start = [0.3, 0.6, 0.2, -0.8, 0.4, 0.5, 1.2];
    let mut far = start;
    far[3] = -1.0;
    let poses = smoothik::analytic::wam::continuity::segment_poses(
        &tool_pose(&wam, &start),
        &tool_pose(&wam, &far),
        9,
    );
    let goals: Vec<Goal> = poses.into_iter().map(Goal::Pose).collect();
    let family = smoothik::analytic::closed_form_for(&wam).unwrap();
    let base = Resolution {
        sub_poses: 10,
        samples: 180,
    };
    let m = fewest_reconfigurations(family.as_ref(), &goals, Some(&start), 180, base, NEVER)
        .unwrap()
        .unwrap();
    assert_eq!(m.breaks, 1, "{m:?}");
    assert_eq!(m.confirmed.len(), 1);
    let (at, finest) = m.confirmed[0];
    assert_eq!(m.pieces[0], (0, at - 1));
    assert_eq!((finest.sub_poses, finest.samples), (40, 720));
    // Independently: the elbow of the start's band passes its limit at
    // `at`, no within-limits configuration there is joined to the start.
    let arm = Wam::new(&wam).unwrap();
    let Goal::Pose(end) = goals[at] else {
        unreachable!("pose goals")
    };
    for s in arm.self_motion(&end, 36, &Cost::JointCentring).unwrap() {
        if s.within_limits {
            assert!(!arm
                .continuous_between(&start, &s.q, 4 * at * base.sub_poses, 720)
                .unwrap());
        }
    }
}
