//! A controller step in a loop, for profiling (`perf record -g`, `perf stat`)
//! and for a load-robust timing: the scenario of `benches/control.rs` (a
//! frame task, a posture task, position and velocity limits, the default
//! smooth operator) on a 7-DOF arm, stepped `batches x 1000` times; prints
//! the fastest batch's time per step (the minimum is what other processes
//! on the machine disturb least) and the median batch's. With `accel`, an
//! acceleration limit too, every step after the same moving previous command
//! (the braking-distance bounds of every joint). With `near` or `far`, the
//! robot's built-in collision model and a `CollisionLimit` too, against a
//! wall 2 cm (`near`: its rows constrain the command) or 1 m (`far`: the
//! self pairs and the wall's broad phase only) beyond the tool.
//!
//! `cargo run --release --example control_profile -- [robot] [batches] [accel|near|far]`

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Rotation3, Translation3};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Scene, Shape};
use smoothik::control::collision_limit::CollisionLimit;
use smoothik::control::{ControlOptions, Controller, Limit, Task};
use smoothik::kinematics::fk;
use smoothik::model::robots;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("panda", String::as_str);
    let batches: usize = args.get(2).and_then(|b| b.parse().ok()).unwrap_or(200);
    let model = robots::load(name).expect("a built-in robot");
    let q = [0.2, 0.5, -0.3, -1.4, 0.1, 1.4, -0.2];
    let goal: Vec<f64> = q.iter().map(|x| x + 0.1).collect();
    let tasks = vec![
        vec![Task::frame("tool", fk(&model, &goal).unwrap())],
        vec![Task::posture(q.to_vec(), 1.0)],
    ];
    let accel = args.get(3).is_some_and(|a| a == "accel");
    let mut limits = vec![Limit::position(), Limit::Velocity(vec![2.0; 7])];
    if accel {
        limits.push(Limit::Acceleration(vec![5.0; 7]));
    }
    let wall = match args.get(3).map(String::as_str) {
        Some("near") => Some(0.02),
        Some("far") => Some(1.0),
        _ => None,
    };
    if let Some(gap) = wall {
        let collision = builtin_collision(&model)
            .unwrap()
            .expect("a collision model");
        let tool = fk(&model, &q).unwrap().translation.vector;
        let mut scene = Scene::new();
        let pose = smoothik::Transform::from_parts(
            Translation3::new(tool.x + gap + 0.02, tool.y, tool.z),
            Rotation3::identity(),
        );
        let shape = Shape::Box {
            size: [0.04, 0.8, 0.8],
        };
        scene.add_shape("wall", shape, pose).unwrap();
        let limit = CollisionLimit::new(Arc::new(collision), Some(scene));
        limits.push(Limit::Collision(limit));
    }
    let previous = if accel {
        [0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.1]
    } else {
        [0.0; 7]
    };
    let ctl = Controller::new(&model, tasks, &limits, ControlOptions::default()).unwrap();
    let mut ws = ctl.new_workspace();
    let mut out = [0.0; 7];
    let mut times = Vec::with_capacity(batches);
    for _ in 0..batches {
        let start = Instant::now();
        for _ in 0..1000 {
            ws.set_previous(&previous).unwrap();
            ctl.step_into(&mut ws, black_box(&q), 0.001, None, &mut out)
                .unwrap();
            black_box(&out);
        }
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let info = ws.info;
    println!(
        "collision rows {}, least distance {:.4} m",
        info.collision_rows, info.distance
    );
    println!(
        "{name}: fastest batch {:.3} µs/step, median {:.3} µs/step",
        times[0],
        times[times.len() / 2]
    );
}
