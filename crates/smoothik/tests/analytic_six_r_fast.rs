//! The fast path of the 6R closed forms (`analytic::six_r_fast`): its FK
//! (product of exponentials on precomputed axis data) equals the model's
//! general FK to 1e-12, and its solutions equal the reference
//! `six_r_solve::solve_raw`'s (same count, branches and angles to 1e-9;
//! the same count next to the wrist singularity),
//! on every 6R arm of a family (built-ins, the real UR5 URDF, in other
//! frames), including poses at the wrist singularity and unreachable ones;
//! `auto`'s closed-form answer is the nearest within-limits solution, from
//! starts within the limits and whole turns away.

mod analytic_common;

use analytic_common::*;
use proptest::prelude::*;
use smoothik::analytic::six_r::fast::Fast6;
use smoothik::analytic::six_r::solve::{solve_raw, RawSet};
use smoothik::analytic::{closed_form_for, SixR};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::transform::{rot_x, rot_z, translation};
use smoothik::model::{robots, JointSpec, Model};

/// Every 6R arm of a family, in its own frame and with a moved base and
/// tool; the UR5 also with the axes of joints 3 and 4 reversed (so that
/// the three parallel axes do not all point one way: the sum `q2 + q3 + q4`
/// of the fast form then has signs).
fn arms() -> Vec<Model> {
    let frame = translation(0.3, -0.2, 0.5) * rot_x(0.7) * rot_z(-1.2);
    let tool = translation(0.01, 0.02, 0.15) * rot_x(0.3);
    let mut out = Vec::new();
    for m in [
        robots::ur5(),
        flipped_axes(&robots::ur5(), &[2, 3]),
        robots::puma560(),
        import("ur5/ur5_robot.urdf", Some("base_link"), Some("tool0")),
    ] {
        out.push(m.with_base(frame).with_tool(tool));
        out.push(m);
    }
    out
}

/// `model` with the axes of `joints` reversed (the same arm, those joints
/// counted the other way).
fn flipped_axes(model: &Model, joints: &[usize]) -> Model {
    let specs: Vec<JointSpec> = model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| JointSpec {
            name: j.name.clone(),
            kind: j.kind,
            origin: j.origin,
            axis: j.axis.into_inner() * if joints.contains(&i) { -1.0 } else { 1.0 },
            offset: j.offset,
            limits: Some((model.variables()[i].lower, model.variables()[i].upper)),
            mimic: None,
        })
        .collect();
    Model::new(
        "ur5_flipped",
        *model.base(),
        specs,
        *model.flange(),
        *model.tool(),
    )
    .unwrap()
}

/// Whether the two sets hold the same solutions (as sets: each of `a` has
/// a partner in `b` with the same branch and angles within `tol`, and the
/// counts agree) and the same singular flag.
fn same_sets(a: &RawSet<6>, b: &RawSet<6>, tol: f64) -> bool {
    a.singular == b.singular
        && a.items.len() == b.items.len()
        && a.items.as_slice().iter().all(|x| {
            b.items
                .as_slice()
                .iter()
                .any(|y| x.branch == y.branch && same_angles(&x.q, &y.q, tol))
        })
}

/// Whether each solution of `a` has a partner in `b` with angles within
/// `tol`, whatever its branch label (at the singular wrist the two wrist
/// labels of one configuration are a matter of rounding).
fn covered(a: &RawSet<6>, b: &RawSet<6>, tol: f64) -> bool {
    a.items.as_slice().iter().all(|x| {
        b.items
            .as_slice()
            .iter()
            .any(|y| same_angles(&x.q, &y.q, tol))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn fast_fk_equals_the_general_fk(u in prop::collection::vec(0.0..1.0f64, 6)) {
        for m in arms() {
            let solver = SixR::new(&m).unwrap();
            let fast = Fast6::new(solver.axes());
            let q: [f64; 6] = config(&m, &u).try_into().unwrap();
            let (a, b) = (fast.fk(&q), tool_pose(&m, &q));
            let dp = (a.translation.vector - b.translation.vector).abs().max();
            let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
            prop_assert!(dp <= 1e-12 && dr <= 1e-12, "{}: {dp:e} {dr:e}", m.name());
        }
    }

    #[test]
    fn fast_solutions_equal_the_reference_ones(
        u in prop::collection::vec(0.0..1.0f64, 6),
        wrist in prop_oneof![Just(None), Just(Some(0.0)), (-1e-6..1e-6f64).prop_map(Some)],
        far in prop::bool::weighted(0.1),
    ) {
        check_fast_against_reference(&u, wrist, far)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every candidate's unit pairs are the cosine and sine of its angles
    /// (the FK confirmation uses the pairs, the answer the angles: a pair
    /// that disagreed would only be caught there, and polished away), and
    /// a candidate reproduces the configuration the goal came from.
    #[test]
    fn candidate_pairs_match_their_angles(u in prop::collection::vec(0.0..1.0f64, 6)) {
        for m in arms() {
            let solver = SixR::new(&m).unwrap();
            let fast = Fast6::new(solver.axes());
            let q = config(&m, &u);
            let mut singular = false;
            let found = fast.candidates(&tool_pose(&m, &q), &q, &mut singular);
            for (angles, _) in found.as_slice() {
                for a in angles {
                    let (s, c) = a.q.sin_cos();
                    prop_assert!(
                        (a.c - c).abs() <= 1e-12 && (a.s - s).abs() <= 1e-12,
                        "{}: {a:?}",
                        m.name()
                    );
                }
            }
            let reproduced = found
                .as_slice()
                .iter()
                .any(|(angles, _)| same_angles(&angles.map(|a| a.q), &q, 1e-9));
            prop_assert!(singular || reproduced, "{}: {q:?}", m.name());
        }
    }
}

/// The fast path's solutions against the reference's for the arm
/// configuration `u` (fractions of the ranges), the wrist joint set to
/// `wrist` when given, the goal moved 5 m away when `far`.
fn check_fast_against_reference(
    u: &[f64],
    wrist: Option<f64>,
    far: bool,
) -> Result<(), TestCaseError> {
    for m in arms() {
        let solver = SixR::new(&m).unwrap();
        let mut q = config(&m, u);
        if let Some(w) = wrist {
            q[4] = w;
        }
        let mut goal = tool_pose(&m, &q);
        if far {
            goal.translation.vector.x += 5.0;
        }
        let fast = solver.solve_raw(&goal, &q);
        let reference = solve_raw(solver.axes(), &m, &goal, &q);
        // Near the wrist singularity the solutions are ill-conditioned
        // (rounding moves them by ~1e-5): the same count there, the
        // same solutions elsewhere. Within 1e-6 rad of it the two
        // implementations may round to opposite sides of the singular
        // test (u = [0.2676, 0.8716, 0, ..], wrist = 1.43e-7: one says
        // singular and leaves out the branches at the singular wrist);
        // the set flagged singular is then a subset of the other.
        if wrist.is_none() || wrist == Some(0.0) {
            prop_assert!(
                same_sets(&fast, &reference, 1e-9),
                "{}: {fast:?} vs {reference:?}",
                m.name()
            );
        } else if fast.singular == reference.singular {
            prop_assert_eq!(fast.items.len(), reference.items.len(), "{}", m.name());
        } else {
            let (sub, sup) = if fast.singular {
                (&fast, &reference)
            } else {
                (&reference, &fast)
            };
            prop_assert!(
                covered(sub, sup, 1e-5),
                "{}: {fast:?} vs {reference:?}",
                m.name()
            );
        }
        prop_assert_eq!(fast.items.is_empty(), far);
        for s in fast.items.as_slice() {
            let (dp, dr) = error(&m, &s.q, &goal);
            prop_assert!(dp <= 1e-10 && dr <= 1e-10, "{}: {dp:e} {dr:e}", m.name());
        }
    }
    Ok(())
}

/// The input on which the two implementations round to opposite sides of
/// the singular-wrist test (found by the property above).
#[test]
fn the_sides_of_the_singular_wrist_test_may_differ() {
    let u = [0.26757877467402574, 0.8715682273592075, 0.0, 0.0, 0.0, 0.0];
    check_fast_against_reference(&u, Some(1.425789973306196e-7), false).unwrap();
}

/// Squared joint distance.
fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// `auto`'s closed-form answer (`ClosedForm::nearest_exact`, which takes
/// only the candidates whose lower bound can still win, and FK-confirms only
/// those it tries) is the within-limits solution of the full solve nearest
/// `q0`, and reaches the goal.
fn check_nearest(m: &Model, q: &[f64], q0: &[f64]) -> Result<(), TestCaseError> {
    let solver = SixR::new(m).unwrap();
    let family = closed_form_for(m).unwrap();
    let goal = tool_pose(m, q);
    let all = solver.solve(&goal, Some(q0)).unwrap();
    let best = all
        .solutions
        .iter()
        .filter(|s| s.within_limits)
        .map(|s| distance2(&s.q, q0))
        .min_by(f64::total_cmp);
    let mut out = [0.0; 6];
    let got = family.nearest_exact(&Goal::Pose(goal), q0, &mut out);
    if all.singular {
        prop_assert!(!got, "{}: a singular pose is left to the search", m.name());
        return Ok(());
    }
    prop_assert_eq!(got, best.is_some(), "{}", m.name());
    if let Some(d) = best {
        prop_assert!(
            (distance2(&out, q0) - d).abs() <= 1e-9 * (1.0 + d),
            "{}",
            m.name()
        );
        prop_assert!(m.within_limits(&out, 0.0), "{}", m.name());
        let (dp, dr) = error(m, &out, &goal);
        prop_assert!(dp <= 1e-10 && dr <= 1e-10, "{}: {dp:e} {dr:e}", m.name());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// From a start within the limits.
    #[test]
    fn nearest_exact_is_the_nearest_within_limits_solution(
        u in prop::collection::vec(0.0..1.0f64, 6),
        v in prop::collection::vec(0.0..1.0f64, 6),
    ) {
        for m in arms() {
            check_nearest(&m, &config(&m, &u), &config(&m, &v))?;
        }
    }

    /// From a start whole turns away (outside the limits too): the lower
    /// bounds count a difference to the nearest whole turn, the fit moves by
    /// whole turns into the limits.
    #[test]
    fn nearest_exact_from_a_start_turns_away(
        u in prop::collection::vec(0.0..1.0f64, 6),
        v in prop::collection::vec(0.0..1.0f64, 6),
        turns in prop::collection::vec(-2i32..=2, 6),
    ) {
        for m in arms() {
            let mut q0 = config(&m, &v);
            for (x, k) in q0.iter_mut().zip(&turns) {
                *x += f64::from(*k) * std::f64::consts::TAU;
            }
            check_nearest(&m, &config(&m, &u), &q0)?;
        }
    }
}
