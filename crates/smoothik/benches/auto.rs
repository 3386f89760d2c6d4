//! Criterion benchmarks of method `auto`, per robot: one solve of a random
//! reachable pose from the middle of the ranges (cycling through 256
//! prepared goals; on the UR5 also with `analytic = "seeds"`, the numeric
//! search without the closed-form answer), a batch of those 256 goals, and
//! the thesis's WAM trajectory (50 waypoints).

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{solve_batch, Seeds};
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::{Options, Solver, SolverWorkspace};

const GOALS: usize = 256;

fn bench_solve(c: &mut Criterion) {
    for name in ["panda", "iiwa14", "ur5", "wam"] {
        let model = robots::load(name).unwrap();
        let goals = SplitMix64::new(1).pose_goals(&model, GOALS);
        let mid = model.middle();
        let solver = Solver::new("auto").unwrap();
        let options = Options::default();
        let mut ws = SolverWorkspace::new(&model);
        let mut k = 0;
        c.bench_function(&format!("auto/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % GOALS;
                black_box(solver.solve_with(&model, &goals[k], &mid, &options, &mut ws))
            })
        });
        if name == "ur5" {
            // The numeric search alone (closed-form solutions as seeds only),
            // as `auto` ran on the UR5 before its closed form answered first.
            let params = vec![("analytic".to_string(), "seeds".into())];
            let seeds_only = Solver::with_params("auto", &params).unwrap();
            c.bench_function("auto/ur5_analytic_seeds", |b| {
                b.iter(|| {
                    k = (k + 1) % GOALS;
                    black_box(seeds_only.solve_with(&model, &goals[k], &mid, &options, &mut ws))
                })
            });
        }
        c.bench_function(&format!("auto/{name}_batch_{GOALS}"), |b| {
            b.iter(|| {
                black_box(solve_batch(
                    &model,
                    &goals,
                    Seeds::One(&mid),
                    "auto",
                    &options,
                    None,
                ))
            })
        });
    }
}

fn bench_trajectory(c: &mut Criterion) {
    let model = robots::wam();
    let q0 = [0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0];
    let x0 = tool_pose(&model, &q0);
    let poses: Vec<Goal> = (0..50)
        .map(|k| {
            let t = k as f64 / 49.0;
            let mut pose = x0;
            pose.translation.vector += Vector3::new(
                -0.05 * t,
                0.2 * t * (4.0 * PI * t).cos(),
                0.1 * (4.0 * PI * t).sin(),
            );
            Goal::Pose(pose)
        })
        .collect();
    let options = Options::default();
    c.bench_function("auto/wam_thesis_trajectory", |b| {
        b.iter(|| {
            black_box(solve_trajectory(
                &model, &poses, &q0, "auto", &options, None,
            ))
        })
    });
}

criterion_group!(benches, bench_solve, bench_trajectory);
criterion_main!(benches);
