//! The controller's limits where they cannot all hold (issue 26): a start
//! outside the range, a joint already too fast to stop, a previous command
//! beyond the velocity limit. The velocity limit holds, then the
//! acceleration limit, and the position limit yields with the least
//! overshoot (see `tests/control_limits.rs` for the feasible cases).

mod common;
mod control_limits_support;

use common::place;
use control_limits_support::{all_limits, check_tick, outside, tasks, Mask, Rates, ISSUE};
use smoothik::control::viability::{braking_distance, braking_speed};
use smoothik::control::{ControlOptions, ControlWorkspace, Controller, Task};
use smoothik::model::robots;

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
