//! Collision-free IK (`solve::collision`, `auto`'s damper and filtered
//! closed forms): every converged answer is collision-free by an exact
//! proxy oracle independent of the checker (parry3d-f64's point
//! projections, `collision_oracle`), on random scenes of boxes, cylinders,
//! spheres and a floor around every built-in arm; the closed-form filter
//! keeps exactly the branches the oracle calls free; a start in collision
//! moves out; a goal inside an obstacle ends as `collision`; batches are
//! deterministic at any thread count and honour per-row bases.

mod collision_oracle;
mod solve_collision_support;

use solve_collision_support::{goal_at, options_with, oracle_distance, pose, random_scene};

use proptest::prelude::*;
use smoothik::analytic::{closed_form_for, SeedSet};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Scene, Shape};
use smoothik::kinematics::fk::{fk_frames, tool_pose};
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{solve_batch, solve_batch_on, Seeds};
use smoothik::solve::{solve, CollisionCheck, Options, Status};
use smoothik::Transform;

/// Every converged answer is free by the oracle, its reported distance is
/// the oracle's (to 1e-7, less the margin), and a `collision` answer
/// collides; over random scenes around one built-in arm.
fn answers_are_free_by_the_oracle(name: &str, seed: u64, margin: f64) {
    let model = robots::load(name).unwrap();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let scene = random_scene(&model, &collision, seed, 6);
    let check = CollisionCheck::build(&model, &collision, Some(&scene), true, margin)
        .unwrap()
        .unwrap();
    let options = options_with(check);
    let mut rng = SplitMix64::new(seed ^ 0x5eed);
    let mut q = vec![0.0; model.dof()];
    let mid = model.middle();
    for _ in 0..3 {
        rng.configuration(&model, &mut q);
        let goal = goal_at(&model, &q);
        let res = solve(&model, &goal, "auto", &mid, &options).unwrap();
        let d = res.distance.expect("checked");
        let exact = oracle_distance(&model, &collision, &scene, true, model.base(), &res.q, 0.2);
        if res.converged {
            assert!(
                exact >= margin - 1e-9,
                "{name} seed {seed}: converged at oracle distance {exact} (margin {margin})"
            );
            assert!(d >= 0.0, "{name} seed {seed}: distance {d}");
            assert!(res.within_limits, "{name} seed {seed}");
        }
        if exact < 0.2 {
            assert!(
                (d - (exact - margin)).abs() < 1e-7,
                "{name} seed {seed}: reported {d}, oracle {exact} - {margin}"
            );
        }
        if res.status == Status::Collision {
            assert!(
                d < 0.0 && exact < margin + 1e-9,
                "{name} seed {seed}: {d} {exact}"
            );
            assert!(res.position_error <= 1e-5 && res.orientation_error <= 1e-4);
        }
        let start = oracle_distance(&model, &collision, &scene, true, model.base(), &mid, 0.2);
        let reported = res.start_distance.expect("checked");
        assert!(
            (start >= 0.2 && reported >= 0.2 - margin - 1e-9)
                || (reported - (start - margin)).abs() < 1e-7,
            "{name} seed {seed}: start {reported} vs {start}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn converged_answers_are_collision_free_on_every_arm(
        robot in 0usize..9,
        seed in any::<u64>(),
        padded in any::<bool>(),
    ) {
        let name = robots::names()[robot];
        answers_are_free_by_the_oracle(name, seed, if padded { 0.01 } else { 0.0 });
    }
}

/// The closed-form filter keeps every free branch: on the 6R arms, the
/// number of within-limits solutions the oracle calls free equals the
/// number `auto` can choose from, and `auto` answers with the nearest free
/// one (or `collision` when there is none and the pose is not singular).
#[test]
fn closed_form_filter_keeps_exactly_the_free_branches() {
    let mut checked = 0;
    // The UR5's fitted proxies overlap (base_link with upper_arm_link) in
    // 1,999 of 2,000 random configurations, a pair its ACM keeps: its
    // self-collision would leave no free branch, so it is checked against
    // the world alone; the Puma 560 (52 of 2,000) with itself too.
    for (name, self_on) in [("ur5", false), ("puma560", true)] {
        let model = robots::load(name).unwrap();
        let collision = builtin_collision(&model).unwrap().unwrap();
        let family = closed_form_for(&model).unwrap();
        for seed in 0..40u64 {
            let scene = random_scene(&model, &collision, seed, 8);
            let check = CollisionCheck::build(&model, &collision, Some(&scene), self_on, 0.0)
                .unwrap()
                .unwrap();
            let mut rng = SplitMix64::new(seed);
            let mut q = vec![0.0; 6];
            rng.configuration(&model, &mut q);
            let Goal::Pose(goal) = goal_at(&model, &q) else {
                unreachable!()
            };
            let mid = model.middle();
            let mut set = SeedSet::default();
            let complete = family.within_limits_at(&goal, &mid, 0.0, &mut set).unwrap();
            let free: Vec<Vec<f64>> = set
                .as_slice()
                .iter()
                .map(|s| s[..6].to_vec())
                .filter(|s| {
                    oracle_distance(&model, &collision, &scene, self_on, model.base(), s, 0.1)
                        >= 0.0
                })
                .collect();
            let filtered = smoothik::solve::collision::free_solutions(
                &check,
                &mut Default::default(),
                set.as_slice().iter().map(|s| &s[..6]),
            );
            assert_eq!(filtered.len(), free.len(), "{name} seed {seed}");
            let res = solve(
                &model,
                &Goal::Pose(goal),
                "auto",
                &mid,
                &options_with(check),
            )
            .unwrap();
            if let Some(nearest) = free.first() {
                assert!(res.converged, "{name} seed {seed}: {:?}", res.status);
                assert_eq!(
                    res.iterations, 0,
                    "{name} seed {seed}: the closed form answers"
                );
                let gap: f64 = res.q.iter().zip(nearest).map(|(a, b)| (a - b).abs()).sum();
                assert!(
                    gap < 1e-9,
                    "{name} seed {seed}: not the nearest free branch"
                );
                checked += 1;
            } else if complete && !set.as_slice().is_empty() {
                assert_eq!(res.status, Status::Collision, "{name} seed {seed}");
            }
        }
    }
    assert!(checked >= 20, "only {checked} poses with a free branch");
}

/// A start in collision is reported (`start_distance < 0`) and the answer
/// is free: the Panda started through a box beside its elbow.
#[test]
fn a_start_in_collision_moves_out() {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = model.middle();
    let frames = fk_frames(&model, &q0).unwrap();
    // A box around the elbow (frame 4) of the start.
    let elbow = frames[4].translation.vector;
    let mut scene = Scene::new();
    let cube = Shape::Box {
        size: [0.12, 0.12, 0.12],
    };
    scene
        .add_shape("box", cube, pose(elbow.x, elbow.y, elbow.z, 0.0))
        .unwrap();
    let check = CollisionCheck::build(&model, &collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    let options = options_with(check);
    let mut rng = SplitMix64::new(4);
    let mut q = vec![0.0; 7];
    let mut solved = 0;
    for _ in 0..10 {
        rng.configuration(&model, &mut q);
        let goal = Goal::Pose(tool_pose(&model, &q));
        for method in ["auto", "dls"] {
            let res = solve(&model, &goal, method, &q0, &options).unwrap();
            assert!(
                res.start_distance.unwrap() < 0.0,
                "{method}: the start collides"
            );
            let exact =
                oracle_distance(&model, &collision, &scene, true, model.base(), &res.q, 0.2);
            if res.converged {
                assert!(exact >= -1e-9, "{method}: converged in collision: {exact}");
                solved += (method == "auto") as usize;
            }
        }
    }
    assert!(
        solved >= 8,
        "auto solved {solved} of 10 from a colliding start"
    );
}

/// The damper itself takes a colliding start out: one local solve (no
/// restarts, no closed form) toward a goal next to the start.
#[test]
fn the_damper_slides_a_colliding_start_out_along_the_self_motion() {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = model.middle();
    let frames = fk_frames(&model, &q0).unwrap();
    let elbow = frames[4].translation.vector;
    let mut scene = Scene::new();
    let ball = Shape::Sphere { radius: 0.03 };
    scene
        .add_shape("ball", ball, pose(elbow.x + 0.06, elbow.y, elbow.z, 0.0))
        .unwrap();
    // The world alone: the damper's sliding, not the fitted proxies'
    // self-overlaps (the Panda's link5-link7 in 24 % of random states).
    let check = CollisionCheck::build(&model, &collision, Some(&scene), false, 0.0)
        .unwrap()
        .unwrap();
    let options = Options {
        params: vec![("max_restarts".into(), 0.0.into())],
        max_iter: 200,
        ..options_with(check)
    };
    let goal = Goal::Pose(tool_pose(&model, &q0));
    let mut long = options.clone();
    long.params.push(("local_iter".into(), 200.0.into()));
    let res = solve(&model, &goal, "auto", &q0, &long).unwrap();
    assert!(res.start_distance.unwrap() < 0.0);
    assert!(res.converged, "{:?} {:?}", res.status, res.distance);
    assert!(res.iterations > 0, "moved by the local step");
    let exact = oracle_distance(&model, &collision, &scene, false, model.base(), &res.q, 0.2);
    assert!(exact >= 0.0, "{exact}");
}

/// A goal inside an obstacle: status `collision`, the goal met, the
/// distance negative; within the usual budget (no hang).
#[test]
fn a_goal_inside_an_obstacle_ends_as_collision() {
    for name in ["panda", "ur5", "planar4r"] {
        let model = robots::load(name).unwrap();
        let collision = builtin_collision(&model).unwrap().unwrap();
        let mut rng = SplitMix64::new(9);
        let mut q = vec![0.0; model.dof()];
        let mut seen = 0;
        for _ in 0..6 {
            rng.configuration(&model, &mut q);
            let goal = goal_at(&model, &q);
            let tip = tool_pose(&model, &q).translation.vector;
            let mut scene = Scene::new();
            let ball = Shape::Sphere { radius: 0.08 };
            scene
                .add_shape("ball", ball, pose(tip.x, tip.y, tip.z, 0.0))
                .unwrap();
            let check = CollisionCheck::build(&model, &collision, Some(&scene), false, 0.0)
                .unwrap()
                .unwrap();
            let res = solve(&model, &goal, "auto", &model.middle(), &options_with(check)).unwrap();
            assert!(!res.converged, "{name}: converged inside the ball");
            if res.status == Status::Collision {
                assert!(res.distance.unwrap() < 0.0);
                seen += 1;
            }
        }
        assert!(seen >= 5, "{name}: {seen} of 6 reported as collision");
    }
}

/// Batches with a scene: the same answers at 1, 2 and 3 threads (bits),
/// equal to single solves; per-row bases equal models built at those bases.
#[test]
fn batches_are_deterministic_and_honour_per_row_bases() {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let scene = random_scene(&model, &collision, 5, 8);
    let check = CollisionCheck::build(&model, &collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    let options = options_with(check.clone());
    let mut rng = SplitMix64::new(21);
    let goals = rng.pose_goals(&model, 24);
    let mid = model.middle();
    let bits = |r: &[smoothik::solve::IkResult]| -> Vec<Vec<u64>> {
        r.iter()
            .map(|x| x.q.iter().map(|v| v.to_bits()).collect())
            .collect()
    };
    let one = solve_batch(&model, &goals, Seeds::One(&mid), "auto", &options, Some(1)).unwrap();
    for threads in [2, 3] {
        let other = solve_batch(
            &model,
            &goals,
            Seeds::One(&mid),
            "auto",
            &options,
            Some(threads),
        )
        .unwrap();
        assert_eq!(bits(&one), bits(&other), "{threads} threads");
    }
    for (goal, r) in goals.iter().zip(&one) {
        let single = solve(&model, goal, "auto", &mid, &options).unwrap();
        assert_eq!(bits(&[single]), bits(std::slice::from_ref(r)));
    }
    // Per-row bases: the robot moved; the scene stays in the world.
    let bases: Vec<Transform> = (0..goals.len())
        .map(|i| {
            pose(
                0.1 * (i % 3) as f64,
                -0.05 * (i % 4) as f64,
                0.02 * i as f64,
                0.2 * i as f64,
            )
        })
        .collect();
    let moved_goals: Vec<Goal> = goals
        .iter()
        .zip(&bases)
        .map(|(g, b)| match g {
            Goal::Pose(t) => Goal::Pose(b * t),
            _ => unreachable!(),
        })
        .collect();
    let based = solve_batch_on(
        &model,
        &moved_goals,
        Seeds::One(&mid),
        &bases,
        "auto",
        &options,
        Some(2),
    )
    .unwrap();
    let based3 = solve_batch_on(
        &model,
        &moved_goals,
        Seeds::One(&mid),
        &bases,
        "auto",
        &options,
        Some(3),
    )
    .unwrap();
    assert_eq!(bits(&based), bits(&based3));
    for ((r, b), g) in based.iter().zip(&bases).zip(&moved_goals) {
        let at = model.with_base(*b);
        let Goal::Pose(target) = g else {
            unreachable!()
        };
        let reached = tool_pose(&at, &r.q);
        if r.converged {
            assert!((reached.translation.vector - target.translation.vector).norm() < 1e-5);
            let exact = oracle_distance(&model, &collision, &scene, true, b, &r.q, 0.2);
            assert!(exact >= -1e-9, "free at its base: {exact}");
        }
    }
}

/// Self-collision off with a scene checks the world alone; no scene and
/// self-collision off checks nothing.
#[test]
fn self_collision_off_checks_the_world_alone() {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let scene = random_scene(&model, &collision, 2, 4);
    assert!(CollisionCheck::build(&model, &collision, None, false, 0.0)
        .unwrap()
        .is_none());
    let world = CollisionCheck::build(&model, &collision, Some(&scene), false, 0.0)
        .unwrap()
        .unwrap();
    assert_eq!(world.checker().n_self_pairs(), 0);
    let both = CollisionCheck::build(&model, &collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    assert!(both.checker().n_self_pairs() > 0);
    let mut scratch = smoothik::solve::CollisionScratch::new();
    let mut rng = SplitMix64::new(8);
    let mut q = vec![0.0; 7];
    for _ in 0..200 {
        rng.configuration(&model, &mut q);
        let d = world.distance(scratch.workspace(&world), &q);
        let exact = oracle_distance(&model, &collision, &scene, false, model.base(), &q, 0.3);
        if exact < 0.3 {
            assert!((d - exact).abs() < 1e-7, "{d} {exact}");
        }
    }
}

/// A margin that is not finite is refused; the thesis methods are judged.
#[test]
fn bad_margins_are_refused_and_every_method_is_judged() {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    for m in [f64::NAN, f64::INFINITY] {
        let err = CollisionCheck::build(&model, &collision, None, true, m).unwrap_err();
        assert!(
            matches!(err, smoothik::Error::ParameterOutOfRange { .. }),
            "{err}"
        );
    }
    let check = CollisionCheck::build(&model, &collision, None, true, 0.0)
        .unwrap()
        .unwrap();
    let goal = Goal::Pose(tool_pose(&model, &model.middle()));
    for method in ["smooth", "dls", "analytic", "panda_analytic"] {
        let res = solve(
            &model,
            &goal,
            method,
            &model.middle(),
            &options_with(check.clone()),
        )
        .unwrap();
        assert!(
            res.distance.is_some() && res.start_distance.is_some(),
            "{method}"
        );
    }
    // A check compiled for another robot.
    let other = robots::iiwa14();
    let err = solve(&other, &goal, "auto", &other.middle(), &options_with(check)).unwrap_err();
    assert!(
        matches!(err, smoothik::Error::CollisionModelMismatch { .. }),
        "{err}"
    );
}
