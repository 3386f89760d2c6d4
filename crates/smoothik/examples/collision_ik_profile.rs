//! Collision-free IK in a loop and in batch, for instruction counts that do
//! not depend on the machine's load and for the tail of slow goals:
//!
//! ```text
//! cargo build --release --example collision_ik_profile
//! valgrind --tool=callgrind --toggle-collect='*collision_ik_profile::run_*' \
//!     target/release/examples/collision_ik_profile panda floor single 200
//! ```
//!
//! `collision_ik_profile ROBOT BED MODE [GOALS] [THREADS]`: the built-in
//! `ROBOT` with its built-in collision model (self-collision checked) in
//! `BED`: `floor` (cuRobo's protocol: a 4 x 4 x 0.2 m box under the base,
//! the root link and the first moving link allowed to touch it) or `clutter` (the floor and eight
//! boxes of 8-25 cm within the arm's reach, seeded). Goals: the FK of
//! uniform configurations within the limits that the proxies find free
//! (so a free answer exists by the proxies themselves), solved from the
//! middle of the ranges with `auto`. `single` solves them one at a time
//! (`run_single`: its instructions / GOALS are the mean per solve) and
//! prints the status counts and the distribution of wall time per goal;
//! `batch` runs one `solve_batch` on THREADS threads (default 2) and
//! prints solves/s. `scenes` is MotionBenchMaker's batch column in Rust:
//! per goal, a scene of its own, compiled from the robot's bare checker
//! (`Checker::with_scene`, as the Python binding's checker cache does for
//! each new scene) and then one solve in it; `run_compile` (the scenes
//! alone, run twice: a warm-up and the timed pass, so its instructions /
//! (2 x GOALS) are one compilation) and `run_scenes` (scene and solve,
//! once: / GOALS) split the instructions. Bed
//! `mbm` is a MotionBenchMaker-like scene (a table, a shelf of boards and
//! posts, cylinders: 16 objects within reach besides the floor, and the
//! scene's allowed pairs naming the links at most two apart, as MBM's
//! matrices do). Environment: `GOALS=colliding` takes configurations
//! the proxies find in collision instead (their poses may or may not have
//! a free answer: the tail), `MAX_RESTARTS` sets `auto`'s parameter,
//! `DEFERRED=0` measures every result's distances (the default defers
//! them, as the Python binding does: `CollisionCheck::deferred`), and
//! `MBM=DIR` takes MotionBenchMaker's `ROBOT` (`panda` or `ur5`) from its
//! data folder `DIR` (`benchmarks/mbm/setup.sh`) in place of the built-in:
//! the mesh URDF's fitted covers with the meshes as the exact narrow phase
//! (`benches/common/mbm_robot.rs`).

use std::sync::Arc;
use std::time::Instant;

#[path = "../benches/common/ik_scene.rs"]
mod ik_scene;
#[path = "../benches/common/mbm_robot.rs"]
mod mbm_robot;

use nalgebra::{Rotation3, Translation3};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Checker, Scene, Shape};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::methods::ParamValue;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{solve_batch, Seeds};
use smoothik::solve::{solve, CollisionCheck, IkResult, Options};
use smoothik::{Model, Transform};

fn scene_for(model: &Model, links: [&str; 2], bed: &str) -> Scene {
    let mut scene = ik_scene::ik_scene(model, links, bed == "clutter");
    if bed == "mbm" {
        mbm_like(&mut scene, model.base().translation.vector.z);
    }
    scene
}

/// A MotionBenchMaker-like scene: a table top, a shelf of 3 boards and 4
/// posts, 6 seeded boxes and 2 cylinders on it (16 objects), and the
/// allowed link pairs of an MBM scene's matrix (every pair of links at
/// most 2 apart along the chain, as MBM lists its adjacent and
/// always-touching pairs).
fn mbm_like(scene: &mut Scene, z: f64) {
    let at = |x: f64, y: f64, h: f64| {
        Transform::from_parts(Translation3::new(x, y, z + h), Rotation3::identity())
    };
    let mut add = |name: &str, shape: Shape, pose: Transform| {
        scene.add_shape(name, shape, pose).unwrap();
    };
    add(
        "table",
        Shape::Box {
            size: [0.8, 1.2, 0.04],
        },
        at(0.7, 0.0, 0.3),
    );
    for (k, h) in [0.55, 0.8, 1.05].iter().enumerate() {
        add(
            &format!("board{k}"),
            Shape::Box {
                size: [0.35, 0.9, 0.02],
            },
            at(0.85, 0.0, *h),
        );
    }
    for (k, (x, y)) in [(0.68, -0.45), (0.68, 0.45), (1.02, -0.45), (1.02, 0.45)]
        .iter()
        .enumerate()
    {
        add(
            &format!("post{k}"),
            Shape::Box {
                size: [0.02, 0.02, 0.8],
            },
            at(*x, *y, 0.7),
        );
    }
    let mut rng = SplitMix64::new(9);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    for k in 0..6 {
        let (x, y) = (u(0.5, 0.9), u(-0.5, 0.5));
        let size = [u(0.04, 0.12), u(0.04, 0.12), u(0.05, 0.2)];
        add(
            &format!("item{k}"),
            Shape::Box { size },
            at(x, y, 0.32 + 0.5 * size[2]),
        );
    }
    for k in 0..2 {
        let (x, y) = (u(0.5, 0.9), u(-0.5, 0.5));
        let shape = Shape::Cylinder {
            radius: 0.03,
            length: 0.15,
        };
        add(&format!("can{k}"), shape, at(x, y, 0.395));
    }
}

/// Allows, in `scene`, every pair of the collision model's links at most
/// two apart in its list (MBM's matrices list such pairs by name).
fn allow_near_links(scene: &mut Scene, names: &[String]) {
    for (i, a) in names.iter().enumerate() {
        for b in names.iter().skip(i + 1).take(2) {
            scene.set_allowed(a, b, true);
        }
    }
}

/// The scenes column's inputs: the robot, its bare checker, the scene,
/// the goals and the start.
struct PerProblem<'a> {
    model: &'a Model,
    bare: &'a Checker,
    scene: &'a Scene,
    goals: &'a [Goal],
    q0: &'a [f64],
}

impl PerProblem<'_> {
    /// Per goal, the bare checker compiled for the scene and, with
    /// `options`, one solve from `q0` in it (the compile alone without).
    fn run(&self, options: Option<&Options>) -> Vec<IkResult> {
        let mut out = Vec::new();
        for g in self.goals {
            let checker = Arc::new(self.bare.with_scene(Some(self.scene)));
            let Some(options) = options else {
                std::hint::black_box(&checker);
                continue;
            };
            let check = CollisionCheck::new(checker, 0.0).unwrap().deferred();
            let options = Options {
                collision: Some(check),
                ..options.clone()
            };
            out.push(solve(self.model, g, "auto", self.q0, &options).unwrap());
        }
        out
    }
}

#[inline(never)]
fn run_compile(problems: &PerProblem) {
    problems.run(None);
}

#[inline(never)]
fn run_scenes(problems: &PerProblem, options: &Options) -> Vec<IkResult> {
    problems.run(Some(options))
}

/// `n` goals whose configurations the proxies find free (`colliding`:
/// in collision).
fn free_goals(model: &Model, checker: &Checker, n: usize, colliding: bool) -> Vec<Goal> {
    let mut rng = SplitMix64::new(3);
    let mut ws = checker.workspace();
    let mut q = vec![0.0; model.dof()];
    let mut goals = Vec::new();
    while goals.len() < n {
        rng.configuration(model, &mut q);
        if checker.in_collision_unchecked(&mut ws, model.base(), &q, 0.0) == colliding {
            goals.push(Goal::Pose(tool_pose(model, &q)));
        }
    }
    goals
}

#[inline(never)]
fn run_single(
    model: &Model,
    goals: &[Goal],
    q0: &[f64],
    options: &Options,
) -> Vec<(IkResult, f64)> {
    goals
        .iter()
        .map(|g| {
            let t = Instant::now();
            let r = solve(model, g, "auto", q0, options).unwrap();
            (r, t.elapsed().as_secs_f64() * 1e6)
        })
        .collect()
}

#[inline(never)]
fn run_batch(
    model: &Model,
    goals: &[Goal],
    q0: &[f64],
    options: &Options,
    t: usize,
) -> Vec<IkResult> {
    solve_batch(model, goals, Seeds::One(q0), "auto", options, Some(t)).unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let (name, bed, mode) = (arg(1, "panda"), arg(2, "floor"), arg(3, "single"));
    let n: usize = arg(4, "200").parse().unwrap();
    let threads: usize = arg(5, "2").parse().unwrap();
    let (model, collision) = match std::env::var("MBM") {
        Ok(dir) => mbm_robot::mbm_robot(std::path::Path::new(&dir), &name),
        Err(_) => {
            let model = robots::load(&name).unwrap();
            let collision = builtin_collision(&model).unwrap().unwrap();
            (model, collision)
        }
    };
    let links = collision.links();
    let mut scene = scene_for(&model, [&links[0].name, &links[1].name], &bed);
    if bed == "mbm" {
        let names: Vec<String> = links.iter().map(|l| l.name.clone()).collect();
        allow_near_links(&mut scene, &names);
    }
    let check = CollisionCheck::build(&model, &collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    let colliding = std::env::var("GOALS").is_ok_and(|g| g == "colliding");
    let goals = free_goals(&model, check.checker(), n, colliding);
    let restarts = std::env::var("MAX_RESTARTS").map_or(200.0, |r| r.parse().unwrap());
    let measured = std::env::var("DEFERRED").is_ok_and(|d| d == "0");
    let options = Options {
        collision: Some(if measured { check } else { check.deferred() }),
        params: vec![("max_restarts".into(), ParamValue::Number(restarts))],
        ..Options::default()
    };
    let q0 = model.middle();
    let results: Vec<IkResult> = if mode == "scenes" {
        let bare = Checker::new(&model, &collision, None).unwrap();
        let problems = PerProblem {
            model: &model,
            bare: &bare,
            scene: &scene,
            goals: &goals,
            q0: &q0,
        };
        run_compile(&problems);
        let t = Instant::now();
        run_compile(&problems);
        let compile = t.elapsed().as_secs_f64() / n as f64;
        let t = Instant::now();
        let out = run_scenes(&problems, &options);
        let s = t.elapsed().as_secs_f64() / n as f64;
        println!(
            "scenes: {:.1} µs per problem (scene compiled and one solve), of which the scene {:.1} µs",
            s * 1e6,
            compile * 1e6
        );
        out
    } else if mode == "batch" {
        let t = Instant::now();
        let out = run_batch(&model, &goals, &q0, &options, threads);
        let s = t.elapsed().as_secs_f64();
        println!("batch: {:.0} solves/s on {threads} threads", n as f64 / s);
        out
    } else {
        let timed = run_single(&model, &goals, &q0, &options);
        let mut us: Vec<f64> = timed.iter().map(|x| x.1).collect();
        us.sort_by(f64::total_cmp);
        let q = |p: f64| us[((us.len() - 1) as f64 * p) as usize];
        let mean = us.iter().sum::<f64>() / us.len() as f64;
        println!(
            "single: median {:.1} µs, p90 {:.1}, p99 {:.1}, max {:.1}, mean {:.1}; over 1 ms: {}",
            q(0.5),
            q(0.9),
            q(0.99),
            q(1.0),
            mean,
            us.iter().filter(|&&x| x > 1000.0).count()
        );
        timed.into_iter().map(|x| x.0).collect()
    };
    let mut counts = std::collections::BTreeMap::new();
    for r in &results {
        *counts.entry(r.status.name()).or_insert(0) += 1;
    }
    let iters: usize = results.iter().map(|r| r.iterations).sum();
    println!("{name} {bed}: {counts:?}; iterations {iters}");
}
