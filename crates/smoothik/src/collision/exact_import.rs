//! Exact geometry while importing (URDF, MJCF): [`ExactParts`] gathers each
//! link's collision elements as they are, beside the proxies that cover
//! them, and hands them to the [`CollisionModel`] at the end.
//!
//! A link keeps exact geometry only when every one of its collision
//! elements has an exact form (meshes that were read, spheres, capsules,
//! boxes, cylinders): a mesh replaced by the segment fallback, or an
//! ellipsoid, leaves the whole link to its proxies. The model keeps exact
//! geometry only when some element is covered loosely (a mesh, a box or a
//! cylinder): a model of spheres and capsules only is exact already.

use std::path::Path;
use std::sync::Arc;

use super::exact::ExactGeometry;
use super::mesh_hook;
use super::model::CollisionModel;
use super::shape::Shape;
use crate::error::Result;
use crate::model::Transform;

/// Per link: its exact parts so far, or `None` once one element has no
/// exact form.
#[derive(Debug, Clone)]
pub struct ExactParts {
    links: Vec<Option<ExactGeometry>>,
    loose: bool,
}

impl ExactParts {
    /// No parts yet for `n_links` links.
    pub fn new(n_links: usize) -> ExactParts {
        ExactParts {
            links: vec![Some(ExactGeometry::new()); n_links],
            loose: false,
        }
    }

    /// Link `link` has the primitive `shape` at `pose` (link frame).
    pub fn shape(&mut self, link: usize, pose: &Transform, shape: &Shape) {
        self.loose |= matches!(shape, Shape::Box { .. } | Shape::Cylinder { .. });
        if let Some(g) = &mut self.links[link] {
            g.push_shape(*pose, shape);
        }
    }

    /// Link `link` has the mesh file `path` (scaled by `scale`) at `pose`:
    /// read once per process ([`mesh_hook::mesh_geometry`]). Call it after
    /// the mesh's cover was fitted (which read the file without error).
    ///
    /// Errors: the reader's, for a file that cannot be read.
    pub fn mesh(
        &mut self,
        link: usize,
        pose: &Transform,
        path: &Path,
        scale: [f64; 3],
        name: &str,
    ) -> Result<()> {
        self.loose = true;
        if self.links[link].is_some() {
            // The cover's reading already reported the file's caveats.
            let (shape, triangles) = mesh_hook::mesh_geometry(path, scale, name, &mut Vec::new())?;
            if let Some(g) = &mut self.links[link] {
                g.push_shared(*pose, shape, triangles);
            }
        }
        Ok(())
    }

    /// Link `link` has an element without exact form: it keeps its proxies only.
    pub fn inexact(&mut self, link: usize) {
        self.links[link] = None;
    }

    /// `model` with the gathered geometry on its links (links in the same
    /// order), when some element is covered loosely; `model` as it is
    /// otherwise.
    pub fn apply(self, model: CollisionModel) -> Result<CollisionModel> {
        if !self.loose {
            return Ok(model);
        }
        let mut out = model;
        for (i, g) in self.links.into_iter().enumerate() {
            if let Some(g) = g.filter(|g| !g.is_empty()) {
                let name = out.links()[i].name.clone();
                out = out.with_exact(&name, Some(Arc::new(g)))?;
            }
        }
        Ok(out)
    }
}
