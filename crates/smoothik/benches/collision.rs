//! Criterion benchmarks of the collision queries: the Panda's built-in
//! proxies (ACM-filtered self pairs) against a scene of 50 boxes, over a
//! fixed set of 1,024 random configurations within the limits.
//!
//! - `collision/check/panda_50_boxes`: one boolean self + world check;
//! - `collision/check_free/panda_50_boxes`: the same on the free
//!   configurations only (no early exit: every pair is looked at);
//! - `collision/check_self/panda`: self-collision only;
//! - `collision/distance/panda_50_boxes`: the nearest pair with its gradient;
//! - `collision/batch/panda_50_boxes_x65536`: 65,536 checks in parallel
//!   (rayon's pool: all cores; run with `RAYON_NUM_THREADS=2` for 2 cores);
//! - `collision/fk/panda`: forward kinematics alone, the floor under the check.

#[path = "common/collision_scene.rs"]
mod collision_scene;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::Checker;
use smoothik::kinematics::update_frames;
use smoothik::model::robots;
use smoothik::Workspace;
use std::hint::black_box;

fn bench_collision(c: &mut Criterion) {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let scene = collision_scene::fifty_boxes();
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let bare = Checker::new(&model, &collision, None).unwrap();
    let dof = model.dof();
    let n = 1024;
    let qs = collision_scene::configurations(&model, n);
    let mut ws = checker.workspace();
    let colliding = (0..n)
        .filter(|&i| {
            checker
                .in_collision(&mut ws, &qs[i * dof..(i + 1) * dof], 0.0)
                .unwrap()
        })
        .count();
    eprintln!(
        "panda: {} proxies, {} self pairs checked, {} boxes; {colliding} of {n} configurations collide",
        collision.n_proxies(),
        checker.n_self_pairs(),
        scene.len()
    );
    let base = *model.base();
    let mut i = 0;
    c.bench_function("collision/check/panda_50_boxes", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            let q = &qs[i * dof..(i + 1) * dof];
            black_box(checker.in_collision_unchecked(&mut ws, &base, black_box(q), 0.0))
        })
    });
    let free: Vec<usize> = (0..n)
        .filter(|&i| {
            !checker
                .in_collision(&mut ws, &qs[i * dof..(i + 1) * dof], 0.0)
                .unwrap()
        })
        .collect();
    let mut j = 0;
    c.bench_function("collision/check_free/panda_50_boxes", |b| {
        b.iter(|| {
            j = (j + 1) % free.len();
            let q = &qs[free[j] * dof..(free[j] + 1) * dof];
            black_box(checker.in_collision_unchecked(&mut ws, &base, black_box(q), 0.0))
        })
    });
    let mut ws_bare = bare.workspace();
    c.bench_function("collision/check_self/panda", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            let q = &qs[i * dof..(i + 1) * dof];
            black_box(bare.in_collision_unchecked(&mut ws_bare, &base, black_box(q), 0.0))
        })
    });
    c.bench_function("collision/distance/panda_50_boxes", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            let q = &qs[i * dof..(i + 1) * dof];
            black_box(checker.distance_unchecked(&mut ws, &base, black_box(q)));
            black_box(ws.gradient[0])
        })
    });
    let mut kin = Workspace::new(&model);
    c.bench_function("collision/fk/panda", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            update_frames(&model, &mut kin, black_box(&qs[i * dof..(i + 1) * dof]));
            black_box(kin.frames[7].translation.x)
        })
    });
    let big = 65_536;
    let batch: Vec<f64> = (0..big)
        .flat_map(|r| qs[(r % n) * dof..(r % n + 1) * dof].to_vec())
        .collect();
    let mut out = vec![false; big];
    let mut group = c.benchmark_group("collision/batch");
    group.throughput(Throughput::Elements(big as u64));
    group.sample_size(10);
    group.bench_function("panda_50_boxes_x65536", |b| {
        b.iter(|| {
            checker
                .in_collision_batch(&batch, &[], 0.0, &mut out)
                .unwrap();
            black_box(out[0])
        })
    });
    group.finish();
}

criterion_group!(benches, bench_collision);
criterion_main!(benches);
