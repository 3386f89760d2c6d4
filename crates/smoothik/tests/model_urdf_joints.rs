//! URDF joint semantics on small documents written for the tests: mimic
//! joints, continuous joints, URDF 1.2 unbounded limits, and arbitrary
//! origins and axes against transforms composed by hand from the URDF
//! specification (`xyz` then `rpy` = `Rz(yaw) Ry(pitch) Rx(roll)`).

mod model_urdf_common;

use std::f64::consts::PI;

use model_urdf_common::{config_from_unit, data_path, fd_jacobian, pose_error, unit_samples};
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::task::wrap_angle;
use smoothik::kinematics::{fk, jacobian};
use smoothik::model::urdf;
use smoothik::model::{JointKind, Model};
use smoothik::Transform;

fn small(name: &str) -> Model {
    urdf::from_urdf_file(data_path(&format!("small/{name}.urdf")), None, None).unwrap()
}

/// The URDF origin `xyz`, `rpy` composed from elementary rotations.
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
    let rot =
        |axis: Vector3<f64>, angle| Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
    let r = rot(Vector3::z(), rpy[2]) * rot(Vector3::y(), rpy[1]) * rot(Vector3::x(), rpy[0]);
    Transform::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), r)
}

fn turn(axis: [f64; 3], angle: f64) -> Transform {
    let axis = Unit::new_normalize(Vector3::from(axis));
    Transform::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&axis, angle),
    )
}

fn slide(axis: [f64; 3], distance: f64) -> Transform {
    let v = Vector3::from(axis).normalize() * distance;
    Transform::from_parts(Translation3::from(v), Rotation3::identity())
}

/// FK of `small/mimic.urdf` written out joint by joint from the document.
fn mimic_fk_by_hand(q: &[f64]) -> Transform {
    let (lead, wrist) = (q[0], q[1]);
    let follow = -0.5 * lead + 0.25;
    let slide_value = 0.1 * wrist + 0.02;
    let echo = 2.0 * follow - 0.1;
    origin([0.0, 0.0, 0.3], [0.0, 0.0, 0.2])
        * turn([0.0, 0.0, 1.0], lead)
        * origin([0.4, 0.0, 0.0], [0.3, 0.0, 0.0])
        * turn([0.0, 1.0, 1.0], follow)
        * origin([0.0, 0.1, 0.0], [0.0, -0.7, 0.1])
        * origin([0.2, 0.0, 0.05], [0.0; 3])
        * slide([1.0, 0.0, 0.0], slide_value)
        * origin([0.0, 0.0, 0.15], [0.1, 0.2, 0.3])
        * turn([0.0, 2.0, 0.0], wrist)
        * origin([0.05, 0.0, 0.0], [0.0; 3])
        * turn([0.0, 0.0, -1.0], echo)
        * origin([0.0, 0.0, 0.1], [0.0; 3])
}

/// Mimic joints have no variable: the solver sees `lead` and `wrist` only.
#[test]
fn mimic_joints_follow_their_leaders_without_variables() {
    let model = small("mimic");
    assert_eq!(model.n_joints(), 5);
    assert_eq!(model.dof(), 2);
    let names: Vec<_> = model.variables().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["lead", "wrist"]);
    let echo = &model.joints()[4];
    // echo = 2 * (-0.5 * lead + 0.25) - 0.1: composed onto the independent joint.
    assert_eq!(echo.variable, 0);
    assert!((echo.multiplier + 1.0).abs() < 1e-15 && (echo.offset - 0.4).abs() < 1e-15);
    let slide = &model.joints()[2];
    assert_eq!((slide.kind, slide.variable), (JointKind::Prismatic, 1));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// FK of the mimic robot equals the hand-written chain.
    #[test]
    fn mimic_fk_matches_the_document(u in unit_samples()) {
        let model = small("mimic");
        let q = config_from_unit(&model, &u[..2]);
        let err = pose_error(&fk(&model, &q).unwrap(), &mimic_fk_by_hand(&q));
        prop_assert!(err < 1e-12, "error {err:e}");
    }

    /// The Jacobian sums each mimic joint's column, times its multiplier,
    /// into its leader's: it matches finite differences of FK.
    #[test]
    fn mimic_and_continuous_jacobians_match_finite_differences(u in unit_samples()) {
        for model in [small("mimic"), small("continuous")] {
            let q = config_from_unit(&model, &u[..model.dof()]);
            let err = (jacobian(&model, &q).unwrap() - fd_jacobian(&model, &q, 1e-6)).abs().max();
            prop_assert!(err < 1e-6, "{}: error {err:e}", model.name());
        }
    }

    /// Continuous joints are unbounded and periodic: any real angle is a
    /// valid configuration, and angles 2 pi apart (or wrapped into
    /// `(-pi, pi]`) give the same pose.
    #[test]
    fn continuous_joints_are_unbounded_and_periodic(
        spin in -50.0..50.0f64, arm in -1.0..1.0f64, roll in -50.0..50.0f64, turns in -3i32..3
    ) {
        let model = small("continuous");
        let q = [spin, arm, roll];
        prop_assert!(model.within_limits(&q, 0.0));
        let shifted = [spin + 2.0 * PI * f64::from(turns), arm, roll - 2.0 * PI];
        let wrapped = [wrap_angle(spin), arm, wrap_angle(roll)];
        let pose = fk(&model, &q).unwrap();
        prop_assert!(pose_error(&pose, &fk(&model, &shifted).unwrap()) < 1e-11);
        prop_assert!(pose_error(&pose, &fk(&model, &wrapped).unwrap()) < 1e-11);
    }

    /// Any origin and axis of a revolute and a prismatic joint, with a
    /// fixed joint after them, imports as the URDF specification composes it.
    #[test]
    fn arbitrary_origins_and_axes_follow_the_specification(
        xyz in prop::array::uniform3(-2.0..2.0f64),
        rpy in prop::array::uniform3(-PI..PI),
        axis in prop::array::uniform3(-1.0..1.0f64),
        fixed_rpy in prop::array::uniform3(-PI..PI),
        q in prop::array::uniform2(-1.0..1.0f64),
    ) {
        prop_assume!(Vector3::from(axis).norm() > 0.1);
        let xml = two_joint_document(xyz, rpy, axis, fixed_rpy);
        let model = urdf::from_urdf_str(&xml, None, None).unwrap();
        let expected = origin(xyz, rpy) * turn(axis, q[0])
            * origin(rpy, xyz) * slide(axis, q[1])
            * origin([0.1, 0.0, 0.0], fixed_rpy);
        let err = pose_error(&fk(&model, &q).unwrap(), &expected);
        prop_assert!(err < 1e-12, "error {err:e}");
    }
}

/// Revolute `xyz/rpy/axis`, then prismatic with `xyz` and `rpy` swapped, then a fixed tip.
fn two_joint_document(xyz: [f64; 3], rpy: [f64; 3], axis: [f64; 3], fixed_rpy: [f64; 3]) -> String {
    let v = |a: [f64; 3]| format!("{:?} {:?} {:?}", a[0], a[1], a[2]);
    format!(
        r#"<robot name="two"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
        <joint name="r" type="revolute"><parent link="a"/><child link="b"/>
          <origin xyz="{}" rpy="{}"/><axis xyz="{}"/>
          <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
        <joint name="p" type="prismatic"><parent link="b"/><child link="c"/>
          <origin xyz="{}" rpy="{}"/><axis xyz="{}"/>
          <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
        <joint name="f" type="fixed"><parent link="c"/><child link="d"/>
          <origin xyz="0.1 0 0" rpy="{}"/></joint></robot>"#,
        v(xyz),
        v(rpy),
        v(axis),
        v(rpy),
        v(xyz),
        v(axis),
        v(fixed_rpy)
    )
}

/// Continuous joints get `(-inf, inf)` variables; a velocity-only `<limit>` is ignored.
#[test]
fn continuous_variables_have_infinite_limits() {
    let model = small("continuous");
    let bounds: Vec<_> = model
        .variables()
        .iter()
        .map(|v| (v.lower, v.upper))
        .collect();
    assert_eq!(bounds[0], (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(bounds[1], (-1.0, 1.0));
    assert_eq!(bounds[2], (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(model.middle(), vec![0.0, 0.0, 0.0]);
}

/// In URDF 1.2, a `<limit>` without bounds means no limit, for revolute and
/// prismatic joints alike; in URDF 1.0 the same document is an error.
#[test]
fn urdf_1_2_limits_without_bounds_are_unbounded() {
    let doc = |version: &str| {
        format!(
            r#"<robot name="v" {version}><link name="a"/><link name="b"/><link name="c"/>
            <joint name="r" type="revolute"><parent link="a"/><child link="b"/>
              <axis xyz="0 0 1"/><limit/></joint>
            <joint name="p" type="prismatic"><parent link="b"/><child link="c"/>
              <axis xyz="1 0 0"/><limit effort="3"/></joint></robot>"#
        )
    };
    let model = urdf::from_urdf_str(&doc(r#"version="1.2""#), None, None).unwrap();
    assert!(model.variables().iter().all(|v| !v.is_bounded()));
    assert!(urdf::from_urdf_str(&doc(""), None, None).is_err());
}

/// Fixed joints before the first moving joint fold into its origin, and
/// the base transform stays the identity.
#[test]
fn leading_fixed_joints_fold_into_the_first_origin() {
    let xml = r#"<robot name="f"><link name="w"/><link name="a"/><link name="b"/>
        <joint name="mount" type="fixed"><parent link="w"/><child link="a"/>
          <origin xyz="1 2 3" rpy="0.1 0.2 0.3"/></joint>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
          <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/></joint></robot>"#;
    let model = urdf::from_urdf_str(xml, None, None).unwrap();
    assert_eq!(model.base(), &Transform::identity());
    let expected = origin([1.0, 2.0, 3.0], [0.1, 0.2, 0.3]) * origin([0.0, 0.0, 0.5], [0.0; 3]);
    assert!(pose_error(&model.joints()[0].origin, &expected) < 1e-15);
    assert_eq!(model.flange(), &Transform::identity());
}
