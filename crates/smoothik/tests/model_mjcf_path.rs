//! MJCF import, the chain's ends (`model/mjcf/path.rs`): the base body's
//! frame, a tip body or site (and the two of one name), the tool, several
//! leaves, unknown names listing a few close ones, and the chain's URDF
//! export.

mod model_mjcf_common;

use model_mjcf_common::{error, import, message, pose_error};
use nalgebra::{Rotation3, Vector3};
use smoothik::kinematics::fk;
use smoothik::model::urdf;
use smoothik::{Error, Transform};

#[test]
fn the_chain_runs_from_the_base_body_frame_to_a_body_or_a_site_and_the_tool() {
    let xml = r#"<mujoco><worldbody><body name="base" pos="0 0 1" euler="0 0 90">
        <body name="link" pos="1 0 0"><joint name="j" axis="0 0 1"/>
          <site name="tcp" pos="0.5 0 0" euler="0 90 0"/><body name="end" pos="1 0 0"/>
          <body name="other" pos="0 1 0"/></body></body></worldbody></mujoco>"#;
    let world = import(xml, None, Some("tcp")).model;
    let p = fk(&world, &[0.0]).unwrap();
    assert!((p.translation.vector - Vector3::new(0.0, 1.5, 1.0)).norm() < 1e-14);
    assert!(
        (p.rotation * Vector3::z() - Vector3::y()).norm() < 1e-14,
        "the site's own turn"
    );
    let based = import(xml, Some("base"), Some("site:tcp")).model;
    let p = fk(&based, &[0.0]).unwrap().translation.vector;
    assert!(
        (p - Vector3::new(1.5, 0.0, 0.0)).norm() < 1e-14,
        "in the base body's frame: {p}"
    );
    let tool = Transform::from_parts([0.0, 0.0, 0.1].into(), Rotation3::identity());
    let options = smoothik::model::mjcf::MjcfOptions {
        tool,
        ..smoothik::model::mjcf::MjcfOptions::chain(None, Some("end"))
    };
    let with_tool = smoothik::model::mjcf::import_mjcf_str(xml, &options)
        .unwrap()
        .model;
    let plain = import(xml, None, Some("end")).model;
    let (a, b) = (
        fk(&with_tool, &[0.3]).unwrap(),
        fk(&plain, &[0.3]).unwrap() * tool,
    );
    assert!(pose_error(&a, &b) < 1e-15);
    // Several leaves: the error lists them; a body below no base is refused.
    let leaves = message(xml, None, None);
    assert!(
        leaves.contains("\"end\"") && leaves.contains("\"other\""),
        "{leaves}"
    );
    let not_above = message(xml, Some("end"), Some("other"));
    assert!(not_above.contains("not above"), "{not_above}");
}

#[test]
fn a_body_and_a_site_of_one_name_pick_the_body_unless_prefixed() {
    let xml = r#"<mujoco><worldbody><body name="hand"><joint name="j" axis="0 0 1"/>
        <site name="hand" pos="1 0 0"/></body></worldbody></mujoco>"#;
    let body = import(xml, None, Some("hand"));
    assert!(body.warnings.iter().any(|w| w.contains("site:hand")));
    assert!(fk(&body.model, &[0.0]).unwrap().translation.vector.norm() < 1e-15);
    let site = import(xml, None, Some("site:hand")).model;
    assert!((fk(&site, &[0.0]).unwrap().translation.vector - Vector3::x()).norm() < 1e-15);
}

#[test]
fn unknown_bodies_and_sites_list_a_few_close_names() {
    let bodies: String = (0..40)
        .map(|i| format!(r#"<body name="link{i}"><joint name="j{i}"/>"#))
        .chain((0..40).map(|_| "</body>".to_string()))
        .collect();
    let xml = format!("<mujoco><worldbody>{bodies}</worldbody></mujoco>");
    match error(&xml, None, Some("link_7")) {
        Error::UnknownMjcfName {
            kind,
            name,
            closest,
            count,
        } => {
            assert_eq!(
                (kind.as_str(), name.as_str(), count),
                ("body or site", "link_7", 41)
            );
            assert!(
                closest.len() <= 5 && closest.contains(&"link7".to_string()),
                "{closest:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    let base = error(&xml, Some("lnk3"), None).to_string();
    assert!(
        base.contains("unknown body \"lnk3\"") && base.contains("\"link3\""),
        "{base}"
    );
}

#[test]
fn to_urdf_exports_an_mjcf_chain_with_the_same_fk_and_limits() {
    let xml = r#"<mujoco><worldbody><body name="a" pos="0 0 1" euler="10 20 30">
        <joint name="j1" axis="0 1 0" range="-90 90" ref="10"/><joint name="s" type="slide" range="0 0.2"/>
        <body name="b" pos="1 0 0"><joint name="j2" pos="0.1 0 0" axis="1 1 0"/><site name="t" pos="0 0 0.2"/>
        </body></body></worldbody></mujoco>"#;
    let model = import(xml, None, Some("t")).model;
    let back = urdf::from_urdf_str(&urdf::to_urdf(&model), None, None).unwrap();
    assert_eq!(back.dof(), model.dof());
    for (a, b) in back.variables().iter().zip(model.variables()) {
        let same = (a.lower - b.lower).abs() < 1e-12 && (a.upper - b.upper).abs() < 1e-12;
        assert!(
            same || (a.lower == b.lower && a.upper == b.upper),
            "{a:?} {b:?}"
        );
    }
    for q in [[0.1745, 0.0, 0.0], [1.0, 0.1, -2.0]] {
        assert!(pose_error(&fk(&back, &q).unwrap(), &fk(&model, &q).unwrap()) < 1e-12);
    }
}
