//! Property: a path made by FK of a smooth joint curve within limits comes
//! back with no reconfiguration, every waypoint reached, and a joint path
//! that a continuous one follows: every step confirmed by dense re-solving.

mod path_common;

use proptest::prelude::*;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::path::{solve_path, PathOptions};
use smoothik::solve::Options;

/// A smooth curve `c_i + a_i sin(w s + p_i)` inside the inner half of each range.
fn curve(model: &Model, phase: &[f64], amp: f64, n: usize) -> Vec<Vec<f64>> {
    let (lo, hi): (Vec<f64>, Vec<f64>) = (model.lower().collect(), model.upper().collect());
    (0..n)
        .map(|k| {
            let s = k as f64 / (n - 1) as f64;
            (0..model.dof())
                .map(|i| {
                    let (l, h) = if lo[i].is_finite() {
                        (lo[i], hi[i])
                    } else {
                        (-3.0, 3.0)
                    };
                    let c = 0.5 * (l + h) + 0.25 * (h - l) * phase[i].sin();
                    c + amp * 0.2 * (h - l) * ((2.0 * s + phase[i]).sin() - phase[i].sin())
                })
                .collect()
        })
        .collect()
}

/// The property for one curve: every waypoint reached, no
/// reconfiguration, every row confirmed by dense re-solving.
fn no_reconfiguration(model: &Model, phase: &[f64], amp: f64) -> Result<(), TestCaseError> {
    let qs = curve(model, phase, amp, 25);
    prop_assume!(qs.iter().all(|q| model.within_limits(q, 0.0)));
    let goals: Vec<Goal> = qs.iter().map(|q| Goal::Pose(tool_pose(model, q))).collect();
    let r = solve_path(
        model,
        &goals,
        Some(&qs[0]),
        &Options::default(),
        &PathOptions::default(),
    )
    .unwrap();
    prop_assert!(r.reached.iter().all(|&x| x));
    prop_assert_eq!(r.reconfigurations.len(), 0, "{:?}", r.reconfigurations);
    prop_assert!(r.steps.iter().all(|s| s.continuous));
    for (i, q) in r.q.iter().enumerate() {
        let qa = if i == 0 { &qs[0] } else { &r.q[i - 1] };
        let goal = Goal::Pose(tool_pose(model, q));
        prop_assert!(
            path_common::dense_continuous(model, qa, q, &goal, 16, 0.05),
            "row {} not confirmed",
            i
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, .. ProptestConfig::default() })]
    #[test]
    fn smooth_joint_curves_need_no_reconfiguration(
        phase in proptest::collection::vec(-3.0f64..3.0, 7),
        amp in 0.05f64..0.5,
        which in 0usize..2,
    ) {
        let model = [robots::panda(), robots::iiwa14()][which].clone();
        no_reconfiguration(&model, &phase, amp)?;
    }
}

/// The case a random seed found on main (kept here, as proptest's
/// regression file keeps only seeds): the iiwa from its stretched
/// configuration (every joint 0 but q6, the elbow straight).
#[test]
fn the_iiwa_from_its_stretched_configuration() {
    let phase = [0.0, 0.0, 0.0, 0.0, 0.0, -1.6575639328336689, 0.0];
    no_reconfiguration(&robots::iiwa14(), &phase, 0.45070219591173666).unwrap();
}

/// A case a random seed found (2026-12-25): the iiwa, row 1.
#[test]
fn the_iiwa_near_its_shoulder_limit() {
    let phase = [
        0.0,
        -1.5523449523504997,
        2.1782224071005936,
        0.0,
        0.0,
        -0.5034864498818553,
        -2.1839654431730704,
    ];
    no_reconfiguration(&robots::iiwa14(), &phase, 0.4092887811361177).unwrap();
}
