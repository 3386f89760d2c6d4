//! A controller step in a loop, for profiling (`perf record -g`, `perf stat`)
//! and for a load-robust timing: the scenario of `benches/control.rs` (a
//! frame task, a posture task, position and velocity limits, the default
//! smooth operator) on a 7-DOF arm, stepped `batches x 1000` times; prints
//! the fastest batch's time per step (the minimum is what other processes
//! on the machine disturb least) and the median batch's. With `accel`, an
//! acceleration limit too, every step after the same moving previous command
//! (the braking-distance bounds of every joint).
//!
//! `cargo run --release --example control_profile -- [robot] [batches] [accel]`

use std::hint::black_box;
use std::time::Instant;

use smoothik::control::{ControlOptions, ControlWorkspace, Controller, Limit, Task};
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
    let previous = if accel {
        [0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.1]
    } else {
        [0.0; 7]
    };
    let ctl = Controller::new(&model, tasks, &limits, ControlOptions::default()).unwrap();
    let mut ws = ControlWorkspace::new(&model);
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
    println!(
        "{name}: fastest batch {:.3} µs/step, median {:.3} µs/step",
        times[0],
        times[times.len() / 2]
    );
}
