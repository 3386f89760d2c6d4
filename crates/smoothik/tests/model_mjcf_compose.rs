//! MJCF import, model composition (`model/mjcf/compose.rs`): `<replicate>`
//! (placement of each replica from the previous one, suffixes, nesting,
//! the couplings it copies, the bound on its size) and `<attach>` (a body,
//! a frame's content or a whole world body from an `<asset><model>`, with
//! the prefix, the attached model's own compiler settings and default
//! classes, nesting, cycles). The models are data files shared with
//! tests/test_mjcf_compose.py, which checks the FK of every body against
//! MuJoCo itself.

mod model_mjcf_common;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use model_mjcf_common::{import, message, pose, pose_error, Folder};
use nalgebra::{Rotation3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::fk;
use smoothik::model::mjcf::{self, MjcfImport, MjcfOptions, MAX_EXPANDED_ELEMENTS};
use smoothik::{Error, Transform};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/mjcf/compose")
        .join(name)
}

fn import_file(name: &str, base: Option<&str>, tip: &str) -> MjcfImport {
    mjcf::import_mjcf_file(data(name), &MjcfOptions::chain(base, Some(tip)))
        .unwrap_or_else(|e| panic!("{name} -> {tip} imports: {e}"))
}

fn file_message(path: &Path, tip: Option<&str>) -> String {
    match mjcf::import_mjcf_file(path, &MjcfOptions::chain(None, tip)) {
        Ok(_) => panic!("{} must not import", path.display()),
        Err(e) => e.to_string(),
    }
}

/// MuJoCo's documented example of `<replicate>` (XML reference,
/// "replicate"), with sites so that each replica is a chain's tip.
/// A hinge at the world's origin holds the replicas (a chain needs a joint).
const ALICE: &str = r#"<mujoco><worldbody><body name="root"><joint name="j"/>
  <replicate count="2" offset="0 1 0" euler="90 0 0">
    <replicate count="2" sep="-" offset="1 0 0" euler="0 90 0">
      <site name="Alice" size=".1"/>
    </replicate>
  </replicate></body></worldbody></mujoco>"#;

#[test]
fn replicas_are_placed_and_named_as_in_mujocos_documented_example() {
    // The saved model of the reference: inner suffix first, then the outer.
    let expected = [
        ("Alice-00", [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
        ("Alice-10", [1.0, 0.0, 0.0], [1.0, 0.0, 1.0, 0.0]),
        ("Alice-01", [0.0, 1.0, 0.0], [1.0, 1.0, 0.0, 0.0]),
        ("Alice-11", [1.0, 1.0, 0.0], [0.5, 0.5, 0.5, 0.5]),
    ];
    for (name, pos, quat) in expected {
        let model = import(ALICE, None, Some(name)).model;
        let error = pose_error(&fk(&model, &[0.0]).unwrap(), &pose(pos, quat));
        assert!(error < 1e-15, "{name}: {error:e}");
    }
    assert!(matches!(
        mjcf::import_mjcf_str(ALICE, &MjcfOptions::chain(None, Some("Alice"))),
        Err(Error::UnknownMjcfName { .. })
    ));
}

#[test]
fn suffixes_have_as_many_digits_as_the_count() {
    let xml = |count: usize| {
        format!(
            r#"<mujoco><worldbody><replicate count="{count}" offset="0.1 0 0">
            <body name="b"><joint name="j"/></body></replicate></worldbody></mujoco>"#
        )
    };
    for (count, first, last) in [(9, "b0", "b8"), (10, "b00", "b09"), (100, "b000", "b099")] {
        for tip in [first, last] {
            let model = import(&xml(count), None, Some(tip)).model;
            assert_eq!(model.dof(), 1);
        }
        let last_index: usize = last[1..].parse().unwrap();
        let at = fk(&model_of(&xml(count), last), &[0.0]).unwrap();
        let x = at.translation.x;
        assert!((x - 0.1 * last_index as f64).abs() < 1e-12, "{last}: {x}");
    }
    let model = import(&xml(10), None, Some("b03")).model;
    assert_eq!(variable_names(&model), ["j03"]);
}

/// The names of the model's variables (its independent joints), in order.
fn variable_names(model: &smoothik::Model) -> Vec<String> {
    model.variables().iter().map(|v| v.name.clone()).collect()
}

fn model_of(xml: &str, tip: &str) -> smoothik::Model {
    import(xml, None, Some(tip)).model
}

/// The frame of replica `i` of replicate.xml's outer replicate: at
/// `p_i = sum_{k < i} R(k e) offset`, rotated by `R(i e)` (moving z-y-x
/// Euler angles of `e`, in degrees).
fn replica_frame(i: usize) -> Transform {
    let rotation = |k: f64| {
        let [a, b, c] = [25.0, 10.0, 5.0].map(|d: f64| (k * d).to_radians());
        Rotation3::from_axis_angle(&Vector3::z_axis(), a)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), c)
    };
    let offset = Vector3::new(0.4, 0.1, 0.05);
    let p: Vector3<f64> = (0..i).map(|k| rotation(k as f64) * offset).sum();
    Transform::from_parts(Translation3::from(p), rotation(i as f64))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn each_replica_is_the_first_moved_by_its_replicate_frame(
        q in prop::collection::vec(-1.5f64..1.5, 3),
    ) {
        let first = import_file("replicate.xml", None, "pad-1_0").model;
        prop_assert_eq!(first.dof(), 3);
        for i in 1..3 {
            let replica = import_file("replicate.xml", None, &format!("pad-1_{i}")).model;
            prop_assert_eq!(
                variable_names(&replica),
                [format!("j1_{i}"), format!("j2_{i}"), format!("f-1_{i}")]
            );
            let expected = replica_frame(i) * fk(&first, &q).unwrap();
            let error = pose_error(&fk(&replica, &q).unwrap(), &expected);
            prop_assert!(error < 1e-12, "replica {}: {:e}", i, error);
        }
    }
}

#[test]
fn each_replica_gets_its_own_copy_of_the_couplings_inside_it() {
    // <equality><joint joint1="j3" joint2="j2" polycoef="0 0.5 ..."> in
    // each replica: j3_i follows j2_i; the coupling o3 -> o2 outside stays.
    for i in 0..3 {
        let import = import_file("replicate.xml", None, &format!("tcp_{i}"));
        assert_eq!(
            variable_names(&import.model),
            [format!("j1_{i}"), format!("j2_{i}")]
        );
        assert!(import.warnings.is_empty(), "{:?}", import.warnings);
    }
    let other = import_file("replicate.xml", None, "other_tip").model;
    assert_eq!(variable_names(&other), ["o1", "o2"]);
    let xml = r#"<mujoco><worldbody>
      <body name="fixed"><joint name="k"/><geom size="0.1"/></body>
      <replicate count="2"><body name="b"><joint name="j"/></body></replicate>
      </worldbody><equality><joint joint1="k" joint2="j"/></equality></mujoco>"#;
    let err = message(xml, None, Some("b0"));
    assert!(
        err.contains("<joint> (the MJCF text line 4)")
            && err.contains("and elements outside it")
            && err.contains("line 3"),
        "{err}"
    );
}

#[test]
fn keyframes_of_a_replicated_model_are_read_over_every_replica() {
    let import = import_file("replicate.xml", None, "tcp_1");
    let bent = &import.model.keyframes()[0];
    assert_eq!(bent.name, "bent");
    assert_eq!(bent.q, [0.4, 0.5], "j1_1 and j2_1 are qpos 5 and 6");
}

#[test]
fn replicate_counts_are_checked_and_the_expansion_is_bounded() {
    for count in ["0", "-2", "two", ""] {
        let xml = format!(
            r#"<mujoco><worldbody><replicate count="{count}"><body name="b"><joint/></body>
            </replicate></worldbody></mujoco>"#
        );
        let err = message(&xml, None, None);
        assert!(
            err.contains("<replicate>") && err.contains("count"),
            "{err}"
        );
    }
    let missing = r#"<mujoco><worldbody><replicate><body/></replicate></worldbody></mujoco>"#;
    assert!(message(missing, None, None).contains("needs a count"));
    let bomb = r#"<mujoco><worldbody><replicate count="1000"><replicate count="1000">
      <replicate count="1000"><body name="b"><joint/></body></replicate></replicate>
      </replicate></worldbody></mujoco>"#;
    let err = message(bomb, None, None);
    assert!(
        err.contains(&MAX_EXPANDED_ELEMENTS.to_string()),
        "a replicate bomb is refused before it is built: {err}"
    );
}

/// The pose of the arm model's tcp in its `mount` body, read alone.
fn arm_alone(q: &[f64]) -> Transform {
    let arm = import_file("attach_arm.xml", Some("mount"), "tcp").model;
    assert_eq!(variable_names(&arm), ["s", "e"], "w follows e");
    fk(&arm, q).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn an_attached_body_moves_as_in_its_own_model_where_it_is_attached(
        q in prop::collection::vec(-1.9f64..1.9, 2),
    ) {
        // The scene's table: pos 0.2 0 0.5, euler 0 0 90 (degrees, the
        // scene's unit), lift at 0.
        let table = pose([0.2, 0.0, 0.5], [(PI / 4.0).cos(), 0.0, 0.0, (PI / 4.0).sin()]);
        // left/: the arm's body "shoulder" in a frame at 0.1 0 0, 45 degrees about z.
        let frame = pose([0.1, 0.0, 0.0], [(PI / 8.0).cos(), 0.0, 0.0, (PI / 8.0).sin()]);
        // Its mount body, 0.05 up in the arm's world, carries the shoulder.
        let mount = pose([0.0, 0.0, 0.05], [1.0, 0.0, 0.0, 0.0]);
        let left = import_file("attach_scene.xml", None, "left/tcp").model;
        prop_assert_eq!(variable_names(&left), ["lift", "left/s", "left/e"]);
        let at = fk(&left, &[0.0, q[0], q[1]]).unwrap();
        let error = pose_error(&at, &(table * frame * arm_alone(&q)));
        prop_assert!(error < 1e-12, "left: {:e}", error);
        // right/: the arm's whole world body, mount included.
        let right = import_file("attach_scene.xml", None, "right/tcp").model;
        let at = fk(&right, &[0.0, q[0], q[1]]).unwrap();
        let error = pose_error(&at, &(table * mount * arm_alone(&q)));
        prop_assert!(error < 1e-12, "right: {:e}", error);
    }
}

#[test]
fn an_attached_model_keeps_its_compiler_settings_and_default_classes() {
    // The arm is in radians with its own classes: its joints' range is
    // [-2, 2] rad (the scene's main class would say [-10, 10] degrees, and
    // its joint axis x would turn the shoulder about x).
    let left = import_file("attach_scene.xml", None, "left/hand_pad").model;
    assert_eq!(
        variable_names(&left),
        ["lift", "left/s", "left/e", "left/hand_slide"]
    );
    let limits: Vec<(f64, f64)> = left
        .variables()
        .iter()
        .map(|v| (v.lower, v.upper))
        .collect();
    assert_eq!(limits, [(0.0, 0.3), (-2.0, 2.0), (-2.0, 2.0), (0.0, 0.05)]);
    // The hand, attached by the arm, is in degrees (its palm's euler="0 90 0"):
    // its slide axis y of the finger, turned 30 degrees about z, then 90
    // about y, in the wrist frame.
    let at = |slide: f64| {
        fk(&left, &[0.0, 0.3, -0.2, slide])
            .unwrap()
            .translation
            .vector
    };
    let moved = (at(0.04) - at(0.0)) / 0.04;
    let wrist = import_file("attach_scene.xml", None, "left/tcp").model;
    let wrist_rotation = fk(&wrist, &[0.0, 0.3, -0.2]).unwrap().rotation;
    let in_wrist = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), PI / 2.0)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), PI / 6.0)
        * Vector3::y();
    assert!(
        (moved - wrist_rotation * in_wrist).norm() < 1e-12,
        "{moved}"
    );
}

#[test]
fn what_refers_to_an_attached_subtree_comes_along_prefixed() {
    let import = import_file("attach_scene.xml", None, "left/tcp");
    // <equality><joint joint1="w" joint2="e"> of the arm: left/w follows left/e.
    assert_eq!(import.model.dof(), 3);
    let names: Vec<&str> = import
        .collision
        .bodies
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    let index = |n: &str| names.iter().position(|b| *b == n).unwrap();
    let (a, b) = (index("left/shoulder"), index("left/wrist"));
    assert!(
        import
            .collision
            .allowed
            .iter()
            .any(|p| (p.a, p.b) == (a, b) && p.reason == mjcf::AllowReason::Excluded),
        "the arm's <contact><exclude> comes along: {names:?}"
    );
    // The scene's own keyframe reads over the attached joints; the arm's
    // keys follow, prefixed (tests/model_mjcf_keyframes.rs).
    let keys = import.model.keyframes();
    let names: Vec<&str> = keys.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(names, ["home", "left/arm_home", "right/arm_home"]);
    assert_eq!(keys[0].q, [0.1, 0.5, -0.4]);
}

#[test]
fn a_replicate_around_an_attach_copies_what_the_attach_brought() {
    // MuJoCo's names: the attach's prefix, then the replica's suffix; the
    // arm's coupling (w follows e) and exclude in each replica.
    for i in 0..2 {
        let import = import_file("replicate_attach.xml", None, &format!("arm/tcp#{i}"));
        assert_eq!(
            variable_names(&import.model),
            [
                format!("slide#{i}"),
                format!("arm/s#{i}"),
                format!("arm/e#{i}")
            ]
        );
        let names: Vec<&str> = import
            .collision
            .bodies
            .iter()
            .map(|b| b.name.as_str())
            .collect();
        let index = |n: String| names.iter().position(|b| *b == n).unwrap();
        let pair = (
            index(format!("arm/shoulder#{i}")),
            index(format!("arm/wrist#{i}")),
        );
        assert!(import
            .collision
            .allowed
            .iter()
            .any(|p| (p.a, p.b) == pair && p.reason == mjcf::AllowReason::Excluded));
    }
}

#[test]
fn an_attached_models_meshes_are_found_from_its_own_folder_and_meshdir() {
    let dir = Folder::new("attach-meshes");
    dir.write(
        "parts/gripper/gripper.xml",
        r#"<mujoco><compiler meshdir="assets" angle="radian"/>
        <asset><mesh file="finger.stl" scale="0.001 0.001 0.001"/></asset>
        <worldbody><body name="finger"><joint name="f" axis="0 1 0"/>
          <geom type="mesh" mesh="finger"/></body></worldbody></mujoco>"#,
    );
    let scene = dir.write(
        "scene.xml",
        r#"<mujoco><compiler meshdir="elsewhere"/>
        <asset><model name="gripper" file="parts/gripper/gripper.xml"/></asset>
        <worldbody><body name="arm"><joint name="a"/><geom size="0.1"/>
          <attach model="gripper" body="finger" prefix="g/"/></body></worldbody></mujoco>"#,
    );
    let import = mjcf::import_mjcf_file(&scene, &MjcfOptions::chain(None, Some("g/finger")))
        .unwrap_or_else(|e| panic!("{e}"));
    let finger = import
        .collision
        .bodies
        .iter()
        .find(|b| b.name == "g/finger")
        .unwrap();
    let expected = dir.0.join("parts/gripper/assets/finger.stl");
    match &finger.geoms[0].shape {
        mjcf::GeomShape::Mesh { name, file, scale } => {
            assert_eq!(name, "g/finger");
            assert_eq!(file.as_deref(), Some(expected.as_path()));
            assert_eq!(*scale, [0.001; 3]);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_self_attachment_copies_a_body_with_its_classes_and_couplings() {
    // The copy keeps the class it inherits where it is written (joint axis
    // x of class "red" for a2), and <equality> a2 -> a1 is copied for it.
    let copy = import_file("self_attach.xml", None, "copy_fore").model;
    assert_eq!(variable_names(&copy), ["p", "copy_a1"]);
    let original = import_file("self_attach.xml", None, "fore").model;
    let post = pose(
        [1.0, 0.0, 0.0],
        [(PI / 4.0).cos(), 0.0, 0.0, (PI / 4.0).sin()],
    );
    for q in [[0.0, 0.3], [0.2, -1.0]] {
        let lift = Transform::from_parts(Translation3::new(0.0, 0.0, q[0]), Rotation3::identity());
        let expected = post * lift * fk(&original, &[q[1]]).unwrap();
        assert!(pose_error(&fk(&copy, &q).unwrap(), &expected) < 1e-12);
    }
    let nested = r#"<mujoco><worldbody><body name="a"><joint/>
      <replicate count="2"><body name="r"><joint/></body></replicate></body>
      <attach body="a" prefix="b"/></worldbody></mujoco>"#;
    assert!(message(nested, None, Some("r0")).contains("holds a replicate"));
}

#[test]
fn attach_errors_name_the_problem() {
    let dir = Folder::new("attach-errors");
    let arm = std::fs::read_to_string(data("attach_arm.xml")).unwrap();
    dir.write(
        "arm.xml",
        &arm.replace("file=\"attach_hand.xml\"", "file=\"hand.xml\""),
    );
    dir.write(
        "hand.xml",
        &std::fs::read_to_string(data("attach_hand.xml")).unwrap(),
    );
    let scene = |attach: &str| {
        dir.write(
            "scene.xml",
            &format!(
                r#"<mujoco><asset><model name="arm" file="arm.xml"/></asset>
                <worldbody>{attach}</worldbody></mujoco>"#
            ),
        )
    };
    let cases = [
        (
            r#"<attach model="hand" prefix="a"/>"#,
            "no <asset><model> is named \"hand\"",
        ),
        (r#"<attach model="arm" body="elbow"/>"#, "needs a prefix"),
        (
            r#"<attach model="arm" body="knee" prefix="a"/>"#,
            "no body is named \"knee\"",
        ),
        (
            r#"<attach model="arm" body="s" frame="f" prefix="a"/>"#,
            "not both",
        ),
        (
            r#"<attach body="mount" prefix="a"/>"#,
            "no body is named \"mount\" in this model",
        ),
        (
            r#"<attach prefix="a"/>"#,
            "a self-attachment names a body or a frame",
        ),
    ];
    for (attach, expected) in cases {
        let err = file_message(&scene(attach), None);
        assert!(
            err.contains(expected) && err.contains("<attach>"),
            "{attach}: {err}"
        );
    }
    // A model that attaches itself through another: the files are named.
    dir.write(
        "a.xml",
        r#"<mujoco><asset><model name="b" file="b.xml"/></asset>
        <worldbody><attach model="b" prefix="b/"/></worldbody></mujoco>"#,
    );
    dir.write(
        "b.xml",
        r#"<mujoco><asset><model name="a" file="a.xml"/></asset>
        <worldbody><body name="x"/><attach model="a" prefix="a/"/></worldbody></mujoco>"#,
    );
    let err = file_message(&dir.0.join("a.xml"), None);
    assert!(
        err.contains("attach cycle") && err.contains("a.xml -> ") && err.contains("b.xml"),
        "{err}"
    );
}
