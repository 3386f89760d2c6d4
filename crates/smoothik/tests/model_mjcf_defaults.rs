//! MJCF import, default classes (`model/mjcf/defaults.rs`, `attrs.rs`):
//! nested classes with `class` and `childclass` down the tree, the
//! orientation form written last winning over the classes', and short
//! number lists replacing only the first numbers of a class value.

mod model_mjcf_common;

use std::f64::consts::{FRAC_PI_2, PI};

use model_mjcf_common::{axis_angle, import, message};
use nalgebra::{Rotation3, Vector3};
use smoothik::kinematics::fk;

#[test]
fn defaults_nest_and_childclass_applies_down_the_tree() {
    let xml = r#"<mujoco><compiler angle="radian"/>
      <default><joint axis="0 1 0" range="-1 1"/>
        <default class="arm"><joint range="-2 2"/>
          <default class="wrist"><joint axis="1 0 0"/></default></default></default>
      <worldbody><body name="a" childclass="arm"><joint name="j1"/>
          <body name="b"><joint name="j2" class="wrist"/>
            <body name="c" childclass="wrist"><joint name="j3" range="-3 3"/>
              <body name="d"><joint name="j4" class="main"/><body name="tip"/></body>
          </body></body></body></worldbody></mujoco>"#;
    let model = import(xml, None, None).model;
    let axes: Vec<Vector3<f64>> = model.joints().iter().map(|j| j.axis.into_inner()).collect();
    assert_eq!(
        axes,
        [Vector3::y(), Vector3::x(), Vector3::x(), Vector3::y()]
    );
    let uppers: Vec<f64> = model.variables().iter().map(|v| v.upper).collect();
    assert_eq!(
        uppers,
        [2.0, 2.0, 3.0, 1.0],
        "class, inherited, own value, main"
    );
    let unknown = message(
        &xml.replace("class=\"wrist\"/>", "class=\"wirst\"/>"),
        None,
        None,
    );
    assert!(
        unknown.contains("unknown default class \"wirst\"") && unknown.contains("\"wrist\""),
        "{unknown}"
    );
}

#[test]
fn the_orientation_form_written_last_wins_over_the_class_ones() {
    // As MuJoCo 4.0.0 resolves them (checked against it): the element's own
    // form, else the nearest class's, whichever form each writes.
    let xml = |defaults: &str, site: &str| {
        format!(
            r#"<mujoco><default>{defaults}</default><worldbody><body name="b"><joint name="j"/>
            <site name="s" {site}/></body></worldbody></mujoco>"#
        )
    };
    let rotation = |defaults: &str, site: &str| {
        let model = import(&xml(defaults, site), None, Some("s")).model;
        fk(&model, &[0.0]).unwrap().rotation
    };
    let (rz90, rx180) = (
        axis_angle(Vector3::z(), FRAC_PI_2),
        axis_angle(Vector3::x(), PI),
    );
    let near = |a: Rotation3<f64>, b: Rotation3<f64>| (a.matrix() - b.matrix()).abs().max() < 1e-15;
    assert!(near(
        rotation(r#"<site euler="0 0 90"/>"#, r#"quat="0 1 0 0""#),
        rx180
    ));
    assert!(near(rotation(r#"<site euler="0 0 90"/>"#, ""), rz90));
    let nested = r#"<site euler="0 0 90"/><default class="c"><site quat="0 1 0 0"/></default>"#;
    assert!(near(rotation(nested, r#"class="c""#), rx180));
    let nested = r#"<site quat="0 1 0 0"/><default class="c"><site euler="0 0 90"/></default>"#;
    assert!(near(rotation(nested, r#"class="c""#), rz90));
}

#[test]
fn a_short_number_list_replaces_only_the_first_numbers_of_the_class_value() {
    let xml = r#"<mujoco><compiler angle="radian"/><default><joint axis="1 1 1" range="-1 1"/></default>
      <worldbody><body name="b"><joint name="j" axis="0" range="-0.5"/><body name="tip"/></body>
      </worldbody></mujoco>"#;
    let model = import(xml, None, None).model;
    let axis = model.joints()[0].axis.into_inner();
    assert!(
        (axis - Vector3::new(0.0, 1.0, 1.0).normalize()).norm() < 1e-15,
        "{axis}"
    );
    assert_eq!(
        (model.variables()[0].lower, model.variables()[0].upper),
        (-0.5, 1.0)
    );
}
