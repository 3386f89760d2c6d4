//! MJCF collision data: which geoms are collision geoms (contype or
//! conaffinity, group 3, a `collision` class), where they ride (chain
//! bodies on their frames, bodies off the chain held at their XML pose,
//! the scene left out), mesh files found with meshdir and assetdir,
//! MuJoCo's filter (weld groups, parent-child, `<contact><exclude>`) as the
//! ACM, and [`CollisionModel::from_mjcf`]'s proxies.

mod model_mjcf_common;

use model_mjcf_common::{import, pose_error};
use nalgebra::{Point3, Vector3};
use smoothik::collision::{CollisionModel, Proxy, Reason};
use smoothik::kinematics::fk_frames;
use smoothik::model::mjcf::{AllowReason, GeomShape, MjcfCollision};

const ROBOT: &str = r#"<mujoco><compiler angle="radian" meshdir="parts"/>
  <asset><mesh name="shell" file="sub/shell.stl" scale="0.001 0.001 0.001"/><mesh file="cover.obj"/></asset>
  <default><default class="visual"><geom contype="0" conaffinity="0" group="2"/></default>
    <default class="collision"><geom contype="0" conaffinity="0"/></default></default>
  <worldbody><geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.1"><geom name="base_geom" size="0.1"/>
      <body name="upper" pos="0 0 0.2"><joint name="j1" axis="0 0 1"/>
        <geom name="upper_visual" class="visual" type="mesh" mesh="shell"/>
        <geom name="upper_capsule" type="capsule" fromto="0 0 0 1 0 0" size="0.05"/>
        <body name="plate" pos="1 0 0"><geom name="plate_box" type="box" size="0.1 0.2 0.01" group="3" contype="0" conaffinity="0"/>
          <body name="fore"><joint name="j2" axis="0 1 0"/>
            <geom name="fore_mesh" class="collision" type="mesh" mesh="cover"/>
            <geom type="cylinder" size="0.03 0.4" pos="0.4 0 0" euler="0 1.5707963267948966 0"/>
            <body name="hand" pos="0.8 0 0"><joint name="j3" axis="1 0 0"/><site name="tcp" pos="0.1 0 0"/>
              <body name="finger" pos="0.05 0 0"><joint name="f" type="slide" axis="0 1 0" ref="0.01"/>
                <geom name="finger_pad" type="box" size="0.01 0.01 0.02"/></body></body>
      </body></body></body></body>
    <body name="table" pos="2 0 0"><geom name="table_top" type="box" size="0.5 0.5 0.02"/></body>
    <body name="cube" pos="1 1 1"><freejoint/><geom name="cube_geom" type="box" size="0.02 0.02 0.02"/></body>
  </worldbody>
  <contact><exclude body1="upper" body2="finger"/></contact></mujoco>"#;

fn collision(base: Option<&str>) -> (smoothik::Model, MjcfCollision) {
    let imported = import(ROBOT, base, Some("tcp"));
    (imported.model, imported.collision)
}

fn body<'c>(c: &'c MjcfCollision, name: &str) -> &'c smoothik::model::mjcf::CollisionBody {
    c.bodies
        .iter()
        .find(|b| b.name == name)
        .unwrap_or_else(|| panic!("no body {name}"))
}

#[test]
fn collision_geoms_are_those_of_contype_group_3_or_a_collision_class() {
    let (_, c) = collision(None);
    let names: Vec<&str> = c
        .bodies
        .iter()
        .flat_map(|b| b.geoms.iter().map(|g| g.name.as_str()))
        .collect();
    assert_eq!(
        names,
        [
            "base_geom",
            "upper_capsule",
            "plate_box",
            "fore_mesh",
            "fore/geom1",
            "finger_pad"
        ],
        "no visual, floor, table or cube geom"
    );
    let capsule = &body(&c, "upper").geoms[0];
    assert_eq!(
        capsule.shape,
        GeomShape::Capsule {
            radius: 0.05,
            half_length: 0.5
        }
    );
    assert!((capsule.pose.translation.vector - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
    // fromto: z runs from the second point to the first.
    assert!((capsule.pose.rotation * Vector3::z() + Vector3::x()).norm() < 1e-15);
    assert_eq!((capsule.contype, capsule.conaffinity), (1, 1));
}

#[test]
fn bodies_ride_on_their_frames_and_bodies_off_the_chain_are_held() {
    let (model, c) = collision(None);
    let frames: Vec<usize> = c.bodies.iter().map(|b| b.frame).collect();
    assert_eq!(
        frames,
        [0, 1, 1, 2, 3],
        "base, upper, plate, fore, the hand's finger"
    );
    let q = [0.4, -0.7, 1.1];
    let world = fk_frames(&model, &q).unwrap();
    // The finger is held at its XML pose (slide at its ref): 0.05 m along
    // the hand's x, so at the TCP minus 0.05 m along the hand's x.
    let finger = body(&c, "finger");
    let finger_world = world[finger.frame] * finger.offset;
    let tcp = smoothik::kinematics::fk(&model, &q).unwrap();
    let expected = tcp * smoothik::model::transform::translation(-0.05, 0.0, 0.0);
    assert!(pose_error(&finger_world, &expected) < 1e-14);
    // From the base body: the base's geoms ride on frame 0 at the identity.
    let (_, based) = collision(Some("base"));
    let base = body(&based, "base");
    assert_eq!(
        (base.frame, base.offset),
        (0, smoothik::Transform::identity())
    );
}

#[test]
fn mesh_files_are_found_with_meshdir_as_mujoco_finds_them() {
    let (_, c) = collision(None);
    let GeomShape::Mesh { name, file, scale } = &body(&c, "fore").geoms[0].shape else {
        panic!("a mesh");
    };
    assert_eq!(name, "cover", "the file's stem names an unnamed mesh");
    assert_eq!(
        file.as_deref(),
        Some(std::path::Path::new("parts/cover.obj"))
    );
    assert_eq!(*scale, [1.0; 3]);
    let with = |compiler: &str| {
        let xml = ROBOT.replace(r#"<compiler angle="radian" meshdir="parts"/>"#, compiler);
        let c = import(&xml, None, Some("tcp")).collision;
        let GeomShape::Mesh { file, .. } = &body(&c, "fore").geoms[0].shape else {
            panic!()
        };
        file.clone().unwrap()
    };
    let assetdir = with(r#"<compiler angle="radian" assetdir="assets"/>"#);
    assert_eq!(assetdir, std::path::Path::new("assets/cover.obj"));
    let both = with(r#"<compiler angle="radian" assetdir="assets" meshdir="/abs/meshes"/>"#);
    assert_eq!(
        both,
        std::path::Path::new("/abs/meshes/cover.obj"),
        "meshdir wins, absolute as is"
    );
    let strip =
        with(r#"<compiler angle="radian" strippath="true"/>"#.replace("cover.obj", "x").as_str());
    assert_eq!(strip, std::path::Path::new("cover.obj"));
}

#[test]
fn the_acm_is_mujocos_collision_filter() {
    let (_, c) = collision(None);
    let index = |n: &str| c.bodies.iter().position(|b| b.name == n).unwrap();
    let reason = |a: &str, b: &str| {
        let (a, b) = (index(a).min(index(b)), index(a).max(index(b)));
        c.allowed
            .iter()
            .find(|p| (p.a, p.b) == (a, b))
            .map(|p| p.reason)
    };
    assert_eq!(
        reason("upper", "plate"),
        Some(AllowReason::Welded),
        "no joint between them"
    );
    // As in MuJoCo, parent-child filtering skips bodies welded to the world.
    assert_eq!(reason("base", "upper"), None);
    assert_eq!(reason("base", "fore"), None, "two joints apart");
    assert_eq!(
        reason("plate", "fore"),
        Some(AllowReason::Adjacent),
        "fore's parent is in upper's weld group"
    );
    assert_eq!(reason("upper", "fore"), Some(AllowReason::Adjacent));
    assert_eq!(reason("upper", "finger"), Some(AllowReason::Excluded));
    assert_eq!(reason("fore", "finger"), None);
    let no_filter = ROBOT.replace(
        "<worldbody>",
        r#"<option><flag filterparent="disable"/></option><worldbody>"#,
    );
    let c2 = import(&no_filter, None, Some("tcp")).collision;
    assert!(c2.allowed.iter().all(|p| p.reason != AllowReason::Adjacent));
}

#[test]
fn the_collision_model_covers_every_geom_it_can() {
    let (model, c) = collision(None);
    let proxies = CollisionModel::from_mjcf(&model, &c).unwrap();
    // cover.obj does not exist: that geom is left out, the reader's error
    // naming the file is a warning, and the rest of the model stands.
    assert_eq!(proxies.skipped, ["fore_mesh (mesh)"]);
    assert_eq!(proxies.warnings.len(), 1, "{:?}", proxies.warnings);
    assert!(
        proxies.warnings[0].contains("cover.obj"),
        "{:?}",
        proxies.warnings
    );
    let cm = &proxies.model;
    assert_eq!(
        cm.link_names(),
        ["base", "upper", "plate", "fore", "finger"]
    );
    assert_eq!(cm.n_proxies(), 5);
    cm.check_fits(&model).unwrap();
    // The upper capsule's ends in the world follow joint 1.
    let q = [0.5, 0.0, 0.0];
    let world = fk_frames(&model, &q).unwrap();
    let upper = &cm.links()[1];
    let Proxy::Capsule { a, b, radius } = upper.proxies[0] else {
        panic!("a capsule")
    };
    assert_eq!(radius, 0.05);
    let ends = [
        world[upper.frame] * upper.offset * a,
        world[upper.frame] * upper.offset * b,
    ];
    let at = |x: f64| Point3::new(x * 0.5f64.cos(), x * 0.5f64.sin(), 0.3);
    assert!(
        ends.iter().any(|e| (e - at(1.0)).norm() < 1e-14)
            && ends.iter().any(|e| (e - at(0.0)).norm() < 1e-14)
    );
    let acm = cm.acm();
    assert!(
        cm.link_index("hand").is_err(),
        "the hand has no geometry, so no link"
    );
    assert_eq!(
        acm.get("upper", "finger").map(|p| p.reason),
        Some(Reason::User)
    );
    assert_eq!(
        acm.get("plate", "fore").map(|p| p.reason),
        Some(Reason::Adjacent)
    );
    assert!(
        !acm.is_disabled("base", "upper"),
        "welded to the world: checked, as in MuJoCo"
    );
    assert!(!acm.is_disabled("base", "fore"));
    assert_eq!(
        acm.get("upper", "plate").map(|p| p.reason),
        Some(Reason::Rigid)
    );
}
