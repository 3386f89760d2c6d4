//! URDF documents as found in the wild (issue 12, items 4-8; issue 11,
//! items 3 and 13): non-kinematic elements are ignored, a second `<axis>` is
//! a warning, parse errors name the element and line, mimic modes, locked
//! joints, followers' limits, xacro files, non-regular and oversized files,
//! and bounded name lists in messages. Data files are in tests/data/urdf/small
//! (also read by tests/test_urdf.py).

mod model_urdf_common;

use model_urdf_common::{data_path, pose_error, read_data};
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use smoothik::kinematics::fk;
use smoothik::model::urdf::{self, MimicMode, UrdfImport, UrdfOptions, MAX_DOCUMENT_BYTES};
use smoothik::{Error, Transform};

fn import(name: &str, options: &UrdfOptions) -> UrdfImport {
    urdf::import_urdf_file(data_path(&format!("small/{name}")), options).unwrap()
}

fn reason(err: Error) -> String {
    match err {
        Error::Urdf { reason } => reason,
        other => panic!("expected Error::Urdf, got {other:?}"),
    }
}

fn turn(axis: [f64; 3], angle: f64) -> Transform {
    Transform::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(axis)), angle),
    )
}

fn shift(x: f64, y: f64, z: f64) -> Transform {
    Transform::from_parts(Translation3::new(x, y, z), Rotation3::identity())
}

#[test]
fn non_kinematic_elements_never_fail_an_import() {
    let imported = import("non_kinematic.urdf", &UrdfOptions::default());
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    let model = imported.model;
    assert_eq!(model.dof(), 3);
    let q = [0.4, -0.3, 0.1];
    let by_hand = shift(0.0, 0.0, 0.3)
        * turn([0.0, 0.0, 1.0], q[0])
        * shift(0.4, 0.0, 0.0)
        * turn([1.0, 0.0, 0.0], std::f64::consts::FRAC_PI_2)
        * turn([0.0, 0.0, 1.0], q[1])
        * shift(0.1, 0.0, 0.0)
        * shift(q[2], 0.0, 0.0);
    assert!(pose_error(&fk(&model, &q).unwrap(), &by_hand) < 1e-12);
}

#[test]
fn a_second_axis_is_a_warning_and_the_first_is_used() {
    let imported = import("two_axes.urdf", &UrdfOptions::default());
    let [warning] = imported.warnings.as_slice() else {
        panic!("{:?}", imported.warnings)
    };
    for needle in [
        "j2",
        "line 16",
        "second <axis> (line 21)",
        "(line 20) is used",
        "urdfdom",
    ] {
        assert!(warning.contains(needle), "{needle}: {warning}");
    }
    let q = [0.2, 0.5, -0.4];
    let by_hand = turn([0.0, 0.0, 1.0], q[0])
        * shift(0.3, 0.0, 0.0)
        * turn([0.0, 1.0, 0.0], q[1])
        * shift(0.3, 0.0, 0.0)
        * turn([0.0, 1.0, 0.0], q[2]);
    assert!(pose_error(&fk(&imported.model, &q).unwrap(), &by_hand) < 1e-12);
}

#[test]
fn parse_errors_name_the_element_the_attribute_and_the_line() {
    let err = urdf::import_urdf_file(data_path("small/bad_float.urdf"), &UrdfOptions::default());
    let text = reason(err.unwrap_err());
    for needle in [
        "<limit>",
        "line 20",
        "joint name=\"knee\"",
        "line 15",
        "lower=\"-1.57.\"",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let xacro_value = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <origin xyz="${x} 0 0"/><limit lower="-1" upper="1"/></joint></robot>"#;
    let text = reason(urdf::from_urdf_str(xacro_value, None, None).unwrap_err());
    assert!(
        text.contains("line 3") && text.contains("run xacro first"),
        "{text}"
    );
}

#[test]
fn joints_without_range_are_locked_as_urdfdom_reads_them() {
    let imported = import("limits_locked.urdf", &UrdfOptions::default());
    let model = &imported.model;
    assert_eq!(model.dof(), 2);
    assert_eq!(model.variables()[1].name, "j2");
    let text = imported.warnings.join("\n");
    assert!(
        text.contains("\"stop\"") && text.contains("fixed at 0.3"),
        "{text}"
    );
    assert!(
        text.contains("\"wheel\"") && text.contains("without lower and upper"),
        "{text}"
    );
    let q = [0.7, 0.25];
    let by_hand = turn([0.0, 0.0, 1.0], q[0])
        * shift(0.3, 0.0, 0.0)
        * turn([0.0, 0.0, 1.0], 0.3)
        * shift(0.2, 0.0, 0.0)
        * shift(q[1], 0.0, 0.0)
        * shift(0.1, 0.0, 0.0);
    assert!(pose_error(&fk(model, &q).unwrap(), &by_hand) < 1e-12);
    // URDF 1.2: omitted bounds are infinite, so the wheel is unbounded.
    let v1_2 = read_data("small/limits_locked.urdf").replace(
        "<robot name=\"limits_locked\">",
        "<robot name=\"l\" version=\"1.2\">",
    );
    let model = urdf::from_urdf_str(&v1_2, None, None).unwrap();
    assert_eq!(model.dof(), 3);
    assert!(!model.variables()[2].is_bounded());
}

#[test]
fn mimic_modes_decide_what_a_follower_off_the_chain_does() {
    let options = |mimic| UrdfOptions {
        tip_link: Some("right_tip".into()),
        mimic,
        ..UrdfOptions::default()
    };
    let follow = import("mimic_off_chain.urdf", &options(MimicMode::Follow));
    let independent = import("mimic_off_chain.urdf", &options(MimicMode::Independent));
    let lock = import("mimic_off_chain.urdf", &options(MimicMode::Lock));
    for imported in [&follow, &independent] {
        assert_eq!(imported.model.dof(), 3);
        let finger = &imported.model.variables()[2];
        assert_eq!((finger.lower, finger.upper), (0.0, 0.05));
    }
    assert!(
        follow.warnings[0].contains("independent"),
        "{:?}",
        follow.warnings
    );
    assert!(independent.warnings.is_empty());
    assert_eq!(lock.model.dof(), 2);
    assert!(
        lock.warnings[0].contains("locked at 0.01"),
        "{:?}",
        lock.warnings
    );
    let q = [0.3, -0.6];
    let held = fk(&follow.model, &[q[0], q[1], 0.01]).unwrap();
    assert!(pose_error(&fk(&lock.model, &q).unwrap(), &held) < 1e-12);
    assert_eq!(MimicMode::from_name("lock").unwrap(), MimicMode::Lock);
    assert!(reason(MimicMode::from_name("mirror").unwrap_err()).contains("\"follow\""));
}

/// A follower's own limits narrow its leader's: in small/mimic.urdf,
/// follow = -0.5 lead + 0.25 within [-1, 1] needs lead in [-1.5, 2.5], and
/// slide = 0.1 wrist + 0.02 within [0, 0.2] needs wrist in [-0.2, 1.8].
#[test]
fn followers_limits_bound_their_leaders() {
    let imported = import("mimic.urdf", &UrdfOptions::default());
    let model = &imported.model;
    let range = |i: usize| (model.variables()[i].lower, model.variables()[i].upper);
    assert_eq!(range(0), (-1.5, 2.0));
    assert!((range(1).0 + 0.2).abs() < 1e-12 && range(1).1 == 1.5);
    assert_eq!(imported.warnings.len(), 2, "{:?}", imported.warnings);
    // lead = -1.8 puts follow at 1.15, past its upper limit 1.
    assert!(!model.within_limits(&[-1.8, 0.0], 0.0));
    assert!(model.within_limits(&[-1.4, 0.0], 0.0));
    // wrist = -0.5 puts slide at -0.03, past its lower limit 0.
    assert!(!model.within_limits(&[0.0, -0.5], 0.0));
    // With independent mimics, every joint has its own variable and limits.
    let options = UrdfOptions {
        mimic: MimicMode::Independent,
        ..UrdfOptions::default()
    };
    assert_eq!(import("mimic.urdf", &options).model.dof(), 5);
}

#[test]
fn incompatible_follower_limits_are_an_error() {
    let xml = read_data("small/mimic.urdf").replace(
        r#"<mimic joint="lead" multiplier="-0.5" offset="0.25"/>"#,
        r#"<mimic joint="lead" multiplier="1" offset="5"/>"#,
    );
    let text = reason(urdf::from_urdf_str(&xml, None, None).unwrap_err());
    assert!(
        text.contains("\"follow\"") && text.contains("no range"),
        "{text}"
    );
}

#[test]
fn xacro_files_ask_for_xacro_first() {
    let path = data_path("small/xacro_only.urdf.xacro");
    let text = reason(urdf::import_urdf_file(&path, &UrdfOptions::default()).unwrap_err());
    assert!(text.contains("run xacro first"), "{text}");
    let text = reason(
        urdf::from_urdf_str(&read_data("small/xacro_only.urdf.xacro"), None, None).unwrap_err(),
    );
    assert!(text.contains("run xacro first"), "{text}");
}

#[test]
fn only_regular_files_up_to_the_cap_are_read() {
    for path in ["/dev/zero", "/dev/null", "/"] {
        let text = reason(urdf::from_urdf_file(path, None, None).unwrap_err());
        assert!(text.contains("not a regular file"), "{path}: {text}");
    }
    let dir = std::env::temp_dir().join(format!("smoothik-urdf-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.urdf");
    // A sparse file: no disk space is used.
    std::fs::File::create(&big)
        .unwrap()
        .set_len(MAX_DOCUMENT_BYTES + 1)
        .unwrap();
    let text = reason(urdf::from_urdf_file(&big, None, None).unwrap_err());
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        text.contains("64 MiB") && text.contains("MAX_DOCUMENT_BYTES"),
        "{text}"
    );
}

#[test]
fn document_type_definitions_and_entities_are_refused() {
    let laughs = r#"<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa">
        <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]><robot name="&b;"><link name="l"/></robot>"#;
    let external = r#"<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>
        <robot name="&x;"><link name="l"/></robot>"#;
    for xml in [laughs, external] {
        let text = reason(urdf::from_urdf_str(xml, None, None).unwrap_err());
        assert!(text.contains("document type definitions"), "{text}");
    }
}

#[test]
fn messages_list_a_few_dozen_names_then_count_the_rest() {
    let n = 20_000;
    let links: String = (0..n).map(|i| format!("<link name=\"l{i}\"/>")).collect();
    let xml = format!("<robot name=\"many\">{links}</robot>");
    let err = urdf::from_urdf_str(&xml, Some("nope"), None).unwrap_err();
    let text = err.to_string();
    assert!(text.len() < 1000, "{} bytes", text.len());
    assert!(text.contains(&format!("... and {} more", n - 30)), "{text}");
    let text = urdf::from_urdf_str(&xml, None, None)
        .unwrap_err()
        .to_string();
    assert!(text.len() < 1000 && text.contains("more"), "{text}");
    // A long path in a message (base not an ancestor of the tip).
    let joints: String = (1..n)
        .map(|i| {
            format!(
                "<joint name=\"j{i}\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>",
                i - 1
            )
        })
        .collect();
    let xml = format!("<robot name=\"long\">{links}{joints}<link name=\"side\"/></robot>");
    let text = urdf::from_urdf_str(&xml, Some("side"), Some(&format!("l{}", n - 1)))
        .unwrap_err()
        .to_string();
    assert!(text.len() < 1000 && text.contains("more"), "{text}");
}

/// TinyXML (behind urdfdom and pybullet) accepts trailing NUL bytes (as
/// pybullet_data's humanoid.urdf) and a late XML declaration (as
/// biped2d_pybullet.urdf); so does the import, with a warning for the latter.
#[test]
fn tinyxml_quirks_of_shipped_files_are_tolerated() {
    let chain = read_data("small/two_axes.urdf");
    let late = format!("\n\n  {chain}\0\0\r\n\0");
    let imported = urdf::import_urdf_str(&late, &UrdfOptions::default()).unwrap();
    assert_eq!(imported.model.dof(), 3);
    assert!(
        imported.warnings[0].contains("XML declaration") && imported.warnings[0].contains("line 3")
    );
    // Lines are still counted in the original document.
    assert!(
        imported.warnings[1].contains("line 23"),
        "{:?}",
        imported.warnings
    );
    let inner_nul = chain.replace("<link name=\"b\"/>", "<link name=\"b\"/>\0");
    assert!(urdf::from_urdf_str(&inner_nul, None, None).is_err());
}
