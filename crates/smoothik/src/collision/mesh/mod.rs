//! Collision meshes: reading them, and covering them with spheres or
//! capsules that provably hold the whole surface.
//!
//! - [`read`]: STL (binary and ASCII), OBJ and COLLADA files as a
//!   [`TriMesh`], bounded in size, with the URDF `<mesh scale>`.
//! - [`resolve`]: `package://`, `file://` and relative `filename`s of a
//!   URDF, found as the viewer finds them.
//! - [`fit`]: the conservative fitter ([`fit_cover`]): at most `k` pieces
//!   whose union holds every point within a stated margin of the surface,
//!   proven per triangle ([`cover`]), made tight by clustering dense surface
//!   samples ([`sample`], [`cluster`], [`capsule`]).
//! - [`geometry`]: point-triangle distance, winding numbers, depth.
//!
//! Frames and units: everything is in the mesh file's own frame, in metres
//! after scaling; placing a cover on a link (the URDF `<collision><origin>`)
//! is the caller's.

pub mod capsule;
pub mod cluster;
pub mod cover;
pub mod dae_guard;
pub mod fit;
pub mod geometry;
pub mod read;
pub mod resolve;
pub mod sample;
pub mod trimesh;

use std::path::Path;

pub use cover::{Core, Piece};
pub use fit::{fit_cover, FitOptions, MeshCover, PieceKind};
pub use read::{read_mesh, MAX_MESH_BYTES};
pub use resolve::resolve_mesh_path;
pub use trimesh::TriMesh;

use crate::error::Result;

/// Reads the mesh file `path`, scales it by `scale` and covers it
/// ([`read_mesh`] then [`fit_cover`]); warnings of the reader are appended
/// to `warnings`.
pub fn fit_mesh_file(
    path: &Path,
    scale: [f64; 3],
    options: &FitOptions,
    warnings: &mut Vec<String>,
) -> Result<MeshCover> {
    let mesh = read_mesh(path, scale, warnings)?;
    fit_cover(&mesh, options)
}
