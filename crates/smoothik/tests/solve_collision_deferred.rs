//! Collision-free IK with deferred distances (`CollisionCheck::deferred`)
//! and `auto`'s dense sweep of the 7R free parameter: a deferred check
//! gives the same answers as a measuring one, with the distances left to
//! the caller (and equal to the measuring check's once measured); every
//! goal whose own configuration is free by the proxies is solved
//! collision-free, narrow free bands of the free parameter included;
//! a batch with a deferred check equals the single solves, on two threads,
//! one (the calling thread) and for a batch of one.

#[path = "../benches/common/ik_scene.rs"]
mod ik_scene;

use smoothik::collision::robots::builtin_collision;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{solve_batch, Seeds};
use smoothik::solve::{solve, CollisionCheck, Options, Status};
use smoothik::Model;

/// The robot's self-and-scene check in the clutter scene.
fn check_of(model: &Model) -> CollisionCheck {
    let collision = builtin_collision(model).unwrap().unwrap();
    let links = collision.links();
    let scene = ik_scene::ik_scene(model, [&links[0].name, &links[1].name], true);
    CollisionCheck::build(model, &collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap()
}

/// `n` goals from configurations `check` finds free (`free`) or colliding.
fn goals(model: &Model, check: &CollisionCheck, n: usize, free: bool, seed: u64) -> Vec<Goal> {
    let mut rng = SplitMix64::new(seed);
    let mut ws = check.checker().workspace();
    let mut q = vec![0.0; model.dof()];
    let mut out = Vec::new();
    while out.len() < n {
        rng.configuration(model, &mut q);
        if check.collides(&mut ws, &q) != free {
            out.push(Goal::Pose(tool_pose(model, &q)));
        }
    }
    out
}

fn with(check: CollisionCheck) -> Options {
    Options {
        collision: Some(check),
        ..Options::default()
    }
}

#[test]
fn a_deferred_check_gives_the_same_answers_and_leaves_the_distances() {
    for name in ["ur5", "panda", "iiwa14"] {
        let model = robots::load(name).unwrap();
        let check = check_of(&model);
        let mut ws = check.checker().workspace();
        let q0 = model.middle();
        // Free goals (answered in closed form) and colliding ones (some
        // free elsewhere, some met only in collision: the search's paths).
        let mut all = goals(&model, &check, 24, true, 1);
        all.extend(goals(&model, &check, 8, false, 2));
        let (mut statuses, mut collided) = (0, 0);
        for goal in &all {
            let measured = solve(&model, goal, "auto", &q0, &with(check.clone())).unwrap();
            let deferred = solve(&model, goal, "auto", &q0, &with(check.deferred())).unwrap();
            assert_eq!(measured.q, deferred.q, "{name}");
            assert_eq!(measured.status, deferred.status, "{name}");
            assert_eq!(deferred.start_distance, None, "{name}");
            // Only a colliding answer carries the distance that ranked it.
            if deferred.status == Status::Converged {
                assert_eq!(deferred.distance, None, "{name}");
            }
            let d = check.result_distance(&mut ws, &deferred.q);
            assert_eq!(measured.distance, Some(d), "{name}");
            assert_eq!(measured.start_distance, Some(check.distance(&mut ws, &q0)));
            assert_eq!(deferred.converged, d >= 0.0 && measured.converged, "{name}");
            statuses += 1;
            collided += usize::from(measured.status == Status::Collision);
        }
        assert_eq!(statuses, all.len());
        assert!(collided < all.len(), "{name}: every goal collided");
    }
}

#[test]
fn every_goal_free_by_the_proxies_is_solved_free() {
    // 400 free goals per 7R arm: the seeded bed of
    // examples/collision_ik_profile.rs met one Panda goal in 1,000 whose
    // coarse sweep found every branch colliding (a narrow free band of
    // `q7`); the dense sweep answers it in closed form.
    for name in ["panda", "iiwa14"] {
        let model = robots::load(name).unwrap();
        let check = check_of(&model);
        let mut ws = check.checker().workspace();
        let q0 = model.middle();
        let all = goals(&model, &check, 400, true, 3);
        let options = with(check.deferred());
        let results = solve_batch(&model, &all, Seeds::One(&q0), "auto", &options, Some(2));
        // One thread and batches of one run on the calling thread: the same answers.
        let one = solve_batch(&model, &all, Seeds::One(&q0), "auto", &options, Some(1));
        let results = results.unwrap();
        assert_eq!(results, one.unwrap(), "{name}");
        let first = solve_batch(&model, &all[..1], Seeds::One(&q0), "auto", &options, None);
        assert_eq!(first.unwrap()[0], results[0], "{name}");
        for (goal, r) in all.iter().zip(results) {
            assert!(r.converged, "{name}: {:?}", r.status);
            assert!(!check.collides(&mut ws, &r.q), "{name}");
            let single = solve(&model, goal, "auto", &q0, &options).unwrap();
            assert_eq!(
                single.q, r.q,
                "{name}: the batch row equals the single solve"
            );
        }
    }
}
