//! `<compiler>`: the settings that change how the rest is read.
//!
//! Every `<compiler>` element of the model (includes resolved) is read in
//! document order, each attribute it has replacing the value before (as
//! MuJoCo's reader does). Read: `angle` (`degree`, MJCF's default, or
//! `radian`; it applies to hinge `range` and `ref`, `euler` and the angle of
//! `axisangle`), `eulerseq` (three of `xyzXYZ`: lower case rotates with the
//! frame, upper case about the fixed parent axes), `autolimits` (default
//! true: a `range` alone makes a joint limited), `meshdir`, `texturedir`,
//! `assetdir` and `strippath` (where mesh files are), and `coordinate`
//! (`global` is refused, as MuJoCo does).

use std::path::{Path, PathBuf};

use super::attrs::Attrs;
use super::element::{Document, Element};
use crate::error::Result;

/// The resolved compiler settings.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Compiler {
    /// Whether angles are written in degrees.
    pub degree: bool,
    /// The Euler sequence, three of `xyzXYZ`.
    pub eulerseq: [u8; 3],
    /// Whether a `range` alone makes a joint limited.
    pub autolimits: bool,
    /// `meshdir`, or `assetdir` when `meshdir` is not given.
    pub meshdir: Option<String>,
    /// Whether path information is removed from file names.
    pub strippath: bool,
    /// The folder of the model these settings belong to (relative mesh
    /// files and `meshdir` start there).
    pub dir: PathBuf,
}

/// The compiler settings of the main model (index 0) and of every model
/// attached into it (`compose.rs`): an element is read with those of the
/// model it comes from ([`Element::scope`]), as MuJoCo's attached objects
/// keep their own model's compiler.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Compilers(pub Vec<Compiler>);

impl Compilers {
    /// The settings `element` is read with.
    pub fn of(&self, element: &Element) -> &Compiler {
        self.0.get(element.scope).unwrap_or(&self.0[0])
    }
}

impl Default for Compiler {
    fn default() -> Compiler {
        Compiler {
            degree: true,
            eulerseq: *b"xyz",
            autolimits: true,
            meshdir: None,
            strippath: false,
            dir: PathBuf::new(),
        }
    }
}

impl Compiler {
    /// The settings of every `<compiler>` of the document.
    pub fn read(doc: &Document) -> Result<Compiler> {
        let mut out = Compiler {
            dir: doc.model_dir.clone(),
            ..Compiler::default()
        };
        let mut assetdir = None;
        let mut meshdir = None;
        for element in doc.root.children_named("compiler") {
            let attrs = Attrs::own(doc, element);
            let angle = if out.degree { "degree" } else { "radian" };
            out.degree = attrs.keyword("angle", &["degree", "radian"], angle)? == "degree";
            if let Some(seq) = attrs.text("eulerseq") {
                let bytes = seq.as_bytes();
                if bytes.len() != 3 || !bytes.iter().all(|b| b"xyzXYZ".contains(b)) {
                    return Err(attrs.bad("eulerseq", seq, "three of x, y, z, X, Y, Z"));
                }
                out.eulerseq = [bytes[0], bytes[1], bytes[2]];
            }
            out.autolimits = attrs.boolean("autolimits", out.autolimits)?;
            out.strippath = attrs.boolean("strippath", out.strippath)?;
            if attrs.keyword("coordinate", &["local", "global"], "local")? == "global" {
                return Err(attrs.error(
                    "coordinate=\"global\" is no longer supported by MuJoCo (frames are local)",
                ));
            }
            if let Some(dir) = attrs.text("assetdir") {
                assetdir = Some(dir.to_string());
            }
            if let Some(dir) = attrs.text("meshdir") {
                meshdir = Some(dir.to_string());
            }
        }
        out.meshdir = meshdir.or(assetdir);
        Ok(out)
    }

    /// Converts an angle as written to radians.
    pub fn angle(&self, value: f64) -> f64 {
        if self.degree {
            value / 180.0 * std::f64::consts::PI
        } else {
            value
        }
    }

    /// Where the mesh file `file` of the model lies, as MuJoCo finds it:
    /// `strippath` removes the folders of `file`; an absolute `file` is used
    /// as is; otherwise an absolute `meshdir` is prefixed, or else the
    /// model's folder joined with `meshdir`.
    pub fn mesh_path(&self, file: &str) -> PathBuf {
        let model_dir = self.dir.as_path();
        let file = if self.strippath {
            file.rsplit(['/', '\\']).next().unwrap_or(file)
        } else {
            file
        };
        let file = Path::new(file);
        if file.is_absolute() {
            return file.to_path_buf();
        }
        match &self.meshdir {
            Some(dir) if Path::new(dir).is_absolute() => Path::new(dir).join(file),
            Some(dir) => model_dir.join(dir).join(file),
            None => model_dir.join(file),
        }
    }
}

/// A file name without folders and extension: MuJoCo's name of a mesh
/// asset that has none.
pub(super) fn mesh_name(file: &str) -> String {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.rsplit_once('.').map_or(base, |(s, _)| s).to_string()
}
