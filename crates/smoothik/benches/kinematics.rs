//! Criterion benchmarks of forward kinematics and the Jacobian (WAM, Panda).

use criterion::{criterion_group, criterion_main, Criterion};
use smoothik::kinematics::{compute_jacobian, fk::tool_pose, update_frames};
use smoothik::model::robots;
use smoothik::Workspace;
use std::hint::black_box;

fn bench_kinematics(c: &mut Criterion) {
    for model in [robots::wam(), robots::panda()] {
        let q: Vec<f64> = model.middle().iter().map(|m| m + 0.1).collect();
        let mut ws = Workspace::new(&model);
        c.bench_function(&format!("fk/{}", model.name()), |b| {
            b.iter(|| black_box(tool_pose(&model, black_box(&q))))
        });
        c.bench_function(&format!("jacobian/{}", model.name()), |b| {
            b.iter(|| {
                update_frames(&model, &mut ws, black_box(&q));
                compute_jacobian(&model, &mut ws);
                black_box(ws.jacobian[(0, 0)])
            })
        });
    }
}

criterion_group!(benches, bench_kinematics);
criterion_main!(benches);
