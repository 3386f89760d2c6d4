//! URDF import of real robot descriptions (Franka Panda and UR5 of
//! example-robot-data, KUKA iiwa of pybullet's data; see
//! `tests/data/urdf/SOURCES.md`): FK against the built-in DH models, the
//! Jacobian against finite differences, default links, the tool option and
//! mimic joints of the Panda's gripper.

mod model_urdf_common;

use std::f64::consts::{FRAC_PI_4, PI};

use model_urdf_common::{
    config_from_unit, data_path, fd_jacobian, pose_error, read_data, unit_samples,
};
use proptest::prelude::*;
use smoothik::kinematics::{fk, jacobian};
use smoothik::model::transform::{rot_z, translation};
use smoothik::model::urdf::{self, MimicMode, UrdfOptions};
use smoothik::model::{robots, JointKind, Model};
use smoothik::{Error, Transform};

const PANDA: &str = "panda/panda.urdf";
const UR5: &str = "ur5/ur5_robot.urdf";
const IIWA: &str = "iiwa/model.urdf";

fn import(file: &str, base: Option<&str>, tip: Option<&str>) -> Model {
    urdf::from_urdf_file(data_path(file), base, tip).expect("real URDF imports")
}

/// Panda from `panda_link0` to `panda_link8` (the flange, 0.107 m beyond
/// joint 7's frame): no offset at either end against the built-in.
fn panda_urdf() -> Model {
    import(PANDA, None, Some("panda_link8"))
}

/// UR5 from `base_link` to `tool0` (the flange).
fn ur5_urdf() -> Model {
    import(UR5, Some("base_link"), Some("tool0"))
}

/// iiwa from `lbr_iiwa_link_0` to `lbr_iiwa_link_7` (the document's only leaf).
fn iiwa_urdf() -> Model {
    import(IIWA, None, None)
}

/// The built-in UR5's frame 0 is the controller's base frame, which the
/// URDF calls `base`: `base_link` turned by pi about z. So the built-in pose
/// is `Rz(pi) * (URDF pose in base_link)`.
fn ur5_world_offset() -> Transform {
    rot_z(PI)
}

/// The built-in iiwa14 ends at the flange, `d7 = 0.126` m beyond joint 6's
/// frame; the URDF's last link `lbr_iiwa_link_7` sits 0.081 m beyond it, so
/// the built-in pose is `(URDF pose) * Tz(0.045)`.
fn iiwa_flange_offset() -> Transform {
    translation(0.0, 0.0, 0.045)
}

#[test]
fn real_urdfs_have_the_joints_and_limits_of_their_data_sheets() {
    let cases = [
        (panda_urdf(), robots::panda()),
        (ur5_urdf(), robots::ur5()),
        (iiwa_urdf(), robots::iiwa14()),
    ];
    for (imported, built) in &cases {
        assert_eq!(imported.dof(), built.dof(), "{}", built.name());
        for (a, b) in imported.variables().iter().zip(built.variables()) {
            assert_eq!(a.kind, JointKind::Revolute);
            assert!(a.is_bounded());
            // The Panda and iiwa limits agree to the URDF's digits. The UR5
            // URDF (ROS ur_description) limits the elbow to ±pi where the
            // data sheet and the built-in allow ±2 pi.
            if a.name == "elbow_joint" {
                assert!((a.upper - PI).abs() < 1e-10 && (b.upper - 2.0 * PI).abs() < 1e-12);
            } else {
                assert!((a.lower - b.lower).abs() < 1e-4, "{} lower", a.name);
                assert!((a.upper - b.upper).abs() < 1e-4, "{} upper", a.name);
            }
        }
    }
    let names: Vec<_> = panda_urdf()
        .variables()
        .iter()
        .map(|v| v.name.clone())
        .collect();
    let built: Vec<_> = robots::panda()
        .variables()
        .iter()
        .map(|v| v.name.clone())
        .collect();
    assert_eq!(names, built);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The imported Panda equals the built-in (modified DH, flange 0.107) with no offset.
    #[test]
    fn panda_urdf_fk_matches_built_in(u in unit_samples()) {
        let (imported, built) = (panda_urdf(), robots::panda());
        let q = config_from_unit(&built, &u[..7]);
        let err = pose_error(&fk(&imported, &q).unwrap(), &fk(&built, &q).unwrap());
        prop_assert!(err < 1e-9, "error {err:e} at {q:?}");
    }

    /// The imported UR5 equals the built-in once the base turn `Rz(pi)` is applied.
    #[test]
    fn ur5_urdf_fk_matches_built_in(u in unit_samples()) {
        let (imported, built) = (ur5_urdf(), robots::ur5());
        let q = config_from_unit(&imported, &u[..6]);
        let urdf_pose = ur5_world_offset() * fk(&imported, &q).unwrap();
        let err = pose_error(&urdf_pose, &fk(&built, &q).unwrap());
        prop_assert!(err < 1e-9, "error {err:e} at {q:?}");
    }

    /// The imported iiwa equals the built-in iiwa14 once the flange `Tz(0.045)` is applied.
    #[test]
    fn iiwa_urdf_fk_matches_built_in(u in unit_samples()) {
        let (imported, built) = (iiwa_urdf(), robots::iiwa14());
        let q = config_from_unit(&built, &u[..7]);
        let urdf_pose = fk(&imported, &q).unwrap() * iiwa_flange_offset();
        let err = pose_error(&urdf_pose, &fk(&built, &q).unwrap());
        prop_assert!(err < 1e-9, "error {err:e} at {q:?}");
    }

    /// The geometric Jacobian of every imported robot (the Panda with its
    /// TCP and its mimic-free finger chain included) matches central finite
    /// differences of FK.
    #[test]
    fn imported_jacobians_match_finite_differences(u in unit_samples()) {
        let models = [
            import(PANDA, None, Some("panda_hand_tcp")),
            import(PANDA, None, Some("panda_leftfinger")),
            ur5_urdf(),
            iiwa_urdf(),
        ];
        for model in &models {
            let q = config_from_unit(model, &u[..model.dof()]);
            let analytic = jacobian(model, &q).unwrap();
            let numeric = fd_jacobian(model, &q, 1e-6);
            let err = (analytic - numeric).abs().max();
            prop_assert!(err < 1e-6, "{}: error {err:e}", model.name());
        }
    }
}

/// Several leaves below the root are an error that lists them.
#[test]
fn default_tip_lists_the_leaves_when_there_are_several() {
    let err = urdf::from_urdf_file(data_path(PANDA), None, None).unwrap_err();
    let Error::Urdf { reason } = &err else {
        panic!("expected Error::Urdf, got {err:?}")
    };
    for leaf in ["panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"] {
        assert!(reason.contains(leaf), "{reason}");
    }
    let err = urdf::from_urdf_file(data_path(UR5), None, None)
        .unwrap_err()
        .to_string();
    for leaf in ["ee_link", "base", "tool0"] {
        assert!(err.contains(&format!("\"{leaf}\"")), "{err}");
    }
}

/// The default base is the root above the tip: `world` for the UR5, whose
/// `world_joint` is the identity, so the chain matches `base_link -> tool0`.
#[test]
fn default_base_is_the_root_of_the_tip() {
    let from_root = import(UR5, None, Some("tool0"));
    let q = [0.3, -1.1, 0.7, 0.2, -0.4, 1.3];
    let err = pose_error(&fk(&from_root, &q).unwrap(), &fk(&ur5_urdf(), &q).unwrap());
    assert!(err < 1e-15);
}

/// A tip link past fixed joints equals the flange link with the same fixed
/// transform given as the tool option; both equal the built-in with that tool.
#[test]
fn tool_option_equals_a_fixed_tcp_link() {
    let tcp = rot_z(-FRAC_PI_4) * translation(0.0, 0.0, 0.1034);
    let by_link = import(PANDA, None, Some("panda_hand_tcp"));
    let options = UrdfOptions {
        tip_link: Some("panda_link8".into()),
        tool: tcp,
        ..UrdfOptions::default()
    };
    let by_tool = urdf::from_urdf(data_path(PANDA).to_str().unwrap(), &options).unwrap();
    assert_eq!(by_tool.tool(), &tcp);
    let built = robots::panda().with_tool(tcp);
    let q = [0.5, -0.3, 0.2, -1.9, 0.4, 1.8, -0.7];
    let reference = fk(&built, &q).unwrap();
    assert!(pose_error(&fk(&by_link, &q).unwrap(), &reference) < 1e-12);
    assert!(pose_error(&fk(&by_tool, &q).unwrap(), &reference) < 1e-12);
}

/// `from_urdf` takes XML text or a path; `from_urdf_str` and
/// `from_urdf_file` agree.
#[test]
fn text_and_path_import_the_same_model() {
    let text = read_data(IIWA);
    let options = UrdfOptions::default();
    let by_text = urdf::from_urdf(&text, &options).unwrap();
    let by_path = urdf::from_urdf(data_path(IIWA).to_str().unwrap(), &options).unwrap();
    let by_str = urdf::from_urdf_str(&text, None, None).unwrap();
    assert_eq!(by_text, by_path);
    assert_eq!(by_text, by_str);
    assert_eq!(by_text.name(), "lbr_iiwa");
}

/// The Panda's left finger is a prismatic joint after the hand: the chain
/// to it has 8 variables, and the finger moves the tip along the hand's +y.
#[test]
fn panda_finger_chain_adds_a_prismatic_variable() {
    let model = import(PANDA, None, Some("panda_leftfinger"));
    assert_eq!(model.dof(), 8);
    assert_eq!(model.variables()[7].kind, JointKind::Prismatic);
    assert_eq!(
        (model.variables()[7].lower, model.variables()[7].upper),
        (0.0, 0.04)
    );
    let mut q = vec![0.1, -0.2, 0.3, -1.5, 0.2, 1.2, 0.4, 0.0];
    let closed = fk(&model, &q).unwrap();
    q[7] = 0.03;
    let open = fk(&model, &q).unwrap();
    let moved = closed.rotation.inverse() * (open.translation.vector - closed.translation.vector);
    assert!((moved - nalgebra::Vector3::new(0.0, 0.03, 0.0)).norm() < 1e-12);
}

/// The right finger mimics the left one, which is not on the chain to the
/// right finger. By default (`mimic = follow`) the right finger becomes an
/// independent variable with its own limits, and a warning names both
/// joints; `lock` holds it at its offset (dof 7, FK of the arm unchanged).
#[test]
fn panda_right_finger_with_its_leader_off_the_chain_imports_with_a_warning() {
    let tip = Some("panda_rightfinger".to_string());
    let options = |mimic| UrdfOptions {
        tip_link: tip.clone(),
        mimic,
        ..UrdfOptions::default()
    };
    let follow = urdf::import_urdf_file(data_path(PANDA), &options(MimicMode::Follow)).unwrap();
    assert_eq!(follow.model.dof(), 8);
    let finger = &follow.model.variables()[7];
    assert_eq!(finger.name, "panda_finger_joint2");
    assert_eq!((finger.lower, finger.upper), (0.0, 0.04));
    let text = follow.warnings.join("\n");
    assert!(
        text.contains("panda_finger_joint2")
            && text.contains("panda_finger_joint1")
            && text.contains("not on the chain"),
        "{text}"
    );
    let lock = urdf::import_urdf_file(data_path(PANDA), &options(MimicMode::Lock)).unwrap();
    assert_eq!(lock.model.dof(), 7);
    assert!(
        lock.warnings.iter().any(|w| w.contains("locked at 0")),
        "{:?}",
        lock.warnings
    );
    let q = [0.1, -0.2, 0.3, -1.5, 0.2, 1.2, 0.4];
    let with_finger: Vec<f64> = q.iter().copied().chain([0.0]).collect();
    let pose_error =
        fk(&follow.model, &with_finger).unwrap().inverse() * fk(&lock.model, &q).unwrap();
    assert!(pose_error.translation.vector.norm() < 1e-12);
    assert!((pose_error.rotation.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-12);
}

/// A chain may start in the middle of the arm: links 3 to 8 of the Panda
/// hold joints 4 to 7, and their FK is the built-in's frame 3 inverse times
/// its flange.
#[test]
fn a_sub_chain_is_the_relative_pose_of_its_end_links() {
    let sub = import(PANDA, Some("panda_link3"), Some("panda_link8"));
    assert_eq!(sub.dof(), 4);
    let built = robots::panda();
    let q = [0.4, -0.6, 1.1, -2.0, 0.5, 2.1, -0.3];
    let frames = smoothik::kinematics::fk_frames(&built, &q).unwrap();
    let expected = frames[3].inverse() * fk(&built, &q).unwrap();
    assert!(pose_error(&fk(&sub, &q[3..]).unwrap(), &expected) < 1e-12);
}
