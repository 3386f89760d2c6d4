//! Every way a URDF import can fail returns its own clear error, and none panics.

mod model_urdf_common;

use model_urdf_common::data_path;
use smoothik::model::urdf::{from_urdf, from_urdf_file, from_urdf_str, UrdfOptions};
use smoothik::Error;

/// A document with links `a`, `b`, `c`, `d` and the given joints.
fn doc(joints: &str) -> String {
    format!(
        r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>{joints}</robot>"#
    )
}

fn revolute(name: &str, parent: &str, child: &str) -> String {
    joint(
        name,
        "revolute",
        parent,
        child,
        r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, inner: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{inner}</joint>"#
    )
}

/// The chain a -> b -> c -> d, all revolute.
fn good_chain() -> String {
    [
        revolute("j1", "a", "b"),
        revolute("j2", "b", "c"),
        revolute("j3", "c", "d"),
    ]
    .concat()
}

fn import_error(xml: &str, base: Option<&str>, tip: Option<&str>) -> Error {
    match from_urdf_str(xml, base, tip) {
        Ok(model) => panic!("expected an error, imported {} joints", model.n_joints()),
        Err(e) => e,
    }
}

/// The `reason` of an [`Error::Urdf`], which must contain every `needle`.
fn urdf_reason(err: Error, needles: &[&str]) -> String {
    let Error::Urdf { reason } = &err else {
        panic!("expected Error::Urdf, got {err:?}")
    };
    for needle in needles {
        assert!(reason.contains(needle), "{needle:?} not in {reason:?}");
    }
    reason.clone()
}

#[test]
fn the_good_chain_imports() {
    assert_eq!(
        from_urdf_str(&doc(&good_chain()), None, None)
            .unwrap()
            .dof(),
        3
    );
}

#[test]
fn malformed_xml_is_reported_with_the_parser_message() {
    for xml in [
        "",
        "not xml",
        "<robot name=\"t\"><link name=\"a\">",
        "<robot><link/></robot>",
    ] {
        urdf_reason(import_error(xml, None, None), &["malformed document"]);
    }
    let hinge = doc(&joint("j", "hinge", "a", "b", ""));
    urdf_reason(
        import_error(&hinge, None, None),
        &["malformed document", "hinge"],
    );
}

#[test]
fn unknown_links_list_the_available_ones() {
    let xml = doc(&good_chain());
    for (base, tip) in [
        (Some("nope"), None),
        (None, Some("nope")),
        (Some("a"), Some("nope")),
    ] {
        match import_error(&xml, base, tip) {
            Error::UnknownLink { name, available } => {
                assert_eq!(name, "nope");
                assert_eq!(available, ["a", "b", "c", "d"]);
            }
            other => panic!("expected UnknownLink, got {other:?}"),
        }
    }
    let message = import_error(&xml, Some("x"), None).to_string();
    assert!(message.contains("available links: a, b, c, d"), "{message}");
}

#[test]
fn a_base_that_is_not_an_ancestor_of_the_tip_is_an_error() {
    let xml = doc(&good_chain());
    urdf_reason(
        import_error(&xml, Some("c"), Some("b")),
        &["not an ancestor", "a -> b"],
    );
    let branches = doc(&[revolute("j1", "a", "b"), revolute("j2", "a", "c")].concat());
    urdf_reason(
        import_error(&branches, Some("b"), Some("c")),
        &["\"b\"", "a -> c"],
    );
    urdf_reason(import_error(&xml, Some("b"), Some("b")), &["same link"]);
}

#[test]
fn cycles_and_second_parents_are_errors() {
    let cycle = doc(&[
        revolute("j1", "a", "b"),
        revolute("j2", "b", "c"),
        revolute("j3", "c", "a"),
    ]
    .concat());
    urdf_reason(
        import_error(&cycle, Some("a"), Some("c")),
        &["cycle", "a -> b -> c -> a"],
    );
    let self_loop = doc(&revolute("j1", "a", "a"));
    urdf_reason(import_error(&self_loop, None, None), &["cycle"]);
    let two_parents = doc(&[revolute("j1", "a", "c"), revolute("j2", "b", "c")].concat());
    urdf_reason(
        import_error(&two_parents, None, None),
        &["two parents", "j1", "j2", "\"c\""],
    );
}

#[test]
fn several_roots_or_leaves_without_a_choice_are_errors() {
    let forest = doc(&[revolute("j1", "a", "b"), revolute("j2", "c", "d")].concat());
    urdf_reason(
        import_error(&forest, None, None),
        &["several root links", "\"a\"", "\"c\""],
    );
    // With a tip, its own root is the base.
    assert_eq!(from_urdf_str(&forest, None, Some("d")).unwrap().dof(), 1);
    let fork = doc(&[
        revolute("j1", "a", "b"),
        revolute("j2", "b", "c"),
        revolute("j3", "b", "d"),
    ]
    .concat());
    urdf_reason(
        import_error(&fork, None, None),
        &["several leaf links", "\"c\"", "\"d\""],
    );
}

#[test]
fn revolute_and_prismatic_joints_without_limits_are_errors() {
    for kind in ["revolute", "prismatic"] {
        let xml = doc(&joint("j", kind, "a", "b", r#"<axis xyz="0 0 1"/>"#));
        urdf_reason(
            import_error(&xml, Some("a"), Some("b")),
            &["\"j\"", "no <limit"],
        );
    }
    // A continuous joint with the same missing limit is fine.
    let xml = doc(&joint("j", "continuous", "a", "b", ""));
    assert!(from_urdf_str(&xml, Some("a"), Some("b")).is_ok());
}

#[test]
fn non_finite_numbers_are_errors() {
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let cases = [
        (
            format!(r#"<origin xyz="nan 0 0"/>{limit}"#),
            "joint j origin xyz[0]",
        ),
        (
            format!(r#"<origin rpy="0 inf 0"/>{limit}"#),
            "joint j origin rpy[1]",
        ),
        (
            format!(r#"<axis xyz="0 0 -inf"/>{limit}"#),
            "joint j axis[2]",
        ),
        (
            r#"<limit lower="nan" upper="1" effort="1" velocity="1"/>"#.into(),
            "joint j limit lower",
        ),
    ];
    for (inner, what_expected) in cases {
        let xml = doc(&joint("j", "revolute", "a", "b", &inner));
        match import_error(&xml, Some("a"), Some("b")) {
            Error::NonFinite { what, .. } => assert_eq!(what, what_expected),
            other => panic!("expected NonFinite for {inner}, got {other:?}"),
        }
    }
    let mimic = [
        revolute("j1", "a", "b"),
        joint(
            "j2",
            "continuous",
            "b",
            "c",
            r#"<mimic joint="j1" multiplier="inf"/>"#,
        ),
    ]
    .concat();
    assert!(matches!(
        import_error(&doc(&mimic), Some("a"), Some("c")),
        Error::NonFinite { .. }
    ));
    let one_sided = r#"<limit lower="-inf" upper="1" effort="1" velocity="1"/>"#;
    let xml = doc(&joint("j", "revolute", "a", "b", one_sided));
    assert!(matches!(
        import_error(&xml, Some("a"), Some("b")),
        Error::JointLimitsNonFinite { .. }
    ));
}

#[test]
fn zero_axes_and_inverted_limits_are_errors() {
    let zero = r#"<axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let xml = doc(&joint("j", "revolute", "a", "b", zero));
    assert_eq!(
        import_error(&xml, Some("a"), Some("b")),
        Error::InvalidAxis { joint: "j".into() }
    );
    // pybullet's "no limit" convention (lower > upper) is refused with a way out.
    let limit = r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#;
    let xml = doc(&joint("j", "prismatic", "a", "b", limit));
    urdf_reason(
        import_error(&xml, Some("a"), Some("b")),
        &["\"j\"", "line 1", "lower > upper", "pybullet", "continuous"],
    );
}

#[test]
fn inconsistent_documents_are_errors() {
    urdf_reason(
        import_error(r#"<robot name="t"/>"#, None, None),
        &["no <link>"],
    );
    let dup_link = r#"<robot name="t"><link name="a"/><link name="a"/></robot>"#;
    urdf_reason(
        import_error(dup_link, None, None),
        &["link name \"a\" is used twice"],
    );
    let dup_joint = doc(&[revolute("j", "a", "b"), revolute("j", "b", "c")].concat());
    urdf_reason(
        import_error(&dup_joint, None, None),
        &["joint name \"j\" is used twice"],
    );
    let undeclared = doc(&revolute("j", "a", "z"));
    urdf_reason(
        import_error(&undeclared, None, None),
        &["child link \"z\" is not a <link>"],
    );
    let floating = doc(&joint("j", "floating", "a", "b", ""));
    urdf_reason(
        import_error(&floating, Some("a"), Some("b")),
        &["\"j\"", "Floating"],
    );
    let all_fixed = doc(&joint("j", "fixed", "a", "b", ""));
    urdf_reason(
        import_error(&all_fixed, Some("a"), Some("b")),
        &["no revolute"],
    );
}

#[test]
fn mimic_leaders_that_cannot_lead_are_errors() {
    let follower = |leader: &str| {
        joint(
            "m",
            "continuous",
            "b",
            "c",
            &format!(r#"<mimic joint="{leader}"/>"#),
        )
    };
    let off_chain = [
        revolute("j1", "a", "b"),
        follower("side"),
        revolute("side", "a", "d"),
    ]
    .concat();
    // A leader off the chain is no error (see model_urdf_limits.rs).
    assert!(from_urdf_str(&doc(&off_chain), Some("a"), Some("c")).is_ok());
    let missing = [revolute("j1", "a", "b"), follower("ghost")].concat();
    urdf_reason(
        import_error(&doc(&missing), Some("a"), Some("c")),
        &["\"ghost\"", "not a joint"],
    );
    let fixed = [joint("j1", "fixed", "a", "b", ""), follower("j1")].concat();
    urdf_reason(
        import_error(&doc(&fixed), Some("a"), Some("c")),
        &["fixed joint"],
    );
    let looped = [
        joint("j1", "continuous", "a", "b", r#"<mimic joint="m"/>"#),
        follower("j1"),
    ]
    .concat();
    urdf_reason(
        import_error(&doc(&looped), Some("a"), Some("c")),
        &["loop", "j1 -> m -> j1"],
    );
}

#[test]
fn unreadable_files_name_the_path() {
    let path = data_path("does/not/exist.urdf");
    let err = from_urdf_file(&path, None, None).unwrap_err();
    urdf_reason(err, &["cannot read URDF file", "exist.urdf"]);
    let err = from_urdf(path.to_str().unwrap(), &UrdfOptions::default()).unwrap_err();
    urdf_reason(err, &["cannot read URDF file"]);
}

#[test]
fn error_kinds_name_the_variants_for_the_bindings() {
    let xml = doc(&good_chain());
    assert_eq!(import_error(&xml, Some("x"), None).kind(), "UnknownLink");
    assert_eq!(import_error("<", None, None).kind(), "Urdf");
}
