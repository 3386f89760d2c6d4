//! Path mode in a scene (issue 29 item 3): every node is collision-free,
//! every continuous step is certified, and the certificates hold under
//! dense sampling (200 points per step, by the checker); through free
//! space every step is certified. (Not yet here: the obstacle on the start
//! branch forcing a `collision` break; the UR5 case built for it found no
//! free start with the built-in proxies.)

mod path_common;

use nalgebra::Vector3;
use path_common::{mid_range_start, trace};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Checker, Scene, Shape};
use smoothik::model::robots;
use smoothik::path::{solve_path_avoiding, PathCollision, PathOptions, PathResult};
use smoothik::solve::Options;
use smoothik::{Model, Transform};

/// Every row free and every certified step free at 201 points.
fn assert_certificates_hold(model: &Model, checker: &Checker, out: &PathResult, q0: &[f64]) {
    let c = out.collision.as_ref().expect("certificates");
    let mut ws = checker.workspace();
    let mut q = vec![0.0; model.dof()];
    for (row, qr) in out.q.iter().enumerate() {
        assert!(
            !checker.in_collision(&mut ws, qr, 0.0).unwrap(),
            "row {row} collides"
        );
        if out.steps[row].continuous {
            assert!(
                c.certified[row],
                "row {row}: a continuous step not certified"
            );
        }
        if !c.certified[row] {
            continue;
        }
        let from: &[f64] = if row == 0 { q0 } else { &out.q[row - 1] };
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            for k in 0..q.len() {
                q[k] = from[k] + t * (qr[k] - from[k]);
            }
            let d = checker
                .distance(&mut ws, &q)
                .unwrap()
                .map_or(f64::INFINITY, |p| p.contact.distance);
            assert!(
                d >= c.clearance[row] - 1e-12,
                "row {row} at {t}: {d} < {}",
                c.clearance[row]
            );
        }
    }
}

fn sphere_at(p: Vector3<f64>, radius: f64) -> Scene {
    let mut scene = Scene::new();
    let pose = Transform::from_parts(p.into(), nalgebra::Rotation3::identity());
    scene
        .add_shape("obstacle", Shape::Sphere { radius }, pose)
        .unwrap();
    scene
}

#[test]
fn a_path_through_free_space_is_certified_on_every_step() {
    let name = "panda";
    let model = robots::load(name).unwrap();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = mid_range_start(&model, 3, 0.2);
    let goals = trace(&model, &q0, "line", 8);
    let scene = sphere_at(Vector3::new(-1.5, -1.5, 1.5), 0.1);
    let guard = PathCollision::new(&model, &collision, Some(&scene), true, 0.0).unwrap();
    let out = solve_path_avoiding(
        &model,
        &goals,
        Some(&q0),
        &Options::default(),
        &PathOptions::default(),
        Some(&guard),
    )
    .unwrap();
    let c = out.collision.as_ref().unwrap();
    assert!(
        out.reconfigurations.is_empty(),
        "{name}: {:?}",
        out.reconfigurations
    );
    assert!(c.certified.iter().all(|&x| x), "{name}: {:?}", c.certified);
    assert!(out.reached.iter().all(|&x| x));
    let checker = guard.certifier().checker();
    assert_certificates_hold(&model, checker, &out, &q0);
    let samples: usize = c.samples.iter().sum();
    println!(
        "{name}: {} rows, {samples} certificate samples",
        out.q.len()
    );
}
