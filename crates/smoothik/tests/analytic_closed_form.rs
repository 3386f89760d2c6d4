//! `analytic::ClosedForm` as generic code sees it: the WAM's family found
//! once per model (the iiwa's and the Panda's recognised too), its seeds and candidates exact by independent FK, its
//! proofs and checks neutral on goals it does not solve.

use std::sync::Arc;

use smoothik::analytic::{closed_form_for, Continuity, Resolution, SeedSet, CANDIDATE_SAMPLES};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::task::goal_distance;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, LIMIT_TOLERANCE};
use smoothik::solve::auto::seeds::SplitMix64;

const COARSE: Resolution = Resolution {
    sub_poses: 4,
    samples: 72,
};

#[test]
fn a_model_gets_its_family_once_and_the_right_one() {
    let wam = robots::wam();
    let a = closed_form_for(&wam).expect("the WAM has a closed form");
    let b = closed_form_for(&wam.clone()).expect("a clone too");
    assert!(Arc::ptr_eq(&a, &b), "cached by Model::identity");
    assert_eq!(a.family(), "wam");
    assert_eq!(a.model().identity(), wam.identity());
    for (name, family) in [("panda", "panda"), ("iiwa14", "srs")] {
        let m = robots::load(name).unwrap();
        assert_eq!(
            closed_form_for(&m).map(|f| f.family()),
            Some(family),
            "{name}"
        );
    }
    for name in ["planar3r", "laparoscopic"] {
        let m = robots::load(name).unwrap();
        assert!(closed_form_for(&m).is_none(), "{name}");
    }
    let ur5 = closed_form_for(&robots::ur5()).expect("the UR5 is in the 6R UR family");
    assert_eq!(ur5.family(), "ur");
}

#[test]
fn seeds_and_candidates_reach_the_pose_and_respect_the_limits() {
    let wam = robots::wam();
    let family = closed_form_for(&wam).unwrap();
    let mut rng = SplitMix64::new(7);
    let mut q = vec![0.0; 7];
    let mut seeds = SeedSet::default();
    let mut set = Vec::new();
    let mut covered = 0;
    for _ in 0..20 {
        rng.configuration(&wam, &mut q);
        let goal = Goal::Pose(tool_pose(&wam, &q));
        family.seeds(&goal, &q, &mut seeds);
        assert!(!seeds.is_empty());
        for s in seeds.as_slice() {
            let (dp, dr) = goal_distance(&goal, &tool_pose(&wam, &s[..7]));
            assert!(dp < 1e-9 && dr < 1e-9, "seed off by {dp} m, {dr} rad");
            assert!(s[7..].iter().all(|&x| x == 0.0));
        }
        family
            .candidates(&goal, &q, CANDIDATE_SAMPLES, &mut set)
            .unwrap();
        covered += set.len();
        for c in &set {
            assert!(c.within_limits && wam.within_limits(&c.q, LIMIT_TOLERANCE));
            let (dp, dr) = goal_distance(&goal, &tool_pose(&wam, &c.q));
            assert!(dp < 1e-9 && dr < 1e-9, "candidate off by {dp} m, {dr} rad");
            assert!(c.swivel.is_some());
        }
        assert!(!family.out_of_reach(&goal));
        assert!(!family.proves_unreachable(&goal, &q));
    }
    assert!(covered > 0, "within-limits candidates exist");
}

#[test]
fn unreachable_poses_are_proved_and_other_goals_are_left_alone() {
    let wam = robots::wam();
    let family = closed_form_for(&wam).unwrap();
    let q = wam.middle();
    let mut far = tool_pose(&wam, &q);
    far.translation.vector.x += 5.0;
    let far = Goal::Pose(far);
    assert!(family.solves(&far));
    assert!(family.out_of_reach(&far) && family.proves_unreachable(&far, &q));
    let position = Goal::Position(tool_pose(&wam, &q).translation.vector);
    assert!(!family.solves(&position));
    let mut seeds = SeedSet::default();
    family.seeds(&position, &q, &mut seeds);
    assert!(seeds.is_empty());
    let mut set = vec![];
    family.candidates(&position, &q, 72, &mut set).unwrap();
    assert!(set.is_empty());
    assert!(!family.out_of_reach(&position) && !family.proves_unreachable(&position, &q));
    assert_eq!(family.continuity(&q, &position, COARSE).unwrap(), None);
}

#[test]
fn continuity_follows_a_short_segment_and_joins_the_start_to_itself() {
    let wam = robots::wam();
    let family = closed_form_for(&wam).unwrap();
    let q = [0.1, 0.5, 0.2, 1.8, 0.1, 0.4, 0.0];
    let mut next = tool_pose(&wam, &q);
    next.translation.vector.z += 0.01;
    match family.continuity(&q, &Goal::Pose(next), COARSE).unwrap() {
        Some(Continuity::Path(path)) => {
            let end = path.last().unwrap();
            let (dp, dr) = goal_distance(&Goal::Pose(next), &tool_pose(&wam, end));
            assert!(dp < 1e-9 && dr < 1e-9);
        }
        other => panic!("expected a path, got {other:?}"),
    }
    assert!(family.continuous_between(&q, &q, COARSE).unwrap());
    let outside = [0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0];
    assert_eq!(
        family
            .continuity(&outside, &Goal::Pose(next), COARSE)
            .unwrap(),
        None,
        "a start outside the limits is not checked"
    );
}

#[test]
fn the_projection_onto_the_self_motion_is_exact_and_near_the_seed() {
    let wam = robots::wam();
    let family = closed_form_for(&wam).unwrap();
    let mut rng = SplitMix64::new(11);
    let (mut q, mut out) = (vec![0.0; 7], vec![0.0; 7]);
    let mut checked = 0;
    for _ in 0..200 {
        rng.configuration(&wam, &mut q);
        let goal = Goal::Pose(tool_pose(&wam, &q));
        // A solution is its own projection.
        assert!(family.project_exact(&goal, &q, 0.0, &mut out));
        let back = q
            .iter()
            .zip(&out)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(back < 1e-7, "{q:?} projected to {out:?}");
        // A seed 0.01 rad off: an exact solution, near it away from the
        // shoulder and wrist singularities (`q2`, `q6` near 0).
        let seed: Vec<f64> = q
            .iter()
            .map(|x| x + 0.01 * (rng.next_f64() - 0.5))
            .collect();
        if !wam.within_limits(&seed, LIMIT_TOLERANCE) {
            continue;
        }
        let within = family.project_exact(&goal, &seed, 0.0, &mut out);
        let (dp, dr) = goal_distance(&goal, &tool_pose(&wam, &out));
        assert!(dp < 1e-9 && dr < 1e-9, "off by {dp} m, {dr} rad");
        assert_eq!(within, wam.within_limits(&out, 0.0));
        if q[1].sin().abs() > 0.3 && q[5].sin().abs() > 0.3 {
            let moved = seed
                .iter()
                .zip(&out)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(moved < 0.05, "{seed:?} moved by {moved}");
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked} non-singular seeds");
    let mut far = tool_pose(&wam, &q);
    far.translation.vector.x += 5.0;
    assert!(!family.project_exact(&Goal::Pose(far), &q, 0.0, &mut out));
    let position = Goal::Position(tool_pose(&wam, &q).translation.vector);
    assert!(!family.project_exact(&position, &q, 0.0, &mut out));
}
