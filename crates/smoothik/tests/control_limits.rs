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
//! least overshoot: tested below, as is the WAM reproducer of the issue.

mod common;

use common::place;
use nalgebra::Vector3;
use proptest::prelude::*;
use smoothik::control::viability::{braking_distance, braking_speed};
use smoothik::control::{
    ControlOptions, ControlWorkspace, Controller, Limit, StepBatch, Target, Task,
};
use smoothik::kinematics::{self, TaskSpace};
use smoothik::model::{robots, Model};

/// Which limits a controller has.
#[derive(Debug, Clone, Copy)]
struct Mask {
    position: bool,
    velocity: bool,
    acceleration: bool,
}

/// Every subset of the three limits.
fn masks() -> impl Iterator<Item = Mask> {
    (0..8).map(|m| Mask {
        position: m & 1 != 0,
        velocity: m & 2 != 0,
        acceleration: m & 4 != 0,
    })
}

/// A stream's tick, speed and acceleration limits \[s, rad/s, rad/s²\].
#[derive(Debug, Clone, Copy)]
struct Rates {
    dt: f64,
    v: f64,
    a: f64,
}

fn limits(model: &Model, mask: Mask, rates: Rates) -> Vec<Limit> {
    let n = model.dof();
    let mut out = Vec::new();
    if mask.position {
        out.push(Limit::position());
    }
    if mask.velocity {
        out.push(Limit::Velocity(vec![rates.v; n]));
    }
    if mask.acceleration {
        out.push(Limit::Acceleration(vec![rates.a; n]));
    }
    out
}

/// A tool task (frame, or position on planar and short arms) with a high
/// gain, then a posture task that pulls hard toward its target.
fn tasks(model: &Model) -> Vec<Vec<Task>> {
    let tool = if model.is_planar() || model.dof() < 6 {
        let mut t = Task::position("tool", Vector3::zeros());
        if let (Task::Position(p), true) = (&mut t, model.is_planar()) {
            p.space = TaskSpace::PlanarPosition;
        }
        t
    } else {
        let mut t = Task::frame("tool", kinematics::fk(model, &model.middle()).unwrap());
        if let Task::Frame(f) = &mut t {
            f.gain = 20.0;
        }
        t
    };
    vec![vec![tool], vec![Task::posture(model.middle(), 50.0)]]
}

/// The targets of every tick: segments of `ticks / segments` ticks, each
/// with a tool target (FK of a configuration in range) and a posture target
/// up to a quarter of the range beyond the limits, jumping between segments.
fn stream(model: &Model, u: &[f64], ticks: usize, segments: usize) -> Vec<[Target; 2]> {
    let n = model.dof();
    let seg: Vec<[Target; 2]> = (0..segments)
        .map(|s| {
            let a = &u[(2 * s * n) % (u.len() - n)..][..n];
            let b = &u[((2 * s + 1) * n) % (u.len() - n)..][..n];
            let pose = kinematics::fk(model, &place(model, a, 0.9)).unwrap();
            let tool = if model.is_planar() || n < 6 {
                Target::Position(pose.translation.vector)
            } else {
                Target::Pose(pose)
            };
            [tool, Target::Configuration(place(model, b, 1.5))]
        })
        .collect();
    (0..ticks)
        .map(|k| seg[k * segments / ticks].clone())
        .collect()
}

/// Checks one tick's command `dq` at `q` after `prev` against the limits of `mask`.
fn check_tick(
    model: &Model,
    (mask, rates): (Mask, Rates),
    q: &[f64],
    prev: &[f64],
    dq: &[f64],
) -> Result<(), String> {
    let dt = rates.dt;
    for (i, v) in model.variables().iter().enumerate() {
        if !dq[i].is_finite() {
            return Err(format!("dq[{i}] = {}", dq[i]));
        }
        if mask.velocity && dq[i].abs() > rates.v * (1.0 + 1e-12) {
            return Err(format!("|dq[{i}]| = {} > {}", dq[i].abs(), rates.v));
        }
        let jump = (dq[i] - prev[i]).abs();
        let allowed = rates.a * dt * (1.0 + 1e-9) + 1e-12 * (1.0 + prev[i].abs());
        if mask.acceleration && jump > allowed {
            return Err(format!(
                "|dq[{i}] - prev| = {jump} > a dt = {} ({:.1}x)",
                rates.a * dt,
                jump / (rates.a * dt)
            ));
        }
        let next = q[i] + dq[i] * dt;
        let tol = 1e-12 * (1.0 + v.lower.abs().max(v.upper.abs()));
        if mask.position && v.is_bounded() && !(next >= v.lower - tol && next <= v.upper + tol) {
            return Err(format!(
                "q[{i}] + dq dt = {next} outside [{}, {}]",
                v.lower, v.upper
            ));
        }
    }
    Ok(())
}

/// Runs `targets` through `step` (targets set on the controller) from
/// `start` at rest, checking every tick; returns the commands.
fn run_step(
    model: &Model,
    limits_of: (Mask, Rates),
    start: &[f64],
    (targets, dts): (&[[Target; 2]], &[f64]),
) -> Result<Vec<Vec<f64>>, String> {
    let (mask, rates) = limits_of;
    let lim = limits(model, mask, rates);
    let mut ctl = Controller::new(model, tasks(model), &lim, ControlOptions::default()).unwrap();
    let mut q = start.to_vec();
    let mut prev = vec![0.0; model.dof()];
    let mut out = Vec::with_capacity(targets.len());
    for (k, [tool, posture]) in targets.iter().enumerate() {
        ctl.set_target(0, 0, tool.clone()).unwrap();
        ctl.set_target(1, 0, posture.clone()).unwrap();
        let rates = Rates {
            dt: dts[k],
            ..rates
        };
        let dq = ctl.step(&q, rates.dt).unwrap();
        check_tick(model, (mask, rates), &q, &prev, &dq)
            .map_err(|e| format!("{} {mask:?} {rates:?}, step, tick {k}: {e}", model.name()))?;
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += d * rates.dt;
        }
        prev.clone_from(&dq);
        out.push(dq);
    }
    Ok(out)
}

/// Runs `targets` through `step_batch` for robots starting at `starts`
/// (rows), the previous commands passed back every tick (none on the
/// first), checking every row of every tick; returns row 0's commands.
fn run_batch(
    model: &Model,
    limits_of: (Mask, Rates),
    starts: &[Vec<f64>],
    (targets, dts): (&[[Target; 2]], &[f64]),
) -> Result<Vec<Vec<f64>>, String> {
    let (mask, rates) = limits_of;
    let n = model.dof();
    let lim = limits(model, mask, rates);
    let ctl = Controller::new(model, tasks(model), &lim, ControlOptions::default()).unwrap();
    let mut qs: Vec<f64> = starts.concat();
    let rows = starts.len();
    let mut prev = vec![0.0; qs.len()];
    let mut out = vec![0.0; qs.len()];
    let mut first = Vec::with_capacity(targets.len());
    for (k, t) in targets.iter().enumerate() {
        let rates = Rates {
            dt: dts[k],
            ..rates
        };
        let row_targets = vec![t.to_vec(); rows];
        let batch = StepBatch {
            qs: &qs,
            dt: rates.dt,
            targets: Some(&row_targets),
            previous: (k > 0).then_some(prev.as_slice()),
        };
        ctl.step_batch_with(&batch, &mut out, &Default::default())
            .unwrap();
        for r in 0..rows {
            let at = r * n..(r + 1) * n;
            check_tick(
                model,
                (mask, rates),
                &qs[at.clone()],
                &prev[at.clone()],
                &out[at],
            )
            .map_err(|e| {
                format!(
                    "{} {mask:?} {rates:?}, batch row {r}, tick {k}: {e}",
                    model.name()
                )
            })?;
        }
        for (x, d) in qs.iter_mut().zip(&out) {
            *x += d * rates.dt;
        }
        prev.clone_from(&out);
        first.push(out[..n].to_vec());
    }
    Ok(first)
}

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

/// The issue's rates: dt = 0.01 s, v = 2 rad/s, a = 1 rad/s².
const ISSUE: Rates = Rates {
    dt: 0.01,
    v: 2.0,
    a: 1.0,
};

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

fn all_limits(model: &Model, rates: Rates) -> Vec<Limit> {
    let mask = Mask {
        position: true,
        velocity: true,
        acceleration: true,
    };
    limits(model, mask, rates)
}

/// Distance of `x` outside `[l, u]` (0 inside).
fn outside(x: f64, l: f64, u: f64) -> f64 {
    (l - x).max(x - u).max(0.0)
}

/// A start outside the range, at rest: the velocity and acceleration limits
/// hold on every tick, the position limit yields (no joint moves farther
/// out), the joints come back as fast as those two allow, and once inside
/// they stay inside. On every robot.
#[test]
fn a_start_outside_the_range_comes_back_within_the_velocity_and_acceleration_limits() {
    let rates = Rates {
        dt: 0.01,
        v: 2.0,
        a: 5.0,
    };
    let free = Mask {
        position: false,
        velocity: true,
        acceleration: true,
    };
    for model in robots::all() {
        let n = model.dof();
        let lim = all_limits(&model, rates);
        let mut ctl =
            Controller::new(&model, tasks(&model), &lim, ControlOptions::default()).unwrap();
        let u: Vec<f64> = (0..n)
            .map(|i| if i % 2 == 0 { 1.3 } else { -1.2 })
            .collect();
        let mut q = place(&model, &u, 1.0);
        let mut prev = vec![0.0; n];
        let mut inside = vec![false; n];
        for k in 0..800 {
            let dq = ctl.step(&q, rates.dt).unwrap();
            check_tick(&model, (free, rates), &q, &prev, &dq)
                .unwrap_or_else(|e| panic!("{} tick {k}: {e}", model.name()));
            for (i, v) in model.variables().iter().enumerate() {
                let before = outside(q[i], v.lower, v.upper);
                q[i] += dq[i] * rates.dt;
                let after = outside(q[i], v.lower, v.upper);
                assert!(
                    after <= before + 1e-12,
                    "{} q[{i}] moved out at tick {k}",
                    model.name()
                );
                if inside[i] {
                    assert!(
                        after <= 1e-12,
                        "{} q[{i}] left its range at tick {k}",
                        model.name()
                    );
                }
                inside[i] |= after == 0.0;
            }
            prev = dq;
        }
        assert!(inside.iter().all(|&b| b), "{}: {inside:?}", model.name());
    }
}

/// A joint already too fast to stop before its limit (2 rad/s toward a limit
/// 0.05 rad away, a = 1 rad/s²: its stop needs 2 rad): it brakes by exactly
/// `a dt` every tick, overshoots by the least possible distance (the
/// discrete braking distance, less the room it had), comes back and stays
/// within the range; the velocity and acceleration limits hold throughout.
#[test]
fn a_joint_too_fast_to_stop_brakes_as_hard_as_allowed() {
    let wam = robots::wam();
    let rates = ISSUE;
    let lim = all_limits(&wam, rates);
    let upper = wam.variables()[0].upper;
    let tasks = vec![vec![Task::posture(wam.middle(), 1.0)]];
    let ctl = Controller::new(&wam, tasks, &lim, ControlOptions::default()).unwrap();
    let mut q = wam.middle();
    q[0] = upper - 0.05;
    let mut prev = vec![0.0; 7];
    prev[0] = 2.0;
    let mut ws = ControlWorkspace::new(&wam);
    ws.set_previous(&prev).unwrap();
    let step = rates.a * rates.dt;
    // Its first command is already braked: 2 - a dt.
    let expected_peak = q[0] + braking_distance(2.0 - step, rates.dt, step);
    let free = Mask {
        position: false,
        velocity: true,
        acceleration: true,
    };
    let (mut peak, mut back) = (q[0], false);
    let mut dq = vec![0.0; 7];
    for k in 0..2000 {
        ctl.step_into(&mut ws, &q.clone(), rates.dt, None, &mut dq)
            .unwrap();
        check_tick(&wam, (free, rates), &q, &prev, &dq).unwrap_or_else(|e| panic!("tick {k}: {e}"));
        if prev[0] - step > braking_speed(upper - q[0], rates.dt, step) {
            // Still too fast for the reserve: the hardest braking allowed.
            assert!(
                (dq[0] - (prev[0] - step)).abs() < 1e-12,
                "tick {k}: {} after {}",
                dq[0],
                prev[0]
            );
        }
        q[0] += dq[0] * rates.dt;
        for i in 1..7 {
            q[i] += dq[i] * rates.dt;
        }
        peak = peak.max(q[0]);
        if back {
            assert!(q[0] <= upper + 1e-12, "left again at tick {k}: {}", q[0]);
        }
        back |= q[0] <= upper && peak > upper;
        prev.clone_from(&dq);
    }
    assert!(
        (peak - expected_peak).abs() < 1e-9,
        "peak {peak} vs {expected_peak}"
    );
    assert!(back, "never came back: {}", q[0]);
}

/// A previous command beyond the velocity limit (5 rad/s, limit 2 rad/s):
/// the velocity limit holds (the command is 2 rad/s at most) and the
/// acceleration limit yields to it, for that tick only.
#[test]
fn a_previous_command_beyond_the_velocity_limit_yields_to_it() {
    let wam = robots::wam();
    let rates = ISSUE;
    let lim = all_limits(&wam, rates);
    let tasks = vec![vec![Task::posture(wam.middle(), 1.0)]];
    let ctl = Controller::new(&wam, tasks, &lim, ControlOptions::default()).unwrap();
    let q = wam.middle();
    let mut prev = vec![0.0; 7];
    prev[3] = 5.0;
    prev[4] = -5.0;
    let mut out = vec![0.0; 7];
    ctl.step_batch(&q, rates.dt, None, Some(&prev), &mut out)
        .unwrap();
    assert_eq!(out[3], 2.0);
    assert_eq!(out[4], -2.0);
    // The next tick is within both again.
    let next: Vec<f64> = q.iter().zip(&out).map(|(x, d)| x + d * rates.dt).collect();
    let mut again = vec![0.0; 7];
    ctl.step_batch(&next, rates.dt, None, Some(&out), &mut again)
        .unwrap();
    for i in 0..7 {
        assert!(again[i].abs() <= 2.0 && (again[i] - out[i]).abs() <= rates.a * rates.dt + 1e-15);
    }
}
