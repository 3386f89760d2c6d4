//! A brute-force oracle for the exact narrow phase (`collision_exact.rs`):
//! triangle soups in the world, their least distance by every triangle
//! pair (vertex against triangle, edge against edge, and edge through
//! triangle for intersection), a soup against a solid box (a vertex inside,
//! or a triangle pair with the box's faces), and the meshes of a small
//! planar arm written as STL files with a URDF that names them.
#![allow(dead_code)]

use nalgebra::{Point3, Vector3};
use smoothik::collision::distance::segment::segment_segment;
use smoothik::collision::mesh::geometry::closest_on_triangle;
use smoothik::collision::mesh::TriMesh;
use smoothik::Transform;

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

/// The box `[-s/2, s/2]^3` (sides `size`) as 12 outward triangles.
pub fn box_mesh(size: [f64; 3]) -> TriMesh {
    let h = Vector3::from(size) * 0.5;
    let v: Vec<Point3<f64>> = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    TriMesh::new("box", v, t).unwrap()
}
