//! Property tests of the controller over random target streams on every
//! built-in robot: streams through the zero configuration (the stretched
//! arm: elbow and wrist singular on the WAM, the 4R, the iiwa, the UR5...),
//! streams that leave the workspace and come back, starts outside the
//! limits. Checked every tick: the integrated q never leaves its range (and
//! never moves away from it when it started outside), |q̇_i| <= v_i, no NaN;
//! and the command's Lipschitz constant in q and in the target, measured
//! along the streams (singular configurations included), stays bounded.
//! Half the cases weight a posture task into the frame task's level (a
//! stacked level of `6 + dof` rows) and put a joint-centring term into the
//! lower level's stack with a position task on a joint frame.

mod common;

use common::place;
use nalgebra::Vector3;
use proptest::prelude::*;
use smoothik::control::{ControlOptions, ControlWorkspace, Controller, Limit, Target, Task};
use smoothik::kinematics;
use smoothik::model::{robots, Model, Transform};

const DT: f64 = 0.01;
const SPEED: f64 = 2.0;
/// Bound asserted on the measured Lipschitz constants, `|Δq̇| / |Δx|`
/// [1/s per rad, or rad/s per m]. The smooth filter keeps every singular
/// value at least σ0 = 0.005, so the constant is bounded; a pseudoinverse's
/// grows without bound at a singularity.
const LIPSCHITZ_BOUND: f64 = 2.0e4;

/// A stream of tool targets: FK along a joint path from `a` through the
/// zero configuration to `b`, its positions pushed out by `stretch` in the
/// middle third (out of reach when `stretch > 1`).
fn stream(model: &Model, a: &[f64], b: &[f64], ticks: usize, stretch: f64) -> Vec<Transform> {
    (0..ticks)
        .map(|k| {
            let s = k as f64 / (ticks - 1) as f64;
            let q: Vec<f64> = a
                .iter()
                .zip(b)
                .map(|(x, y)| {
                    if s < 0.5 {
                        x * (1.0 - 2.0 * s)
                    } else {
                        y * (2.0 * s - 1.0)
                    }
                })
                .collect();
            let mut pose = kinematics::fk(model, &q).unwrap();
            if (1.0 / 3.0..2.0 / 3.0).contains(&s) {
                pose.translation.vector *= stretch;
            }
            pose
        })
        .collect()
}

fn controller(model: &Model, with_acceleration: bool, mixed: bool) -> Controller {
    let n = model.dof();
    let task = if model.is_planar() || n < 6 {
        let mut t = Task::position("tool", Vector3::zeros());
        if let (Task::Position(p), true) = (&mut t, model.is_planar()) {
            p.space = kinematics::TaskSpace::PlanarPosition;
        }
        t
    } else {
        Task::frame("tool", Transform::identity())
    };
    let mut tasks = vec![vec![task]];
    if mixed {
        tasks[0].push(Task::Posture {
            target: model.middle(),
            gain: 1.0,
            weight: 0.05,
        });
    }
    if n > 3 {
        tasks.push(vec![
            Task::JointCentring {
                gain: 0.5,
                weight: 1.0,
            },
            Task::Damping { weight: 0.5 },
        ]);
        if mixed {
            // A position task on the second joint's frame (its origin
            // held) joins the joint-space terms in one stack.
            let elbow = &model.joints()[1].name;
            let at = kinematics::fk_frames(model, &model.middle()).unwrap()[2];
            tasks[1].push(Task::position(elbow, at.translation.vector));
        }
    }
    let mut limits = vec![Limit::position(), Limit::Velocity(vec![SPEED; n])];
    if with_acceleration {
        limits.push(Limit::Acceleration(vec![50.0; n]));
    }
    Controller::new(model, tasks, &limits, ControlOptions::default()).unwrap()
}

fn target_of(model: &Model, pose: &Transform) -> Target {
    if model.is_planar() || model.dof() < 6 {
        Target::Position(pose.translation.vector)
    } else {
        Target::Pose(*pose)
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Distance of `x` outside `[l, u]` (0 inside).
fn outside(x: f64, l: f64, u: f64) -> f64 {
    (l - x).max(x - u).max(0.0)
}

/// Every target of `ctl` in order (for a per-call override), the first replaced by `first`.
fn targets_with(ctl: &Controller, first: Target) -> Vec<Target> {
    let mut all: Vec<Target> = ctl
        .tasks()
        .flatten()
        .filter_map(|t| match t {
            Task::Frame(f) => Some(Target::Pose(f.target)),
            Task::Position(p) => Some(Target::Position(p.target)),
            Task::Posture { target, .. } => Some(Target::Configuration(target.clone())),
            _ => None,
        })
        .collect();
    all[0] = first;
    all
}

/// Measured `|q̇(q + δ) - q̇(q)| / |δ|` and the same for a target moved by
/// `δ`, every command after the same previous command `prev` (the
/// acceleration limit's).
fn lipschitz(
    ctl: &Controller,
    (q, prev): (&[f64], &[f64]),
    target: &Target,
    dir: &[f64],
) -> (f64, f64) {
    let n = q.len();
    let eps = 1e-7;
    let mut ws = ControlWorkspace::new(ctl.model());
    ws.set_previous(prev).unwrap();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let t = targets_with(ctl, target.clone());
    ctl.step_into(&mut ws.clone(), q, DT, Some(&t), &mut a)
        .unwrap();
    let qd: Vec<f64> = q.iter().zip(dir).map(|(x, d)| x + eps * d).collect();
    ctl.step_into(&mut ws.clone(), &qd, DT, Some(&t), &mut b)
        .unwrap();
    let dq: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let in_q = norm(&dq) / (eps * norm(dir));
    let moved = match target {
        Target::Pose(p) => {
            let mut p = *p;
            p.translation.vector.x += eps;
            Target::Pose(p)
        }
        Target::Position(p) => Target::Position(p + Vector3::new(eps, 0.0, 0.0)),
        Target::Configuration(c) => Target::Configuration(c.clone()),
    };
    ctl.step_into(&mut ws, q, DT, Some(&targets_with(ctl, moved)), &mut b)
        .unwrap();
    let dq: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    (in_q, norm(&dq) / eps)
}

fn check_stream(
    model: &Model,
    start: &[f64],
    targets: &[Transform],
    (accel, mixed): (bool, bool),
    dirs: &[f64],
) -> Result<(f64, f64), TestCaseError> {
    let ctl_proto = controller(model, accel, mixed);
    let mut ctl = ctl_proto.clone();
    let n = model.dof();
    let mut q = start.to_vec();
    let mut ws = ControlWorkspace::new(model);
    let mut dq = vec![0.0; n];
    let (mut lq, mut lt) = (0.0f64, 0.0f64);
    for (k, pose) in targets.iter().enumerate() {
        let target = target_of(model, pose);
        ctl.set_target(0, 0, target.clone()).unwrap();
        ctl.step_into(&mut ws, &q, DT, None, &mut dq).unwrap();
        for (i, v) in model.variables().iter().enumerate() {
            prop_assert!(dq[i].is_finite(), "{}: NaN at tick {k}", model.name());
            prop_assert!(
                dq[i].abs() <= SPEED * (1.0 + 1e-12),
                "{}: |dq[{i}]| = {}",
                model.name(),
                dq[i]
            );
            let before = outside(q[i], v.lower, v.upper);
            let after = outside(q[i] + dq[i] * DT, v.lower, v.upper);
            prop_assert!(
                after <= before + 1e-12,
                "{}: q[{i}] left its range at tick {k}: {} -> {}",
                model.name(),
                before,
                after
            );
            q[i] += dq[i] * DT;
        }
        if k % 10 == 0 {
            let dir = &dirs[(k / 10 * n) % (dirs.len() - n)..][..n];
            let (a, b) = lipschitz(&ctl_proto, (&q, ws.previous(n)), &target, dir);
            lq = lq.max(a);
            lt = lt.max(b);
        }
    }
    prop_assert!(
        lq < LIPSCHITZ_BOUND && lt < LIPSCHITZ_BOUND,
        "{}: Lipschitz {lq} in q, {lt} in target",
        model.name()
    );
    Ok((lq, lt))
}

/// Robot index, start and end of the joint path, start configuration, stretch,
/// acceleration limit on or off, mixed levels or not, directions of the Lipschitz probes.
type Case = (
    usize,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    f64,
    (bool, bool),
    Vec<f64>,
);

fn case() -> impl Strategy<Value = Case> {
    (
        0..robots::names().len(),
        prop::collection::vec(-1.0..1.0f64, 16),
        prop::collection::vec(-1.0..1.0f64, 16),
        prop::collection::vec(-1.2..1.2f64, 16),
        prop::sample::select(vec![1.0, 1.6]),
        (any::<bool>(), any::<bool>()),
        prop::collection::vec(-1.0..1.0f64, 64),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn limits_hold_and_the_command_stays_continuous(
        (r, a, b, s, stretch, accel, dirs) in case()
    ) {
        let model = robots::all().swap_remove(r);
        let n = model.dof();
        let a = place(&model, &a[..n], 1.0);
        let b = place(&model, &b[..n], 1.0);
        let start = place(&model, &s[..n], 1.0);
        let targets = stream(&model, &a, &b, 150, stretch);
        check_stream(&model, &start, &targets, accel, &dirs)?;
    }
}

/// The stretched zero configuration (elbow and wrist singular) is a target
/// of the stream on every robot: the measured Lipschitz constants there are
/// printed and bounded.
#[test]
fn the_command_is_lipschitz_through_the_stretched_singularity_on_every_robot() {
    for model in robots::all() {
        let n = model.dof();
        let a: Vec<f64> = model.middle().iter().map(|m| m + 0.3).collect();
        let b: Vec<f64> = model.middle().iter().map(|m| m - 0.3).collect();
        let targets = stream(&model, &a, &b, 120, 1.0);
        let dirs: Vec<f64> = (0..64)
            .map(|i| ((i * 7919) % 13) as f64 / 6.0 - 1.0)
            .collect();
        for mixed in [false, true] {
            let (lq, lt) = check_stream(&model, &a, &targets, (false, mixed), &dirs).unwrap();
            println!(
                "{} (mixed levels: {mixed}): Lipschitz {lq:.1} in q, {lt:.1} in target (n = {n})",
                model.name()
            );
        }
    }
}
