//! `Model::velocity_limits`: the URDF's `<limit velocity>` kept by the
//! import (0 = not given), built-in data, the export round trip, identity,
//! and the controller's `Limit::ModelVelocity` on top of them.

use smoothik::control::{velocity_limits_from_urdf, ControlOptions, Controller, Limit, Task};
use smoothik::kinematics::fk;
use smoothik::model::urdf::{from_urdf_file, from_urdf_str, to_urdf};
use smoothik::model::{robots, Model};
use smoothik::Error;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/urdf")
        .join(path)
}

/// `<limit velocity>` of each named joint, read with a plain text scan of the file.
fn velocities_in_text(text: &str, joints: &[String]) -> Vec<f64> {
    joints
        .iter()
        .map(|name| {
            let start = text
                .find(&format!("<joint name=\"{name}\""))
                .expect("joint");
            let rest = &text[start..];
            let block = &rest[..rest.find("</joint>").expect("end")];
            let at = block.find("velocity=\"").expect("velocity") + 10;
            block[at..at + block[at..].find('"').unwrap()]
                .parse()
                .unwrap()
        })
        .collect()
}

#[test]
fn panda_urdf_velocities_are_those_of_the_file() {
    let path = data("panda/panda.urdf");
    let model = from_urdf_file(&path, Some("panda_link0"), Some("panda_link8")).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let names: Vec<String> = model.variables().iter().map(|v| v.name.clone()).collect();
    let expected = velocities_in_text(&text, &names);
    assert_eq!(expected, vec![2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]);
    assert_eq!(model.velocity_limits().unwrap(), expected);
    assert_eq!(velocity_limits_from_urdf(&model, &text).unwrap(), expected);
    // The built-in Panda carries the same published values.
    assert_eq!(robots::panda().velocity_limits().unwrap(), expected);
}

const TWO_JOINTS: &str = r#"<robot name="two">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" VEL1/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" VEL2/></joint>
  <joint name="j3" type="revolute"><parent link="c"/><child link="d"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" VEL3/>MIMIC</joint>
</robot>"#;

fn two(v1: &str, v2: &str, v3: &str, mimic: &str) -> String {
    TWO_JOINTS
        .replace("VEL1", v1)
        .replace("VEL2", v2)
        .replace("VEL3", v3)
        .replace("MIMIC", mimic)
}

#[test]
fn missing_or_zero_velocity_is_not_given() {
    let none = from_urdf_str(&two("", "", "", ""), None, None).unwrap();
    assert_eq!(none.velocity_limits(), None);
    for v in none.variables() {
        assert_eq!(v.velocity, None);
    }
    let zero = two("velocity=\"0\"", "velocity=\"1.5\"", "", "");
    let model = from_urdf_str(&zero, None, None).unwrap();
    let v = model.velocity_limits().unwrap();
    assert_eq!(v[..2], [f64::INFINITY, 1.5]);
    assert!(v[2].is_infinite());
}

#[test]
fn a_negative_velocity_is_skipped_with_a_warning() {
    let xml = two("velocity=\"-1\"", "velocity=\"2\"", "", "");
    let options = smoothik::model::urdf::UrdfOptions::links(None, None);
    let imported = smoothik::model::urdf::import_urdf(&xml, &options).unwrap();
    assert_eq!(imported.model.variables()[0].velocity, None);
    assert_eq!(imported.model.variables()[1].velocity, Some(2.0));
    assert!(imported
        .warnings
        .iter()
        .any(|w| w.contains("j1") && w.contains("velocity")));
}

#[test]
fn a_mimic_joint_narrows_its_leaders_speed() {
    // j3 = 2 q2: |2 q̇2| <= 4 bounds q̇2 by 2, tighter than j2's own 3.
    let mimic = r#"<mimic joint="j2" multiplier="2"/>"#;
    let xml = two("velocity=\"1\"", "velocity=\"3\"", "velocity=\"4\"", mimic);
    let model = from_urdf_str(&xml, None, None).unwrap();
    assert_eq!(model.dof(), 2);
    assert_eq!(model.velocity_limits().unwrap(), vec![1.0, 2.0]);
}

#[test]
fn export_round_trip_keeps_the_velocities() {
    for model in [robots::panda(), robots::ur5(), robots::wam()] {
        let back = from_urdf_str(&to_urdf(&model), None, None).unwrap();
        assert_eq!(
            back.velocity_limits(),
            model.velocity_limits(),
            "{}",
            model.name()
        );
    }
}

#[test]
fn with_velocity_limits_checks_and_renews_identity() {
    let wam = robots::wam();
    assert_eq!(wam.velocity_limits(), None);
    let set = wam.with_velocity_limits(&[Some(1.0); 7]).unwrap();
    assert_ne!(set.identity(), wam.identity());
    assert_ne!(set, wam, "the speed limits take part in equality");
    assert_eq!(set.velocity_limits().unwrap(), vec![1.0; 7]);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut v = vec![Some(1.0); 7];
        v[3] = Some(bad);
        match wam.with_velocity_limits(&v) {
            Err(Error::InvalidLimit { field, .. }) => assert_eq!(field, "velocity_limits[3]"),
            other => panic!("{bad}: {other:?}"),
        }
    }
    assert!(matches!(
        wam.with_velocity_limits(&[None; 6]),
        Err(Error::WrongLength { .. })
    ));
    fn shared<T: Send + Sync>() {}
    shared::<Model>();
}

#[test]
fn model_velocity_limit_bounds_the_integrated_command() {
    let path = data("panda/panda.urdf");
    let model = from_urdf_file(&path, Some("panda_link0"), Some("panda_link8")).unwrap();
    let v = model.velocity_limits().unwrap();
    let mut q = model.middle();
    let far: Vec<f64> = q.iter().map(|x| x + 1.2).collect();
    let target = fk(&model, &far).unwrap();
    let mut task = Task::frame("tool", target);
    if let Task::Frame(f) = &mut task {
        f.gain = 50.0;
    }
    let limits = [Limit::position(), Limit::ModelVelocity];
    let mut ctl =
        Controller::new(&model, vec![vec![task]], &limits, ControlOptions::default()).unwrap();
    assert_eq!(ctl.limits().velocity[..7], v[..]);
    let mut saturated = 0;
    for _ in 0..200 {
        let dq = ctl.step(&q, 0.01).unwrap();
        for (i, d) in dq.iter().enumerate() {
            assert!(d.abs() <= v[i] * (1.0 + 1e-12), "joint {i}: {d} > {}", v[i]);
        }
        saturated += usize::from(ctl.workspace().info.velocity_scale < 1.0);
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += d * 0.01;
        }
    }
    assert!(saturated > 0, "the gain drives the arm to its speed limits");
    // A model without speed limits: the request is an error naming the field.
    let err = Controller::new(
        &robots::wam(),
        vec![],
        &[Limit::ModelVelocity],
        ControlOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::InvalidLimit { ref field, .. } if field == "limits[0].velocity"));
}
