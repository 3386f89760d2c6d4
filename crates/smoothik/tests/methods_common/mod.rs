//! Helpers shared by the `methods_*`, `solve_*` and scenario tests: nearby
//! goals made by FK, one-step runs, independent FK checks.
#![allow(dead_code)]

use nalgebra::DMatrix;
use smoothik::kinematics::task::{goal_distance, task_error};
use smoothik::kinematics::{fk, jacobian, Goal, TaskSpace, TaskWeights};
use smoothik::methods::ParamValue;
use smoothik::model::Model;
use smoothik::solve::{solve, IkResult, Options};

/// A small deterministic generator (tests must not depend on a seed file).
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in `[0, 1)`.
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[-a, a)`.
    pub fn sym(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next() - 1.0)
    }
}

/// `count` starts in the middle 60 % of every range, each with the goal
/// reached by FK at the start plus a random offset of at most `delta` per joint.
pub fn nearby_cases(
    model: &Model,
    task: TaskSpace,
    count: usize,
    delta: f64,
    seed: u64,
) -> Vec<(Vec<f64>, Goal)> {
    let mut rng = Lcg(seed);
    (0..count)
        .map(|_| {
            let q0: Vec<f64> = model
                .variables()
                .iter()
                .map(|v| v.middle() + 0.3 * (v.upper - v.lower) * rng.sym(1.0))
                .collect();
            let qg: Vec<f64> = q0.iter().map(|x| x + rng.sym(delta)).collect();
            (q0, Goal::of_pose(task, &fk(model, &qg).unwrap()))
        })
        .collect()
}

/// Parameter overrides from `(name, value)` pairs.
pub fn params(pairs: &[(&str, f64)]) -> Vec<(String, ParamValue)> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), ParamValue::Number(*v)))
        .collect()
}

/// Checks a result against the goal by independent FK: the reported errors
/// are the FK errors, and when converged they are within the tolerances.
pub fn check_by_fk(model: &Model, goal: &Goal, r: &IkResult, options: &Options) {
    let (dp, dr) = goal_distance(goal, &fk(model, &r.q).unwrap());
    assert!(
        (dp - r.position_error).abs() < 1e-12,
        "reported position error {} vs FK {dp}",
        r.position_error
    );
    assert!(
        (dr - r.orientation_error).abs() < 1e-12,
        "reported orientation error {} vs FK {dr}",
        r.orientation_error
    );
    assert_eq!(r.within_limits, model.within_limits(&r.q, 1e-9));
    if r.converged {
        assert!(
            dp <= options.tol_position && dr <= options.tol_orientation,
            "converged but FK error ({dp}, {dr})"
        );
    }
}

/// Solves every case with `id` and asserts each converges, checked by FK.
pub fn assert_all_converge(
    model: &Model,
    task: TaskSpace,
    id: &str,
    count: usize,
    delta: f64,
    options: &Options,
) {
    for (k, (q0, goal)) in nearby_cases(model, task, count, delta, 11)
        .iter()
        .enumerate()
    {
        let r = solve(model, goal, id, q0, options).unwrap();
        check_by_fk(model, goal, &r, options);
        assert!(
            r.converged,
            "{id} on {} case {k}: {} after {} iterations, errors ({}, {})",
            model.name(),
            r.status.name(),
            r.iterations,
            r.position_error,
            r.orientation_error
        );
        assert_eq!(r.method, id);
    }
}

/// One step of `id` from `q0` toward `goal` (trace on): returns `Δθ` and the result.
pub fn one_step(
    model: &Model,
    goal: &Goal,
    id: &str,
    q0: &[f64],
    overrides: &[(&str, f64)],
) -> (Vec<f64>, IkResult) {
    let options = Options {
        max_iter: 1,
        tol_position: 1e-15,
        tol_orientation: 1e-15,
        stall_window: 0,
        min_step: 0.0,
        trace: true,
        params: params(overrides),
        ..Options::default()
    };
    let r = solve(model, goal, id, q0, &options).unwrap();
    let t = r.trace.as_ref().unwrap();
    assert_eq!(
        t.steps(),
        1,
        "{id}: expected one step, status {}",
        r.status.name()
    );
    let dq = t
        .q_at(1)
        .iter()
        .zip(t.q_at(0))
        .map(|(a, b)| a - b)
        .collect();
    (dq, r)
}

/// The weighted task Jacobian at `q` (nalgebra, independent of the solver's).
pub fn task_jacobian(model: &Model, task: TaskSpace, q: &[f64]) -> DMatrix<f64> {
    let j6 = jacobian(model, q).unwrap();
    let rows = task.rows();
    DMatrix::from_fn(rows.len(), model.dof(), |r, c| j6[(rows[r], c)])
}

/// The task error at `q` (unit weights).
pub fn error_at(model: &Model, goal: &Goal, q: &[f64]) -> Vec<f64> {
    let mut e = vec![0.0; goal.task().dim()];
    task_error(
        goal,
        &fk(model, q).unwrap(),
        &TaskWeights::default(),
        &mut e,
    );
    e
}

/// The pseudoinverse step `J^† e` at `q` with nalgebra (full-rank `J`).
pub fn pinv_step(model: &Model, goal: &Goal, q: &[f64]) -> Vec<f64> {
    let j = task_jacobian(model, goal.task(), q);
    let e = nalgebra::DVector::from_vec(error_at(model, goal, q));
    let jp = j.transpose() * (&j * j.transpose()).try_inverse().unwrap();
    (jp * e).iter().copied().collect()
}

/// Largest violation of any joint limit over every state of a trace [rad].
pub fn max_violation(model: &Model, r: &IkResult) -> f64 {
    let t = r.trace.as_ref().expect("trace requested");
    (0..t.len())
        .map(|k| violation(model, t.q_at(k)))
        .fold(0.0, f64::max)
}

/// Largest violation of any joint limit at `q` [rad].
pub fn violation(model: &Model, q: &[f64]) -> f64 {
    model
        .variables()
        .iter()
        .zip(q)
        .map(|(v, &x)| (v.lower - x).max(x - v.upper).max(0.0))
        .fold(0.0, f64::max)
}

/// Asserts two vectors agree to `tol` (absolute, scaled by `1 + |want|_∞`).
pub fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    let scale = 1.0 + want.iter().map(|x| x.abs()).fold(0.0, f64::max);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= tol * scale, "{what}[{i}]: {g} vs {w}");
    }
}

/// On the WAM's pose goals (`cases` nearby cases from `seed`), for each
/// `γ_max` of `gamma_maxes`: every joint changes by at most `γ_max` per step
/// and every recorded `γ` (one per task direction) lies in `[0, γ_max]`
/// (`sdls` and `smooth` bound their steps so).
pub fn assert_steps_bounded(id: &str, gamma_maxes: &[f64], cases: usize, seed: u64) {
    let wam = smoothik::model::robots::wam();
    for &gamma_max in gamma_maxes {
        let o = Options {
            trace: true,
            params: params(&[("gamma_max", gamma_max)]),
            ..Options::default()
        };
        for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, cases, 1.0, seed) {
            let r = solve(&wam, &goal, id, &q0, &o).unwrap();
            let t = r.trace.as_ref().unwrap();
            assert_eq!(t.step_width, 6);
            for k in 0..t.steps() {
                let step = t
                    .q_at(k + 1)
                    .iter()
                    .zip(t.q_at(k))
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(step <= gamma_max + 1e-12, "{id}, step {k}: {step}");
                assert!(t
                    .step_at(k)
                    .iter()
                    .all(|&g| (0.0..=gamma_max + 1e-15).contains(&g)));
            }
        }
    }
}

/// Percentage of `count` Table 1 problems of the thesis (4R, goals by FK of
/// configurations drawn within the limits, start `q = 0`) that `id` solves
/// with `options` plus the parameter `overrides`.
pub fn table1_solved(id: &str, overrides: &[(&str, f64)], count: usize, options: &Options) -> f64 {
    let arm = smoothik::model::robots::planar4r();
    let mut rng = Lcg(7);
    let o = Options {
        params: params(overrides),
        ..options.clone()
    };
    let mut solved = 0;
    for _ in 0..count {
        let qg: Vec<f64> = arm
            .variables()
            .iter()
            .map(|v| v.upper * rng.sym(1.0))
            .collect();
        let goal = Goal::of_pose(TaskSpace::PlanarPosition, &fk(&arm, &qg).unwrap());
        let r = solve(&arm, &goal, id, &[0.0; 4], &o).unwrap();
        solved += usize::from(r.converged && r.position_error <= o.tol_position);
    }
    100.0 * solved as f64 / count as f64
}

/// With every joint of the 4R in the middle of its range (out of every
/// joint-limit band), `method`'s first step is the pseudoinverse step
/// `J^† e`; returns the result of that step (its trace recorded).
pub fn assert_mid_range_step_is_pinv(method: &str) -> IkResult {
    let arm = smoothik::model::robots::planar4r();
    let q0 = [0.3, 0.4, -0.2, 0.5];
    let goal = Goal::PlanarPosition(nalgebra::Vector2::new(0.5, 0.6));
    let (dq, r) = one_step(&arm, &goal, method, &q0, &[]);
    assert_close(&dq, &pinv_step(&arm, &goal, &q0), 1e-10, method);
    r
}
