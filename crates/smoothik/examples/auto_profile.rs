//! Where `auto`'s time goes on the 7R arms (Panda, iiwa): per-call time of
//! `auto` from the middle of the ranges on 256 random goals (as
//! `benchmarks/python_calls.py` picks them), its iterations, and the cost of
//! the family's analytic seeds alone. For `perf record -g`, pass `loop` to
//! solve the Panda's goals in a loop for a few seconds. Run:
//!
//! ```text
//! cargo run --release -p smoothik --example auto_profile [loop]
//! ```

use std::hint::black_box;
use std::time::Instant;

use smoothik::analytic::closed_form::SeedSet;
use smoothik::analytic::closed_form_for;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{Options, Solver, SolverWorkspace};

/// Median of `v` (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let looping = std::env::args().any(|a| a == "loop");
    println!("| robot | auto median µs | mean iterations | valid % | seeds() median µs |");
    println!("|---|---|---|---|---|");
    for name in ["panda", "iiwa14"] {
        let model = robots::load(name).expect("built-in");
        let goals = SplitMix64::new(1).pose_goals(&model, 256);
        let mid = model.middle();
        let auto = Solver::new("auto").expect("registered");
        let options = Options::default();
        let mut ws = SolverWorkspace::new(&model);
        if looping {
            let t = Instant::now();
            while t.elapsed().as_secs_f64() < 4.0 {
                for g in &goals {
                    black_box(auto.solve_with(&model, g, &mid, &options, &mut ws).ok());
                }
            }
            continue;
        }
        let (mut times, mut iters, mut valid) = (Vec::new(), 0usize, 0usize);
        let mut per_goal: Vec<f64> = Vec::new();
        for _ in 0..5 {
            for g in &goals {
                let t = Instant::now();
                let r = auto.solve_with(&model, g, &mid, &options, &mut ws);
                times.push(t.elapsed().as_secs_f64() * 1e6);
                let r = r.expect("solves");
                iters += r.iterations;
                per_goal.push(r.iterations as f64);
                valid += usize::from(r.converged && r.within_limits);
            }
        }
        let family = closed_form_for(&model).expect("a 7R family");
        let mut set = SeedSet::default();
        let mut seed_times = Vec::new();
        for _ in 0..5 {
            for g in &goals {
                let t = Instant::now();
                family.seeds(g, &mid, &mut set);
                seed_times.push(t.elapsed().as_secs_f64() * 1e6);
            }
        }
        let n = times.len() as f64;
        per_goal.sort_by(f64::total_cmp);
        let pct = |p: f64| per_goal[((per_goal.len() - 1) as f64 * p) as usize];
        println!(
            "{name} iterations: p10 {} p25 {} p50 {} p75 {} p90 {} max {}",
            pct(0.1),
            pct(0.25),
            pct(0.5),
            pct(0.75),
            pct(0.9),
            pct(1.0)
        );
        println!(
            "| {name} | {:.2} | {:.2} | {:.1} | {:.2} |",
            median(&mut times),
            iters as f64 / n,
            100.0 * valid as f64 / n,
            median(&mut seed_times)
        );
    }
}
