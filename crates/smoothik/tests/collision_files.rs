//! The collision files: round trips of the proxy, ACM, SRDF and scene
//! files; MoveIt planning scenes (MotionBenchMaker's format) and cuRobo
//! worlds read to the poses they state; URDF `<collision>` primitives,
//! spherized URDFs and the mesh fallback; typed errors for bad input; and
//! the sampled ACM, deterministic for a seed at any thread count.

use nalgebra::{Point3, Vector3};
use smoothik::collision::acm_sample::{sample_acm, SampleOptions};
use smoothik::collision::io::acm_file::{read_acm, read_srdf, write_acm, write_srdf};
use smoothik::collision::io::curobo_world::{read_curobo_world, write_curobo_world};
use smoothik::collision::io::moveit_scene::read_moveit_scene;
use smoothik::collision::io::spheres::{read_proxies, write_proxies};
use smoothik::collision::mesh_hook::MeshOptions;
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::urdf::collision_from_urdf;
use smoothik::collision::{Checker, Geometry, Proxy, Reason, Scene, Shape};
use smoothik::model::robots;
use smoothik::model::urdf::{import_urdf_links, LinkOptions, UrdfOptions};
use smoothik::{Error, Transform};

#[test]
fn proxy_files_round_trip_and_read_curobo_spheres() {
    let model = robots::panda();
    let c = builtin_collision(&model).unwrap().unwrap();
    let with_sphere = c
        .with_link_proxies(
            "panda_link7",
            vec![Proxy::Sphere {
                center: Point3::new(0.0, 0.01, 0.08),
                radius: 0.05,
            }],
        )
        .unwrap();
    let text = write_proxies(&with_sphere);
    let back = read_proxies("<text>", &text, &model, None).unwrap();
    assert_eq!(back.links(), with_sphere.links());
    for (a, b, p) in with_sphere.acm().iter() {
        assert!(back.acm().is_disabled(a, b), "{a} {b} {p:?} lost");
    }
    // cuRobo's own layout: robot_cfg.kinematics.collision_spheres, on a
    // structure given by the caller.
    let curobo = "robot_cfg:\n  kinematics:\n    collision_spheres:\n      panda_link3:\n        - center: [0.0, 0.0, -0.1]\n          radius: 0.06\n    self_collision_ignore:\n      panda_link3: [panda_link5]\n";
    let read = read_proxies("franka.yml", curobo, &model, Some(&c)).unwrap();
    assert_eq!(read.n_proxies(), 1);
    assert_eq!(
        read.acm().get("panda_link3", "panda_link5").unwrap().reason,
        Reason::User
    );
    let err = read_proxies(
        "x.yml",
        "collision_spheres:\n  nolink:\n    - {center: [0,0,0], radius: 0.1}\n",
        &model,
        Some(&c),
    );
    assert!(matches!(err, Err(Error::UnknownLink { .. })), "{err:?}");
    let nan = read_proxies(
        "x.yml",
        "collision_spheres:\n  panda_link1:\n    - {center: [0,nan,0], radius: 0.1}\n",
        &model,
        Some(&c),
    );
    assert!(
        matches!(nan, Err(Error::NonFinite { ref what, .. }) if what.contains("center[1]")),
        "{nan:?}"
    );
    let negative = read_proxies(
        "x.yml",
        "collision_spheres:\n  panda_link1:\n    - {center: [0,0,0], radius: -0.1}\n",
        &model,
        Some(&c),
    );
    assert!(
        matches!(negative, Err(Error::InvalidShape { .. })),
        "{negative:?}"
    );
}

#[test]
fn acm_files_and_srdf_round_trip_with_reasons_and_counts() {
    let model = robots::panda();
    let c = builtin_collision(&model).unwrap().unwrap();
    let links = c.link_names();
    let text = write_acm(c.acm(), "panda");
    assert_eq!(&read_acm("<text>", &text, &links).unwrap(), c.acm());
    let srdf = write_srdf(c.acm(), "panda");
    let back = read_srdf("<text>", &srdf, &links).unwrap();
    for (a, b, p) in c.acm().iter() {
        assert_eq!(back.get(a, b).unwrap().reason, p.reason);
    }
    let unknown = r#"<robot name="x"><disable_collisions link1="panda_link1" link2="gripper" reason="Never"/></robot>"#;
    assert!(matches!(
        read_srdf("x.srdf", unknown, &links),
        Err(Error::UnknownLink { .. })
    ));
    let dtd = r#"<!DOCTYPE robot [<!ENTITY a "b">]><robot/>"#;
    assert!(matches!(
        read_srdf("x.srdf", dtd, &links),
        Err(Error::CollisionFile { .. })
    ));
}

#[test]
fn scenes_round_trip_through_curobo_yaml() {
    let mut scene = Scene::new();
    let p = Transform::from_parts(
        nalgebra::Translation3::new(0.4, -0.2, 0.3),
        nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.3),
    );
    scene
        .add_shape(
            "table",
            Shape::Box {
                size: [1.0, 0.8, 0.05],
            },
            p,
        )
        .unwrap();
    scene
        .add_shape("ball", Shape::Sphere { radius: 0.1 }, p)
        .unwrap();
    scene
        .add_shape(
            "rod",
            Shape::Capsule {
                radius: 0.02,
                length: 0.5,
            },
            p,
        )
        .unwrap();
    scene
        .add_shape(
            "can",
            Shape::Cylinder {
                radius: 0.04,
                length: 0.12,
            },
            p,
        )
        .unwrap();
    scene
        .add_shape(
            "floor",
            Shape::HalfSpace {
                normal: [0.0, 0.0, 1.0],
                offset: -0.1,
            },
            Transform::identity(),
        )
        .unwrap();
    let cloud = Geometry::Spheres {
        centers: vec![Point3::new(0.1, 0.0, 0.0), Point3::new(0.0, 0.2, 0.1)],
        radius: 0.01,
    };
    scene.add("cloud", cloud, p).unwrap();
    let parts = Geometry::Shapes(vec![
        (
            Transform::translation(0.0, 0.0, 0.1),
            Shape::Box {
                size: [0.1, 0.1, 0.1],
            },
        ),
        (Transform::identity(), Shape::Sphere { radius: 0.05 }),
    ]);
    scene.add("shelf", parts, p).unwrap();
    scene.set_allowed("panda_hand", "ball", true);
    let text = write_curobo_world(&scene);
    let back = read_curobo_world("<text>", &text).unwrap();
    assert_eq!(back.names(), scene.names());
    assert_eq!(back.allowed(), scene.allowed());
    for (a, b) in scene.objects().iter().zip(back.objects()) {
        let d = (a.pose.to_homogeneous() - b.pose.to_homogeneous())
            .abs()
            .max();
        assert!(d < 1e-12, "{}: pose differs by {d}", a.name);
        assert_eq!(a.geometry.type_name(), b.geometry.type_name());
    }
    // cuRobo's own capsule form: base and tip in the object's frame.
    let capsule = "capsule:\n  c:\n    radius: 0.05\n    base: [0, 0, 0]\n    tip: [0, 0, 0.4]\n    pose: [1, 0, 0, 1, 0, 0, 0]\n";
    let s = read_curobo_world("w.yml", capsule).unwrap();
    let c = &s.objects()[0];
    assert!((c.pose.translation.vector - Vector3::new(1.0, 0.0, 0.2)).norm() < 1e-12);
    let mesh = "mesh:\n  m: {file_path: a.stl, pose: [0,0,0,1,0,0,0]}\n";
    assert!(matches!(
        read_curobo_world("w.yml", mesh),
        Err(Error::UnknownShapeType { .. })
    ));
}

/// A scene in MotionBenchMaker's format: an object with its own pose and two
/// primitives, a cylinder (height, radius), and an allowed pair.
const MBM_SCENE: &str = "name: box_panda
world:
  collision_objects:
    - header: {frame_id: panda_link0}
      id: shelf
      pose:
        position: {x: 0.5, y: 0.0, z: 0.2}
        orientation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}
      primitives:
        - type: box
          dimensions: [0.4, 0.2, 0.02]
        - type: cylinder
          dimensions: [0.3, 0.05]
      primitive_poses:
        - position: {x: 0.1, y: 0, z: 0}
          orientation: {x: 0, y: 0, z: 0, w: 1}
        - position: {x: 0, y: 0, z: 0.15}
          orientation: {x: 0, y: 0, z: 0, w: 1}
allowed_collision_matrix:
  entry_names: [panda_link0, shelf]
  entry_values:
    - [false, true]
    - [true, false]
";

#[test]
fn moveit_scenes_compose_object_and_primitive_poses() {
    let scene = read_moveit_scene("scene0001.yaml", MBM_SCENE).unwrap();
    assert!(scene.allows("shelf", "panda_link0"));
    let shelf = scene.get("shelf").unwrap();
    let Geometry::Shapes(parts) = &shelf.geometry else {
        panic!("two primitives")
    };
    // The box's centre: object pose (yaw 90 degrees) times (0.1, 0, 0).
    let centre = shelf.pose * parts[0].0 * Point3::origin();
    assert!(
        (centre - Point3::new(0.5, 0.1, 0.2)).norm() < 1e-12,
        "{centre}"
    );
    assert_eq!(
        parts[1].1,
        Shape::Cylinder {
            radius: 0.05,
            length: 0.3
        }
    );
    // The scene's allowed pair takes the link out of the check.
    let model = robots::panda();
    let c = builtin_collision(&model).unwrap().unwrap();
    let checker = Checker::new(&model, &c, Some(&scene)).unwrap();
    let mut ws = checker.workspace();
    let mut contacts = Vec::new();
    checker
        .contacts(&mut ws, &model.middle(), 10.0, &mut contacts)
        .unwrap();
    assert!(contacts
        .iter()
        .all(|p| !(p.link == 0 && matches!(p.other, smoothik::collision::PairEnd::Object(_)))));
    let cone = MBM_SCENE.replace("type: cylinder", "type: cone");
    assert!(matches!(
        read_moveit_scene("s.yaml", &cone),
        Err(Error::UnknownShapeType { .. })
    ));
    let nan = MBM_SCENE.replace("x: 0.5", "x: .nan");
    assert!(
        matches!(read_moveit_scene("s.yaml", &nan), Err(Error::NonFinite { ref what, .. }) if what.contains("position.x"))
    );
    let zero = MBM_SCENE.replace("[0.4, 0.2, 0.02]", "[0.4, 0.0, 0.02]");
    assert!(matches!(
        read_moveit_scene("s.yaml", &zero),
        Err(Error::InvalidShape { .. })
    ));
    // MotionBenchMaker's files write positions and orientations as lists.
    let lists = MBM_SCENE
        .replace("{x: 0.5, y: 0.0, z: 0.2}", "[0.5, 0.0, 0.2]")
        .replace(
            "{x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}",
            "[0, 0, 0.7071067811865476, 0.7071067811865476]",
        )
        .replace("{x: 0.1, y: 0, z: 0}", "[0.1, 0, 0]")
        .replace("{x: 0, y: 0, z: 0.15}", "[0, 0, 0.15]")
        .replace("{x: 0, y: 0, z: 0, w: 1}", "[0, 0, 0, 1]");
    assert!(!lists.contains("{x:"));
    let listed = read_moveit_scene("s.yaml", &lists).unwrap();
    let listed_shelf = listed.get("shelf").unwrap();
    let Geometry::Shapes(listed_parts) = &listed_shelf.geometry else {
        panic!("two primitives")
    };
    for (a, b) in listed_parts.iter().zip(parts) {
        let (pa, pb) = (listed_shelf.pose * a.0, shelf.pose * b.0);
        assert!((pa.to_homogeneous() - pb.to_homogeneous()).norm() < 1e-12);
    }
    for (bad, reason) in [("[0.5, 0.0]", "list of 3"), ("0.5", "must be a mapping")] {
        let text = MBM_SCENE.replace("{x: 0.5, y: 0.0, z: 0.2}", bad);
        let err = read_moveit_scene("s.yaml", &text).unwrap_err().to_string();
        assert!(err.contains(reason) && err.contains("position"), "{err}");
    }
    let deep = format!("world: {}{}", "[".repeat(200), "]".repeat(200));
    assert!(matches!(
        read_moveit_scene("s.yaml", &deep),
        Err(Error::CollisionFile { .. })
    ));
}

#[test]
fn scene_edits_and_bad_poses_give_typed_errors() {
    let mut scene = Scene::new();
    let g = scene.generation();
    scene
        .add_shape("a", Shape::Sphere { radius: 0.1 }, Transform::identity())
        .unwrap();
    assert!(scene.generation() > g);
    assert!(matches!(
        scene.add_shape("a", Shape::Sphere { radius: 0.1 }, Transform::identity()),
        Err(Error::UnknownObject { .. })
    ));
    assert!(matches!(
        scene.move_object("b", Transform::identity()),
        Err(Error::UnknownObject { .. })
    ));
    let mut sheared = Transform::identity();
    sheared.rotation = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::new(
        1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0,
    ));
    assert!(matches!(
        scene.move_object("a", sheared),
        Err(Error::NotRigidTransform { .. })
    ));
    let bad = [
        Shape::Sphere { radius: -1.0 },
        Shape::Box {
            size: [1.0, 0.0, 1.0],
        },
        Shape::Cylinder {
            radius: 0.1,
            length: f64::NAN,
        },
        Shape::HalfSpace {
            normal: [0.0; 3],
            offset: 0.0,
        },
    ];
    for shape in bad {
        assert!(
            scene.add_shape("z", shape, Transform::identity()).is_err(),
            "{shape:?}"
        );
    }
    scene.remove("a").unwrap();
    assert!(scene.is_empty());
}

/// A small arm with every primitive, a mesh, and a gripper finger off the chain.
const URDF: &str = r#"<robot name="tiny">
  <link name="base"><collision><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision></link>
  <link name="arm">
    <collision><origin xyz="0 0 0.25"/><geometry><box size="0.05 0.08 0.5"/></geometry></collision>
    <collision><geometry><mesh filename="package://tiny/missing.stl"/></geometry></collision>
  </link>
  <link name="hand"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.04"/></geometry></collision></link>
  <link name="finger"><collision><geometry><capsule radius="0.01" length="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <joint name="f" type="prismatic"><parent link="hand"/><child link="finger"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04"/></joint>
</robot>"#;

#[test]
fn urdf_collision_elements_become_proxies_with_a_stated_mesh_fallback() {
    let options = UrdfOptions::links(Some("base"), Some("hand"));
    let links = LinkOptions {
        joint_values: vec![("f".into(), 0.03)],
    };
    let urdf = import_urdf_links(URDF, &options, &links).unwrap();
    let mut warnings = urdf.import.warnings.clone();
    let c = collision_from_urdf(&urdf, &MeshOptions::default(), &mut warnings)
        .unwrap()
        .unwrap();
    let finger = &c.links()[c.link_index("finger").unwrap()];
    assert_eq!(finger.frame, 2);
    assert!((finger.offset.translation.vector - Vector3::new(0.03, 0.0, 0.1)).norm() < 1e-12);
    let arm = &c.links()[c.link_index("arm").unwrap()];
    assert!(
        arm.proxies.len() >= 2,
        "the box's capsules and the mesh fallback"
    );
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("missing.stl") && w.contains("instead")),
        "{warnings:?}"
    );
    assert!(warnings.iter().any(|w| w.contains("boxes")));
    // The box's capsules hold its corners.
    let corners = [(0.025, 0.04, 0.0), (-0.025, -0.04, 0.5)];
    for (x, y, z) in corners {
        let p = Point3::new(x, y, z);
        let inside = arm.proxies.iter().any(|q| {
            let (a, b) = q.ends();
            let t = smoothik::collision::distance::point::segment_parameter(&p, &a, &b);
            (p - (a + (b - a) * t)).norm() <= q.radius() + 1e-12
        });
        assert!(inside, "corner {p} outside the box's capsules");
    }
    // Adjacent pairs from the tree, the finger's included.
    assert_eq!(
        c.acm().get("hand", "finger").unwrap().reason,
        Reason::Adjacent
    );
    assert_eq!(c.acm().get("base", "arm").unwrap().reason, Reason::Adjacent);
    // A spherized URDF reads exactly: one sphere per <collision>.
    let spherized = URDF
        .replace(
            r#"<box size="0.05 0.08 0.5"/>"#,
            r#"<sphere radius="0.03"/>"#,
        )
        .replace(
            r#"<mesh filename="package://tiny/missing.stl"/>"#,
            r#"<sphere radius="0.02"/>"#,
        );
    let urdf = import_urdf_links(&spherized, &options, &links).unwrap();
    let c = collision_from_urdf(&urdf, &MeshOptions::default(), &mut Vec::new())
        .unwrap()
        .unwrap();
    let arm = &c.links()[c.link_index("arm").unwrap()];
    assert_eq!(
        arm.proxies,
        vec![
            Proxy::Sphere {
                center: Point3::new(0.0, 0.0, 0.25),
                radius: 0.03
            },
            Proxy::Sphere {
                center: Point3::origin(),
                radius: 0.02
            },
        ]
    );
    let bad = URDF.replace(r#"radius="0.04""#, r#"radius="nan""#);
    let urdf = import_urdf_links(&bad, &options, &links);
    assert!(matches!(urdf, Err(Error::NonFinite { .. })), "{urdf:?}");
}

#[test]
fn the_sampled_acm_is_deterministic_at_any_thread_count() {
    let model = robots::panda();
    let c = builtin_collision(&model).unwrap().unwrap();
    let options = SampleOptions {
        samples: 2000,
        seed: 9,
        never: true,
        ..SampleOptions::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| sample_acm(&model, &c, &options).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    assert!(one
        .iter()
        .any(|(_, _, p)| p.reason == Reason::Never && p.samples == 2000 && p.colliding == 0));
    let other = sample_acm(
        &model,
        &c,
        &SampleOptions {
            seed: 10,
            ..options
        },
    )
    .unwrap();
    assert_eq!(
        other.counts()[Reason::Always as usize],
        one.counts()[Reason::Always as usize]
    );
    assert!(matches!(
        sample_acm(
            &model,
            &c,
            &SampleOptions {
                samples: 0,
                ..options
            }
        ),
        Err(Error::ParameterOutOfRange { .. })
    ));
}
