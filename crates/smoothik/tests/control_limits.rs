//! The controller's limits as guarantees (issue 26, E4): with
//! `q_{k+1} = q_k + q̇_k dt_k` (ticks of one length, or of lengths drawn
//! from half to one and a half times it), every combination of the position,
//! velocity and acceleration limits holds on every tick, to rounding, from a
//! start at rest inside the range: on every built-in robot, over long
//! random streams of targets that jump (posture targets up to a quarter of
//! the range beyond the limits, high gains), through `step` and through
//! `step_batch` (whose rows equal `step`'s commands bit for bit). The first
//! tick starts from rest (a zero previous command). Where the bounds cannot
//! all hold (a start outside the range, a joint already too fast to stop, a
//! previous command beyond the velocity limit), the velocity limit holds,
//! then the acceleration limit, and the position limit yields with the
//! least overshoot: tested in `control_limits_infeasible.rs`; the WAM
//! reproducer of the issue is below.

mod common;
mod control_limits_support;

use common::place;
use control_limits_support::{
    check_tick, limits, masks, run_batch, run_step, stream, Mask, Rates, ISSUE,
};
use proptest::prelude::*;
use smoothik::control::{ControlOptions, Controller, Limit, Task};
use smoothik::kinematics;
use smoothik::model::{robots, Model};

/// Every subset of the limits on `model` with `rates`, from starts drawn
/// from `u`, through `step` and `step_batch` (three rows, the first from
/// `step`'s start: its commands must be `step`'s, bit for bit); with
/// `jitter`, every tick's length drawn from `[0.5, 1.5] dt`.
fn check_every_combination(
    model: &Model,
    (rates, jitter): (Rates, bool),
    u: &[f64],
    ticks: usize,
) -> Result<(), String> {
    let n = model.dof();
    let targets = stream(model, u, ticks, 8);
    let dts: Vec<f64> = (0..ticks)
        .map(|k| match jitter {
            true => rates.dt * (1.0 + 0.5 * u[(k * 7) % u.len()]),
            false => rates.dt,
        })
        .collect();
    let targets = (targets.as_slice(), dts.as_slice());
    let starts: Vec<Vec<f64>> = (0..3)
        .map(|r| place(model, &u[u.len() - (r + 1) * n..][..n], 0.95))
        .collect();
    for mask in masks() {
        let stepped = run_step(model, (mask, rates), &starts[0], targets)?;
        let batched = run_batch(model, (mask, rates), &starts, targets)?;
        if stepped != batched {
            let k = stepped
                .iter()
                .zip(&batched)
                .position(|(a, b)| a != b)
                .unwrap();
            return Err(format!(
                "{} {mask:?}: step and step_batch differ at tick {k}: {:?} vs {:?}",
                model.name(),
                stepped[k],
                batched[k]
            ));
        }
    }
    Ok(())
}

const DTS: [f64; 4] = [0.001, 0.005, 0.01, 0.03];
const SPEEDS: [f64; 3] = [0.5, 2.0, 6.0];
const ACCELERATIONS: [f64; 3] = [0.5, 5.0, 60.0];

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn every_combination_of_limits_holds_on_long_random_streams(
        r in 0..robots::names().len(),
        (d, s, a) in (0..DTS.len(), 0..SPEEDS.len(), 0..ACCELERATIONS.len()),
        jitter in any::<bool>(),
        u in prop::collection::vec(-1.0..1.0f64, 16 * 20),
    ) {
        let model = robots::all().swap_remove(r);
        let rates = Rates { dt: DTS[d], v: SPEEDS[s], a: ACCELERATIONS[a] };
        check_every_combination(&model, (rates, jitter), &u, 300).map_err(TestCaseError::fail)?;
    }
}

/// The same on every built-in robot, with a fixed stream (so that none is
/// left to chance) and the issue's rates (a = 1 rad/s², v = 2 rad/s,
/// dt = 0.01 s), with ticks of one length and of random lengths.
#[test]
fn every_combination_of_limits_holds_on_every_robot() {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let u: Vec<f64> = (0..16 * 20)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect();
    let rates = ISSUE;
    for model in robots::all() {
        for jitter in [false, true] {
            check_every_combination(&model, (rates, jitter), &u, 400).unwrap();
        }
    }
}

/// The first tick starts from rest: with a = 1 rad/s² and dt = 0.01 s, no
/// joint's first command exceeds 0.01 rad/s (issue: 2 rad/s, 200x), through
/// `step` and through `step_batch` without `previous`.
#[test]
fn the_first_tick_starts_from_rest() {
    let wam = robots::wam();
    let far = kinematics::fk(&wam, &[1.0; 7]).unwrap();
    let lim = [
        Limit::position(),
        Limit::Velocity(vec![2.0; 7]),
        Limit::Acceleration(vec![1.0; 7]),
    ];
    let tasks = vec![vec![Task::frame("tool", far)]];
    let mut ctl = Controller::new(&wam, tasks, &lim, ControlOptions::default()).unwrap();
    let q = wam.middle();
    let dq = ctl.step(&q, 0.01).unwrap();
    assert!(dq.iter().all(|v| v.abs() <= 0.01 + 1e-15), "{dq:?}");
    assert!(dq.iter().any(|v| v.abs() > 0.009), "{dq:?}");
    let mut out = vec![0.0; 14];
    ctl.step_batch(&[q.clone(), q].concat(), 0.01, None, None, &mut out)
        .unwrap();
    assert_eq!(&out[..7], &dq[..]);
    assert_eq!(&out[7..], &dq[..]);
}

/// The issue's reproducer: a posture 1 rad beyond the WAM's upper limits
/// (gain 100), position, velocity (2 rad/s) and acceleration (1 rad/s²)
/// limits, from the middle of the ranges (the issue: an abrupt stop at the
/// limits, 145x the acceleration bound with `step`, 135x with `step_batch`).
/// Every tick keeps all three bounds (printed: the largest acceleration
/// over its bound, 1.0 at most); the arm comes to rest by its limits.
#[test]
fn the_wam_brakes_onto_its_upper_limits() {
    let wam = robots::wam();
    let upper: Vec<f64> = wam.variables().iter().map(|v| v.upper).collect();
    let target: Vec<f64> = upper.iter().map(|u| u + 1.0).collect();
    let rates = ISSUE;
    let mask = Mask {
        position: true,
        velocity: true,
        acceleration: true,
    };
    let lim = limits(&wam, mask, rates);
    let tasks = vec![vec![Task::posture(target, 100.0)]];
    let mut ctl = Controller::new(&wam, tasks.clone(), &lim, ControlOptions::default()).unwrap();
    let batch_ctl = Controller::new(&wam, tasks, &lim, ControlOptions::default()).unwrap();
    let (mut q, mut qb) = (wam.middle(), wam.middle());
    let (mut prev, mut prev_b) = (vec![0.0; 7], vec![0.0; 7]);
    let mut out = vec![0.0; 7];
    let mut worst: f64 = 0.0;
    for k in 0..1500 {
        let dq = ctl.step(&q, rates.dt).unwrap();
        check_tick(&wam, (mask, rates), &q, &prev, &dq)
            .unwrap_or_else(|e| panic!("step, tick {k}: {e}"));
        batch_ctl
            .step_batch(&qb, rates.dt, None, Some(&prev_b), &mut out)
            .unwrap();
        check_tick(&wam, (mask, rates), &qb, &prev_b, &out)
            .unwrap_or_else(|e| panic!("batch, tick {k}: {e}"));
        for i in 0..7 {
            worst = worst.max((dq[i] - prev[i]).abs() / (rates.a * rates.dt));
            q[i] += dq[i] * rates.dt;
            qb[i] += out[i] * rates.dt;
        }
        prev = dq;
        prev_b.clone_from(&out);
    }
    println!("largest |dq - prev| / (a dt): {worst:.6}");
    // At rest in the joint-limit band (the activations release the posture
    // there and the joint-limit task holds the joints off the limits).
    for (i, v) in wam.variables().iter().enumerate() {
        let band = 0.1 * (v.upper - v.lower);
        assert!(q[i] > upper[i] - band, "q[{i}] = {} vs {}", q[i], upper[i]);
        assert!(prev[i].abs() < 1e-3, "still moving: {prev:?}");
    }
    assert_eq!(q, qb);
}
