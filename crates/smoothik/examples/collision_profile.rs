//! The collision benchmarks' queries in a loop, for instruction counts
//! that do not depend on the machine's load:
//!
//! ```text
//! cargo build --release --example collision_profile
//! valgrind --tool=callgrind --toggle-collect='*collision_profile::run_*' \
//!     target/release/examples/collision_profile check 1
//! ```
//!
//! `collision_profile QUERY [ROUNDS]` runs QUERY (`fk`, `check`,
//! `check_free`, `check_self`, `distance`) on each of the benchmark's 1,024
//! configurations ROUNDS times (default 1) and prints a checksum; the
//! instructions of the `run_*` function divided by `1024 x ROUNDS` are the
//! cost of one query.

#[path = "../benches/common/collision_scene.rs"]
mod collision_scene;

use std::hint::black_box;

use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Checker, CollisionWorkspace};
use smoothik::kinematics::update_frames;
use smoothik::model::robots;
use smoothik::{Model, Transform, Workspace};

#[inline(never)]
fn run_fk(model: &Model, ws: &mut Workspace, qs: &[f64]) -> f64 {
    let mut sum = 0.0;
    for q in qs.chunks(model.dof()) {
        update_frames(model, ws, black_box(q));
        sum += ws.frames[7].translation.x;
    }
    sum
}

#[inline(never)]
fn run_check(c: &Checker, ws: &mut CollisionWorkspace, base: &Transform, qs: &[f64]) -> f64 {
    let mut hits = 0.0;
    for q in qs.chunks(c.model().dof()) {
        hits += c.in_collision_unchecked(ws, base, black_box(q), 0.0) as u8 as f64;
    }
    hits
}

#[inline(never)]
fn run_distance(c: &Checker, ws: &mut CollisionWorkspace, base: &Transform, qs: &[f64]) -> f64 {
    let mut sum = 0.0;
    for q in qs.chunks(c.model().dof()) {
        let d = c.distance_unchecked(ws, base, black_box(q));
        sum += d.map_or(0.0, |p| p.contact.distance) + ws.gradient[0];
    }
    sum
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let query = args.get(1).map_or("check", String::as_str);
    let rounds: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(1);
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let scene = collision_scene::fifty_boxes();
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let bare = Checker::new(&model, &collision, None).unwrap();
    let base = *model.base();
    let dof = model.dof();
    let mut qs = collision_scene::configurations(&model, 1024);
    let mut ws = checker.workspace();
    if query == "check_free" {
        let rows: Vec<Vec<f64>> = qs
            .chunks(dof)
            .filter(|q| !checker.in_collision_unchecked(&mut ws, &base, q, 0.0))
            .map(<[f64]>::to_vec)
            .collect();
        qs = rows.concat();
    }
    let n = qs.len() / dof;
    let mut kin = Workspace::new(&model);
    let mut ws_bare = bare.workspace();
    let mut total = 0.0;
    for _ in 0..rounds {
        total += match query {
            "fk" => run_fk(&model, &mut kin, &qs),
            "check" | "check_free" => run_check(&checker, &mut ws, &base, &qs),
            "check_self" => run_check(&bare, &mut ws_bare, &base, &qs),
            "distance" => run_distance(&checker, &mut ws, &base, &qs),
            other => panic!("unknown query {other:?}"),
        };
    }
    println!("{query}: {n} configurations x {rounds}, checksum {total:.9}");
}
