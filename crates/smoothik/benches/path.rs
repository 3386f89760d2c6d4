//! Path mode on a 7-DOF arm (Panda): a circle of 200 and 1000 waypoints
//! from a mid-range start, on one thread and on the pool (one thread per
//! core); the greedy trajectory beside it.

use criterion::{criterion_group, criterion_main, Criterion};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::model::Transform;
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::Options;

fn circle(n: usize) -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    let arm = robots::panda();
    let q0 = arm.middle();
    let p0 = tool_pose(&arm, &q0);
    let goals = (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64;
            let d = nalgebra::Vector3::new(0.05 * (a.cos() - 1.0), 0.05 * a.sin(), 0.0);
            Goal::Pose(Transform::from_parts(
                (p0.translation.vector + d).into(),
                p0.rotation,
            ))
        })
        .collect();
    (arm, q0, goals)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("path");
    g.sample_size(10);
    for n in [200, 1000] {
        let (arm, q0, goals) = circle(n);
        let o = Options::default();
        for (label, threads) in [("1_thread", Some(1)), ("pool", None)] {
            let p = PathOptions {
                threads,
                ..PathOptions::default()
            };
            g.bench_function(format!("ik_path_panda_circle_{n}_{label}"), |b| {
                b.iter(|| solve_path(&arm, &goals, Some(&q0), &o, &p).unwrap())
            });
        }
        g.bench_function(format!("ik_trajectory_panda_circle_{n}"), |b| {
            b.iter(|| solve_trajectory(&arm, &goals, &q0, "auto", &o, None).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
