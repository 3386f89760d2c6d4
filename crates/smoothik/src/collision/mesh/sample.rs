//! Dense samples of a mesh surface on a regular barycentric grid.
//!
//! Each triangle with longest edge `L` is cut into `n²` copies of itself
//! scaled by `1/n`, `n = ceil(L / spacing)` (at least 1), and the corners of
//! those copies are the samples: the triangle's own corners among them. Every
//! point of a triangle lies in one of the copies, whose longest edge is
//! `L / n <= spacing`, and every point of a triangle with longest edge `l`
//! lies within `l / √3` of one of its corners (the farthest point from all
//! three corners is the circumcentre of an acute triangle, `R = l / (2 sin C)
//! <= l / √3` for the largest angle `C >= 60°`, or lies on an edge of an
//! obtuse one, within `l / 2`). So **every point of the surface lies within
//! `spacing / √3` of a sample** ([`covering_radius`]).

use nalgebra::Point3;

use super::trimesh::TriMesh;
use crate::error::{Error, Result};

/// The most samples drawn for one mesh (bounds memory and time: 24 bytes
/// each, 96 MiB in all).
pub const MAX_SAMPLES: usize = 4_000_000;

/// Every surface point lies within this distance of a sample drawn at
/// `spacing` \[m\] (see the [module doc](self)).
pub fn covering_radius(spacing: f64) -> f64 {
    spacing / 3f64.sqrt()
}

/// The grid divisions of a triangle with longest edge `longest` \[m\].
fn divisions(longest: f64, spacing: f64) -> usize {
    ((longest / spacing).ceil() as usize).max(1)
}

/// Surface samples and the triangle each was drawn on.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    /// The points \[m\], in the mesh frame.
    pub points: Vec<Point3<f64>>,
    /// For each point, the index of its triangle in [`TriMesh::triangles`].
    pub triangles: Vec<u32>,
}

/// The samples of the whole surface at `spacing` \[m\] (rules in the
/// [module doc](self)); points shared by neighbouring triangles appear once
/// per triangle.
///
/// Errors: [`Error::ParameterOutOfRange`] for a spacing that is not finite
/// and > 0, or that would draw more than [`MAX_SAMPLES`] points.
pub fn surface_samples(mesh: &TriMesh, spacing: f64) -> Result<Samples> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(spacing_error(spacing, "must be finite and > 0".into()));
    }
    let mut count = 0usize;
    for t in mesh.corners() {
        let n = divisions(longest_edge(&t), spacing);
        count = count.saturating_add((n + 1) * (n + 2) / 2);
    }
    if count > MAX_SAMPLES {
        return Err(spacing_error(
            spacing,
            format!(
                "would draw {count} samples, more than {MAX_SAMPLES} (MAX_SAMPLES): use a larger \
                 spacing"
            ),
        ));
    }
    let mut out = Samples {
        points: Vec::with_capacity(count),
        triangles: Vec::with_capacity(count),
    };
    for (i, t) in mesh.corners().enumerate() {
        triangle_grid(&t, divisions(longest_edge(&t), spacing), &mut out.points);
        out.triangles.resize(out.points.len(), i as u32);
    }
    Ok(out)
}

/// The samples with at most one kept per cube of side `cell` \[m\] (the first
/// in order, so the result is deterministic). Every sample dropped lies
/// within `√3 cell` of one kept, so every surface point lies within
/// `spacing / √3 + √3 cell` of a kept sample. Grids of long thin triangles
/// draw far more points than their area needs; this evens them out.
pub fn thinned(samples: Samples, cell: f64) -> Samples {
    let mut seen = std::collections::HashSet::new();
    let mut out = Samples::default();
    for (p, t) in samples.points.into_iter().zip(samples.triangles) {
        let key = (
            (p.x / cell).floor() as i64,
            (p.y / cell).floor() as i64,
            (p.z / cell).floor() as i64,
        );
        if seen.insert(key) {
            out.points.push(p);
            out.triangles.push(t);
        }
    }
    out
}

/// The grid points `a + (i/n)(b - a) + (j/n)(c - a)`, `i + j <= n`, of
/// triangle `[a, b, c]`, appended to `out`.
pub fn triangle_grid([a, b, c]: &[Point3<f64>; 3], n: usize, out: &mut Vec<Point3<f64>>) {
    let (ab, ac) = (b - a, c - a);
    let inv = 1.0 / n as f64;
    for i in 0..=n {
        for j in 0..=(n - i) {
            out.push(a + ab * (i as f64 * inv) + ac * (j as f64 * inv));
        }
    }
}

/// The longest edge of triangle `t` \[m\].
pub fn longest_edge([a, b, c]: &[Point3<f64>; 3]) -> f64 {
    (b - a).norm().max((c - b).norm()).max((a - c).norm())
}

fn spacing_error(value: f64, reason: String) -> Error {
    Error::ParameterOutOfRange {
        name: "spacing".into(),
        value,
        reason,
    }
}
