//! Measures method `auto` on the goal of issue 7: `N` goals (default 10,000)
//! made by FK of uniform random configurations within limits, solved from the
//! middle of the ranges and again from random seeds; valid % (FK within
//! 1e-5 m and 1e-4 rad, and within limits, checked here independently),
//! median, mean and p99 time per solve \[µs\], per robot and seed mode.
//!
//! `cargo run --release --example auto_benchmark -- 10000 [goal seed, default
//! 12345]`; parameters of
//! `auto` can be overridden by environment variables `AUTO_<NAME>`, e.g.
//! `AUTO_LOCAL_ITER=20`.

use std::time::Instant;

use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{Options, Solver, SolverWorkspace, LIMIT_TOLERANCE};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000);
    let goal_seed: u64 = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(12345);
    println!(
        "auto on {n} random reachable goals per robot (goal seed {goal_seed}; tolerance 1e-5 m, 1e-4 rad)\n"
    );
    print_machine();
    println!("| robot | seed | valid % | median µs | mean µs | p99 µs | max µs | mean iters |");
    println!("|---|---|---|---|---|---|---|---|");
    for name in ["panda", "iiwa14", "ur5", "wam"] {
        let model = robots::load(name).expect("built-in robot");
        for mode in ["mid-range", "random"] {
            run(&model, name, mode, n, goal_seed);
        }
    }
}

/// The machine, versions and load, so that a table can be read later.
fn print_machine() {
    let read = |path: &str| std::fs::read_to_string(path).unwrap_or_default();
    let cpu = read("/proc/cpuinfo")
        .lines()
        .find_map(|l| {
            l.strip_prefix("model name")
                .map(|v| v.trim_start_matches([' ', '\t', ':']).to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let rustc = std::process::Command::new("rustc")
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    println!("- machine: {cpu}, {cores} logical cores; one thread");
    println!(
        "- smoothik {}, {rustc}, release profile",
        env!("CARGO_PKG_VERSION")
    );
    println!(
        "- load average at the start: {}",
        read("/proc/loadavg").trim()
    );
    println!();
}

fn run(model: &Model, name: &str, mode: &str, n: usize, goal_seed: u64) {
    let dof = model.dof();
    let mut solver = Solver::new("auto").expect("auto is registered");
    for (key, value) in std::env::vars() {
        if let (Some(name), Ok(v)) = (key.strip_prefix("AUTO_"), value.parse::<f64>()) {
            solver
                .set(&name.to_lowercase(), v)
                .expect("a parameter of auto");
        }
    }
    let options = Options::default();
    let mut ws = SolverWorkspace::new(model);
    let mut rng = SplitMix64::new(goal_seed);
    let mut q = vec![0.0; dof];
    let mut seed = model.middle();
    let (mut times, mut valid, mut iters) = (Vec::with_capacity(n), 0, 0);
    for _ in 0..n {
        rng.configuration(model, &mut q);
        let goal = Goal::Pose(tool_pose(model, &q));
        if mode == "random" {
            rng.configuration(model, &mut seed);
        }
        let t = Instant::now();
        let res = solver
            .solve_with(model, &goal, &seed, &options, &mut ws)
            .expect("valid inputs");
        times.push(t.elapsed().as_secs_f64() * 1e6);
        let (dp, dr) = goal_distance(&goal, &tool_pose(model, &res.q));
        if res.converged && dp <= 1e-5 && dr <= 1e-4 && model.within_limits(&res.q, LIMIT_TOLERANCE)
        {
            valid += 1;
        }
        iters += res.iterations;
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / n as f64;
    let pct = |p: f64| times[((n as f64 * p) as usize).min(n - 1)];
    println!(
        "| {name} | {mode} | {:.2} | {:.1} | {:.1} | {:.1} | {:.0} | {:.1} |",
        100.0 * valid as f64 / n as f64,
        pct(0.5),
        mean,
        pct(0.99),
        times[n - 1],
        iters as f64 / n as f64
    );
}
