//! MuJoCo 3's model composition, `<replicate>` and `<attach>`, expanded into
//! plain `<frame>`s before the rest of the reader sees the document, as
//! MuJoCo's XML reader (`xml_native_reader.cc`) builds them with
//! `mjs_attach`.
//!
//! - **`<replicate count offset euler sep childclass>`**: its content, with
//!   nested replicates and attaches expanded first, becomes `count` frames.
//!   Replica `i` is rotated by the Euler angles `i * euler` (in the unit
//!   and sequence of `<compiler>`) and placed at `p_i`, where `p_0 = 0` and
//!   `p_{i+1} = p_i + R(i * euler) offset`. Every name in replica `i` gets
//!   the suffix `sep` followed by `i` padded with zeros to the number of
//!   digits of `count` (inner replicates' suffixes come first).
//! - **`<attach model body|frame prefix>`**: the model `<asset><model name
//!   file>` names is read (with its includes, compositions and its own
//!   `<compiler>`, which keeps applying to what comes from it), and its body
//!   `body` with the subtree below it (or its frame `frame`, or else its whole
//!   world body's content) is inserted where the attach stands, in a frame.
//!   Every name from it gets `prefix`, and so do its default classes, which
//!   come along (its top-level class becomes the class `prefix` + `main`, of
//!   which nothing of the attaching model's `main` is inherited, as MuJoCo
//!   resolves an element's defaults in the model it was written in), and its
//!   mesh assets.
//! - **Self-attachment** (`<attach body|frame prefix>` without `model`): a
//!   copy of a body or frame of the same model, names prefixed, its classes
//!   and meshes unchanged (they are this model's). The subtree copied is the
//!   one written (a self-attached subtree that holds a replicate or an
//!   attach is refused).
//! - **Referencing elements** (`<equality>`, `<tendon>`, `<contact>`
//!   entries): as `mjs_attach` copies them, an element all of whose
//!   references (joints, bodies, sites, geoms, tendons) name elements of a
//!   replica or an attached subtree is copied with them, renamed the same
//!   way, and a replicate drops the original; one that names elements both
//!   inside and outside a replicate is an error (as in MuJoCo, whose copy
//!   would name a deleted element).
//! - **Keyframes** are not replicated (a replica's joints are read by the
//!   model's own keys over the whole `qpos`). An attached model's keys are
//!   kept with it ([`Attached`]) and read after the attaching model's own,
//!   as MuJoCo's `mjs_attach` appends them (`keyframes.rs`).
//!
//! Bounds: attached models nest at most
//! [`MAX_INCLUDE_DEPTH`](super::files::MAX_INCLUDE_DEPTH) deep, a model may
//! not attach itself through others (the files are named), every file
//! counts against [`MAX_FILES`](super::files::MAX_FILES), and the expanded
//! document holds at most [`MAX_EXPANDED_ELEMENTS`] elements.
//!
//! Files: `replicate.rs` expands replicates, `attach.rs` attaches.

use std::path::{Path, PathBuf};

use super::compiler::{Compiler, Compilers};
use super::element::{Document, Element};
use super::namespace::REFERENCING;
use crate::error::Result;

mod attach;
mod replicate;

/// Most elements an expanded document may hold (replicates multiply them).
pub const MAX_EXPANDED_ELEMENTS: usize = 1 << 20;

/// What [`expand`] gives: the document with every replicate and attach
/// expanded, the compiler settings of each model it now holds, and the
/// models attached into it (for their keyframes).
pub(super) type Expanded = (Document, Compilers, Vec<Attached>);

/// A model attached with `<attach model>`, kept for its keyframes
/// (`keyframes.rs`): the model as expanded, every joint of it stamped with
/// the attribute [`Attached::stamp`] whose value is the joint's position
/// in the model's document; the copies it inserts into the attaching
/// model carry the same stamps.
#[derive(Debug, Clone)]
pub(super) struct Attached {
    /// The stamp's attribute name, one per attach.
    pub stamp: String,
    /// The attach's prefix (of the keys' names too).
    pub prefix: String,
    /// The attached model, expanded, its files those of the whole document.
    pub doc: Document,
    /// The models it attached itself.
    pub nested: Vec<Attached>,
}

/// The attribute an attach stamps its joints with (followed by the
/// attach's number): not an MJCF attribute, so no reader sees it.
const STAMP: &str = "smoothik-attach-";

/// The document with every replicate and attach expanded, and the compiler
/// settings of each model it now holds.
pub(super) fn expand(mut doc: Document) -> Result<Expanded> {
    let main = Compiler::read(&doc)?;
    let main_file = std::fs::canonicalize(&doc.files[0]).unwrap_or_default();
    let mut composer = Composer {
        files: std::mem::take(&mut doc.files),
        compilers: vec![main],
        stack: vec![main_file],
        elements: 0,
        attached: Vec::new(),
        stamps: 0,
    };
    let dir = doc.model_dir.clone();
    composer.model(&mut doc.root, 0, &dir)?;
    let mut attached = std::mem::take(&mut composer.attached);
    for a in &mut attached {
        a.set_files(&composer.files);
    }
    doc.files = composer.files;
    Ok((doc, Compilers(composer.compilers), attached))
}

struct Composer {
    /// Display names of every file read, main model's first.
    files: Vec<String>,
    /// Compiler settings by scope.
    compilers: Vec<Compiler>,
    /// The model files being attached now, outermost first.
    stack: Vec<PathBuf>,
    /// Elements produced so far.
    elements: usize,
    /// The models attached into the model being expanded now.
    attached: Vec<Attached>,
    /// Attaches stamped so far.
    stamps: usize,
}

impl Attached {
    /// Gives it and its nested models the whole document's `files`.
    fn set_files(&mut self, files: &[String]) {
        self.doc.files = files.to_vec();
        for n in &mut self.nested {
            n.set_files(files);
        }
    }

    /// Whether it or a model it attached has keyframes.
    fn has_keys(doc: &Document, nested: &[Attached]) -> bool {
        doc.root.children_named("keyframe").next().is_some()
            || nested.iter().any(|n| Attached::has_keys(&n.doc, &n.nested))
    }
}

/// One model being expanded: its scope, folder and referencing sections.
struct ModelCx {
    scope: usize,
    dir: PathBuf,
    /// `<asset><model>` entries: (name or `None`, file, the element).
    assets: Vec<(Option<String>, String, Element)>,
    /// The referencing sections of the model's root, taken out while its
    /// world body is expanded.
    sections: Vec<Element>,
    /// Elements to add to the root once done (what attached models bring).
    added: Vec<Element>,
    /// The model's world bodies as written (under a root), where
    /// self-attachments find what they copy.
    written: Element,
}

impl Composer {
    /// Expands the world bodies of the model whose root is `root`.
    fn model(&mut self, root: &mut Element, scope: usize, dir: &Path) -> Result<()> {
        let assets = root
            .children_named("asset")
            .flat_map(|a| a.children_named("model"))
            .map(|m| {
                let file = m.attr("file").unwrap_or_default().to_string();
                (m.attr("name").map(String::from), file, m.clone())
            })
            .collect();
        let (sections, rest): (Vec<Element>, Vec<Element>) = std::mem::take(&mut root.children)
            .into_iter()
            .partition(|c| REFERENCING.contains(&c.tag.as_str()));
        root.children = rest;
        let mut cx = ModelCx {
            scope,
            dir: dir.to_path_buf(),
            assets,
            sections,
            added: Vec::new(),
            written: Element::new(
                root.tag.clone(),
                Vec::new(),
                root.children_named("worldbody").cloned().collect(),
                root.file,
                root.line,
            ),
        };
        for child in &mut root.children {
            if child.tag == "worldbody" {
                self.tree(child, &mut cx)?;
            }
        }
        root.children.append(&mut cx.sections);
        root.children.append(&mut cx.added);
        Ok(())
    }

    /// Expands the compositions among the children of `element` (a body,
    /// frame, world body or replicate), depth first.
    fn tree(&mut self, element: &mut Element, cx: &mut ModelCx) -> Result<()> {
        let mut out = Vec::with_capacity(element.children.len());
        for mut child in std::mem::take(&mut element.children) {
            self.count(1, &child)?;
            match child.tag.as_str() {
                "replicate" => {
                    self.tree(&mut child, cx)?;
                    out.extend(self.replicate(child, cx)?);
                }
                "attach" => out.push(self.attach(&child, cx)?),
                "body" | "frame" => {
                    self.tree(&mut child, cx)?;
                    out.push(child);
                }
                _ => out.push(child),
            }
        }
        element.children = out;
        Ok(())
    }

    fn count(&mut self, more: usize, at: &Element) -> Result<()> {
        self.elements += more;
        if self.elements > MAX_EXPANDED_ELEMENTS {
            return Err(self.error(
                at,
                format!(
                    "the expanded model would hold more than {MAX_EXPANDED_ELEMENTS} elements \
                     (MAX_EXPANDED_ELEMENTS)"
                ),
            ));
        }
        Ok(())
    }

    /// A document of the files read so far, to describe elements with.
    fn describer(&self) -> Document {
        Document {
            root: Element::new(String::new(), Vec::new(), Vec::new(), 0, 0),
            files: self.files.clone(),
            model_dir: PathBuf::new(),
        }
    }

    fn describe(&self, element: &Element) -> String {
        self.describer().describe(element)
    }

    fn place(&self, element: &Element) -> String {
        self.describer().place(element)
    }

    fn error(&self, element: &Element, what: impl std::fmt::Display) -> crate::error::Error {
        self.describer().error(element, what)
    }
}
