//! The one place where collision meshes become proxies.
//!
//! [`mesh_proxies`] takes a mesh file, the link it belongs to and the
//! options, and returns the spheres that cover it: the mesh is read by
//! [`super::mesh::read_mesh`] and covered by the conservative fitter
//! ([`super::mesh::fit_cover`]: every point within `padding` of the mesh
//! surface lies in the spheres, proven per triangle). A mesh file that is
//! missing gets the stated fallback of [`MeshOptions`] with a warning from
//! the URDF reader (never a silent empty proxy); one that exists but cannot
//! be read is an [`Error::Mesh`].

use std::path::{Path, PathBuf};

use parry3d_f64::shape::SharedShape;

use super::exact::shared_mesh;
use super::mesh::{fit_mesh_file, read_mesh, resolve, FitOptions};
use super::shape::Proxy;
use crate::error::{Error, Result};

/// How meshes are covered and found.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOptions {
    /// Proxies per mesh (`k` of the fitter).
    pub count: usize,
    /// Padding (m) added around the mesh surface: no point of the mesh may
    /// lie outside the union of the proxies shrunk by it.
    pub padding: f64,
    /// `package://NAME/...` resolves to `DIR/...` for each `(NAME, DIR)`.
    pub packages: Vec<(String, PathBuf)>,
    /// Relative mesh paths resolve against this folder (the URDF's own,
    /// when read from a file).
    pub base_dir: Option<PathBuf>,
    /// The fallback while no mesh is read: a capsule of this radius (m)
    /// along the link's segment (from its origin to its child links'
    /// origins), or a sphere of it at the origin for a link without
    /// children. It is a guess, not a cover: the warning says so.
    pub fallback_radius: f64,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            count: 8,
            padding: 0.0,
            packages: Vec::new(),
            base_dir: None,
            fallback_radius: 0.05,
        }
    }
}

/// The proxies covering the mesh at `path` (scaled by `scale` per axis) of
/// link `link`, in the mesh's frame: at most [`MeshOptions::count`] spheres
/// whose union holds every point within [`MeshOptions::padding`] of the
/// surface. Fitted covers are kept per process (keyed by the file's path,
/// length and modification time, the scale and the options), so a URDF
/// imported again is not fitted again. `Ok(None)` is never returned by this build (it is the answer of
/// a build without a mesh reader, which the caller falls back from).
///
/// Errors: [`Error::Mesh`] naming the file and the link for a mesh that
/// cannot be read; [`Error::ParameterOutOfRange`] for a count outside
/// `1..=1024` or a padding that is negative or not finite.
pub fn mesh_proxies(
    path: &Path,
    scale: [f64; 3],
    link: &str,
    options: &MeshOptions,
    warnings: &mut Vec<String>,
) -> Result<Option<Vec<Proxy>>> {
    let fit = FitOptions {
        count: options.count,
        margin: options.padding,
        ..FitOptions::default()
    };
    let key = cache_key(path, scale, options);
    if let Some(found) = key
        .as_ref()
        .and_then(|k| cache().lock().ok()?.get(k).cloned())
    {
        return Ok(Some(found));
    }
    let cover = fit_mesh_file(path, scale, &fit, warnings).map_err(|e| match e {
        Error::Mesh { path, reason } => Error::Mesh {
            path,
            reason: format!("{reason} (collision mesh of link {link:?})"),
        },
        other => other,
    })?;
    let proxies = cover.proxies();
    if let (Some(k), Ok(mut c)) = (key, cache().lock()) {
        if c.len() >= CACHE_ENTRIES {
            c.clear();
        }
        c.insert(k, proxies.clone());
    }
    Ok(Some(proxies))
}

/// The triangle mesh at `path` (scaled by `scale` per axis) as exact
/// geometry of link `link`, in the mesh's frame, with its number of
/// triangles: what the checker's narrow phase tests when the mesh's cover
/// ([`mesh_proxies`]) calls a pair colliding. Kept per process like the
/// covers (keyed by the file's path, length, modification time and the
/// scale), so every model imported from the file shares one mesh.
///
/// Errors: [`Error::Mesh`] naming the file and the link for a mesh that
/// cannot be read.
pub fn mesh_geometry(
    path: &Path,
    scale: [f64; 3],
    link: &str,
    warnings: &mut Vec<String>,
) -> Result<(SharedShape, usize)> {
    let key = cache_key(path, scale, &MeshOptions::default()).map(|k| (k.0, k.1, k.2, k.3));
    if let Some(found) = key
        .as_ref()
        .and_then(|k| mesh_cache().lock().ok()?.get(k).cloned())
    {
        return Ok(found);
    }
    let mesh = read_mesh(path, scale, warnings).map_err(|e| match e {
        Error::Mesh { path, reason } => Error::Mesh {
            path,
            reason: format!("{reason} (collision mesh of link {link:?})"),
        },
        other => other,
    })?;
    let found = (shared_mesh(&mesh), mesh.triangles().len());
    if let (Some(k), Ok(mut c)) = (key, mesh_cache().lock()) {
        if c.len() >= CACHE_ENTRIES {
            c.clear();
        }
        c.insert(k, found.clone());
    }
    Ok(found)
}

/// A read mesh: the canonical path, the file's length and modification
/// time, the scale's bits.
type MeshKey = (PathBuf, u64, Option<std::time::SystemTime>, [u64; 3]);

type MeshCache = std::sync::Mutex<std::collections::HashMap<MeshKey, (SharedShape, usize)>>;

fn mesh_cache() -> &'static MeshCache {
    static CACHE: std::sync::OnceLock<MeshCache> = std::sync::OnceLock::new();
    CACHE.get_or_init(Default::default)
}

/// Covers kept per process, so that importing a URDF again (or another
/// chain of it) does not fit its meshes again; emptied when full.
const CACHE_ENTRIES: usize = 4096;

/// A fitted mesh: the canonical path, the file's length and modification
/// time, the scale's and options' bits.
type CacheKey = (
    PathBuf,
    u64,
    Option<std::time::SystemTime>,
    [u64; 3],
    usize,
    u64,
);

fn cache() -> &'static std::sync::Mutex<std::collections::HashMap<CacheKey, Vec<Proxy>>> {
    static CACHE: std::sync::OnceLock<
        std::sync::Mutex<std::collections::HashMap<CacheKey, Vec<Proxy>>>,
    > = std::sync::OnceLock::new();
    CACHE.get_or_init(Default::default)
}

/// The cache key of a mesh file (`None` when the file cannot be inspected:
/// then it is fitted, and fails, as usual).
fn cache_key(path: &Path, scale: [f64; 3], options: &MeshOptions) -> Option<CacheKey> {
    let canonical = path.canonicalize().ok()?;
    let meta = std::fs::metadata(&canonical).ok()?;
    Some((
        canonical,
        meta.len(),
        meta.modified().ok(),
        scale.map(f64::to_bits),
        options.count,
        options.padding.to_bits(),
    ))
}

/// The file a URDF `<mesh filename>` names: `package://NAME/rest` through
/// [`MeshOptions::packages`] when `NAME` is given there, else as the viewer
/// finds it ([`super::mesh::resolve`]: walking up from
/// [`MeshOptions::base_dir`] to a folder named `NAME`, or one holding it);
/// `file://` and absolute paths as they are, relative paths against
/// [`MeshOptions::base_dir`].
///
/// Errors: [`Error::CollisionFile`] for a package neither given nor found.
pub fn resolve_mesh_path(filename: &str, options: &MeshOptions) -> Result<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, tail) = rest.split_once('/').unwrap_or((rest, ""));
        if let Some((_, dir)) = options.packages.iter().find(|(name, _)| name == package) {
            return Ok(dir.join(tail));
        }
        let base = options
            .base_dir
            .clone()
            .unwrap_or_else(|| PathBuf::from("."));
        return resolve::resolve_mesh_path(filename, &base, &[]).map_err(|_| {
            Error::CollisionFile {
                what: filename.to_string(),
                reason: format!(
                    "package {package:?} is not among the packages given, nor a folder above \
                     the URDF (pass packages={{\"{package}\": DIR}})"
                ),
            }
        });
    }
    let plain = filename.strip_prefix("file://").unwrap_or(filename);
    let path = Path::new(plain);
    Ok(match (&options.base_dir, path.is_absolute()) {
        (Some(dir), false) => dir.join(path),
        _ => path.to_path_buf(),
    })
}
