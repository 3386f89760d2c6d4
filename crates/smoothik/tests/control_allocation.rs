//! No allocation in a controller step: with a prebuilt controller and a
//! warm workspace, `step_into` allocates nothing (frame, posture, manipulability,
//! joint-centring tasks, limits, joints in their activation band).

mod allocation_common;

use allocation_common::{fewest_allocations_of, take_turn};
use smoothik::control::{ControlOptions, ControlWorkspace, Controller, Limit, Task};
use smoothik::kinematics::{fk, TaskSpace};
use smoothik::model::robots;

/// Ten steps at `q` with a workspace warmed by one step allocate nothing.
fn assert_warm_steps_do_not_allocate(ctl: &Controller, q: &[f64]) {
    let mut ws = ControlWorkspace::new(ctl.model());
    let mut out = vec![0.0; q.len()];
    ctl.step_into(&mut ws, q, 0.01, None, &mut out).unwrap();
    let allocations = fewest_allocations_of(|| {
        for _ in 0..10 {
            ctl.step_into(&mut ws, q, 0.01, None, &mut out).unwrap();
        }
    });
    assert_eq!(allocations, 0);
    assert!(out.iter().all(|v| v.is_finite()));
}

#[test]
fn a_step_does_not_allocate() {
    let _turn = take_turn();
    let wam = robots::wam();
    let mut q = wam.middle();
    q[1] = wam.variables()[1].upper - 0.05; // in its activation band
    let tasks = vec![
        vec![Task::frame("tool", fk(&wam, &[0.3; 7]).unwrap())],
        vec![
            Task::posture(wam.middle(), 1.0),
            Task::Manipulability {
                space: TaskSpace::Pose,
                gain: 1.0,
                weight: 1.0,
            },
            Task::JointCentring {
                gain: 1.0,
                weight: 1.0,
            },
        ],
    ];
    let limits = [
        Limit::position(),
        Limit::Velocity(vec![2.0; 7]),
        Limit::Acceleration(vec![20.0; 7]),
    ];
    let ctl = Controller::new(&wam, tasks, &limits, ControlOptions::default()).unwrap();
    assert_warm_steps_do_not_allocate(&ctl, &q);
}

#[test]
fn a_step_with_stacked_levels_does_not_allocate() {
    let _turn = take_turn();
    // Weighted levels: frame + position + posture (16 rows), then a position
    // task stacked with joint centring; a workspace from ControlWorkspace::new
    // grows on its first step only.
    let wam = robots::wam();
    let mut q = wam.middle();
    q[1] = wam.variables()[1].upper - 0.05;
    let elbow = smoothik::kinematics::fk_frames(&wam, &q).unwrap()[4]
        .translation
        .vector;
    let tasks = vec![
        vec![
            Task::frame("tool", fk(&wam, &[0.3; 7]).unwrap()),
            Task::position("j4", elbow),
            Task::Posture {
                target: wam.middle(),
                gain: 1.0,
                weight: 0.1,
            },
        ],
        vec![
            Task::position("j2", elbow),
            Task::JointCentring {
                gain: 1.0,
                weight: 1.0,
            },
        ],
    ];
    let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
    let ctl = Controller::new(&wam, tasks, &limits, ControlOptions::default()).unwrap();
    assert_warm_steps_do_not_allocate(&ctl, &q);
}
