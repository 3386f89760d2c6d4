//! What the document importers (`Robot.from_urdf`, `Robot.from_mjcf`) share:
//! the `path_or_xml` argument and the warnings they report.

use std::ffi::CString;
use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyTypeError, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::PyString;

/// A `path_or_xml` argument.
pub enum Document {
    /// A str: the XML itself, or a path (the importer tells them apart).
    Text(String),
    /// An os.PathLike.
    Path(PathBuf),
}

impl Document {
    /// `path_or_xml` read as a [`Document`]; `TypeError` for anything but a
    /// str or an os.PathLike.
    pub fn extract(path_or_xml: &Bound<'_, PyAny>) -> PyResult<Document> {
        if let Ok(text) = path_or_xml.cast::<PyString>() {
            return Ok(Document::Text(text.extract()?));
        }
        path_or_xml.extract().map(Document::Path).map_err(|_| {
            PyTypeError::new_err(format!(
                "path_or_xml must be a str or an os.PathLike, got {}",
                path_or_xml
                    .get_type()
                    .name()
                    .map_or_else(|_| "?".into(), |n| n.to_string())
            ))
        })
    }

    /// Whether a text is XML rather than a path (its first non-blank
    /// character, after a byte-order mark, is `<`), as the importers decide.
    fn is_xml(text: &str) -> bool {
        text.trim_start_matches('\u{feff}')
            .trim_start()
            .starts_with('<')
    }

    /// The folder of the document's file (`None` for XML text).
    pub fn dir(&self) -> Option<PathBuf> {
        match self {
            Document::Text(text) if Document::is_xml(text) => None,
            Document::Text(text) => Path::new(text).parent().map(PathBuf::from),
            Document::Path(path) => path.parent().map(PathBuf::from),
        }
    }

    /// The XML text or the path, as a str.
    pub fn source(&self) -> String {
        match self {
            Document::Text(text) => text.clone(),
            Document::Path(path) => path.display().to_string(),
        }
    }
}

/// Reports each of `warnings` with `warnings.warn` (UserWarning), as
/// `"{format}: {warning}"`.
pub fn warn_all(py: Python<'_>, format: &str, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<PyUserWarning>();
    for warning in warnings {
        let message =
            CString::new(format!("{format}: {warning}").replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, category.as_any(), &message, 1)?;
    }
    Ok(())
}
