//! MJCF import, the body tree (`model/mjcf/tree.rs`, `orientation.rs`,
//! `joints.rs`, `compiler.rs`): body pos and every orientation form, frames,
//! welded bodies, joints (hinge and slide with pos and axis in the body
//! frame, several per body, range and limited, ref, free and ball),
//! `<compiler angle eulerseq autolimits>`, and a property test against a
//! reference FK written as MuJoCo's `mj_kinematics` computes it. (The pytest
//! suite checks the same against MuJoCo itself on the corpus.)

mod model_mjcf_common;

use std::f64::consts::{FRAC_PI_2, PI};

use model_mjcf_common::{
    axis_angle, import, message, pose, pose_error, reference_fk, RefBody, RefJoint,
};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::fk;
use smoothik::model::JointKind;
use smoothik::Transform;

/// A body with one hinge about `axis` and a site `tip` 1 m along x, below
/// a body at `body`, all in `<compiler angle=...>`.
fn one_hinge(compiler: &str, body: &str, joint: &str) -> String {
    format!(
        r#"<mujoco>{compiler}<worldbody><body name="b" {body}><joint name="j" {joint}/>
        <site name="tip" pos="1 0 0"/></body></worldbody></mujoco>"#
    )
}

#[test]
fn a_planar_arm_reaches_the_points_of_its_geometry() {
    let xml = r#"<mujoco><worldbody>
      <body name="upper" pos="0 0 0.5"><joint name="shoulder" axis="0 0 1"/>
        <body name="fore" pos="1 0 0"><joint name="elbow" axis="0 0 1"/>
          <body name="hand" pos="0.5 0 0"/></body></body></worldbody></mujoco>"#;
    let model = import(xml, None, None).model;
    assert_eq!(model.dof(), 2);
    assert_eq!(model.name(), "mjcf");
    let at = |q: [f64; 2]| fk(&model, &q).unwrap().translation.vector;
    assert!((at([0.0, 0.0]) - Vector3::new(1.5, 0.0, 0.5)).norm() < 1e-14);
    assert!((at([FRAC_PI_2, 0.0]) - Vector3::new(0.0, 1.5, 0.5)).norm() < 1e-14);
    assert!((at([FRAC_PI_2, -FRAC_PI_2]) - Vector3::new(0.5, 1.0, 0.5)).norm() < 1e-14);
    assert!(
        model.variables().iter().all(|v| !v.is_bounded()),
        "no range: unbounded"
    );
}

#[test]
fn angles_are_degrees_by_default_in_range_ref_euler_and_axisangle() {
    let degrees = import(
        &one_hinge(
            "",
            r#"euler="0 0 90""#,
            r#"range="-45 90" ref="30" axis="1 0 0""#,
        ),
        None,
        Some("tip"),
    )
    .model;
    let radians = import(
        &one_hinge(
            r#"<compiler angle="radian"/>"#,
            &format!(r#"axisangle="0 0 1 {}""#, FRAC_PI_2),
            &format!(
                r#"range="{} {}" ref="{}" axis="1 0 0""#,
                -PI / 4.0,
                FRAC_PI_2,
                PI / 6.0
            ),
        ),
        None,
        Some("tip"),
    )
    .model;
    let v = &degrees.variables()[0];
    assert!((v.lower + PI / 4.0).abs() < 1e-15 && (v.upper - FRAC_PI_2).abs() < 1e-15);
    assert!(
        (degrees.joints()[0].offset + PI / 6.0).abs() < 1e-15,
        "offset = -ref in rad"
    );
    for q in [-0.5, 0.0, 0.3, 1.2] {
        let (a, b) = (fk(&degrees, &[q]).unwrap(), fk(&radians, &[q]).unwrap());
        assert!(pose_error(&a, &b) < 1e-15, "q = {q}");
    }
    // The body turned 90 degrees about z: the site 1 m along its x is at +y.
    let at_ref = fk(&degrees, &[PI / 6.0]).unwrap();
    assert!((at_ref.translation.vector - Vector3::y()).norm() < 1e-15);
    // A slide's range is a length: never converted.
    let slide = import(
        &one_hinge("", "", r#"type="slide" range="-45 90""#),
        None,
        Some("tip"),
    )
    .model;
    assert_eq!(
        (slide.variables()[0].lower, slide.variables()[0].upper),
        (-45.0, 90.0)
    );
    assert_eq!(slide.joints()[0].kind, JointKind::Prismatic);
}

/// The rotation of body `b` written with `attributes` under `compiler`.
fn body_rotation(compiler: &str, attributes: &str) -> Rotation3<f64> {
    let xml = one_hinge(compiler, attributes, "");
    let model = import(&xml, None, Some("b")).model;
    fk(&model, &[0.0]).unwrap().rotation
}

#[test]
fn eulerseq_lower_case_rotates_with_the_frame_upper_case_about_fixed_axes() {
    let (a, b, c) = (20.0_f64, -35.0_f64, 50.0_f64);
    let (ra, rb, rc) = (a.to_radians(), b.to_radians(), c.to_radians());
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let cases = [
        (
            "xyz",
            axis_angle(x, ra) * axis_angle(y, rb) * axis_angle(z, rc),
        ),
        (
            "XYZ",
            axis_angle(z, rc) * axis_angle(y, rb) * axis_angle(x, ra),
        ),
        (
            "zyx",
            axis_angle(z, ra) * axis_angle(y, rb) * axis_angle(x, rc),
        ),
        (
            "xYz",
            axis_angle(y, rb) * axis_angle(x, ra) * axis_angle(z, rc),
        ),
    ];
    for (seq, expected) in cases {
        let compiler = format!(r#"<compiler eulerseq="{seq}"/>"#);
        let got = body_rotation(&compiler, &format!(r#"euler="{a} {b} {c}""#));
        assert!(
            (got.matrix() - expected.matrix()).abs().max() < 1e-14,
            "eulerseq {seq}"
        );
    }
    // XYZ is URDF's rpy.
    let rpy = Rotation3::from_euler_angles(ra, rb, rc);
    let got = body_rotation(
        r#"<compiler eulerseq="XYZ"/>"#,
        &format!(r#"euler="{a} {b} {c}""#),
    );
    assert!((got.matrix() - rpy.matrix()).abs().max() < 1e-14);
    let bad = message(
        &one_hinge(r#"<compiler eulerseq="xyw"/>"#, "", ""),
        None,
        None,
    );
    assert!(bad.contains("eulerseq") && bad.contains("xyw"), "{bad}");
}

#[test]
fn every_orientation_form_gives_the_rotation_it_names() {
    let radian = r#"<compiler angle="radian"/>"#;
    // quat is normalised.
    let q = body_rotation("", r#"quat="2 0 2 0""#);
    assert!(
        (q.matrix() - axis_angle(Vector3::y(), FRAC_PI_2).matrix())
            .abs()
            .max()
            < 1e-15
    );
    // axisangle: the axis is normalised, the angle in the compiler's unit.
    let aa = body_rotation(radian, "axisangle=\"0 3 4 0.7\"");
    assert!(
        (aa.matrix() - axis_angle(Vector3::new(0.0, 3.0, 4.0), 0.7).matrix())
            .abs()
            .max()
            < 1e-15
    );
    // xyaxes: y is made orthogonal to x; z = x cross y.
    let xy = body_rotation("", r#"xyaxes="0 2 0 -1 1 0""#);
    let expected = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[
        Vector3::y(),
        -Vector3::x(),
        Vector3::z(),
    ]));
    assert!((xy.matrix() - expected.matrix()).abs().max() < 1e-15);
    // zaxis: the smallest rotation taking z to the vector, also when opposite.
    let za = body_rotation("", r#"zaxis="1 0 1""#);
    assert!((za * Vector3::z() - Vector3::new(1.0, 0.0, 1.0).normalize()).norm() < 1e-15);
    assert!(
        (za * Vector3::y() - Vector3::y()).norm() < 1e-15,
        "minimal: y is kept"
    );
    let down = body_rotation("", r#"zaxis="0 0 -1""#);
    assert!((down * Vector3::z() + Vector3::z()).norm() < 1e-15);
    // Two forms on one element, and a zero quaternion, are refused.
    let two = message(
        &one_hinge("", r#"quat="1 0 0 0" euler="0 0 1""#, ""),
        None,
        None,
    );
    assert!(two.contains("more than one of quat"), "{two}");
    let zero = message(&one_hinge("", r#"quat="0 0 0 0""#, ""), None, None);
    assert!(zero.contains("zero quaternion"), "{zero}");
}

#[test]
fn frames_are_composed_into_the_bodies_joints_and_sites_they_hold() {
    let framed = r#"<mujoco><worldbody><frame pos="1 0 0" euler="0 0 90">
        <body name="b" pos="0 1 0"><frame pos="0 0 1" euler="90 0 0">
          <joint name="j" pos="0 1 0" axis="0 0 1"/><site name="s" pos="0 0 1"/></frame>
        </body></frame></worldbody></mujoco>"#;
    // The same, with the frames multiplied out by hand: the body at
    // (1, 0, 0) + Rz90 (0, 1, 0) = (0, 0, 0), turned Rz90; in it, the
    // joint's frame at (0, 0, 1) turned Rx90, so the joint anchor is
    // (0, 0, 1) + Rx90 (0, 1, 0) = (0, 0, 2), its axis Rx90 z = -y, and the
    // site at (0, 0, 1) + Rx90 (0, 0, 1) = (0, -1, 1) with the frame's turn.
    let flat = r#"<mujoco><worldbody><body name="b" pos="0 0 0" euler="0 0 90">
          <joint name="j" pos="0 0 2" axis="0 -1 0"/><site name="s" pos="0 -1 1" euler="90 0 0"/>
        </body></worldbody></mujoco>"#;
    let (a, b) = (
        import(framed, None, Some("s")).model,
        import(flat, None, Some("s")).model,
    );
    for q in [0.0, 0.4, -2.0] {
        let (pa, pb) = (fk(&a, &[q]).unwrap(), fk(&b, &[q]).unwrap());
        assert!(pose_error(&pa, &pb) < 1e-14, "q = {q}");
    }
}

#[test]
fn a_body_without_joints_is_welded_to_its_parent() {
    let xml = r#"<mujoco><worldbody><body name="a" pos="0 0 1"><joint name="j" axis="0 0 1"/>
        <body name="weld" pos="1 0 0" euler="0 0 90"><body name="tip" pos="1 0 0"/></body>
        </body></worldbody></mujoco>"#;
    let model = import(xml, None, None).model;
    assert_eq!(model.n_joints(), 1, "the welded bodies add no joint");
    let p = fk(&model, &[FRAC_PI_2]).unwrap().translation.vector;
    // At q = 90 deg: weld at (0, 1, 1) turned 180 deg; the tip 1 m along -x from it.
    assert!((p - Vector3::new(-1.0, 1.0, 1.0)).norm() < 1e-14, "{p}");
}

#[test]
fn joints_of_one_body_apply_in_order_about_their_anchors_in_the_body_frame() {
    let xml = r#"<mujoco><compiler angle="radian"/><worldbody>
      <body name="b" pos="0.1 0.2 0.3" quat="0.9 0.1 -0.3 0.2">
        <joint name="h1" pos="0.5 0 0" axis="0 0 1" ref="0.2"/>
        <joint name="s" type="slide" pos="3 3 3" axis="1 1 0" ref="-0.1"/>
        <joint name="h2" pos="0 0.4 -0.2" axis="1 0 1"/>
        <body name="tip" pos="0.3 -0.2 0.6" euler="0.3 0.2 0.1"/></body>
      </worldbody></mujoco>"#;
    let model = import(xml, None, None).model;
    assert_eq!(model.dof(), 3);
    let tip_quat = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    let q = tip_quat.quaternion();
    let bodies = [
        RefBody {
            pos: [0.1, 0.2, 0.3],
            quat: [0.9, 0.1, -0.3, 0.2],
            joints: vec![
                RefJoint::Hinge {
                    pos: [0.5, 0.0, 0.0],
                    axis: [0.0, 0.0, 1.0],
                    reference: 0.2,
                },
                RefJoint::Slide {
                    axis: [1.0, 1.0, 0.0],
                    reference: -0.1,
                },
                RefJoint::Hinge {
                    pos: [0.0, 0.4, -0.2],
                    axis: [1.0, 0.0, 1.0],
                    reference: 0.0,
                },
            ],
        },
        RefBody {
            pos: [0.3, -0.2, 0.6],
            quat: [q.w, q.i, q.j, q.k],
            joints: vec![],
        },
    ];
    // eulerseq xyz (moving axes) is nalgebra's Rz Ry Rx only for XYZ; build it.
    let xyz = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), 0.2)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1);
    let xq = UnitQuaternion::from_rotation_matrix(&xyz);
    let mut bodies = bodies;
    bodies[1].quat = [xq.w, xq.i, xq.j, xq.k];
    for q in [[0.2, -0.1, 0.0], [1.0, 0.5, -0.7], [-2.0, 0.0, 3.0]] {
        let got = fk(&model, &q).unwrap();
        let expected = reference_fk(&bodies, &q);
        assert!(pose_error(&got, &expected) < 1e-14, "q = {q:?}");
    }
    // At q = ref the tip is where the XML puts it: no joint has moved.
    let at_ref = fk(&model, &[0.2, -0.1, 0.0]).unwrap();
    let xml_pose = pose([0.1, 0.2, 0.3], [0.9, 0.1, -0.3, 0.2])
        * Transform::from_parts([0.3, -0.2, 0.6].into(), xyz);
    assert!(pose_error(&at_ref, &xml_pose) < 1e-14);
}

#[test]
fn range_and_limited_follow_autolimits() {
    let limits = |compiler: &str, joint: &str| {
        let m = import(&one_hinge(compiler, "", joint), None, Some("tip")).model;
        (m.variables()[0].lower, m.variables()[0].upper)
    };
    let rad = |d: f64| d.to_radians();
    assert_eq!(
        limits("", r#"range="-30 60""#),
        (rad(-30.0), rad(60.0)),
        "autolimits: range alone"
    );
    assert_eq!(
        limits("", r#"range="-30 60" limited="false""#),
        (f64::NEG_INFINITY, f64::INFINITY)
    );
    assert_eq!(limits("", ""), (f64::NEG_INFINITY, f64::INFINITY));
    let no_auto = r#"<compiler autolimits="false"/>"#;
    assert_eq!(
        limits(no_auto, r#"range="-30 60" limited="true""#),
        (rad(-30.0), rad(60.0))
    );
    assert_eq!(limits(no_auto, ""), (f64::NEG_INFINITY, f64::INFINITY));
    let bare = message(&one_hinge(no_auto, "", r#"range="-30 60""#), None, None);
    assert!(
        bare.contains("autolimits") && bare.contains("<joint name=\"j\">"),
        "{bare}"
    );
    let inverted = message(
        &one_hinge("", "", r#"range="60 -30" limited="true""#),
        None,
        None,
    );
    assert!(inverted.contains("lower < upper"), "{inverted}");
    // limited="auto" with lower >= upper is simply not limited (as MuJoCo).
    assert_eq!(
        limits("", r#"range="60 -30""#),
        (f64::NEG_INFINITY, f64::INFINITY)
    );
}

#[test]
fn ref_is_the_xml_pose_and_the_joint_moves_by_qpos_minus_ref() {
    let xml = one_hinge(
        r#"<compiler angle="radian"/>"#,
        "",
        r#"ref="0.5" axis="0 0 1" range="-1 2""#,
    );
    let model = import(&xml, None, Some("tip")).model;
    let at = |q: f64| fk(&model, &[q]).unwrap().translation.vector;
    assert!(
        (at(0.5) - Vector3::x()).norm() < 1e-15,
        "qpos = ref: the XML pose"
    );
    assert!((at(0.5 + FRAC_PI_2) - Vector3::y()).norm() < 1e-15);
    assert_eq!(
        (model.variables()[0].lower, model.variables()[0].upper),
        (-1.0, 2.0),
        "qpos limits"
    );
}

#[test]
fn a_root_free_joint_holds_the_base_and_ball_joints_are_refused() {
    let free = r#"<mujoco><worldbody><body name="root" pos="1 2 3" euler="0 0 90"><freejoint name="float"/>
        <body name="a"><joint name="j" axis="0 0 1"/><body name="tip" pos="1 0 0"/></body>
        </body></worldbody></mujoco>"#;
    let imported = import(free, None, None);
    assert_eq!(imported.model.dof(), 1);
    assert!(imported
        .warnings
        .iter()
        .any(|w| w.contains("free joint") && w.contains("float")));
    let p = fk(&imported.model, &[0.0]).unwrap().translation.vector;
    assert!(
        (p - Vector3::new(1.0, 3.0, 3.0)).norm() < 1e-14,
        "held at the XML pose: {p}"
    );
    // From a base below the free joint, the free joint is not on the chain.
    assert!(import(free, Some("root"), None).warnings.is_empty());
    let ball = free.replace(
        r#"<joint name="j" axis="0 0 1"/>"#,
        r#"<joint name="j" type="ball"/>"#,
    );
    let err = message(&ball, None, None);
    assert!(
        err.contains("ball joint") && err.contains("<joint name=\"j\">"),
        "{err}"
    );
}

/// One random joint of the property test, written as MJCF and as the reference's.
fn joint_strategy() -> impl Strategy<Value = RefJoint> {
    let v3 = || prop::array::uniform3(-1.0..1.0f64);
    prop_oneof![
        (v3(), v3(), -1.0..1.0f64).prop_filter_map("axis", |(pos, axis, reference)| {
            (Vector3::from(axis).norm() > 0.1).then_some(RefJoint::Hinge {
                pos,
                axis,
                reference,
            })
        }),
        (v3(), -0.5..0.5f64).prop_filter_map("axis", |(axis, reference)| {
            (Vector3::from(axis).norm() > 0.1).then_some(RefJoint::Slide { axis, reference })
        }),
    ]
}

fn body_strategy() -> impl Strategy<Value = RefBody> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform4(-1.0..1.0f64),
        prop::collection::vec(joint_strategy(), 0..3),
    )
        .prop_filter("quat", |(_, q, _)| {
            q.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|(pos, quat, joints)| RefBody { pos, quat, joints })
}

fn to_xml(bodies: &[RefBody]) -> String {
    let mut xml = String::from(r#"<mujoco><compiler angle="radian"/><worldbody>"#);
    for (i, body) in bodies.iter().enumerate() {
        let (p, q) = (body.pos, body.quat);
        xml += &format!(
            r#"<body name="b{i}" pos="{} {} {}" quat="{} {} {} {}">"#,
            p[0], p[1], p[2], q[0], q[1], q[2], q[3]
        );
        for (k, joint) in body.joints.iter().enumerate() {
            xml += &match *joint {
                RefJoint::Hinge {
                    pos,
                    axis,
                    reference,
                } => format!(
                    r#"<joint name="h{i}_{k}" pos="{} {} {}" axis="{} {} {}" ref="{reference}"/>"#,
                    pos[0], pos[1], pos[2], axis[0], axis[1], axis[2]
                ),
                RefJoint::Slide { axis, reference } => format!(
                    r#"<joint name="s{i}_{k}" type="slide" axis="{} {} {}" ref="{reference}"/>"#,
                    axis[0], axis[1], axis[2]
                ),
            };
        }
    }
    xml += &"</body>".repeat(bodies.len());
    xml + "</worldbody></mujoco>"
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_chains_move_as_mujoco_moves_them(
        bodies in prop::collection::vec(body_strategy(), 1..6),
        unit in prop::collection::vec(-3.0..3.0f64, 15),
    ) {
        let n: usize = bodies.iter().map(|b| b.joints.len()).sum();
        prop_assume!(n > 0);
        let model = import(&to_xml(&bodies), None, Some(&format!("b{}", bodies.len() - 1))).model;
        prop_assert_eq!(model.dof(), n);
        let q = &unit[..n];
        let err = pose_error(&fk(&model, q).unwrap(), &reference_fk(&bodies, q));
        prop_assert!(err < 1e-13, "error {}", err);
    }
}
