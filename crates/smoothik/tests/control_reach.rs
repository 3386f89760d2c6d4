//! The controller reaches reachable constant targets, on every built-in
//! robot, and tracks through singular configurations.

use smoothik::control::{ControlOptions, Controller, InverseOperator, Limit, Task};
use smoothik::kinematics::{self, task::goal_distance, Goal, TaskSpace};
use smoothik::model::{robots, Model};

fn space(model: &Model) -> TaskSpace {
    if model.is_planar() {
        TaskSpace::PlanarPosition
    } else if model.dof() >= 6 {
        TaskSpace::Pose
    } else {
        TaskSpace::Position
    }
}

fn tracking_task(model: &Model, target_q: &[f64]) -> Task {
    let pose = kinematics::fk(model, target_q).unwrap();
    match space(model) {
        TaskSpace::Pose => Task::frame("tool", pose),
        s => {
            let mut t = Task::position("tool", pose.translation.vector);
            if let Task::Position(p) = &mut t {
                p.space = s;
            }
            t
        }
    }
}

/// Runs `ticks` ticks of `dt` from `q`, returning the final configuration.
fn run(ctl: &mut Controller, q: &mut [f64], dt: f64, ticks: usize) {
    for _ in 0..ticks {
        let dq = ctl.step(q, dt).unwrap();
        for (x, v) in q.iter_mut().zip(&dq) {
            *x += v * dt;
        }
    }
}

/// A target near the start, in the interior of the range.
fn nearby(model: &Model, scale: f64) -> (Vec<f64>, Vec<f64>) {
    let mid = model.middle();
    let start: Vec<f64> = model
        .variables()
        .iter()
        .zip(&mid)
        .map(|(v, m)| {
            if v.is_bounded() {
                m + 0.1 * (v.upper - v.lower)
            } else {
                0.3
            }
        })
        .collect();
    let goal: Vec<f64> = model
        .variables()
        .iter()
        .zip(&start)
        .enumerate()
        .map(|(i, (v, s))| {
            let step = if v.is_bounded() {
                scale * (v.upper - v.lower)
            } else {
                scale
            };
            s + if i % 2 == 0 { step } else { -step }
        })
        .collect();
    (start, goal)
}

#[test]
fn reachable_constant_target_is_reached_on_every_robot() {
    for model in robots::all() {
        let (mut q, goal_q) = nearby(&model, 0.05);
        let task = tracking_task(&model, &goal_q);
        let limits = [Limit::position(), Limit::Velocity(vec![2.0; model.dof()])];
        let mut ctl =
            Controller::new(&model, vec![vec![task]], &limits, ControlOptions::default()).unwrap();
        let gain_task = ctl.tasks().next().unwrap()[0].clone();
        let _ = gain_task;
        run(&mut ctl, &mut q, 0.01, 2000);
        let goal = Goal::of_pose(space(&model), &kinematics::fk(&model, &goal_q).unwrap());
        let (dp, dr) = goal_distance(&goal, &kinematics::fk(&model, &q).unwrap());
        assert!(
            dp < 1e-4 && dr < 1e-3,
            "{}: left {dp} m, {dr} rad",
            model.name()
        );
        assert!(model.within_limits(&q, 1e-9), "{}", model.name());
    }
}

#[test]
fn every_inverse_operator_reaches_a_wam_target() {
    let model = robots::wam();
    for op in InverseOperator::every() {
        let (mut q, goal_q) = nearby(&model, 0.05);
        let task = tracking_task(&model, &goal_q);
        let options = ControlOptions {
            inverse: op,
            gamma_max: None,
        };
        let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
        let mut ctl = Controller::new(&model, vec![vec![task]], &limits, options).unwrap();
        run(&mut ctl, &mut q, 0.01, 2000);
        let goal = Goal::of_pose(TaskSpace::Pose, &kinematics::fk(&model, &goal_q).unwrap());
        let (dp, dr) = goal_distance(&goal, &kinematics::fk(&model, &q).unwrap());
        assert!(
            dp < 1e-4 && dr < 1e-3,
            "{}: left {dp} m, {dr} rad",
            op.name()
        );
    }
}
