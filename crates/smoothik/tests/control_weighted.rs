//! Tasks weighted within one priority level: the level is the weighted
//! least-squares stack of its tasks' rows (each scaled by `sqrt(w / w_max)`).
//!
//! Checked against an independent dense solve (nalgebra's SVD pseudoinverse
//! of the stacked rows, Jacobians by central differences of FK): equal and
//! unequal weights solve the weighted normal equations; a dominant weight
//! gives the first task's solution (the strict priority with the
//! pseudoinverse, the first task alone with the smooth filter, which filters
//! the vanishing rows away); scaling every weight changes nothing; a task of
//! weight 0 changes nothing (the stacked path against the 6-row path).

use nalgebra::{DMatrix, DVector, Vector3};
use smoothik::control::{
    ControlOptions, ControlWorkspace, Controller, InverseOperator, Limit, Target, Task,
};
use smoothik::kinematics::{fk, fk_frames};
use smoothik::model::{robots, Model, Transform};

const DT: f64 = 0.01;

fn q0() -> Vec<f64> {
    vec![0.3, 0.6, -0.4, 1.2, 0.2, 0.5, -0.3]
}

/// World pose of the tool (`None`) or of joint `j`'s frame at `q`.
fn pose(model: &Model, q: &[f64], joint: Option<usize>) -> Transform {
    match joint {
        None => fk(model, q).unwrap(),
        Some(j) => fk_frames(model, q).unwrap()[j + 1],
    }
}

/// The 6 x n geometric Jacobian `[v; w]` by central differences of FK.
fn jacobian(model: &Model, q: &[f64], joint: Option<usize>) -> DMatrix<f64> {
    let n = q.len();
    let h = 1e-6;
    let mut j = DMatrix::zeros(6, n);
    for k in 0..n {
        let (mut a, mut b) = (q.to_vec(), q.to_vec());
        a[k] += h;
        b[k] -= h;
        let (pa, pb) = (pose(model, &a, joint), pose(model, &b, joint));
        let v = (pa.translation.vector - pb.translation.vector) / (2.0 * h);
        // Small rotation R = I + [θ]x: θ from its skew part (sin θ ≈ θ).
        let r = pa.rotation * pb.rotation.inverse();
        let m = r.matrix();
        let theta = Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
        let w = theta / (4.0 * h);
        for r in 0..3 {
            j[(r, k)] = v[r];
            j[(r + 3, k)] = w[r];
        }
    }
    j
}

/// A pose target at the tool's current orientation, `dp` away: its error is `[dp; 0]`.
fn frame_target(model: &Model, q: &[f64], dp: Vector3<f64>) -> Transform {
    let mut t = pose(model, q, None);
    t.translation.vector += dp;
    t
}

fn controller(tasks: Vec<Vec<Task>>, limits: &[Limit], op: InverseOperator) -> Controller {
    let options = ControlOptions {
        inverse: op,
        gamma_max: None,
    };
    Controller::new(&robots::wam(), tasks, limits, options).unwrap()
}

fn weighted(mut t: Task, w: f64) -> Task {
    match &mut t {
        Task::Frame(f) => f.weight = w,
        Task::Position(p) => p.weight = w,
        Task::Posture { weight, .. } | Task::Damping { weight } => *weight = w,
        Task::Manipulability { weight, .. } | Task::JointCentring { weight, .. } => *weight = w,
    }
    t
}

fn step(ctl: &Controller, q: &[f64]) -> Vec<f64> {
    let mut ws = ctl.new_workspace();
    let mut out = vec![0.0; q.len()];
    ctl.step_into(&mut ws, q, DT, None, &mut out).unwrap();
    out
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The dense weighted least-squares displacement: rows `sqrt(w_i) J_i`,
/// right-hand sides `sqrt(w_i) e_i`, solved by nalgebra's pseudoinverse.
fn dense_solve(blocks: &[(f64, DMatrix<f64>, DVector<f64>)]) -> Vec<f64> {
    let top = blocks.iter().map(|b| b.0).fold(0.0, f64::max);
    let rows: usize = blocks.iter().map(|b| b.1.nrows()).sum();
    let n = blocks[0].1.ncols();
    let (mut a, mut e) = (DMatrix::zeros(rows, n), DVector::zeros(rows));
    let mut r = 0;
    for (w, j, err) in blocks {
        let s = (w / top).sqrt();
        a.rows_mut(r, j.nrows()).copy_from(&(j * s));
        e.rows_mut(r, j.nrows()).copy_from(&(err * s));
        r += j.nrows();
    }
    let x = a.clone().pseudo_inverse(1e-12).unwrap() * &e;
    // The weighted normal equations hold: Aᵀ (A x - e) = 0.
    let residual = a.transpose() * (&a * &x - &e);
    assert!(residual.norm() < 1e-9 * (1.0 + e.norm()), "{residual}");
    x.iter().copied().collect()
}

#[test]
fn equal_and_unequal_weights_solve_the_weighted_normal_equations() {
    let wam = robots::wam();
    let q = q0();
    let dp_tool = Vector3::new(0.05, -0.03, 0.04);
    let elbow = pose(&wam, &q, Some(3)).translation.vector;
    let dp_elbow = Vector3::new(-0.02, 0.04, 0.01);
    for (wa, wb) in [(1.0, 1.0), (1.0, 0.3), (0.2, 5.0)] {
        let tasks = vec![vec![
            weighted(Task::frame("tool", frame_target(&wam, &q, dp_tool)), wa),
            weighted(Task::position("j4", elbow + dp_elbow), wb),
        ]];
        let ctl = controller(tasks, &[], InverseOperator::Pinv);
        let dq = step(&ctl, &q);
        let ja = jacobian(&wam, &q, None);
        let jb = jacobian(&wam, &q, Some(3)).rows(0, 3).into_owned();
        let ea = DVector::from_iterator(6, dp_tool.iter().chain(&[0.0; 3]).map(|x| x * DT));
        let eb = DVector::from_iterator(3, dp_elbow.iter().map(|x| x * DT));
        let expected = dense_solve(&[(wa, ja, ea), (wb, jb, eb)]);
        let got: Vec<f64> = dq.iter().map(|v| v * DT).collect();
        assert!(
            max_diff(&got, &expected) < 1e-8,
            "weights ({wa}, {wb}): {got:?} vs {expected:?}"
        );
    }
}

#[test]
fn a_frame_and_a_posture_in_one_level_are_one_weighted_stack() {
    let wam = robots::wam();
    let q = q0();
    let dp = Vector3::new(0.04, 0.02, -0.03);
    let reference = vec![0.0, 0.4, 0.0, 1.0, 0.0, 0.3, 0.0];
    let (w, gain) = (0.05, 2.0);
    let posture = Task::Posture {
        target: reference.clone(),
        gain,
        weight: w,
    };
    let tasks = vec![vec![
        Task::frame("tool", frame_target(&wam, &q, dp)),
        posture,
    ]];
    let ctl = controller(tasks, &[], InverseOperator::Pinv);
    let got: Vec<f64> = step(&ctl, &q).iter().map(|v| v * DT).collect();
    let ea = DVector::from_iterator(6, dp.iter().chain(&[0.0; 3]).map(|x| x * DT));
    let ep = DVector::from_iterator(
        7,
        reference.iter().zip(&q).map(|(r, x)| gain * (r - x) * DT),
    );
    let expected = dense_solve(&[
        (1.0, jacobian(&wam, &q, None), ea),
        (w, DMatrix::identity(7, 7), ep),
    ]);
    assert!(max_diff(&got, &expected) < 1e-8, "{got:?} vs {expected:?}");
    // A compromise: neither task is met exactly.
    let tool_motion = jacobian(&wam, &q, None) * DVector::from_vec(got.clone());
    assert!((tool_motion.rows(0, 3) - dp * DT).norm() > 1e-6);
}

#[test]
fn a_dominant_weight_gives_the_first_tasks_solution() {
    let wam = robots::wam();
    let q = q0();
    let target = frame_target(&wam, &q, Vector3::new(0.05, 0.02, -0.04));
    let elbow = pose(&wam, &q, Some(3)).translation.vector + Vector3::new(0.03, 0.0, 0.02);
    let frame = Task::frame("tool", target);
    let position = Task::position("j4", elbow);
    for ratio in [1e-2, 1e-4, 1e-6, 1e-8, 1e-10] {
        let level = vec![frame.clone(), weighted(position.clone(), ratio)];
        // Pseudoinverse: the weighted stack tends to the strict priority.
        let strict = controller(
            vec![vec![frame.clone()], vec![position.clone()]],
            &[],
            InverseOperator::Pinv,
        );
        let mixed = controller(vec![level.clone()], &[], InverseOperator::Pinv);
        let (a, b) = (step(&mixed, &q), step(&strict, &q));
        println!("pinv {ratio}: {}", max_diff(&a, &b));
        assert!(max_diff(&a, &b) < ratio, "{ratio}: {a:?} vs {b:?}");
        // Smooth filter: the vanishing rows are filtered away, the first task alone.
        let alone = controller(vec![vec![frame.clone()]], &[], InverseOperator::default());
        let mixed = controller(vec![level], &[], InverseOperator::default());
        let (a, b) = (step(&mixed, &q), step(&alone, &q));
        println!("smooth {ratio}: {}", max_diff(&a, &b));
        // The vanishing rows' singular values are filtered up to σ0: their
        // part shrinks as sqrt(w2 / w1) / σ0.
        assert!(
            max_diff(&a, &b) < 10.0 * ratio.sqrt(),
            "{ratio}: {a:?} vs {b:?}"
        );
    }
}

/// A controller with limits active: joint 2 in its activation band.
fn banded_q(model: &Model) -> Vec<f64> {
    let mut q = q0();
    q[1] = model.variables()[1].upper - 0.05;
    q
}

#[test]
fn scaling_every_weight_of_a_level_changes_nothing() {
    let wam = robots::wam();
    let q = banded_q(&wam);
    let target = frame_target(&wam, &q, Vector3::new(0.05, 0.02, -0.04));
    let elbow = pose(&wam, &q, Some(3)).translation.vector + Vector3::new(0.03, 0.0, 0.02);
    let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
    let level = |c: f64| {
        vec![
            weighted(Task::frame("tool", target), 2.0 * c),
            weighted(Task::position("j4", elbow), 0.5 * c),
            Task::Posture {
                target: wam.middle(),
                gain: 1.0,
                weight: 0.1 * c,
            },
        ]
    };
    for op in [
        InverseOperator::default(),
        InverseOperator::Damped { lambda: 0.05 },
    ] {
        let base = step(&controller(vec![level(1.0)], &limits, op), &q);
        for c in [1e-3, 7.3, 1e4] {
            let scaled = step(&controller(vec![level(c)], &limits, op), &q);
            assert!(max_diff(&base, &scaled) < 1e-10, "{} x{c}", op.name());
        }
    }
}

#[test]
fn a_task_of_weight_zero_changes_nothing() {
    // [frame, position(w = 0)] goes through the stacked path, [frame] through
    // the 6-row one: the two agree, with limits active, for every operator.
    // Also away from the limits, where the 6-row path takes K's SVD from J's.
    let wam = robots::wam();
    for q in [banded_q(&wam), q0()] {
        weight_zero_at(&wam, &q);
    }
}

fn weight_zero_at(wam: &Model, q: &[f64]) {
    let target = frame_target(wam, q, Vector3::new(0.05, 0.02, -0.04));
    let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
    let lower = vec![Task::posture(wam.middle(), 1.0)];
    for op in InverseOperator::every() {
        let plain = controller(
            vec![vec![Task::frame("tool", target)], lower.clone()],
            &limits,
            op,
        );
        for extra in [
            weighted(Task::position("j4", Vector3::zeros()), 0.0),
            Task::Damping { weight: 0.0 },
        ] {
            let level = vec![Task::frame("tool", target), extra];
            let stacked = controller(vec![level, lower.clone()], &limits, op);
            let (a, b) = (step(&plain, q), step(&stacked, q));
            assert!(max_diff(&a, &b) < 1e-9, "{}: {a:?} vs {b:?}", op.name());
        }
    }
}

#[test]
fn batch_targets_of_a_mixed_level_follow_task_order() {
    let wam = robots::wam();
    let q = q0();
    let target = frame_target(&wam, &q, Vector3::new(0.05, 0.02, -0.04));
    let reference = vec![0.1; 7];
    let level = vec![
        Task::frame("tool", Transform::identity()),
        Task::Posture {
            target: vec![0.0; 7],
            gain: 1.0,
            weight: 0.2,
        },
    ];
    let mut ctl = controller(
        vec![level],
        &[Limit::position()],
        InverseOperator::default(),
    );
    let targets = vec![
        Target::Pose(target),
        Target::Configuration(reference.clone()),
    ];
    let mut batch = vec![0.0; 7];
    ctl.step_batch(&q, DT, Some(&[targets]), None, &mut batch)
        .unwrap();
    ctl.set_target(0, 0, Target::Pose(target)).unwrap();
    ctl.set_target(0, 1, Target::Configuration(reference))
        .unwrap();
    let single = ctl.step(&q, DT).unwrap();
    assert!(max_diff(&batch, &single) < 1e-14);
    let mut ws = ControlWorkspace::new(&wam);
    let mut grown = vec![0.0; 7];
    ctl.step_into(&mut ws, &q, DT, None, &mut grown).unwrap();
    assert!(
        max_diff(&grown, &single) < 1e-14,
        "a plain workspace grows to fit"
    );
}

#[test]
fn a_lower_level_never_disturbs_the_one_above() {
    // With exact operators the second level acts in the first one's null
    // space: J_A Δq = e_A still (rank-deficient J_B P used to let rounding
    // noise through as singular values of 1e-17 and gains of 1e17).
    let wam = robots::wam();
    let q = q0();
    let dp = Vector3::new(0.05, 0.02, -0.04);
    let elbow = pose(&wam, &q, Some(3)).translation.vector + Vector3::new(0.03, 0.0, 0.02);
    let ja = jacobian(&wam, &q, None);
    let ea = DVector::from_iterator(6, dp.iter().chain(&[0.0; 3]).map(|x| x * DT));
    for op in [
        InverseOperator::Pinv,
        InverseOperator::Continuous,
        InverseOperator::Filtered {
            epsilon: 1e-3,
            lambda_max: 0.01,
        },
    ] {
        let tasks = vec![
            vec![Task::frame("tool", frame_target(&wam, &q, dp))],
            vec![Task::position("j4", elbow)],
        ];
        let ctl = controller(tasks, &[], op);
        let dq = DVector::from_iterator(7, step(&ctl, &q).iter().map(|v| v * DT));
        let residual = (&ja * &dq - &ea).norm();
        assert!(
            residual < 1e-9,
            "{}: |J_A Δq - e_A| = {residual}",
            op.name()
        );
        let first = vec![vec![Task::frame("tool", frame_target(&wam, &q, dp))]];
        let alone: Vec<f64> = step(&controller(first, &[], op), &q)
            .iter()
            .map(|v| v * DT)
            .collect();
        assert!(
            max_diff(dq.as_slice(), &alone) > 1e-6,
            "the second level moves"
        );
    }
}

/// `h(σ)` of section 5.4.1.
fn filter(s: f64, nu: f64, sigma0: f64) -> f64 {
    s + 2.0 * sigma0 / (s * s + nu * s + 2.0)
}

#[test]
fn a_smooth_filtered_stack_matches_the_dense_filtered_solve() {
    // Frame + posture in one level, `smooth_filter` (no selective damping),
    // no limits: Δq = Σ_i v_i (u_i · e) / h(σ_i) over the stack's n triplets,
    // also at the stretched (singular) configuration.
    let wam = robots::wam();
    let (nu, sigma0) = (10.0, 0.005);
    let op = InverseOperator::SmoothFilter { nu, sigma0 };
    for q in [q0(), vec![0.0; 7]] {
        let dp = Vector3::new(0.04, 0.02, -0.03);
        let (w, gain) = (0.02, 1.5);
        let reference: Vec<f64> = (0..7).map(|i| 0.1 * i as f64 - 0.3).collect();
        let level = vec![
            Task::frame("tool", frame_target(&wam, &q, dp)),
            Task::Posture {
                target: reference.clone(),
                gain,
                weight: w,
            },
        ];
        let got: Vec<f64> = step(&controller(vec![level], &[], op), &q)
            .iter()
            .map(|v| v * DT)
            .collect();
        let mut a = DMatrix::zeros(13, 7);
        a.rows_mut(0, 6).copy_from(&jacobian(&wam, &q, None));
        a.rows_mut(6, 7)
            .copy_from(&(DMatrix::identity(7, 7) * w.sqrt()));
        let mut e = DVector::zeros(13);
        for r in 0..3 {
            e[r] = dp[r] * DT;
        }
        for i in 0..7 {
            e[6 + i] = w.sqrt() * gain * (reference[i] - q[i]) * DT;
        }
        let svd = a.svd(true, true);
        let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
        let mut expected = DVector::zeros(7);
        for i in 0..7 {
            let c = u.column(i).dot(&e) / filter(svd.singular_values[i], nu, sigma0);
            expected += vt.row(i).transpose() * c;
        }
        assert!(
            max_diff(&got, expected.as_slice()) < 1e-8,
            "{got:?} vs {expected:?}"
        );
    }
}
