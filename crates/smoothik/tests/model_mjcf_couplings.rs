//! MJCF import, what ties joints together: `<equality><joint>` couplings
//! (linear ones as mimic joints, constants as locked joints, nonlinear ones
//! refused, leaders off the chain), `<equality><connect|weld>` and
//! `<tendon>`s (refused where they bind the chain, skipped elsewhere, a
//! single-joint tendon's range as a joint limit), and `<keyframe>`s.

mod model_mjcf_common;

use std::f64::consts::FRAC_PI_2;

use model_mjcf_common::{import, message, pose_error};
use smoothik::kinematics::fk;
use smoothik::model::mjcf::{self, MimicMode, MjcfOptions};

/// Three hinges about z, 1 m apart along x (`j1` at the root), then a
/// body `tip`; `extra` is appended inside `<mujoco>`.
fn arm(joints: [&str; 3], extra: &str) -> String {
    format!(
        r#"<mujoco><compiler angle="radian"/><worldbody>
        <body name="l1"><joint name="j1" axis="0 0 1" {}/>
          <body name="l2" pos="1 0 0"><joint name="j2" axis="0 0 1" {}/>
            <body name="l3" pos="1 0 0"><joint name="j3" axis="0 0 1" {}/>
              <body name="tip" pos="1 0 0"/>
              <body name="finger" pos="0 0.1 0"><joint name="f" axis="1 0 0" range="0 1"/>
                <site name="pad" pos="0 0.1 0"/></body>
        </body></body></body>
        <body name="object" pos="3 0 0"><freejoint/></body>
        <body name="target" mocap="true"/>
        </worldbody>{extra}</mujoco>"#,
        joints[0], joints[1], joints[2]
    )
}

#[test]
fn a_linear_joint_coupling_makes_a_mimic_joint() {
    let xml = arm(
        ["", r#"ref="0.2""#, r#"ref="-0.1" range="-1 1""#],
        r#"<equality><joint joint1="j3" joint2="j2" polycoef="0.3 -2 0 0 0"/></equality>"#,
    );
    let imported = import(&xml, None, Some("tip"));
    let model = &imported.model;
    assert_eq!(
        (model.dof(), model.n_joints()),
        (2, 3),
        "j3 has no variable"
    );
    // j3's motion is 0.3 - 2 (q2 - 0.2); its qpos range [-1, 1] narrows q2
    // to -1 <= -0.1 + 0.3 - 2 (q2 - 0.2) <= 1, that is [-0.2, 0.8].
    let v = &model.variables()[1];
    assert!(
        (v.lower + 0.2).abs() < 1e-15 && (v.upper - 0.8).abs() < 1e-15,
        "{v:?}"
    );
    assert!(imported.warnings.iter().any(|w| w.contains("narrowed")));
    let plain = import(
        &arm(["", r#"ref="0.2""#, r#"ref="-0.1""#], ""),
        None,
        Some("tip"),
    )
    .model;
    for (q1, q2) in [(0.0, 0.2), (0.4, -0.1), (-1.0, 0.7)] {
        let q3 = -0.1 + 0.3 - 2.0 * (q2 - 0.2);
        let (a, b) = (
            fk(model, &[q1, q2]).unwrap(),
            fk(&plain, &[q1, q2, q3]).unwrap(),
        );
        assert!(pose_error(&a, &b) < 1e-14);
    }
}

#[test]
fn couplings_compose_lock_and_refuse_as_the_issue_asks() {
    // A follower of a follower follows the independent joint.
    let chain = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j3" joint2="j2" polycoef="0 2 0 0 0"/>
        <joint joint1="j2" joint2="j1" polycoef="0.1 3 0 0 0"/></equality>"#,
    );
    let model = import(&chain, None, Some("tip")).model;
    assert_eq!(model.dof(), 1);
    let plain = import(&arm(["", "", ""], ""), None, Some("tip")).model;
    let q1 = 0.3;
    let (q2, q3) = (0.1 + 3.0 * q1, 2.0 * (0.1 + 3.0 * q1));
    assert!(
        pose_error(
            &fk(&model, &[q1]).unwrap(),
            &fk(&plain, &[q1, q2, q3]).unwrap()
        ) < 1e-14
    );
    // Without joint2 the joint is locked at ref + a0.
    let locked = import(
        &arm(
            ["", "", ""],
            r#"<equality><joint joint1="j2" polycoef="0.5 0 0 0 0"/></equality>"#,
        ),
        None,
        Some("tip"),
    )
    .model;
    assert_eq!(locked.dof(), 2);
    assert!(
        pose_error(
            &fk(&locked, &[0.1, 0.2]).unwrap(),
            &fk(&plain, &[0.1, 0.5, 0.2]).unwrap()
        ) < 1e-14
    );
    // Nonlinear: refused, naming both joints.
    let err = message(
        &arm(
            ["", "", ""],
            r#"<equality><joint name="quad" joint1="j3" joint2="j1" polycoef="0 1 0.5 0 0"/></equality>"#,
        ),
        None,
        Some("tip"),
    );
    assert!(
        err.contains("<joint name=\"quad\">")
            && err.contains("\"j3\"")
            && err.contains("\"j1\"")
            && err.contains("degree above 1"),
        "{err}"
    );
    // A loop of couplings is an error; an inactive coupling is ignored.
    let looped = message(
        &arm(
            ["", "", ""],
            r#"<equality><joint joint1="j3" joint2="j2"/><joint joint1="j2" joint2="j3"/></equality>"#,
        ),
        None,
        Some("tip"),
    );
    assert!(
        looped.contains("loop")
            && (looped.contains("j3 -> j2 -> j3") || looped.contains("j2 -> j3 -> j2")),
        "{looped}"
    );
    let inactive = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j3" joint2="j2" active="false"/></equality>"#,
    );
    assert_eq!(import(&inactive, None, Some("tip")).model.dof(), 3);
    // A coupling whose follower is off the chain does not touch it.
    let elsewhere = arm(
        ["", "", ""],
        r#"<equality><joint joint1="f" joint2="j1" polycoef="0 1 3 0 0"/></equality>"#,
    );
    assert_eq!(import(&elsewhere, None, Some("tip")).model.dof(), 3);
    // A leader that is no joint of the model: its close names are listed.
    let unknown = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j3" joint2="j_2"/></equality>"#,
    );
    let err = message(&unknown, None, Some("tip"));
    assert!(
        err.contains("joint2: unknown joint \"j_2\"") && err.contains("\"j2\""),
        "{err}"
    );
}

#[test]
fn a_leader_off_the_chain_follows_the_mimic_mode() {
    let xml = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j3" joint2="f" polycoef="0.2 1 0 0 0"/></equality>"#,
    );
    let follow = import(&xml, None, Some("tip"));
    assert_eq!(follow.model.dof(), 3);
    assert!(follow
        .warnings
        .iter()
        .any(|w| w.contains("independent joint") && w.contains("\"f\"")));
    let options = |mimic| MjcfOptions {
        mimic,
        ..MjcfOptions::chain(None, Some("tip"))
    };
    let lock = mjcf::import_mjcf_str(&xml, &options(MimicMode::Lock))
        .unwrap()
        .model;
    assert_eq!(lock.dof(), 2);
    let plain = import(&arm(["", "", ""], ""), None, Some("tip")).model;
    assert!(
        pose_error(
            &fk(&lock, &[0.1, 0.2]).unwrap(),
            &fk(&plain, &[0.1, 0.2, 0.2]).unwrap()
        ) < 1e-14
    );
    let nonlinear = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j3" joint2="j1" polycoef="0 1 1 0 0"/></equality>"#,
    );
    let independent = mjcf::import_mjcf_str(&nonlinear, &options(MimicMode::Independent)).unwrap();
    assert_eq!(
        independent.model.dof(),
        3,
        "independent ignores every coupling"
    );
    assert!(independent.warnings.iter().any(|w| w.contains("ignored")));
}

#[test]
fn connects_and_welds_that_close_a_loop_over_the_chain_are_refused() {
    let weld = arm(
        ["", "", ""],
        r#"<equality><weld name="w" body1="l3" body2="l1"/></equality>"#,
    );
    let err = message(&weld, None, Some("tip"));
    assert!(
        err.contains("<weld name=\"w\">")
            && err.contains("\"j2\", \"j3\"")
            && !err.contains("\"j1\""),
        "{err}"
    );
    let to_world = arm(
        ["", "", ""],
        r#"<equality><connect body1="l2" anchor="0 0 0"/></equality>"#,
    );
    let err = message(&to_world, None, Some("tip"));
    assert!(
        err.contains("<connect>") && err.contains("\"j1\", \"j2\""),
        "{err}"
    );
    // Through a site; between bodies no chain joint moves apart; inactive;
    // to a mocap target or a floating object: not a loop of the chain.
    let site = arm(
        ["", "", ""],
        r#"<equality><weld site1="pad" site2="pad"/><weld body1="tip" body2="l3"/>
        <connect body1="l2" body2="l1" anchor="0 0 0" active="false"/></equality>"#,
    );
    assert_eq!(import(&site, None, Some("tip")).model.dof(), 3);
    let targets = arm(
        ["", "", ""],
        r#"<equality><weld body1="target" body2="tip"/><connect body1="object" body2="l3" anchor="0 0 0"/></equality>"#,
    );
    let imported = import(&targets, None, Some("tip"));
    assert_eq!(
        imported
            .warnings
            .iter()
            .filter(|w| w.contains("motion target"))
            .count(),
        2
    );
    // A loop elsewhere does not stop the chain it does not touch.
    let finger_loop = arm(
        ["", "", ""],
        r#"<equality><connect body1="finger" body2="l3" anchor="0 0 0"/></equality>"#,
    );
    assert_eq!(import(&finger_loop, None, Some("tip")).model.dof(), 3);
    assert!(message(&finger_loop, None, Some("pad")).contains("\"f\""));
}

#[test]
fn tendons_are_refused_where_they_couple_the_chain_and_limit_one_joint_alone() {
    let coupled = arm(
        ["", "", ""],
        r#"<tendon><fixed name="t" range="-0.1 0.1"><joint joint="j1" coef="1"/>
        <joint joint="j2" coef="-1"/></fixed></tendon>"#,
    );
    let err = message(&coupled, None, Some("tip"));
    assert!(
        err.contains("<fixed name=\"t\">")
            && err.contains("\"j1\", \"j2\"")
            && err.contains("limited"),
        "{err}"
    );
    let held = arm(
        ["", "", ""],
        r#"<tendon><fixed name="t"><joint joint="j2" coef="1"/><joint joint="j3" coef="1"/></fixed></tendon>
        <equality><tendon tendon1="t"/></equality>"#,
    );
    assert!(message(&held, None, Some("tip")).contains("holds its length"));
    let spatial = arm(
        ["", "", ""],
        r#"<tendon><spatial name="s" limited="true" range="0 1"><site site="pad"/>
        <geom geom="g"/></spatial></tendon>"#,
    )
    .replace(
        r#"<body name="object" pos="3 0 0">"#,
        r#"<body name="object" pos="3 0 0"><geom name="g" size="0.1"/>"#,
    )
    .replace(
        r#"<body name="l1">"#,
        r#"<body name="l1"><site name="s0"/>"#,
    );
    let spatial = spatial.replace(r#"<geom geom="g"/>"#, r#"<site site="s0"/>"#);
    let err = message(&spatial, None, Some("pad"));
    // j1 moves both of its sites: only j2, j3 and f move them apart.
    assert!(
        err.contains("spatial tendon")
            && err.contains("\"j2\", \"j3\", \"f\"")
            && !err.contains("\"j1\""),
        "{err}"
    );
    // One chain joint alone: its range becomes the joint's limits (coef 2:
    // -0.4 <= 2 q <= 0.6).
    let single = arm(
        ["", r#"range="-1 1""#, ""],
        r#"<tendon><fixed name="t" range="-0.4 0.6"><joint joint="j2" coef="-2"/></fixed></tendon>"#,
    );
    let imported = import(&single, None, Some("tip"));
    let v = &imported.model.variables()[1];
    assert!(
        (v.lower + 0.3).abs() < 1e-15 && (v.upper - 0.2).abs() < 1e-15,
        "{v:?}"
    );
    assert!(imported
        .warnings
        .iter()
        .any(|w| w.contains("narrowed") && w.contains("<fixed name=\"t\">")));
    // Passive tendons (actuation only), tendons with joints off the chain,
    // and tendons elsewhere are skipped.
    let skipped = arm(
        ["", "", ""],
        r#"<tendon><fixed name="drive"><joint joint="j1" coef="1"/><joint joint="j2" coef="1"/></fixed>
        <fixed name="grip" range="-1 1"><joint joint="j3" coef="1"/><joint joint="f" coef="1"/></fixed>
        <fixed name="other" range="-1 1"><joint joint="f" coef="1"/></fixed></tendon>"#,
    );
    let imported = import(&skipped, None, Some("tip"));
    assert_eq!(imported.model.dof(), 3);
    assert!(imported
        .warnings
        .iter()
        .any(|w| w.contains("drive") && w.contains("actuator")));
    assert!(imported
        .warnings
        .iter()
        .any(|w| w.contains("grip") && w.contains("follow")));
}

#[test]
fn keyframes_are_the_chain_part_of_each_key() {
    let xml = arm(
        ["", r#"ref="0.25""#, ""],
        r#"<keyframe><key name="home" qpos="0.1 0.2 0.3 0.9"/>
        <key qpos="1 2"/><key name="all" qpos="1 2 3 4 5 6 7 1 0 0 0"/></keyframe>"#,
    );
    let model = import(&xml, None, Some("tip")).model;
    let keys = model.keyframes();
    assert_eq!(keys.len(), 3);
    assert_eq!(
        (keys[0].name.as_str(), keys[0].q.as_slice()),
        ("home", &[0.1, 0.2, 0.3][..])
    );
    assert_eq!(
        (keys[1].name.as_str(), keys[1].q.as_slice()),
        ("key1", &[1.0, 2.0, 0.0][..]),
        "missing: qpos0"
    );
    assert_eq!(keys[2].q, [1.0, 2.0, 3.0]);
    // The chain from the base l2 takes its own joints' entries; qpos0 is ref.
    let below = import(&xml, Some("l1"), Some("tip")).model;
    assert_eq!(below.keyframes()[1].q, [2.0, 0.0]);
    let short = arm(
        ["", r#"ref="0.25""#, ""],
        r#"<keyframe><key qpos="1"/></keyframe>"#,
    );
    assert_eq!(
        import(&short, None, Some("tip")).model.keyframes()[0].q,
        [1.0, 0.25, 0.0]
    );
    // A key with more entries than the model's qpos (nq = 4 + 7 = 11 here) is refused.
    let long = arm(
        ["", "", ""],
        &format!(r#"<keyframe><key qpos="{}"/></keyframe>"#, "0 ".repeat(12)),
    );
    assert!(message(&long, None, Some("tip")).contains("more than the model's 11"));
    // A mimic joint takes no entry: keys hold the variables only.
    let coupled = arm(
        ["", "", ""],
        r#"<equality><joint joint1="j2" joint2="j1"/></equality>
        <keyframe><key qpos="0.5 0.5 0.7"/></keyframe>"#,
    );
    assert_eq!(
        import(&coupled, None, Some("tip")).model.keyframes()[0].q,
        [0.5, 0.7]
    );
    let _ = FRAC_PI_2;
}
