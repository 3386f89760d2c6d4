//! URDF `<mesh>` collision elements through the mesh hook: a mesh file that
//! exists becomes fitted spheres that hold it (scale and `<origin>`
//! applied, `package://` found by walking up from the URDF's folder, the
//! padding kept); an unreadable one is an error naming the file and the
//! link; a missing one gets the stated fallback with a warning.

mod collision_mesh_common;

use collision_mesh_common::{box_mesh, scratch_dir, write_binary_stl};
use nalgebra::{Point3, Vector3};
use smoothik::collision::mesh_hook::MeshOptions;
use smoothik::collision::urdf::collision_from_urdf;
use smoothik::collision::{CollisionModel, Proxy};
use smoothik::model::urdf::{import_urdf_links, LinkOptions, UrdfOptions};
use smoothik::Error;

/// A two-link arm whose second link's collision is `mesh` scaled by
/// (2, 1, 1) and placed at `xyz="0 0 0.2"`, `rpy="0 0 pi/2"`.
fn urdf(mesh: &str) -> String {
    format!(
        r#"<robot name="meshy">
  <link name="base"/>
  <link name="arm">
    <collision><origin xyz="0 0 0.2" rpy="0 0 1.5707963267948966"/>
      <geometry><mesh filename="{mesh}" scale="2 1 1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
</robot>"#
    )
}

fn collision(xml: &str, meshes: &MeshOptions) -> (smoothik::Result<CollisionModel>, Vec<String>) {
    let options = UrdfOptions::links(Some("base"), Some("arm"));
    let links = import_urdf_links(xml, &options, &LinkOptions::default()).unwrap();
    let mut warnings = Vec::new();
    let model = collision_from_urdf(&links, meshes, &mut warnings).map(|m| m.unwrap());
    (model, warnings)
}

fn holds(proxies: &[Proxy], p: &Point3<f64>) -> bool {
    proxies.iter().any(|s| {
        let (a, b) = s.ends();
        let ab = b - a;
        let t = if ab.norm_squared() > 0.0 {
            ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (a + ab * t)).norm() <= s.radius()
    })
}

#[test]
fn a_mesh_becomes_spheres_that_hold_it_in_the_link_frame() {
    let root = scratch_dir("mesh-urdf");
    let pkg = root.join("meshy_description");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    let mesh = box_mesh([0.1, 0.06, 0.3]);
    write_binary_stl(&mesh, &pkg.join("meshes").join("arm.stl"));
    let xml = urdf("package://meshy_description/meshes/arm.stl");
    let meshes = MeshOptions {
        count: 6,
        padding: 0.01,
        base_dir: Some(pkg.join("urdf")),
        ..MeshOptions::default()
    };
    let (model, warnings) = collision(&xml, &meshes);
    let model = model.unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let arm = &model.links()[model.link_index("arm").unwrap()];
    assert!(!arm.proxies.is_empty() && arm.proxies.len() <= 6);
    // Every box corner, scaled (2, 1, 1), turned by pi/2
    // about z and lifted 0.2, pushed 9.9 mm outward, lies in the spheres.
    for v in mesh.vertices() {
        let scaled = Vector3::new(2.0 * v.x, v.y, v.z);
        for push in [Vector3::zeros(), scaled.normalize() * 0.0099] {
            let s = scaled + push;
            let placed = Point3::new(-s.y, s.x, s.z + 0.2);
            assert!(holds(&arm.proxies, &placed), "{placed} outside");
        }
    }
}

#[test]
fn an_unreadable_mesh_is_an_error_naming_file_and_link() {
    let dir = scratch_dir("mesh-urdf-bad");
    std::fs::write(dir.join("broken.stl"), b"solid x\n facet normal 0 0 0\n").unwrap();
    let meshes = MeshOptions {
        base_dir: Some(dir.clone()),
        ..MeshOptions::default()
    };
    let (model, _) = collision(&urdf("broken.stl"), &meshes);
    match model {
        Err(Error::Mesh { path, reason }) => {
            assert!(path.ends_with("broken.stl"), "{path}");
            assert!(reason.contains("\"arm\""), "{reason}");
        }
        other => panic!("expected Error::Mesh, got {other:?}"),
    }
}

#[test]
fn a_missing_mesh_gets_the_stated_fallback_with_a_warning() {
    let dir = scratch_dir("mesh-urdf-missing");
    let meshes = MeshOptions {
        base_dir: Some(dir),
        ..MeshOptions::default()
    };
    let (model, warnings) = collision(&urdf("nowhere.stl"), &meshes);
    let model = model.unwrap();
    let arm = &model.links()[model.link_index("arm").unwrap()];
    assert!(!arm.proxies.is_empty());
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("nowhere.stl") && w.contains("instead")),
        "{warnings:?}"
    );
}
