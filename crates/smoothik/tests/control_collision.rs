//! The controller's collision limit (issue 29, item 4): a velocity damper
//! per close pair, kept as hard as the joint limits. Over 1,000-tick
//! streams toward targets behind a wall the proxies' least distance stays
//! at or above the margin on every tick (to the linearisation's rounding),
//! the arm comes to rest at the wall without oscillating, a start in
//! collision moves out with a distance that grows on every tick until free,
//! the joint limits still hold on every tick, and `step_batch` rows equal
//! `step`. The projection onto the box and the rows is checked against
//! Dykstra's alternating projections.

mod control_collision_common;

use control_collision_common::*;
use smoothik::collision::Checker;
use smoothik::control::collision_limit::CollisionLimit;
use smoothik::control::nearest_point::{NearestPoint, Projection};
use smoothik::control::{ControlOptions, Controller, Limit};
use smoothik::kinematics;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::Error;

#[test]
fn stream_toward_a_target_behind_a_wall_stops_at_it() {
    let (model, collision) = panda();
    let (scene, target) = behind_wall(&model);
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    for (margin, acceleration) in [
        (0.0, None),
        (0.0, Some(5.0)),
        (0.005, None),
        (0.005, Some(5.0)),
    ] {
        let mut limit = CollisionLimit::new(collision.clone(), Some(scene.clone()));
        limit.margin = margin;
        let mut ctl = controller(&model, limit, target, acceleration);
        let (ds, walls, dqs) = stream(&mut ctl, &checker, &READY, TICKS);
        let case = format!("margin {margin}, acceleration {acceleration:?}");
        // The wall is kept at the margin; the self pairs (one starts 7 mm
        // apart, within the 1 cm margin) never meet.
        let lowest = walls.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            lowest >= margin - 1e-6,
            "{case}: least distance to the wall {lowest}"
        );
        let all = ds.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(all >= 0.0, "{case}: least distance {all}");
        // It came to the wall (the target is behind it).
        let last = *walls.last().unwrap();
        assert!(
            last < margin + 0.01,
            "{case}: stopped {last} m from the wall"
        );
        // At rest at the end, without oscillating: the distance to the wall
        // never grows by more than 1 µm in a tick, and the approach speed
        // (ticks moving it by more than 1 µm) never changes sign.
        let tail = dqs[TICKS - 100..]
            .iter()
            .map(|v| norm(v))
            .fold(0.0, f64::max);
        assert!(
            tail < 0.05,
            "{case}: speed {tail} rad/s in the last 100 ticks"
        );
        let steps: Vec<f64> = walls.windows(2).map(|w| w[1] - w[0]).collect();
        let rise = steps.iter().copied().fold(0.0, f64::max);
        let moving: Vec<f64> = steps.iter().copied().filter(|d| d.abs() > 1e-6).collect();
        let flips = moving.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
        let first_contact = walls
            .iter()
            .position(|&w| w < margin + 1e-4)
            .unwrap_or(TICKS);
        assert!(
            rise < 1e-6 && flips == 0,
            "{case}: rise {rise}, {flips} sign flips"
        );
        println!(
            "{case}: least {lowest:.3e}, last {last:.3e}, tail speed {tail:.2e}, largest rise \
             {rise:.2e}, flips {flips}, contact at {first_contact}"
        );
    }
}

#[test]
fn joint_limits_hold_with_the_collision_limit() {
    let (model, collision) = panda();
    let (scene, target) = behind_wall(&model);
    let (v, a) = (model.velocity_limits().unwrap(), 5.0);
    let mut ctl = controller(
        &model,
        CollisionLimit::new(collision, Some(scene)),
        target,
        Some(a),
    );
    let mut q = READY.to_vec();
    let mut prev = vec![0.0; 7];
    for _ in 0..TICKS {
        let dq = ctl.step(&q, DT).unwrap();
        for i in 0..7 {
            assert!(dq[i].abs() <= v[i] * (1.0 + 1e-12), "speed {dq:?}");
            assert!(
                (dq[i] - prev[i]).abs() <= a * DT * (1.0 + 1e-9),
                "acceleration"
            );
            q[i] += dq[i] * DT;
            let var = &model.variables()[i];
            assert!(q[i] >= var.lower - 1e-12 && q[i] <= var.upper + 1e-12);
        }
        prev = dq;
    }
}

#[test]
fn a_start_in_collision_moves_out() {
    let (model, collision) = panda();
    // The near face of a 30 cm wall 1 cm behind the tool: the hand is inside it.
    let scene = wall_ahead(&model, &READY, -0.01, 0.3);
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let hold = kinematics::fk(&model, &READY).unwrap();
    for acceleration in [None, Some(5.0)] {
        let limit = CollisionLimit::new(collision.clone(), Some(scene.clone()));
        let mut ctl = controller(&model, limit, hold, acceleration);
        let (_, ds, _) = stream(&mut ctl, &checker, &READY, 300);
        assert!(ds[0] < -0.01, "the start is in collision: {}", ds[0]);
        let free = ds.iter().position(|&d| d >= 0.0);
        let free = free.unwrap_or_else(|| panic!("{acceleration:?}: still in collision: {ds:?}"));
        for w in ds[..=free].windows(2) {
            assert!(
                w[1] > w[0],
                "{acceleration:?}: the distance fell {} -> {}",
                w[0],
                w[1]
            );
        }
        // Once free it stays free (the damper holds the hand at the wall).
        let after = ds[free..].iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            after >= -1e-6,
            "{acceleration:?}: back in after {free} ticks: {after}"
        );
        println!("{acceleration:?}: free after {free} ticks");
    }
}

#[test]
fn step_batch_rows_equal_step_with_the_collision_limit() {
    let (model, collision) = panda();
    let (scene, target) = behind_wall(&model);
    let ctl = controller(
        &model,
        CollisionLimit::new(collision, Some(scene)),
        target,
        None,
    );
    let mut rng = SplitMix64::new(29);
    let rows = 40;
    let mut qs = Vec::new();
    for _ in 0..rows {
        qs.extend(READY.iter().map(|q| q + 0.3 * (rng.next_f64() - 0.5)));
    }
    let mut out = vec![0.0; qs.len()];
    ctl.step_batch(&qs, DT, None, None, &mut out).unwrap();
    let mut constrained = 0;
    for r in 0..rows {
        let mut ws = ctl.new_workspace();
        let mut one = vec![0.0; 7];
        ctl.step_into(&mut ws, &qs[r * 7..(r + 1) * 7], DT, None, &mut one)
            .unwrap();
        assert_eq!(one, out[r * 7..(r + 1) * 7], "row {r}");
        constrained += usize::from(ws.info.collision_rows > 0);
    }
    assert!(constrained > 0, "no row came near the wall");
}

#[test]
fn bad_parameters_are_typed_errors() {
    let (model, collision) = panda();
    let base = CollisionLimit::new(collision.clone(), None);
    type Spoil = fn(&mut CollisionLimit);
    let cases: [(&str, Spoil); 6] = [
        ("margin", |l| l.margin = f64::NAN),
        ("margin", |l| l.margin = -0.01),
        ("influence", |l| l.influence = -0.05),
        ("influence", |l| l.influence = f64::INFINITY),
        ("margin", |l| l.margin = l.influence),
        ("gain", |l| l.gain = 0.0),
    ];
    for (field, spoil) in cases {
        let mut limit = base.clone();
        spoil(&mut limit);
        let err = Controller::new(
            &model,
            vec![],
            &[Limit::position(), Limit::Collision(limit)],
            ControlOptions::default(),
        )
        .unwrap_err();
        match err {
            Error::InvalidLimit { field: f, .. } => assert_eq!(f, format!("limits[1].{field}")),
            e => panic!("{field}: {e:?}"),
        }
    }
    let two = [Limit::Collision(base.clone()), Limit::Collision(base)];
    let err = Controller::new(&model, vec![], &two, ControlOptions::default()).unwrap_err();
    assert!(matches!(err, Error::InvalidLimit { .. }), "{err:?}");
    let puma = robots::puma560();
    let limit = CollisionLimit::new(collision, None);
    let err = Controller::new(
        &puma,
        vec![],
        &[Limit::Collision(limit)],
        ControlOptions::default(),
    );
    assert!(
        matches!(err, Err(Error::CollisionModelMismatch { .. })),
        "a Panda's collision model on the Puma: {err:?}"
    );
}

/// Dykstra's alternating projections onto the constraints (converges to the projection).
fn dykstra(normals: &[Vec<f64>], bounds: &[f64], v: &[f64]) -> Vec<f64> {
    let (m, n) = (bounds.len(), v.len());
    let mut x = v.to_vec();
    let mut corr = vec![0.0; m];
    for _ in 0..20_000 {
        for j in 0..m {
            // The correction of a half-space is a multiple of its normal.
            let g = &normals[j];
            let gg = g.iter().map(|a| a * a).sum::<f64>();
            for i in 0..n {
                x[i] -= corr[j] * g[i];
            }
            let s = (0..n).map(|i| g[i] * x[i]).sum::<f64>() - bounds[j];
            corr[j] = (-s / gg).max(0.0);
            for i in 0..n {
                x[i] += corr[j] * g[i];
            }
        }
    }
    x
}

#[test]
fn the_projection_is_the_nearest_point() {
    let mut rng = SplitMix64::new(7);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let mut qp = NearestPoint::default();
    let (mut solved, mut infeasible) = (0, 0);
    for case in 0..60 {
        let n = 2 + case % 5;
        let rows = 1 + case % 4;
        let mut normals = Vec::new();
        let mut bounds = Vec::new();
        qp.clear(n);
        for i in 0..n {
            let (lo, hi) = (u(-1.0, 0.0), u(0.0, 1.0));
            for (sign, b) in [(1.0, lo), (-1.0, -hi)] {
                qp.push_axis(i, sign, b);
                let mut g = vec![0.0; n];
                g[i] = sign;
                normals.push(g);
                bounds.push(b);
            }
        }
        for _ in 0..rows {
            let g: Vec<f64> = (0..n).map(|_| u(-1.0, 1.0)).collect();
            let b = u(-0.5, if case < 40 { 0.0 } else { 2.0 });
            qp.push(&g, b);
            normals.push(g);
            bounds.push(b);
        }
        let v: Vec<f64> = (0..n).map(|_| u(-2.0, 2.0)).collect();
        let mut x = v.clone();
        match qp.solve(&mut x) {
            Projection::Solved => {
                solved += 1;
                for (g, b) in normals.iter().zip(&bounds) {
                    let s = g.iter().zip(&x).map(|(a, c)| a * c).sum::<f64>() - b;
                    assert!(s >= -1e-11, "case {case}: a constraint is violated by {s}");
                }
                let y = dykstra(&normals, &bounds, &v);
                let gap = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(gap < 1e-6, "case {case}: {x:?} vs Dykstra's {y:?}");
            }
            Projection::Infeasible => {
                infeasible += 1;
                // Dykstra's iterate then keeps violating some constraint.
                let y = dykstra(&normals, &bounds, &v);
                let worst = normals
                    .iter()
                    .zip(&bounds)
                    .map(|(g, b)| g.iter().zip(&y).map(|(a, c)| a * c).sum::<f64>() - b)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    worst < -1e-6,
                    "case {case}: reported infeasible, Dykstra meets all"
                );
            }
        }
    }
    assert!(
        solved > 30 && infeasible > 0,
        "{solved} solved, {infeasible} infeasible"
    );
}

/// The metric's factor: `aᵀ W⁻¹ b = (L⁻¹ a) . (L⁻¹ b)` against nalgebra's
/// inverse of `W = Jᵀ S J + μ I`, and `L⁻ᵀ Lᵀ x = x`.
#[test]
fn the_metric_factor_maps_the_metric_to_the_identity() {
    use nalgebra::{DMatrix, DVector, Matrix6xX};
    use smoothik::control::metric::{Metric, ANGULAR_LENGTH, JOINT_WEIGHT};
    let mut rng = SplitMix64::new(3);
    for n in 1..=7 {
        let mut j = Matrix6xX::zeros(n);
        j.iter_mut().for_each(|x| *x = rng.next_f64() - 0.5);
        let m = Metric::new(&j);
        let a: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
        let b: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
        let (mut la, mut lb) = (vec![0.0; n], vec![0.0; n]);
        m.normal(&a, &mut la);
        m.normal(&b, &mut lb);
        let mut w = DMatrix::<f64>::identity(n, n) * JOINT_WEIGHT;
        for r in 0..6 {
            let s = if r < 3 { 1.0 } else { ANGULAR_LENGTH.powi(2) };
            for c in 0..n {
                for d in 0..n {
                    w[(c, d)] += s * j[(r, c)] * j[(r, d)];
                }
            }
        }
        let winv = w.try_inverse().unwrap();
        let exact =
            (DVector::from_column_slice(&a).transpose() * winv * DVector::from_column_slice(&b))[0];
        let ours: f64 = la.iter().zip(&lb).map(|(x, y)| x * y).sum();
        assert!(
            (exact - ours).abs() < 1e-8 * (1.0 + exact.abs()),
            "{n}: {exact} {ours}"
        );
        let mut y = vec![0.0; n];
        m.forward(&a, &mut y);
        m.back(&mut y);
        for (x, y) in a.iter().zip(&y) {
            assert!((x - y).abs() < 1e-10, "{n}: {x} {y}");
        }
    }
}
