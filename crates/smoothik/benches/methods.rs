//! Criterion benchmarks of every registered method on the 4R arm (planar
//! position) and the WAM (full pose): for the iterative ones one iteration
//! (FK, Jacobian, task error, the method's step), and for all one whole
//! solve from a nearby start (direct solvers that do not apply to a robot
//! are skipped).
//!
//! Bench ids: `iteration/<robot>/<method>`, `solve/<robot>/<method>`, and
//! `iteration_transition/<robot>/<method>` for the joint-limit methods at a
//! configuration with two joints in their activation band (the continuous
//! inverse then sums 2^2 pseudoinverses).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use smoothik::kinematics::task::task_error;
use smoothik::kinematics::{compute_jacobian, fk, update_frames, Goal, TaskSpace, TaskWeights};
use smoothik::linalg::TaskMatrix;
use smoothik::methods::{base::activation, Method, Params, Scratch, Step, StepInput};
use smoothik::model::{robots, Model};
use smoothik::solve::iterate::fill_task_jacobian;
use smoothik::solve::registry::{self, Builder};
use smoothik::solve::{Options, Solver, SolverWorkspace};
use smoothik::Workspace;

/// A robot, its task, a start and a goal a little away from it.
struct Case {
    model: Model,
    task: TaskSpace,
    q0: Vec<f64>,
    goal: Goal,
}

fn case(model: Model, task: TaskSpace, q0: Vec<f64>, offset: f64) -> Case {
    let qg: Vec<f64> = q0
        .iter()
        .enumerate()
        .map(|(i, x)| x + offset * if i % 2 == 0 { 1.0 } else { -0.7 })
        .collect();
    let goal = Goal::of_pose(task, &fk(&model, &qg).unwrap());
    Case {
        model,
        task,
        q0,
        goal,
    }
}

fn cases() -> Vec<Case> {
    vec![
        case(
            robots::planar4r(),
            TaskSpace::PlanarPosition,
            vec![0.3, 0.5, -0.4, 0.6],
            0.2,
        ),
        case(
            robots::wam(),
            TaskSpace::Pose,
            vec![0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2],
            0.15,
        ),
    ]
}

/// `q` with the first and third variables inside their activation band
/// (`beta = 0.1` of the range, halfway into it), all others mid-range plus a bit.
fn two_in_transition(model: &Model) -> Vec<f64> {
    let q: Vec<f64> = model
        .variables()
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let range = v.upper - v.lower;
            if i == 0 || i == 2 {
                v.upper - 0.05 * range
            } else {
                v.middle() + 0.1 * range * if i % 2 == 0 { 1.0 } else { -1.0 }
            }
        })
        .collect();
    let active = model
        .variables()
        .iter()
        .zip(&q)
        .filter(|(v, &x)| {
            let h = activation(x, v.lower, v.upper, 0.1);
            h > 0.0 && h < 1.0
        })
        .count();
    assert_eq!(active, 2, "exactly two joints in transition");
    q
}

fn build(id: &str) -> Box<dyn Method> {
    let entry = registry::entry(id).unwrap();
    match entry.builder {
        Builder::Iterative(b) => b(&Params::defaults(entry.info)),
        Builder::Direct(_) => unreachable!("only iterative methods are benchmarked per iteration"),
    }
}

/// One iteration as the loop does it: FK, error, Jacobian, step.
fn bench_iteration(c: &mut Criterion, group: &str, case: &Case, q: &[f64], id: &str) {
    let method = build(id);
    let (model, task) = (&case.model, case.task);
    let weights = TaskWeights::default();
    let mut kin = Workspace::new(model);
    let mut scratch = Scratch::new();
    let mut step = Step::default();
    let mut jac = TaskMatrix::default();
    let mut err = [0.0; 6];
    let m = task.dim();
    c.bench_function(&format!("{group}/{}/{id}", model.name()), |b| {
        b.iter(|| {
            update_frames(model, &mut kin, black_box(q));
            task_error(&case.goal, &kin.tool, &weights, &mut err[..m]);
            compute_jacobian(model, &mut kin);
            fill_task_jacobian(task, &weights, &kin.jacobian, &mut jac);
            let input = StepInput {
                model,
                task,
                weights,
                q,
                error: &err[..m],
                jacobian: &jac,
                diagnostics: false,
            };
            method.step(&input, &mut kin, &mut scratch, &mut step);
            black_box(step.dq[0])
        })
    });
}

/// The parts of an iteration: kinematics, the SVD of the task Jacobian, the
/// continuous inverse with two joints in transition.
fn bench_parts(c: &mut Criterion) {
    for case in cases() {
        let (model, task) = (&case.model, case.task);
        let weights = TaskWeights::default();
        let mut kin = Workspace::new(model);
        let mut jac = TaskMatrix::default();
        let name = model.name();
        c.bench_function(&format!("parts/{name}/fk_jacobian"), |b| {
            b.iter(|| {
                update_frames(model, &mut kin, black_box(&case.q0));
                compute_jacobian(model, &mut kin);
                black_box(kin.jacobian[(0, 0)])
            })
        });
        fill_task_jacobian(task, &weights, &kin.jacobian, &mut jac);
        let mut svd = smoothik::linalg::Svd::new();
        c.bench_function(&format!("parts/{name}/svd"), |b| {
            b.iter(|| {
                svd.compute(black_box(&jac));
                black_box(svd.smallest())
            })
        });
        let mut fast = smoothik::linalg::PseudoInverse::new();
        let mut inv = smoothik::linalg::InverseMatrix::default();
        c.bench_function(&format!("parts/{name}/pinv_cholesky_form"), |b| {
            b.iter(|| {
                fast.form(black_box(&jac), &mut inv);
                black_box(inv[(0, 0)])
            })
        });
        let e = [0.01; 6];
        let mut dq = [0.0; 16];
        c.bench_function(&format!("parts/{name}/pinv_cholesky_apply"), |b| {
            b.iter(|| {
                fast.apply(black_box(&jac), &e[..jac.rows()], &mut dq);
                black_box(dq[0])
            })
        });
        let mut ci = smoothik::linalg::ContinuousInverse::new();
        let mut out = smoothik::linalg::InverseMatrix::default();
        let mut h = vec![1.0; model.dof()];
        h[0] = 0.3;
        h[2] = 0.6;
        c.bench_function(&format!("parts/{name}/continuous_inverse_2"), |b| {
            b.iter(|| black_box(ci.compute(black_box(&jac), &h, &mut out)))
        });
    }
}

fn bench_methods(c: &mut Criterion) {
    for case in cases() {
        let mut ws = SolverWorkspace::new(&case.model);
        // The thesis's tolerances (its experiments; not the library default).
        let options = Options {
            tol_position: 1e-4,
            tol_orientation: 1e-3,
            ..Options::default()
        };
        for info in registry::all() {
            let id = info.id;
            if info.iterative {
                bench_iteration(c, "iteration", &case, &case.q0, id);
            }
            let solver = Solver::new(id).unwrap();
            // Direct solvers (e.g. analytic ones) may not apply to every robot.
            if solver
                .solve_with(&case.model, &case.goal, &case.q0, &options, &mut ws)
                .is_err()
            {
                continue;
            }
            c.bench_function(&format!("solve/{}/{id}", case.model.name()), |b| {
                b.iter(|| {
                    let r = solver
                        .solve_with(
                            &case.model,
                            &case.goal,
                            black_box(&case.q0),
                            &options,
                            &mut ws,
                        )
                        .unwrap();
                    black_box(r.iterations)
                })
            });
        }
        let q = two_in_transition(&case.model);
        for id in registry::all()
            .filter(|i| i.iterative && i.handles_limits)
            .map(|i| i.id)
        {
            bench_iteration(c, "iteration_transition", &case, &q, id);
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_millis(800));
    targets = bench_parts, bench_methods
}
criterion_main!(benches);
