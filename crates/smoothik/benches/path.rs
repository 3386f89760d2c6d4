//! Path mode on a 7-DOF arm (Panda): a circle of 200 and 1000 waypoints
//! from a mid-range start, on one thread and on the pool (one thread per
//! core); the greedy trajectory beside it. The WAM (analytic candidates and
//! continuity checks): a circle and a 150 degree rotation about the tool
//! axis of 200 waypoints from the middle of its ranges, on one thread; and
//! the paths of issue 25 item 5 (a large step, a waypoint out of reach, a
//! circle 60 % reachable, 3 of 13 waypoints 5 m away) beside the sum of
//! their waypoints' single solves (`ik` from the middle of the ranges), so
//! that each ratio comes from one run.

use criterion::{criterion_group, criterion_main, Criterion};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::model::Transform;
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::Options;

fn circle(n: usize) -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    circle_of(robots::panda(), n)
}

fn circle_of(arm: smoothik::Model, n: usize) -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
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

/// A rotation of 150 degrees about the tool axis in `n` poses from the
/// middle of the WAM's ranges.
fn wam_rotation(n: usize) -> (smoothik::Model, Vec<f64>, Vec<Goal>) {
    let arm = robots::wam();
    let q0 = arm.middle();
    let p0 = tool_pose(&arm, &q0);
    let goals = (0..n)
        .map(|i| {
            let a = 150f64.to_radians() * i as f64 / (n - 1) as f64;
            let spin = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), a);
            Goal::Pose(Transform::from_parts(p0.translation, p0.rotation * spin))
        })
        .collect();
    (arm, q0, goals)
}

fn bench_wam(c: &mut Criterion) {
    let mut g = c.benchmark_group("path");
    g.sample_size(10);
    let o = Options::default();
    let p = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    for (name, (arm, q0, goals)) in [
        ("circle", circle_of(robots::wam(), 200)),
        ("rotation", wam_rotation(200)),
    ] {
        let r = solve_path(&arm, &goals, Some(&q0), &o, &p).unwrap();
        eprintln!(
            "wam {name}: {} of 200 reached, {} reconfigurations",
            r.reached.iter().filter(|&&x| x).count(),
            r.reconfigurations.len()
        );
        g.bench_function(format!("ik_path_wam_{name}_200_1_thread"), |b| {
            b.iter(|| solve_path(&arm, &goals, Some(&q0), &o, &p).unwrap())
        });
        g.bench_function(format!("ik_trajectory_wam_{name}_200"), |b| {
            b.iter(|| solve_trajectory(&arm, &goals, &q0, "auto", &o, None).unwrap())
        });
    }
    g.finish();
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

/// The start of issue 25 item 5.
const ISSUE_Q0: [f64; 7] = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];

/// The paths of issue 25 item 5 (and issue 26 E6) from [`ISSUE_Q0`].
fn issue_paths() -> Vec<(&'static str, Vec<Goal>)> {
    let arm = robots::wam();
    let t0 = tool_pose(&arm, &ISSUE_Q0);
    let moved = |d: [f64; 3]| {
        let v = t0.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
        Goal::Pose(Transform::from_parts(v.into(), t0.rotation))
    };
    let circle = |n: usize| -> Vec<Goal> {
        (0..n)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                moved([0.0, 0.12 * (a.cos() - 1.0), 0.12 * a.sin()])
            })
            .collect()
    };
    let e6 = (0..13)
        .map(|k| {
            let far = if [3, 7, 10].contains(&k) { 5.0 } else { 0.0 };
            moved([far, 0.01 * k as f64, -0.01 * k as f64])
        })
        .collect();
    vec![
        ("step", vec![Goal::Pose(t0), moved([0.0, 0.0, -0.24])]),
        ("far", vec![Goal::Pose(t0), moved([3.0, 0.0, 0.0])]),
        ("circle_40", circle(40)),
        ("circle_400", circle(400)),
        ("far_3_of_13", e6),
    ]
}

fn bench_wam_issue(c: &mut Criterion) {
    let mut g = c.benchmark_group("path_issue25");
    g.sample_size(10);
    let arm = robots::wam();
    let o = Options::default();
    let p = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    let mid = arm.middle();
    for (name, goals) in issue_paths() {
        g.bench_function(format!("singles_wam_{name}"), |b| {
            b.iter(|| {
                for goal in &goals {
                    smoothik::solve::solve(&arm, goal, "auto", &mid, &o).unwrap();
                }
            })
        });
        g.bench_function(format!("ik_trajectory_wam_{name}"), |b| {
            b.iter(|| solve_trajectory(&arm, &goals, &ISSUE_Q0, "auto", &o, None).unwrap())
        });
        g.bench_function(format!("ik_path_wam_{name}_1_thread"), |b| {
            b.iter(|| solve_path(&arm, &goals, Some(&ISSUE_Q0), &o, &p).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench, bench_wam, bench_wam_issue);
criterion_main!(benches);
