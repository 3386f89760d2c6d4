//! MJCF import, files and bad input: recursive `<include>`s (relative to the
//! including file, MuJoCo's lookup order, cycles named, repeats, depth and
//! size bounds, files outside the model's folder), documents that must be
//! refused without leaking what an unparsable file holds (DTDs and entities,
//! malformed XML, deep nesting, huge or odd files), and the model's name.

mod model_mjcf_common;

use std::fs;
use std::path::Path;

use model_mjcf_common::{message, Folder};
use smoothik::kinematics::fk;
use smoothik::model::mjcf::{
    self, MjcfOptions, MAX_DOCUMENT_BYTES, MAX_ELEMENT_DEPTH, MAX_INCLUDE_DEPTH,
};

fn import_file(path: &Path, tip: Option<&str>) -> Result<mjcf::MjcfImport, smoothik::Error> {
    mjcf::import_mjcf_file(path, &MjcfOptions::chain(None, tip))
}

fn file_error(path: &Path) -> String {
    import_file(path, None)
        .expect_err("must not import")
        .to_string()
}

const ARM: &str = r#"<mujoco><body name="arm" pos="0 0 1"><joint name="j" axis="0 0 1"/>
    <body name="hand" pos="1 0 0"/></body></mujoco>"#;

#[test]
fn includes_are_read_recursively_relative_to_the_including_file() {
    let dir = Folder::new("recursive");
    dir.write("robot/arm.xml", ARM);
    dir.write(
        "robot/world.xml",
        r#"<mujoco><worldbody><include file="arm.xml"/></worldbody></mujoco>"#,
    );
    dir.write(
        "robot/settings.xml",
        r#"<mujoco><compiler angle="radian"/></mujoco>"#,
    );
    let main = dir.write(
        "scene.xml",
        r#"<mujoco model="scene"><include file="robot/settings.xml"/><include file="robot/world.xml"/>
           <default><joint range="-1 1"/></default></mujoco>"#,
    );
    let model = import_file(&main, Some("hand")).unwrap().model;
    assert_eq!(model.name(), "scene");
    let p = fk(&model, &[std::f64::consts::FRAC_PI_2])
        .unwrap()
        .translation
        .vector;
    assert!(
        (p - nalgebra::Vector3::new(0.0, 1.0, 1.0)).norm() < 1e-15,
        "{p}"
    );
    assert_eq!(
        model.variables()[0].upper,
        1.0,
        "radian, from the included <compiler>"
    );
    // An include outside the model's folder is allowed (MuJoCo allows it).
    let outside = dir.write(
        "elsewhere/scene.xml",
        r#"<mujoco><worldbody><include file="../robot/arm.xml"/></worldbody></mujoco>"#,
    );
    assert!(import_file(&outside, Some("hand")).is_ok());
}

#[test]
fn an_include_is_looked_up_in_the_model_folder_first_as_mujoco_does() {
    let dir = Folder::new("lookup");
    dir.write("parts.xml", &ARM.replace("pos=\"1 0 0\"", "pos=\"2 0 0\""));
    dir.write("sub/parts.xml", ARM);
    dir.write(
        "sub/world.xml",
        r#"<mujoco><worldbody><include file="parts.xml"/></worldbody></mujoco>"#,
    );
    let main = dir.write(
        "main.xml",
        r#"<mujoco><include file="sub/world.xml"/></mujoco>"#,
    );
    let model = import_file(&main, Some("hand")).unwrap().model;
    assert!(
        (fk(&model, &[0.0]).unwrap().translation.x - 2.0).abs() < 1e-15,
        "the model folder's parts.xml"
    );
}

#[test]
fn include_cycles_are_refused_naming_the_files_and_repeats_too() {
    let dir = Folder::new("cycle");
    dir.write("a.xml", r#"<mujoco><include file="b.xml"/></mujoco>"#);
    dir.write("b.xml", r#"<mujoco><include file="a.xml"/></mujoco>"#);
    let main = dir.write("main.xml", r#"<mujoco><include file="a.xml"/></mujoco>"#);
    let err = file_error(&main);
    assert!(err.contains("include cycle"), "{err}");
    let (a, b) = (
        dir.0.join("a.xml").display().to_string(),
        dir.0.join("b.xml").display().to_string(),
    );
    assert!(err.contains(&format!("{a} -> {b} -> {a}")), "{err}");
    let itself = dir.write("self.xml", r#"<mujoco><include file="self.xml"/></mujoco>"#);
    assert!(file_error(&itself).contains("include cycle"));
    dir.write("part.xml", r#"<mujoco><default/></mujoco>"#);
    let twice = dir.write(
        "twice.xml",
        r#"<mujoco><include file="part.xml"/><include file="part.xml"/></mujoco>"#,
    );
    assert!(file_error(&twice).contains("already included"));
}

#[test]
fn include_depth_and_malformed_includes_are_bounded_and_named() {
    let dir = Folder::new("depth");
    let n = MAX_INCLUDE_DEPTH + 2;
    for i in 0..n {
        dir.write(
            &format!("f{i}.xml"),
            &format!(r#"<mujoco><include file="f{}.xml"/></mujoco>"#, i + 1),
        );
    }
    dir.write(&format!("f{n}.xml"), "<mujoco><default/></mujoco>");
    let err = file_error(&dir.0.join("f0.xml"));
    assert!(
        err.contains(&format!("deeper than {MAX_INCLUDE_DEPTH}")),
        "{err}"
    );
    let children = dir.write(
        "children.xml",
        r#"<mujoco><include file="x.xml"><body/></include></mujoco>"#,
    );
    assert!(file_error(&children).contains("cannot have children"));
    let no_file = dir.write("nofile.xml", r#"<mujoco><include/></mujoco>"#);
    assert!(file_error(&no_file).contains("no file attribute"));
    let missing = dir.write(
        "missing.xml",
        r#"<mujoco><include file="nowhere.xml"/></mujoco>"#,
    );
    let err = file_error(&missing);
    assert!(
        err.contains("cannot read MJCF file") && err.contains("nowhere.xml"),
        "{err}"
    );
    dir.write("empty.xml", "<mujoco></mujoco>");
    let empty = dir.write(
        "uses_empty.xml",
        r#"<mujoco><include file="empty.xml"/></mujoco>"#,
    );
    assert!(file_error(&empty).contains("no element below its root"));
    fs::create_dir_all(dir.0.join("folder.xml")).unwrap();
    let folder = dir.write(
        "uses_folder.xml",
        r#"<mujoco><include file="folder.xml"/></mujoco>"#,
    );
    assert!(file_error(&folder).contains("not a regular file"));
}

#[test]
fn an_include_that_fails_to_parse_leaks_none_of_its_content() {
    let dir = Folder::new("leak");
    dir.write(
        "secret.txt",
        "root:SECRET_PASSWORD_HASH:0:0\nmore SECRET lines\n",
    );
    dir.write("tags.xml", "<mujoco><SECRET_TAG></OTHER_SECRET></mujoco>");
    dir.write("entity.xml", "<mujoco>&SECRET_ENTITY;</mujoco>");
    dir.write(
        "attrs.xml",
        r#"<mujoco><a SECRET_ATTR="1" SECRET_ATTR="2"/></mujoco>"#,
    );
    for target in ["secret.txt", "tags.xml", "entity.xml", "attrs.xml"] {
        let main = dir.write(
            "main.xml",
            &format!(r#"<mujoco><include file="{target}"/></mujoco>"#),
        );
        let err = file_error(&main);
        assert!(
            err.contains(target) && err.contains("cannot be parsed"),
            "{err}"
        );
        assert!(!err.contains("SECRET"), "{target}: {err}");
    }
}

#[test]
fn dtds_and_entities_are_refused_before_any_expansion() {
    let laughs = r#"<?xml version="1.0"?><!DOCTYPE mujoco [<!ENTITY a "aaaaaaaaaa">
        <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]><mujoco model="&b;"/>"#;
    let external =
        r#"<!DOCTYPE mujoco [<!ENTITY x SYSTEM "file:///etc/passwd">]><mujoco model="&x;"/>"#;
    for xml in [laughs, external] {
        let err = message(xml, None, None);
        assert!(err.contains("document type definition"), "{err}");
    }
}

#[test]
fn deep_nesting_huge_texts_and_huge_files_are_refused() {
    let deep = |n: usize| {
        format!(
            "<mujoco><worldbody>{}{}</worldbody></mujoco>",
            "<body>".repeat(n),
            "</body>".repeat(n)
        )
    };
    let err = message(&deep(MAX_ELEMENT_DEPTH + 10), None, None);
    assert!(
        err.contains(&format!("deeper than {MAX_ELEMENT_DEPTH}")),
        "{err}"
    );
    // Far deeper than any stack would take if it were walked recursively.
    assert!(message(&deep(200_000), None, None).contains("deeper than"));
    let huge = format!(
        "<mujoco>{}</mujoco>",
        " ".repeat(MAX_DOCUMENT_BYTES as usize)
    );
    assert!(message(&huge, None, None).contains("MAX_DOCUMENT_BYTES"));
    let dir = Folder::new("huge");
    let big = dir.0.join("big.xml");
    fs::File::create(&big)
        .unwrap()
        .set_len(MAX_DOCUMENT_BYTES + 1)
        .unwrap();
    assert!(file_error(&big).contains("MAX_DOCUMENT_BYTES"));
    // All files together are bounded too: the include is over what is left.
    let main = dir.write("main.xml", r#"<mujoco><include file="half.xml"/></mujoco>"#);
    fs::File::create(dir.0.join("half.xml"))
        .unwrap()
        .set_len(MAX_DOCUMENT_BYTES - 10)
        .unwrap();
    let err = file_error(&main);
    assert!(
        err.contains("half.xml") && err.contains("MAX_DOCUMENT_BYTES"),
        "{err}"
    );
}

#[test]
fn other_documents_are_refused_with_what_they_are() {
    let urdf = message(r#"<robot name="r"><link name="a"/></robot>"#, None, None);
    assert!(
        urdf.contains("<robot>") && urdf.contains("from_urdf"),
        "{urdf}"
    );
    let malformed = message("<mujoco><worldbody></mujoco>", None, None);
    assert!(
        malformed.contains("cannot be parsed") && malformed.contains("line 1"),
        "{malformed}"
    );
    let dir = Folder::new("odd");
    assert!(file_error(&dir.0).contains("not a regular file"));
    let no_such = file_error(&dir.0.join("absent.xml"));
    assert!(no_such.contains("cannot read MJCF file"), "{no_such}");
    let global = message(
        r#"<mujoco><compiler coordinate="global"/></mujoco>"#,
        None,
        None,
    );
    assert!(global.contains("coordinate=\"global\""), "{global}");
}

#[test]
fn a_text_model_reads_its_includes_from_the_folder_given() {
    let dir = Folder::new("text");
    dir.write("arm.xml", ARM);
    let xml = r#"<mujoco><worldbody><include file="arm.xml"/></worldbody></mujoco>"#;
    let options = MjcfOptions {
        dir: Some(dir.0.clone()),
        ..MjcfOptions::chain(None, Some("hand"))
    };
    assert_eq!(mjcf::import_mjcf(xml, &options).unwrap().model.dof(), 1);
    let model = smoothik::Model::from_mjcf(xml, &options).unwrap();
    assert_eq!(model.joints()[0].name, "j");
    // import_mjcf tells a path from XML by the first character.
    let path = dir.write("main.xml", xml);
    let from_path = mjcf::import_mjcf(
        path.to_str().unwrap(),
        &MjcfOptions::chain(None, Some("hand")),
    );
    assert_eq!(from_path.unwrap().model.dof(), 1);
}
