//! `to_urdf` round trips: every built-in robot, robots with base and tool
//! transforms, mimic and continuous joints, unbounded prismatic joints and
//! awkward joint names export to a document whose import has the same FK,
//! Jacobian, variables and limits.

mod model_urdf_common;

use model_urdf_common::{config_from_unit, data_path, pose_error, unit_samples};
use nalgebra::{Translation3, Vector3};
use proptest::prelude::*;
use smoothik::kinematics::{fk, jacobian};
use smoothik::model::transform::rpy;
use smoothik::model::urdf::{from_urdf_file, from_urdf_str, to_urdf};
use smoothik::model::{robots, JointKind, JointSpec, Mimic, Model};
use smoothik::Transform;

fn round_trip(model: &Model) -> Model {
    let xml = to_urdf(model);
    from_urdf_str(&xml, None, None).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

/// Same variables (names, kinds, limits), FK and Jacobian at `q`.
fn assert_same_robot(a: &Model, b: &Model, q: &[f64]) {
    assert_eq!(a.dof(), b.dof(), "{}", a.name());
    assert_eq!(a.variables(), b.variables(), "{}", a.name());
    let err = pose_error(&fk(a, q).unwrap(), &fk(b, q).unwrap());
    assert!(err < 1e-12, "{}: FK differs by {err:e}", a.name());
    let jerr = (jacobian(a, q).unwrap() - jacobian(b, q).unwrap())
        .abs()
        .max();
    assert!(jerr < 1e-12, "{}: Jacobian differs by {jerr:e}", a.name());
}

fn pose(xyz: [f64; 3], angles: [f64; 3]) -> Transform {
    Transform::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        rpy(angles[0], angles[1], angles[2]),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Every built-in DH robot exports and re-imports unchanged.
    #[test]
    fn every_built_in_robot_round_trips(u in unit_samples()) {
        for model in robots::all() {
            let back = round_trip(&model);
            prop_assert_eq!(back.name(), model.name());
            assert_same_robot(&model, &back, &config_from_unit(&model, &u[..model.dof()]));
        }
    }

    /// Base and tool transforms survive the round trip.
    #[test]
    fn base_and_tool_transforms_round_trip(
        u in unit_samples(),
        base in (prop::array::uniform3(-1.0..1.0f64), prop::array::uniform3(-3.2..3.2f64)),
        tool in (prop::array::uniform3(-1.0..1.0f64), prop::array::uniform3(-3.2..3.2f64)),
    ) {
        let model = robots::wam().with_base(pose(base.0, base.1)).with_tool(pose(tool.0, tool.1));
        assert_same_robot(&model, &round_trip(&model), &config_from_unit(&model, &u[..7]));
    }

    /// Imported mimic, continuous and real robots export and re-import unchanged.
    #[test]
    fn imported_robots_round_trip(u in unit_samples()) {
        let models = [
            from_urdf_file(data_path("small/mimic.urdf"), None, None).unwrap(),
            from_urdf_file(data_path("small/continuous.urdf"), None, None).unwrap(),
            from_urdf_file(data_path("panda/panda.urdf"), None, Some("panda_leftfinger")).unwrap(),
            from_urdf_file(data_path("ur5/ur5_robot.urdf"), None, Some("tool0")).unwrap(),
            from_urdf_file(data_path("iiwa/model.urdf"), None, None).unwrap(),
        ];
        for model in &models {
            assert_same_robot(model, &round_trip(model), &config_from_unit(model, &u[..model.dof()]));
        }
    }
}

/// The exported links are `world`, `base_link`, `link1..N`, `flange` and
/// `tool`: the flange link gives the pose without the tool.
#[test]
fn exported_links_name_the_flange_and_the_tool() {
    let tool = pose([0.0, 0.0, 0.2], [0.0, 0.3, 0.0]);
    let model = robots::panda().with_tool(tool);
    let xml = to_urdf(&model);
    let to_flange = from_urdf_str(&xml, Some("base_link"), Some("flange")).unwrap();
    let q = [0.1, 0.2, -0.3, -1.0, 0.5, 1.5, 0.2];
    let err = pose_error(
        &(fk(&to_flange, &q).unwrap() * tool),
        &fk(&model, &q).unwrap(),
    );
    assert!(err < 1e-12);
    let last = from_urdf_str(&xml, Some("world"), Some("link7")).unwrap();
    assert_eq!(last.dof(), 7);
}

fn joint(name: &str, kind: JointKind, limits: Option<(f64, f64)>) -> JointSpec {
    JointSpec {
        name: name.into(),
        kind,
        origin: pose([0.1, 0.0, 0.2], [0.2, -0.1, 0.4]),
        axis: Vector3::new(0.3, -1.0, 0.5),
        offset: 0.0,
        limits,
        mimic: None,
    }
}

/// A hand-built model with offsets, an unbounded prismatic joint, a mimic
/// joint, duplicate and empty names and XML-special characters.
fn awkward_model() -> Model {
    let mut specs = vec![
        joint("a&<\"b'>", JointKind::Revolute, Some((-1.0, 2.0))),
        joint("flange_joint", JointKind::Prismatic, None),
        joint("", JointKind::Revolute, None),
        joint("flange_joint", JointKind::Prismatic, Some((0.0, 0.3))),
        joint("twin", JointKind::Revolute, None),
    ];
    specs[0].offset = 0.7;
    specs[1].offset = -0.05;
    specs[4].mimic = Some(Mimic {
        leader: 0,
        multiplier: -2.0,
        offset: 0.1,
    });
    Model::new(
        "awk<ward>",
        pose([0.5, 0.0, 0.0], [0.0, 0.0, 1.0]),
        specs,
        pose([0.0, 0.0, 0.1], [0.0; 3]),
        pose([0.0, 0.05, 0.0], [0.5, 0.0, 0.0]),
    )
    .unwrap()
}

/// Offsets fold into origins; unbounded prismatic joints need `version="1.2"`;
/// names are escaped, and made unique where they clash.
#[test]
fn awkward_models_round_trip() {
    let model = awkward_model();
    let xml = to_urdf(&model);
    assert!(xml.contains("version=\"1.2\""), "{xml}");
    let back = from_urdf_str(&xml, None, None).unwrap();
    assert_eq!(back.name(), "awk<ward>");
    assert_eq!(back.dof(), 4);
    let names: Vec<_> = back.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "a&<\"b'>",
            "flange_joint",
            "joint3",
            "flange_joint_2",
            "twin"
        ]
    );
    assert!(!back.variables()[1].is_bounded() && back.variables()[1].kind == JointKind::Prismatic);
    for q in [[0.3, 0.1, -2.0, 0.2], [-0.9, -4.0, 7.0, 0.0]] {
        let err = pose_error(&fk(&model, &q).unwrap(), &fk(&back, &q).unwrap());
        assert!(err < 1e-12, "FK differs by {err:e}");
        let jerr = (jacobian(&model, &q).unwrap() - jacobian(&back, &q).unwrap())
            .abs()
            .max();
        assert!(jerr < 1e-12, "Jacobian differs by {jerr:e}");
    }
    let bounds = |m: &Model| {
        m.variables()
            .iter()
            .map(|v| (v.lower, v.upper))
            .collect::<Vec<_>>()
    };
    assert_eq!(bounds(&back), bounds(&model));
}

/// A model with only bounded joints stays a URDF 1.0 document.
#[test]
fn bounded_models_export_without_a_version() {
    assert!(!to_urdf(&robots::ur5()).contains("version=\"1.2\""));
}
