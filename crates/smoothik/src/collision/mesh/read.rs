//! Reading mesh files: STL (binary and ASCII), Wavefront OBJ and COLLADA
//! (DAE), through the `mesh-loader` crate (openrr's reader, made for robot
//! description meshes).
//!
//! What is read: the triangles of every mesh in the file, merged into one
//! [`TriMesh`] in the file's frame, in metres after scaling. COLLADA node
//! transforms and `<unit meter>` are applied by the reader, in the scenes it
//! places right (others are refused: [`super::dae_guard`]); `<up_axis>` is
//! not applied (a file that is not `Z_UP` gets a warning, since ROS tools
//! differ on it). OBJ material libraries are never opened: only the named file is read.
//! Vertices are stored as `f32` by the formats (STL) or the reader, so
//! coordinates carry a relative rounding of about `6e-8` (0.06 µm per metre).

use std::io::Read;
use std::path::Path;

use nalgebra::Point3;

use super::trimesh::TriMesh;
use crate::error::{Error, Result};

/// The largest mesh file read: 128 MiB (a binary STL of 2.8 million
/// triangles; robot collision meshes are a few hundred KiB).
pub const MAX_MESH_BYTES: u64 = 128 << 20;

/// The formats read, by file extension (case-insensitive).
pub const MESH_EXTENSIONS: &[&str] = &["stl", "obj", "dae"];

/// Reads the mesh file `path` and multiplies its vertices by `scale` (the URDF
/// `<mesh scale>`; `[1.0; 3]` for none). Caveats (a COLLADA `up_axis` other
/// than `Z_UP`) are appended to `warnings`.
///
/// Errors ([`Error::Mesh`], naming the file): a missing path, a path that is
/// not a regular file (or a link to one), a file larger than
/// [`MAX_MESH_BYTES`], an extension not in [`MESH_EXTENSIONS`], contents the
/// reader rejects, a COLLADA file with a document type definition, nested
/// deeper than 100 levels or with a scene the reader would misplace, a file without triangles, non-finite vertices, and
/// a zero or non-finite scale.
pub fn read_mesh(path: &Path, scale: [f64; 3], warnings: &mut Vec<String>) -> Result<TriMesh> {
    let what = path.display().to_string();
    let bytes = read_bounded(path)?;
    let format = Format::of(path)?;
    let parsed = format
        .parse(&bytes, path, warnings)
        .map_err(|reason| mesh_error(&what, reason))?;
    let (vertices, triangles) = merge(parsed);
    TriMesh::new(&what, vertices, triangles)?.scaled(&what, scale)
}

/// A mesh format this module reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Stl,
    Obj,
    Dae,
}

impl Format {
    /// The format of `path`, from its extension.
    fn of(path: &Path) -> Result<Format> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("stl") => Ok(Format::Stl),
            Some("obj") => Ok(Format::Obj),
            Some("dae") => Ok(Format::Dae),
            other => Err(mesh_error(
                &path.display().to_string(),
                format!(
                    "unknown mesh format (extension {:?}); the formats read are {}",
                    other.unwrap_or(""),
                    MESH_EXTENSIONS.join(", ")
                ),
            )),
        }
    }

    /// The meshes of `bytes`, or the reader's message.
    fn parse(
        self,
        bytes: &[u8],
        path: &Path,
        warnings: &mut Vec<String>,
    ) -> std::result::Result<Vec<mesh_loader::Mesh>, String> {
        let scene = match self {
            Format::Stl => mesh_loader::stl::from_slice(bytes),
            Format::Obj => mesh_loader::obj::from_slice(bytes, Some(path), refuse_other_files),
            Format::Dae => {
                check_collada(bytes, path, warnings)?;
                mesh_loader::collada::from_slice(bytes)
            }
        };
        scene
            .map(|s| s.meshes)
            .map_err(|e| format!("cannot parse as {self:?}: {e}"))
    }
}

/// The file reader handed to the OBJ parser for `mtllib` files: it reads
/// nothing (materials do not matter for geometry, and only the named file may
/// be opened).
fn refuse_other_files(_: &Path) -> std::io::Result<Vec<u8>> {
    Err(std::io::Error::other("material libraries are not read"))
}

/// Refuses COLLADA text with a DTD or deep nesting; warns on an `up_axis`
/// other than `Z_UP`.
fn check_collada(
    bytes: &[u8],
    path: &Path,
    warnings: &mut Vec<String>,
) -> std::result::Result<(), String> {
    let text = String::from_utf8_lossy(bytes);
    if text.contains("<!DOCTYPE") || text.contains("<!ENTITY") {
        return Err("a document type definition (<!DOCTYPE>, <!ENTITY>) is refused".into());
    }
    crate::model::urdf::check_xml_depth(&text).map_err(|e| e.to_string())?;
    super::dae_guard::check_scene(&text)?;
    for axis in ["X_UP", "Y_UP"] {
        if text.contains(&format!("<up_axis>{axis}</up_axis>")) {
            warnings.push(format!(
                "mesh {}: <up_axis>{axis}</up_axis> is not applied (the vertices are used as \
                 written, as for Z_UP)",
                path.display()
            ));
        }
    }
    Ok(())
}

/// All meshes' vertices and triangles in one list (indices offset by the
/// vertices before each mesh).
fn merge(meshes: Vec<mesh_loader::Mesh>) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for mesh in meshes {
        let offset = vertices.len() as u32;
        vertices.extend(
            mesh.vertices
                .iter()
                .map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))),
        );
        triangles.extend(
            mesh.faces
                .iter()
                .map(|f| f.map(|i| i.saturating_add(offset))),
        );
    }
    (vertices, triangles)
}

/// The bytes of the regular file `path`, at most [`MAX_MESH_BYTES`].
fn read_bounded(path: &Path) -> Result<Vec<u8>> {
    let what = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| {
        let reason = if e.kind() == std::io::ErrorKind::NotFound {
            "file not found".to_string()
        } else {
            format!("cannot read: {e}")
        };
        mesh_error(&what, reason)
    })?;
    if !meta.is_file() {
        return Err(mesh_error(
            &what,
            "not a regular file (only regular files are read)".into(),
        ));
    }
    let too_large = |size: u64| {
        mesh_error(
            &what,
            format!(
                "{size} bytes, more than the {} MiB (MAX_MESH_BYTES) a mesh file may have",
                MAX_MESH_BYTES >> 20
            ),
        )
    };
    if meta.len() > MAX_MESH_BYTES {
        return Err(too_large(meta.len()));
    }
    let file =
        std::fs::File::open(path).map_err(|e| mesh_error(&what, format!("cannot open: {e}")))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_MESH_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| mesh_error(&what, format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_MESH_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

fn mesh_error(path: &str, reason: String) -> Error {
    Error::Mesh {
        path: path.to_string(),
        reason,
    }
}
