//! `wam_analytic` and `wam_analytic_theta3` as registered methods: every
//! reachable goal from q = 0 is solved within limits (the thesis's Table 3
//! analytic rows), checked by independent FK.

mod common;

use proptest::prelude::*;
use smoothik::kinematics::{fk, Goal};
use smoothik::model::robots;
use smoothik::model::transform::translation;
use smoothik::solve::{solve, Options, Status};
use smoothik::Error;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// From q = 0, both analytic methods reach every reachable pose within
    /// limits, and the reported errors are those of independent FK.
    #[test]
    fn solves_every_reachable_pose(q in common::config_within_limits(&robots::wam())) {
        let model = robots::wam();
        let goal = Goal::Pose(fk(&model, &q).unwrap());
        for id in ["wam_analytic", "wam_analytic_theta3"] {
            let r = solve(&model, &goal, id, &[0.0; 7], &Options::default()).unwrap();
            prop_assert_eq!(r.status, Status::Converged, "{}", id);
            prop_assert!(r.within_limits && r.converged);
            let (dp, dr) = smoothik::kinematics::task::goal_distance(&goal, &fk(&model, &r.q).unwrap());
            prop_assert!(dp < 1e-9 && dr < 1e-9, "{id}: {dp} {dr}");
            prop_assert_eq!((dp, dr), (r.position_error, r.orientation_error));
        }
    }
}

#[test]
fn unreachable_pose_is_reported_not_solved() {
    let model = robots::wam();
    let far = Goal::Pose(translation(3.0, 0.0, 0.0));
    let r = solve(&model, &far, "wam_analytic", &[0.0; 7], &Options::default()).unwrap();
    assert_eq!(r.status, Status::Unreachable);
    assert!(!r.converged);
    assert!(r.position_error > 1.0);
}

#[test]
fn wrong_task_and_wrong_robot_are_errors() {
    let wam = robots::wam();
    let point = Goal::from_coordinates(smoothik::kinematics::TaskSpace::Position, &[0.3, 0.0, 0.5])
        .unwrap();
    assert!(matches!(
        solve(&wam, &point, "wam_analytic", &[0.0; 7], &Options::default()),
        Err(Error::TaskMismatch { .. })
    ));
    let panda = robots::panda();
    let goal = Goal::Pose(fk(&panda, &[0.1; 7]).unwrap());
    assert!(matches!(
        solve(
            &panda,
            &goal,
            "wam_analytic_theta3",
            &[0.0; 7],
            &Options::default()
        ),
        Err(Error::AnalyticNotApplicable { .. })
    ));
}
