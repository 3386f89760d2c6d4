//! Bad input to model construction gets a specific error naming the field.

use smoothik::model::dh::{from_dh, Convention, DhRow};
use smoothik::model::robots;
use smoothik::model::transform::transform_from_matrix;
use smoothik::{Error, Transform};

fn build(rows: &[DhRow]) -> Result<smoothik::Model, Error> {
    from_dh(
        "t",
        Convention::Standard,
        rows,
        &[],
        Transform::identity(),
        Transform::identity(),
    )
}

#[test]
fn inverted_limits_name_the_joint() {
    let rows = [DhRow::revolute(0.1, 0.0, 0.0, 0.0, 1.0, -1.0)];
    match build(&rows) {
        Err(Error::JointLimitsInverted {
            joint,
            lower,
            upper,
        }) => {
            assert_eq!((joint.as_str(), lower, upper), ("joint1", 1.0, -1.0));
        }
        other => panic!("{other:?}"),
    }
    let equal = [DhRow::revolute(0.1, 0.0, 0.0, 0.0, 1.0, 1.0)];
    assert!(matches!(
        build(&equal),
        Err(Error::JointLimitsInverted { .. })
    ));
}

#[test]
fn non_finite_limits_and_table_entries_are_rejected() {
    let rows = [DhRow::revolute(0.1, 0.0, 0.0, 0.0, f64::NEG_INFINITY, 1.0)];
    assert!(matches!(
        build(&rows),
        Err(Error::JointLimitsNonFinite { .. })
    ));
    let rows = [DhRow::revolute(0.1, 0.0, 0.0, 0.0, f64::NAN, 1.0)];
    assert!(matches!(
        build(&rows),
        Err(Error::JointLimitsNonFinite { .. })
    ));
    let rows = [DhRow::revolute(f64::NAN, 0.0, 0.0, 0.0, -1.0, 1.0)];
    match build(&rows) {
        Err(Error::NonFinite { what, .. }) => assert_eq!(what, "dh[0][0]"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn empty_chain_and_unknown_names_are_rejected() {
    assert!(matches!(build(&[]), Err(Error::EmptyChain)));
    match robots::load("wam7") {
        Err(e @ Error::UnknownRobot { .. }) => {
            let msg = e.to_string();
            for name in robots::names() {
                assert!(msg.contains(name), "{msg} lacks {name}");
            }
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Convention::from_name("weird"),
        Err(Error::UnknownConvention { .. })
    ));
}

#[test]
fn non_rigid_matrices_are_rejected() {
    let mut m = nalgebra::Matrix4::<f64>::identity();
    m[(0, 0)] = 2.0;
    assert!(matches!(
        transform_from_matrix("base", &m),
        Err(Error::NotRigidTransform { .. })
    ));
    m[(0, 0)] = f64::NAN;
    match transform_from_matrix("base", &m) {
        Err(Error::NonFinite { what, .. }) => assert!(what.starts_with("base")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_built_in_loads_by_name_with_valid_limits() {
    let names = robots::names();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    for name in names {
        let model = robots::load(name).unwrap();
        assert_eq!(model.name(), name);
        assert!(model
            .variables()
            .iter()
            .all(|v| v.is_bounded() && v.lower < v.upper));
        assert!(model.within_limits(&model.middle(), 0.0));
    }
    let dofs: Vec<usize> = [
        "planar3r",
        "planar4r",
        "wam",
        "laparoscopic",
        "panda",
        "iiwa14",
        "ur5",
        "puma560",
    ]
    .iter()
    .map(|n| robots::load(n).unwrap().dof())
    .collect();
    assert_eq!(dofs, [3, 4, 7, 10, 7, 7, 6, 6]);
}
