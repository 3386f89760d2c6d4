//! A brute-force oracle for the exact narrow phase (`collision_exact.rs`):
//! triangle soups in the world, their least distance by every triangle
//! pair (vertex against triangle, edge against edge, and edge through
//! triangle for intersection), a soup against a solid box (a vertex inside,
//! or a triangle pair with the box's faces), and the meshes of a small
//! planar arm written as STL files with a URDF that names them.
#![allow(dead_code)]

use std::path::Path;

use nalgebra::{Point3, Rotation3, Translation3, Vector3};
use smoothik::collision::distance::segment::segment_segment;
use smoothik::collision::mesh::geometry::closest_on_triangle;
use smoothik::collision::mesh::TriMesh;

pub use crate::collision_mesh_common::box_mesh;
use smoothik::collision::mesh_hook::MeshOptions;
use smoothik::collision::urdf::collision_from_urdf;
use smoothik::collision::{Checker, CollisionModel, Scene, Shape};
use smoothik::kinematics::fk::fk_frames;
use smoothik::model::urdf::{import_urdf_links, LinkOptions, UrdfOptions};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::{Model, Transform};

use crate::collision_mesh_common::{blob_mesh, scratch_dir, write_binary_stl};

/// Triangles in the world frame (m).
pub type Soup = Vec<[Point3<f64>; 3]>;

/// `mesh` placed at `pose`.
pub fn placed(mesh: &TriMesh, pose: &Transform) -> Soup {
    mesh.corners().map(|t| t.map(|p| pose * p)).collect()
}

/// Whether the segment `p q` meets triangle `t` (Moller-Trumbore, both ends
/// included).
fn segment_hits(p: &Point3<f64>, q: &Point3<f64>, t: &[Point3<f64>; 3]) -> bool {
    let d = q - p;
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let h = d.cross(&e2);
    let a = e1.dot(&h);
    if a.abs() < 1e-15 {
        return false;
    }
    let f = 1.0 / a;
    let s = p - t[0];
    let u = f * s.dot(&h);
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let qv = s.cross(&e1);
    let v = f * d.dot(&qv);
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let w = f * e2.dot(&qv);
    (0.0..=1.0).contains(&w)
}

/// The least distance between two triangles (0 when they meet).
pub fn triangle_distance(a: &[Point3<f64>; 3], b: &[Point3<f64>; 3]) -> f64 {
    for k in 0..3 {
        let (p, q) = (a[k], a[(k + 1) % 3]);
        let (r, s) = (b[k], b[(k + 1) % 3]);
        if segment_hits(&p, &q, b) || segment_hits(&r, &s, a) {
            return 0.0;
        }
    }
    let mut best = f64::INFINITY;
    for p in a {
        best = best.min((closest_on_triangle(p, b) - p).norm());
    }
    for p in b {
        best = best.min((closest_on_triangle(p, a) - p).norm());
    }
    for i in 0..3 {
        for j in 0..3 {
            let (a0, a1) = (a[i], a[(i + 1) % 3]);
            let (b0, b1) = (b[j], b[(j + 1) % 3]);
            let (s, t) = segment_segment(&a0, &a1, &b0, &b1);
            let gap = (a0 + (a1 - a0) * s) - (b0 + (b1 - b0) * t);
            best = best.min(gap.norm());
        }
    }
    best
}

fn ball(t: &[Point3<f64>; 3]) -> (Point3<f64>, f64) {
    let c = Point3::from((t[0].coords + t[1].coords + t[2].coords) / 3.0);
    let r = t.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    (c, r)
}

/// The least distance between two soups (0 when they meet), every
/// triangle pair (pruned only by the triangles' bounding balls).
pub fn soup_distance(a: &Soup, b: &Soup) -> f64 {
    let balls_b: Vec<_> = b.iter().map(ball).collect();
    let mut best = f64::INFINITY;
    for ta in a {
        let (ca, ra) = ball(ta);
        for (tb, (cb, rb)) in b.iter().zip(&balls_b) {
            if (ca - cb).norm() - ra - rb >= best {
                continue;
            }
            best = best.min(triangle_distance(ta, tb));
            if best == 0.0 {
                return 0.0;
            }
        }
    }
    best
}

/// The least distance between a soup and the solid box of `size` at
/// `pose` (0 when a vertex lies inside or a triangle crosses a face).
pub fn soup_box_distance(a: &Soup, size: [f64; 3], pose: &Transform) -> f64 {
    let h = Vector3::from(size) * 0.5;
    let inside = |p: &Point3<f64>| {
        let l = pose.inverse_transform_point(p);
        l.x.abs() <= h.x && l.y.abs() <= h.y && l.z.abs() <= h.z
    };
    if a.iter().flatten().any(inside) {
        return 0.0;
    }
    soup_distance(a, &placed(&box_mesh(size), pose))
}

/// The links: name, parent joint origin along x in the parent (m), mesh
/// origin along x in the link (m).
pub const LINKS: [(&str, f64, f64); 4] = [
    ("base", 0.0, -0.1),
    ("l1", 0.0, 0.15),
    ("l2", 0.3, 0.06),
    ("l3", 0.12, 0.15),
];

/// An arm in the plane z = 0: revolute joints about z, the meshes
/// `meshes[k]` of link `k` (files `DIR/k.stl`) at their origins.
pub struct Arm {
    pub model: Model,
    pub collision: CollisionModel,
    pub meshes: Vec<TriMesh>,
    /// Per link: the mesh's pose in the link frame.
    pub origins: Vec<Transform>,
}

pub fn urdf(dir: &Path, origins: &[(f64, f64, f64)], joints: &[f64]) -> String {
    let mut xml = String::from("<robot name=\"exact3r\">\n");
    for (k, (name, _, _)) in LINKS.iter().enumerate() {
        let (x, y, z) = origins[k];
        xml += &format!(
            "<link name=\"{name}\"><collision><origin xyz=\"{x} {y} {z}\"/><geometry>\
             <mesh filename=\"{}\"/></geometry></collision></link>\n",
            dir.join(format!("{k}.stl")).display()
        );
    }
    xml += "<link name=\"tool\"/>\n";
    for k in 1..LINKS.len() {
        let (parent, child, at) = (LINKS[k - 1].0, LINKS[k].0, joints[k]);
        xml += &format!(
            "<joint name=\"j{k}\" type=\"revolute\"><parent link=\"{parent}\"/>\
             <child link=\"{child}\"/><origin xyz=\"{at} 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-3\" upper=\"3\"/></joint>\n"
        );
    }
    xml += "<joint name=\"jt\" type=\"fixed\"><parent link=\"l3\"/><child link=\"tool\"/>\
            <origin xyz=\"0.3 0 0\"/></joint>\n</robot>";
    xml
}

pub fn arm(
    tag: &str,
    meshes: Vec<TriMesh>,
    origins: &[(f64, f64, f64)],
    joints: &[f64],
    count: usize,
) -> Arm {
    let dir = scratch_dir(&format!("exact-{tag}"));
    for (k, m) in meshes.iter().enumerate() {
        write_binary_stl(m, &dir.join(format!("{k}.stl")));
    }
    let xml = urdf(&dir, origins, joints);
    let options = UrdfOptions::links(Some("base"), Some("tool"));
    let links = import_urdf_links(&xml, &options, &LinkOptions::default()).unwrap();
    let meshes_opt = MeshOptions {
        count,
        ..MeshOptions::default()
    };
    let collision = collision_from_urdf(&links, &meshes_opt, &mut Vec::new())
        .unwrap()
        .unwrap();
    assert!(
        collision.has_exact(),
        "meshes were read: exact geometry kept"
    );
    let origins = origins
        .iter()
        .map(|&(x, y, z)| Transform::translation(x, y, z))
        .collect();
    Arm {
        model: links.import.model.clone(),
        collision,
        meshes,
        origins,
    }
}

/// A star-shaped blob stretched along x (half-lengths `a`, `b`, `c`), wobbled.
pub fn blob(a: f64, b: f64, c: f64, phase: f64) -> TriMesh {
    blob_mesh(1, move |d: &Vector3<f64>| {
        let e = 1.0 / ((d.x / a).powi(2) + (d.y / b).powi(2) + (d.z / c).powi(2)).sqrt();
        e * (1.0 + 0.15 * (5.0 * d.x + 3.0 * d.y + phase).sin())
    })
}

pub fn blob_arm() -> Arm {
    let meshes = vec![
        box_mesh([0.08, 0.08, 0.08]),
        blob(0.13, 0.03, 0.03, 0.0),
        blob(0.06, 0.03, 0.04, 1.0),
        blob(0.14, 0.035, 0.03, 2.0),
    ];
    let origins: Vec<_> = LINKS.iter().map(|l| (l.2, 0.0, 0.0)).collect();
    let joints: Vec<f64> = LINKS.iter().map(|l| l.1).collect();
    arm("blobs", meshes, &origins, &joints, 8)
}

/// Random boxes around the arm, in its plane.
pub fn random_scene(seed: u64, n: usize) -> (Scene, Vec<([f64; 3], Transform)>) {
    let mut rng = SplitMix64::new(seed);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let mut scene = Scene::new();
    let mut boxes = Vec::new();
    for i in 0..n {
        let size = [u(0.03, 0.12), u(0.03, 0.12), u(0.03, 0.1)];
        let (a, r) = (u(-3.1, 3.1), u(0.2, 0.6));
        let pose = Transform::from_parts(
            Translation3::new(r * a.cos(), r * a.sin(), u(-0.04, 0.04)),
            Rotation3::from_axis_angle(&Vector3::z_axis(), u(-3.0, 3.0)),
        );
        scene
            .add_shape(&format!("box{i}"), Shape::Box { size }, pose)
            .unwrap();
        boxes.push((size, pose));
    }
    (scene, boxes)
}

/// The meshes in the world at `q`, one soup per link.
pub fn soups(arm: &Arm, q: &[f64]) -> Vec<Soup> {
    let frames = fk_frames(&arm.model, q).unwrap();
    arm.collision
        .links()
        .iter()
        .map(|l| match LINKS.iter().position(|m| m.0 == l.name) {
            Some(k) => placed(
                &arm.meshes[k],
                &(frames[l.frame] * l.offset * arm.origins[k]),
            ),
            None => Soup::new(),
        })
        .collect()
}

/// The oracle's least distance over every checked pair at `q` (m).
pub fn oracle_distance(
    arm: &Arm,
    checker: &Checker,
    boxes: &[([f64; 3], Transform)],
    q: &[f64],
) -> f64 {
    let s = soups(arm, q);
    let c = &arm.collision;
    let mut best = f64::INFINITY;
    for (a, b) in checker.self_pair_names() {
        let (i, j) = (c.link_index(&a).unwrap(), c.link_index(&b).unwrap());
        best = best.min(soup_distance(&s[i], &s[j]));
    }
    for soup in &s {
        for (size, pose) in boxes {
            best = best.min(soup_box_distance(soup, *size, pose));
        }
    }
    best
}
