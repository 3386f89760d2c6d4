//! The WAM's feasible bands (the "blue stripes" of thesis Figures 48-54):
//! every configuration of the self-motion within limits falls inside the
//! bands, and every band edge is attained by a configuration within limits
//! that reaches the pose.

mod analytic_support;

use analytic_support::*;
use proptest::prelude::*;
use smoothik::analytic::{self, Band, WAM_BAND_SAMPLES};
use smoothik::kinematics::fk;
use smoothik::model::robots;
use smoothik::Model;

/// Sorted, disjoint, inside the joint's limits, edges attained.
fn check_bands(model: &Model, goal: &smoothik::Transform, bands: &[Vec<Band>]) {
    assert_eq!(bands.len(), 7);
    for (j, joint) in bands.iter().enumerate() {
        let v = &model.variables()[j];
        for b in joint {
            assert!(b.lo <= b.hi && b.lo >= v.lower && b.hi <= v.upper, "{b:?}");
            for (edge, q) in [(b.lo, &b.q_lo), (b.hi, &b.q_hi)] {
                assert_eq!(q[j], edge);
                assert!(model.within_limits(q, 0.0));
                assert_reaches(model, q, goal);
            }
        }
        for w in joint.windows(2) {
            assert!(w[0].hi < w[1].lo, "bands overlap: {w:?}");
        }
    }
}

fn in_bands(bands: &[Band], x: f64, tol: f64) -> bool {
    bands.iter().any(|b| x >= b.lo - tol && x <= b.hi + tol)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// Random reachable goals: bands consistent, the generator inside them,
    /// and a finer, differently aligned sampling of the self-motion
    /// (997 swivel angles) inside them to 1e-6.
    #[test]
    fn sampled_self_motion_lies_in_the_bands(u in unit_vector(7), barrett in any::<bool>()) {
        let model = if barrett { robots::wam_barrett() } else { robots::wam() };
        // Strictly inside the limits: the generator's window of swivel
        // angles within limits is then wider than a sample.
        let q = within_limits(&model, &u, 0.05);
        let goal = fk(&model, &q).unwrap();
        let bands = analytic::wam_feasible_bands(&model, &goal, WAM_BAND_SAMPLES).unwrap();
        check_bands(&model, &goal, &bands);
        for (j, joint) in bands.iter().enumerate() {
            prop_assert!(in_bands(joint, q[j], 1e-9), "generator's q{} = {} outside {:?}", j + 1, q[j], joint);
        }
        let motion = analytic::wam_self_motion(&model, &goal, 997, None).unwrap();
        for s in motion.iter().filter(|s| s.within_limits) {
            for (j, joint) in bands.iter().enumerate() {
                prop_assert!(
                    in_bands(joint, s.q[j], 1e-6),
                    "q{} = {} of phi = {:?} outside {:?}", j + 1, s.q[j], s.swivel, joint
                );
            }
        }
    }
}

/// theta4 is constant along each elbow branch, so its bands are at most two
/// points; a pose whose only solutions violate the limits has no band.
#[test]
fn theta4_bands_are_points_and_infeasible_poses_are_empty() {
    let model = robots::wam();
    let q = [0.3, 0.5, -0.2, 1.2, 0.4, 0.7, -0.1];
    let goal = fk(&model, &q).unwrap();
    let bands = analytic::wam_feasible_bands(&model, &goal, 180).unwrap();
    assert!(!bands[3].is_empty() && bands[3].len() <= 2);
    for b in &bands[3] {
        assert!(b.hi - b.lo < 1e-12);
    }
    assert!(in_bands(&bands[3], q[3], 1e-12));
    // The folded arm: theta4 beyond its limit on every solution.
    let folded = [0.3, 0.5, -0.2, 3.3, 0.4, 0.7, -0.1];
    let goal = fk(&model, &folded).unwrap();
    let bands = analytic::wam_feasible_bands(&model, &goal, 90).unwrap();
    assert!(bands.iter().all(Vec::is_empty), "{bands:?}");
}
