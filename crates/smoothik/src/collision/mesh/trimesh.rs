//! A triangle mesh in one frame: vertices and index triples.

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};

/// A triangle soup with shared vertices, in the frame of the file it was read
/// from (after scaling), in metres.
///
/// Invariants (checked by [`TriMesh::new`]): every vertex is finite, every
/// index is below `vertices.len()`, and there is at least one triangle.
/// Degenerate (zero-area) triangles are kept: their vertices are still
/// surface points that a cover must contain.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh from its vertices \[m\] and triangles (indices into `vertices`);
    /// `what` names the source in errors ([`Error::Mesh`]).
    pub fn new(what: &str, vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self> {
        let fail = |reason: String| Error::Mesh {
            path: what.to_string(),
            reason,
        };
        if triangles.is_empty() {
            return Err(fail("the mesh has no triangle".into()));
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(fail(format!(
                "vertex {i} is not finite: {:?}",
                vertices[i].coords.as_slice()
            )));
        }
        let n = vertices.len();
        if let Some(t) = triangles
            .iter()
            .position(|t| t.iter().any(|&i| i as usize >= n))
        {
            return Err(fail(format!(
                "triangle {t} has indices {:?}, but the mesh has {n} vertices",
                triangles[t]
            )));
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }

    /// The vertices \[m\], in the mesh frame.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The triangles, as indices into [`TriMesh::vertices`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The corners of triangle `i` \[m\].
    pub fn triangle(&self, i: usize) -> [Point3<f64>; 3] {
        self.triangles[i].map(|v| self.vertices[v as usize])
    }

    /// Every triangle's corners, in order.
    pub fn corners(&self) -> impl Iterator<Item = [Point3<f64>; 3]> + '_ {
        (0..self.triangles.len()).map(|i| self.triangle(i))
    }

    /// The mesh with every vertex multiplied component-wise by `scale` (the
    /// URDF `<mesh scale="x y z">`). A negative factor mirrors the mesh, and
    /// then (for an odd number of negative factors) the triangles' winding is
    /// reversed so that outward normals stay outward. A zero or non-finite
    /// factor is an [`Error::Mesh`] naming `what`.
    pub fn scaled(mut self, what: &str, scale: [f64; 3]) -> Result<Self> {
        if scale.iter().any(|s| !s.is_finite() || *s == 0.0) {
            return Err(Error::Mesh {
                path: what.to_string(),
                reason: format!("scale {scale:?} must be finite and non-zero"),
            });
        }
        let s = Vector3::from(scale);
        for v in &mut self.vertices {
            v.coords.component_mul_assign(&s);
        }
        if scale.iter().filter(|s| **s < 0.0).count() % 2 == 1 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
        Ok(self)
    }

    /// The axis-aligned bounding box `(min, max)` of the vertices \[m\].
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        let used = self
            .triangles
            .iter()
            .flatten()
            .map(|&i| self.vertices[i as usize]);
        let first = self.vertices[self.triangles[0][0] as usize];
        used.fold((first, first), |(lo, hi), v| (lo.inf(&v), hi.sup(&v)))
    }

    /// The length of the bounding box's diagonal \[m\] (0 for a single point).
    pub fn diagonal(&self) -> f64 {
        let (lo, hi) = self.bounds();
        (hi - lo).norm()
    }

    /// The total area of the triangles \[m²\].
    pub fn area(&self) -> f64 {
        self.corners()
            .map(|[a, b, c]| 0.5 * (b - a).cross(&(c - a)).norm())
            .sum()
    }
}
