//! Point queries on a triangle mesh: the closest point of a triangle, the
//! unsigned distance to the surface, the generalised winding number, and the
//! depth of a point inside the mesh.

use nalgebra::{Point3, Vector3};

use super::trimesh::TriMesh;

/// The point of triangle `[a, b, c]` closest to `p` (Ericson, *Real-Time
/// Collision Detection*, 5.1.5); exact for degenerate triangles too.
pub fn closest_on_triangle(p: &Point3<f64>, [a, b, c]: &[Point3<f64>; 3]) -> Point3<f64> {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() < f64::MIN_POSITIVE {
        // Collinear corners that the edge regions above missed: nearest corner.
        return *[a, b, c]
            .into_iter()
            .min_by(|x, y| (p - *x).norm_squared().total_cmp(&(p - *y).norm_squared()))
            .expect("three corners");
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

/// The distance from `p` to the mesh surface \[m\].
pub fn surface_distance(mesh: &TriMesh, p: &Point3<f64>) -> f64 {
    mesh.corners()
        .map(|t| (p - closest_on_triangle(p, &t)).norm_squared())
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// The generalised winding number of the mesh around `p` (Jacobson et al.,
/// 2013): the sum of the triangles' signed solid angles over 4π. About 1
/// inside a closed, outward-wound mesh, 0 outside, and a smooth blend for
/// meshes with holes.
pub fn winding_number(mesh: &TriMesh, p: &Point3<f64>) -> f64 {
    let total: f64 = mesh.corners().map(|t| solid_angle(p, &t)).sum();
    total / (4.0 * std::f64::consts::PI)
}

/// The signed solid angle of triangle `[a, b, c]` seen from `p` (van
/// Oosterom and Strackee, 1983) \[sr\].
fn solid_angle(p: &Point3<f64>, [a, b, c]: &[Point3<f64>; 3]) -> f64 {
    let (x, y, z): (Vector3<f64>, Vector3<f64>, Vector3<f64>) = (a - p, b - p, c - p);
    let (lx, ly, lz) = (x.norm(), y.norm(), z.norm());
    let numerator = x.dot(&y.cross(&z));
    let denominator = lx * ly * lz + x.dot(&y) * lz + x.dot(&z) * ly + y.dot(&z) * lx;
    2.0 * numerator.atan2(denominator)
}

/// How deep `p` lies inside the mesh \[m\]: its distance to the surface when
/// the winding number says inside (above 1/2), else 0. For a closed mesh,
/// the ball of this radius about `p` lies inside the mesh's solid.
pub fn depth(mesh: &TriMesh, p: &Point3<f64>) -> f64 {
    if winding_number(mesh, p) > 0.5 {
        surface_distance(mesh, p)
    } else {
        0.0
    }
}
