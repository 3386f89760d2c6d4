//! The shared beds of `tests/control_limits.rs` and
//! `tests/control_limits_infeasible.rs`: subsets of the limits, random
//! target streams, one tick's check against the limits, and runs through
//! `step` and `step_batch`.
// Each test file uses a part of it.
#![allow(dead_code)]

use nalgebra::Vector3;
use smoothik::control::{ControlOptions, Controller, Limit, StepBatch, Target, Task};
use smoothik::kinematics::{self, TaskSpace};
use smoothik::model::Model;

use crate::common::place;

/// Which limits a controller has.
#[derive(Debug, Clone, Copy)]
pub struct Mask {
    pub position: bool,
    pub velocity: bool,
    pub acceleration: bool,
}

/// Every subset of the three limits.
pub fn masks() -> impl Iterator<Item = Mask> {
    (0..8).map(|m| Mask {
        position: m & 1 != 0,
        velocity: m & 2 != 0,
        acceleration: m & 4 != 0,
    })
}

/// A stream's tick, speed and acceleration limits \[s, rad/s, rad/s²\].
#[derive(Debug, Clone, Copy)]
pub struct Rates {
    pub dt: f64,
    pub v: f64,
    pub a: f64,
}

pub fn limits(model: &Model, mask: Mask, rates: Rates) -> Vec<Limit> {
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
pub fn tasks(model: &Model) -> Vec<Vec<Task>> {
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
pub fn stream(model: &Model, u: &[f64], ticks: usize, segments: usize) -> Vec<[Target; 2]> {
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
pub fn check_tick(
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
pub fn run_step(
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
pub fn run_batch(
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

pub fn all_limits(model: &Model, rates: Rates) -> Vec<Limit> {
    let mask = Mask {
        position: true,
        velocity: true,
        acceleration: true,
    };
    limits(model, mask, rates)
}

/// Distance of `x` outside `[l, u]` (0 inside).
pub fn outside(x: f64, l: f64, u: f64) -> f64 {
    (l - x).max(x - u).max(0.0)
}

/// The issue's rates: dt = 0.01 s, v = 2 rad/s, a = 1 rad/s².
pub const ISSUE: Rates = Rates {
    dt: 0.01,
    v: 2.0,
    a: 1.0,
};
