//! The collision limit comes to rest (issue 29, item 4, the defects seen
//! after it landed): over a sweep of gains (0.5 to 20 m/s) and ticks (2 to
//! 20 ms) the arm pulled behind a wall never crosses the margin and rests
//! at it without chatter (one row per proxy pair: a row on a link pair's
//! nearest proxies alone alternated between two spheres of the hand); a
//! pair that starts inside the margin moves out to it and stops, also a
//! self pair that cannot reach the margin; an obstacle moved toward the
//! arm with `Controller::move_object` is retreated from with the distance
//! `>= 0` on every tick; `set_scene` replaces the obstacles in place.

mod control_collision_common;

use control_collision_common::*;
use nalgebra::Vector3;
use smoothik::collision::{Checker, PairEnd, Scene, Shape};
use smoothik::control::collision_limit::CollisionLimit;
use smoothik::control::{ControlOptions, Controller, Limit, ObjectVelocity, Task};
use smoothik::{kinematics, Error};

/// Sign changes of joint speeds (each moving by more than 1e-6 rad/s) between consecutive ticks.
fn reversals(dqs: &[Vec<f64>]) -> usize {
    dqs.windows(2)
        .map(|w| {
            (0..w[0].len())
                .filter(|&i| w[0][i] * w[1][i] < 0.0 && (w[1][i] - w[0][i]).abs() > 1e-6)
                .count()
        })
        .sum()
}

fn span(values: &[f64]) -> f64 {
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    hi - lo
}

#[test]
fn the_arm_rests_at_the_wall_for_every_gain_and_tick() {
    let (model, collision) = panda();
    let (scene, target) = behind_wall(&model);
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let mut cases = Vec::new();
    for gain in [0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
        for (dt, margin, acceleration) in [
            (0.01, 0.0, None),
            (0.01, 0.005, Some(5.0)),
            (0.002, 0.0, Some(5.0)),
            (0.02, 0.005, None),
        ] {
            cases.push((gain, dt, margin, acceleration));
        }
    }
    for (gain, dt, margin, acceleration) in cases {
        let mut limit = CollisionLimit::new(collision.clone(), Some(scene.clone()));
        (limit.margin, limit.gain) = (margin, gain);
        let mut ctl = controller(&model, limit, target, acceleration);
        // 4 s of stream (the arm meets the wall within 1 s), then the 200 ticks judged.
        let ticks = (4.0 / dt) as usize + 200;
        let (ds, walls, dqs) = stream_dt(&mut ctl, &checker, &READY, ticks, dt);
        let case = format!("gain {gain}, dt {dt}, margin {margin}, acceleration {acceleration:?}");
        let lowest = walls.iter().copied().fold(f64::INFINITY, f64::min);
        let all = ds.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(lowest >= margin - 1e-8, "{case}: to the wall {lowest}");
        assert!(all >= 0.0, "{case}: least distance {all}");
        let tail = &walls[walls.len() - 200..];
        assert!(
            tail[tail.len() - 1] < margin + 1e-3,
            "{case}: rests {} m from the wall",
            tail[tail.len() - 1]
        );
        // At rest: the distance still within 10 µm, joint speeds that creep
        // (the frame task pulls along the wall, below 0.1 rad/s) without
        // reversing.
        let flips = reversals(&dqs[dqs.len() - 200..]);
        let speed = dqs[dqs.len() - 200..]
            .iter()
            .map(|v| norm(v))
            .fold(0.0, f64::max);
        assert!(span(tail) < 1e-5, "{case}: distance moves {}", span(tail));
        assert!(flips <= 10, "{case}: {flips} speed reversals in 200 ticks");
        assert!(speed < 0.1, "{case}: speed {speed}");
        println!(
            "{case}: least {lowest:.2e}, last 200 ticks: distance span {:.1e}, {flips} \
             reversals, speed {speed:.1e}",
            span(tail)
        );
    }
}

/// The proxies' least distance of the pair `(a, b)` of link names at `q`.
fn pair_distance(checker: &Checker, q: &[f64], a: &str, b: &str) -> f64 {
    let mut ws = checker.workspace();
    let mut pairs = Vec::new();
    checker.contacts(&mut ws, q, 10.0, &mut pairs).unwrap();
    pairs
        .iter()
        .filter(|p| {
            let (x, y) = (checker.name(PairEnd::Link(p.link)), checker.name(p.other));
            (x, y) == (a, b) || (x, y) == (b, a)
        })
        .map(|p| p.contact.distance)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_pair_inside_the_margin_moves_out_to_it_and_stops() {
    let (model, collision) = panda();
    // The arm 1.5 cm from a wall, a 3 cm margin; the tool held where it
    // is. The self pair link5/link7 (7.0 mm apart at the ready pose) is
    // allowed here: it is the second case below.
    let mut scene = wall_ahead(&model, &READY, 0.075, 0.04);
    scene.set_allowed("panda_link5", "panda_link7", true);
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let hold = kinematics::fk(&model, &READY).unwrap();
    let margin = 0.03;
    for (gain, acceleration) in [(0.5, None), (5.0, None), (20.0, Some(5.0))] {
        let mut limit = CollisionLimit::new(collision.clone(), Some(scene.clone()));
        (limit.margin, limit.influence, limit.gain) = (margin, 0.06, gain);
        let mut ctl = controller(&model, limit, hold, acceleration);
        let (_, walls, dqs) = stream(&mut ctl, &checker, &READY, 600);
        let case = format!("gain {gain}, acceleration {acceleration:?}");
        assert!(
            walls[0] > 0.0 && walls[0] < margin - 0.01,
            "{case}: start {}",
            walls[0]
        );
        // Out without falling back, up to the margin (then held there to 10 nm).
        for w in walls.windows(2) {
            assert!(
                w[1] >= w[0].min(margin) - 1e-8,
                "{case}: fell {} -> {}",
                w[0],
                w[1]
            );
        }
        let last = *walls.last().unwrap();
        assert!((last - margin).abs() < 1e-4, "{case}: ends at {last}");
        let speed = dqs[dqs.len() - 100..]
            .iter()
            .map(|v| norm(v))
            .fold(0.0, f64::max);
        assert!(speed < 5e-3, "{case}: still moving at {speed} rad/s");
        println!(
            "{case}: {:.4} -> {last:.6}, tail speed {speed:.1e}",
            walls[0]
        );
    }
    // A self pair that cannot reach the margin: link5 and link7 of the
    // ready pose, 7.0 mm apart, under a 1 cm margin: it separates as far as
    // it can (a gradient ascent, joint speeds falling with the gradient)
    // and rests there within 25 s (it kept moving at 0.5-3.7 rad/s before).
    let self_only = Checker::new(&model, &collision, None).unwrap();
    let mut limit = CollisionLimit::new(collision.clone(), None);
    limit.margin = 0.01;
    let mut ctl = controller(&model, limit, hold, None);
    let mut q = READY.to_vec();
    let start = pair_distance(&self_only, &q, "panda_link5", "panda_link7");
    let mut speeds = Vec::new();
    let mut previous = start;
    for _ in 0..2500 {
        let dq = ctl.step(&q, DT).unwrap();
        q.iter_mut().zip(&dq).for_each(|(q, v)| *q += v * DT);
        let d = pair_distance(&self_only, &q, "panda_link5", "panda_link7");
        assert!(d >= previous - 1e-9, "the self pair fell {previous} -> {d}");
        previous = d;
        speeds.push(norm(&dq));
    }
    let tail = speeds[2400..].iter().copied().fold(0.0, f64::max);
    assert!(start < 0.01 && previous > start, "{start} -> {previous}");
    assert!(
        tail < 1e-3,
        "the self pair keeps the arm moving at {tail} rad/s"
    );
    println!("self pair: {start:.5} -> {previous:.5}, tail speed {tail:.1e}");
}

#[test]
fn the_arm_retreats_before_an_approaching_obstacle() {
    let (model, collision) = panda();
    let hold = kinematics::fk(&model, &READY).unwrap();
    let tool = hold.translation.vector;
    // A 10 cm box 15 cm ahead of the tool, coming at 5 cm/s for 4 s.
    let start = at(tool.x + 0.2, tool.y, tool.z);
    let mut scene = Scene::new();
    let cube = Shape::Box {
        size: [0.1, 0.1, 0.1],
    };
    scene.add_shape("box", cube, start).unwrap();
    let speed = Vector3::new(-0.05, 0.0, 0.0);
    for (margin, acceleration) in [(0.0, None), (0.0, Some(5.0)), (0.005, None)] {
        let mut limit = CollisionLimit::new(collision.clone(), Some(scene.clone()));
        limit.margin = margin;
        let mut ctl = controller(&model, limit, hold, acceleration);
        let mut q = READY.to_vec();
        let mut pose = start;
        let mut lowest = f64::INFINITY;
        for _ in 0..400 {
            let velocity = ObjectVelocity {
                linear: speed,
                angular: Vector3::zeros(),
            };
            ctl.move_object("box", pose, Some(velocity)).unwrap();
            let dq = ctl.step(&q, DT).unwrap();
            q.iter_mut().zip(&dq).for_each(|(q, v)| *q += v * DT);
            pose.translation.vector += speed * DT;
            // Checked against the box where it is after the tick.
            let mut moved = scene.clone();
            moved.move_object("box", pose).unwrap();
            let checker = Checker::new(&model, &collision, Some(&moved)).unwrap();
            let d = to_wall(&checker, &mut checker.workspace(), &q);
            assert!(d >= margin - 1e-6, "margin {margin}: {d} m");
            lowest = lowest.min(d);
        }
        let moved = kinematics::fk(&model, &q).unwrap().translation.vector - tool;
        assert!(moved.x < -0.03, "the tool retreated {moved:?}");
        println!("margin {margin}, {acceleration:?}: least {lowest:.2e}, tool moved {moved:?}");
    }
}

#[test]
fn set_scene_replaces_the_obstacles_in_place() {
    let (model, collision) = panda();
    let (scene, target) = behind_wall(&model);
    let mut ctl = controller(
        &model,
        CollisionLimit::new(collision.clone(), None),
        target,
        None,
    );
    assert!(ctl.scene().is_none());
    ctl.set_scene(Some(scene.clone())).unwrap();
    assert_eq!(ctl.scene(), Some(&scene));
    // The same stream as a controller built with the wall.
    let mut built = controller(
        &model,
        CollisionLimit::new(collision.clone(), Some(scene.clone())),
        target,
        None,
    );
    let mut q = READY.to_vec();
    for _ in 0..300 {
        let a = ctl.step(&q, DT).unwrap();
        assert_eq!(a, built.step(&q, DT).unwrap());
        q.iter_mut().zip(&a).for_each(|(q, v)| *q += v * DT);
    }
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    assert!(to_wall(&checker, &mut checker.workspace(), &q) < 0.01);
    // Errors: an unknown object, a NaN velocity, no collision limit.
    let err = ctl.move_object("nothing", at(0.0, 0.0, 0.0), None);
    assert!(matches!(err, Err(Error::UnknownObject { .. })), "{err:?}");
    let nan = ObjectVelocity {
        linear: Vector3::new(f64::NAN, 0.0, 0.0),
        angular: Vector3::zeros(),
    };
    let err = ctl.move_object("wall", at(0.0, 0.0, 0.0), Some(nan));
    assert!(matches!(err, Err(Error::NonFinite { .. })), "{err:?}");
    let tasks = vec![vec![Task::posture(READY.to_vec(), 1.0)]];
    let mut plain = Controller::new(
        &model,
        tasks,
        &[Limit::position()],
        ControlOptions::default(),
    )
    .unwrap();
    let err = plain.set_scene(None);
    assert!(matches!(err, Err(Error::InvalidLimit { .. })), "{err:?}");
}
