//! Where a URDF `<mesh filename>` lies on disk: the rules of the viewer
//! (`python/smoothik/viewer/meshes.py`), so that the collision proxies are
//! fitted to the files the viewer draws. The first candidate that is a
//! regular file wins:
//!
//! - `package://PKG/REST`: `D/PKG/REST`, then `D/REST`, for each package
//!   folder `D` given in order; then, walking up from the URDF's folder
//!   through its parents, `A/REST` for a folder `A` named `PKG`, and
//!   `A/PKG/REST`;
//! - `file://ABS`: the absolute path `ABS`;
//! - anything else: relative to the URDF's folder (an absolute path as given).

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Most candidate paths an error message lists.
const LISTED_CANDIDATES: usize = 6;

/// The file the URDF `filename` names, for a URDF in folder `urdf_dir` and
/// the package folders `package_dirs` (rules in the [module doc](self)).
///
/// Errors: [`Error::Mesh`] naming `filename` and the first candidates tried
/// when none is a regular file.
pub fn resolve_mesh_path(
    filename: &str,
    urdf_dir: &Path,
    package_dirs: &[PathBuf],
) -> Result<PathBuf> {
    let tried = candidates(filename, urdf_dir, package_dirs);
    if let Some(found) = tried.iter().find(|p| p.is_file()) {
        return Ok(found.clone());
    }
    let mut listed: Vec<String> = tried
        .iter()
        .take(LISTED_CANDIDATES)
        .map(|p| p.display().to_string())
        .collect();
    if tried.len() > LISTED_CANDIDATES {
        listed.push(format!("... and {} more", tried.len() - LISTED_CANDIDATES));
    }
    let hint = if filename.starts_with("package://") && package_dirs.is_empty() {
        " (pass the folder that holds the package as a package folder)"
    } else {
        ""
    };
    Err(Error::Mesh {
        path: filename.to_string(),
        reason: format!("file not found; tried {}{hint}", listed.join(", ")),
    })
}

/// Every path `filename` may name, in the order they are tried.
pub fn candidates(filename: &str, urdf_dir: &Path, package_dirs: &[PathBuf]) -> Vec<PathBuf> {
    if let Some(uri) = filename.strip_prefix("package://") {
        let (package, rest) = uri.split_once('/').unwrap_or((uri, ""));
        let mut out = Vec::new();
        for d in package_dirs {
            out.push(d.join(package).join(rest));
            out.push(d.join(rest));
        }
        let start = absolute(urdf_dir);
        for above in start.ancestors() {
            if above.file_name().is_some_and(|n| n == package) {
                out.push(above.join(rest));
            }
            out.push(above.join(package).join(rest));
        }
        return out;
    }
    if let Some(abs) = filename.strip_prefix("file://") {
        return vec![PathBuf::from(abs)];
    }
    let path = Path::new(filename);
    vec![if path.is_absolute() {
        path.to_path_buf()
    } else {
        urdf_dir.join(path)
    }]
}

/// `dir` made absolute (resolved when it exists, else joined to the current
/// folder), so that walking up its parents reaches the file system's root.
fn absolute(dir: &Path) -> PathBuf {
    dir.canonicalize().unwrap_or_else(|_| {
        std::env::current_dir()
            .map(|cwd| cwd.join(dir))
            .unwrap_or_else(|_| dir.to_path_buf())
    })
}
