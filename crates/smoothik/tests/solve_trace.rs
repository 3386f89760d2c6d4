//! Trace contents: shapes, states consistent with FK and the result, the
//! recorded step, smallest singular value, condition number and
//! activations; tracing does not change the result.

mod methods_common;

use methods_common::*;
use nalgebra::{DMatrix, Vector2};
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::methods::base::activation;
use smoothik::model::robots;
use smoothik::solve::{registry, solve, Options};

/// Ids of the iterative methods (the ones that record a trace).
fn iterative_ids() -> Vec<&'static str> {
    registry::all()
        .filter(|m| m.iterative)
        .map(|m| m.id)
        .collect()
}

fn traced() -> Options {
    Options {
        trace: true,
        ..Options::default()
    }
}

/// States: `iterations + 1` rows of `q`, the first is `q0`, the last the
/// result; `error` is the task-error norm at each state, by FK; step arrays
/// have one row per step.
#[test]
fn shapes_and_states() {
    let wam = robots::wam();
    let (q0, goal) = nearby_cases(&wam, TaskSpace::Pose, 1, 0.3, 7).remove(0);
    for id in iterative_ids() {
        let r = solve(&wam, &goal, id, &q0, &traced()).unwrap();
        let t = r.trace.as_ref().unwrap();
        assert_eq!(t.len(), r.iterations + 1, "{id}");
        assert_eq!(t.steps(), r.iterations);
        assert_eq!(t.q.len(), 7 * t.len());
        assert_eq!(t.activation.len(), 7 * t.steps());
        assert_eq!(t.step.len(), t.step_width * t.steps());
        assert_eq!(t.q_at(0), q0.as_slice());
        assert_eq!(t.q_at(r.iterations), r.q.as_slice());
        for k in 0..t.len() {
            let e = error_at(&wam, &goal, t.q_at(k));
            let norm = e.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((t.error[k] - norm).abs() < 1e-12, "{id} state {k}");
        }
    }
}

/// The step column: `α` for step-size methods, `γ_s` (one per task row) for
/// `sdls` and `smooth`.
#[test]
fn step_column() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.4, 0.6));
    let q0 = [0.3, 0.2, 0.1, 0.1];
    let o = Options {
        params: params(&[("alpha", 0.7)]),
        ..traced()
    };
    let t = solve(&arm, &goal, "pinv", &q0, &o).unwrap().trace.unwrap();
    assert_eq!(t.step_width, 1);
    assert!(t.step.iter().all(|&a| a == 0.7));
    for id in ["sdls", "smooth"] {
        let t = solve(&arm, &goal, id, &q0, &traced())
            .unwrap()
            .trace
            .unwrap();
        assert_eq!(t.step_width, 2, "{id}");
        assert!(t.step.iter().all(|g| g.is_finite() && *g >= 0.0));
    }
}

/// `sigma_min` is the smallest singular value of the task Jacobian at each
/// state (nalgebra), and for `pinv` the condition number is `σ_max / σ_min`.
#[test]
fn singular_values_and_condition() {
    let wam = robots::wam();
    let (q0, goal) = nearby_cases(&wam, TaskSpace::Pose, 1, 0.3, 9).remove(0);
    for id in iterative_ids() {
        let r = solve(&wam, &goal, id, &q0, &traced()).unwrap();
        let t = r.trace.as_ref().unwrap();
        for k in 0..t.steps() {
            let j = task_jacobian(&wam, TaskSpace::Pose, t.q_at(k));
            let s = DMatrix::from(j).singular_values();
            let (lo, hi) = (s.min(), s.max());
            assert!(
                (t.sigma_min[k] - lo).abs() < 1e-10,
                "{id} step {k}: {} vs {lo}",
                t.sigma_min[k]
            );
            assert!(
                t.condition[k] >= 1.0 - 1e-12 && t.condition[k].is_finite(),
                "{id}: {}",
                t.condition[k]
            );
            if id == "pinv" {
                assert!((t.condition[k] - hi / lo).abs() < 1e-8 * hi / lo);
            }
        }
    }
}

/// Activations: for the methods that handle limits through eq. (28), the
/// recorded `h_i` is the activation at each state; other methods record 0.
#[test]
fn activations() {
    let arm = robots::planar4r();
    let goal = Goal::PlanarPosition(Vector2::new(0.0, 0.1));
    let q0 = [1.4, 1.2, -0.3, 0.2];
    for id in [
        "tp_clamping",
        "clamping",
        "cont_tp_clamping",
        "cont_tp_clamping_sf",
        "smooth",
    ] {
        let r = solve(&arm, &goal, id, &q0, &traced()).unwrap();
        let t = r.trace.as_ref().unwrap();
        let beta = r.params.get("beta").unwrap();
        for k in 0..t.steps() {
            for (i, v) in arm.variables().iter().enumerate() {
                assert_eq!(
                    t.activation_at(k)[i],
                    activation(t.q_at(k)[i], v.lower, v.upper, beta),
                    "{id}"
                );
            }
        }
        assert!(t.activation_at(0)[0] > 0.0);
    }
    let t = solve(&arm, &goal, "pinv", &q0, &traced())
        .unwrap()
        .trace
        .unwrap();
    assert!(t.activation.iter().all(|&h| h == 0.0));
}

/// The trace is off by default, and turning it on does not change the
/// result by a single bit (diagnostics never feed back into the steps).
#[test]
fn tracing_does_not_change_the_result() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 3, 0.5, 13) {
        for id in iterative_ids() {
            let plain = solve(&wam, &goal, id, &q0, &Options::default()).unwrap();
            assert!(plain.trace.is_none());
            let traced = solve(&wam, &goal, id, &q0, &traced()).unwrap();
            assert_eq!(plain.q, traced.q, "{id}");
            assert_eq!(
                (plain.status, plain.iterations),
                (traced.status, traced.iterations)
            );
        }
    }
}
