//! The 3R planar arm, position and orientation (thesis section 4.1.1): both
//! assembly modes reach the goal, the generator is found again, unreachable
//! and boundary goals, base and tool honoured, other robots refused.

mod analytic_support;

use analytic_support::*;
use proptest::prelude::*;
use smoothik::analytic;
use smoothik::kinematics::fk;
use smoothik::kinematics::task::{planar_angle, wrap_angle};
use smoothik::model::dh::{from_dh, Convention, DhRow};
use smoothik::model::robots;
use smoothik::model::transform::{rot_x, rot_z, translation};
use smoothik::{Error, Model, Transform};

/// The planar goal `(x, y, phi)` of a world pose.
fn planar(pose: &Transform) -> (f64, f64, f64) {
    (pose.translation.x, pose.translation.y, planar_angle(pose))
}

/// Asserts that `q` reaches the planar pose within [`POSE_TOLERANCE`].
fn assert_planar(model: &Model, q: &[f64], goal: (f64, f64, f64)) {
    let (x, y, phi) = planar(&fk(model, q).unwrap());
    let dp = (x - goal.0).hypot(y - goal.1);
    let dr = wrap_angle(phi - goal.2).abs();
    assert!(
        dp < POSE_TOLERANCE && dr < POSE_TOLERANCE,
        "{q:?}: {dp:.3e} m, {dr:.3e} rad"
    );
}

/// Largest wrapped angle difference.
fn angle_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(x - y).abs())
        .fold(0.0, f64::max)
}

fn mounted(b: &[f64], t: &[f64]) -> Model {
    robots::planar3r()
        .with_base(translation(b[0] - 0.5, b[1] - 0.5, b[2]) * rot_z(6.0 * b[3]))
        .with_tool(translation(0.2 * t[0], 0.2 * t[1] - 0.1, t[2]) * rot_z(6.0 * t[3]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Every solution reaches the goal; the generator is one of them; at
    /// most two (the assembly modes, opposite elbow signs).
    #[test]
    fn both_modes_reach_and_recover(u in unit_vector(3), b in unit_vector(4), t in unit_vector(4), mount in any::<bool>()) {
        let model = if mount { mounted(&b, &t) } else { robots::planar3r() };
        let q = within_limits(&model, &u, 0.0);
        let goal = planar(&fk(&model, &q).unwrap());
        let sols = analytic::planar3r(&model, goal.0, goal.1, goal.2).unwrap();
        prop_assert!(!sols.is_empty() && sols.len() <= 2);
        for s in &sols {
            assert_planar(&model, &s.q, goal);
        }
        if sols.len() == 2 {
            prop_assert_eq!(sols[0].branch.elbow, -sols[1].branch.elbow);
        }
        let best = sols.iter().map(|s| angle_diff(&s.q, &q)).fold(f64::INFINITY, f64::min);
        prop_assert!(best < 1e-6, "generator not found: {best:.3e}");
    }
}

/// Out of reach: no solution, no error. Stretched and folded arms (the
/// boundary) and a goal at the base of an arm with `l1 = l2`: finite,
/// reaching solutions.
#[test]
fn unreachable_boundary_and_centre_goals() {
    let model = robots::planar3r();
    assert!(analytic::planar3r(&model, 1.0, 0.0, 0.0)
        .unwrap()
        .is_empty());
    // The wrist point at the base, closer than l1 - l2 = 0.1.
    assert!(analytic::planar3r(&model, 0.2, 0.0, 0.0)
        .unwrap()
        .is_empty());
    for q in [[0.3, 0.0, 0.5], [0.3, std::f64::consts::PI, -0.5], [0.0; 3]] {
        let goal = planar(&fk(&model, &q).unwrap());
        let sols = analytic::planar3r(&model, goal.0, goal.1, goal.2).unwrap();
        assert!(!sols.is_empty(), "{q:?}");
        for s in &sols {
            assert_planar(&model, &s.q, goal);
        }
    }
    let rows: Vec<DhRow> = [0.3, 0.3, 0.2]
        .iter()
        .map(|&a| DhRow::revolute(a, 0.0, 0.0, 0.1, -3.0, 3.0))
        .collect();
    let equal = from_dh(
        "equal",
        Convention::Standard,
        &rows,
        &[],
        Transform::identity(),
        Transform::identity(),
    )
    .unwrap();
    // DH theta2 = pi: the wrist point at joint 1, theta1 free.
    let q = [0.4, std::f64::consts::PI - 0.1, -1.0];
    let goal = planar(&fk(&equal, &q).unwrap());
    let sols = analytic::planar3r(&equal, goal.0, goal.1, goal.2).unwrap();
    assert!(!sols.is_empty());
    for s in &sols {
        assert_planar(&equal, &s.q, goal);
    }
}

/// Other robots, a tilted base and bad numbers are refused.
#[test]
fn applicability_and_input_errors() {
    for model in [
        robots::wam(),
        robots::planar4r(),
        robots::planar3r().with_base(rot_x(0.2)),
    ] {
        assert!(matches!(
            analytic::planar3r(&model, 0.5, 0.1, 0.0),
            Err(Error::AnalyticNotApplicable { .. })
        ));
    }
    assert!(matches!(
        analytic::planar3r(&robots::planar3r(), f64::NAN, 0.1, 0.0),
        Err(Error::NonFinite { .. })
    ));
}
