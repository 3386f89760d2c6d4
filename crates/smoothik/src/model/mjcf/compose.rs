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
//! Bounds: attached models nest at most [`MAX_INCLUDE_DEPTH`] deep, a model
//! may not attach itself through others (the files are named), every file
//! counts against [`MAX_FILES`], and the expanded document holds at most
//! [`MAX_EXPANDED_ELEMENTS`] elements.

use std::path::{Path, PathBuf};

use nalgebra::{UnitQuaternion, Vector3};

use super::attrs::Attrs;
use super::compiler::{Compiler, Compilers};
use super::element::{mjcf_error, Document, Element};
use super::files::{self, MAX_FILES, MAX_INCLUDE_DEPTH};
use super::namespace::{
    brought_along, namespace_reference, namespace_tree, referencing_inside, touching, tree_names,
    REFERENCING,
};
use super::orientation;
use crate::error::Result;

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

    /// The frames of a replicate whose content is expanded already.
    fn replicate(&mut self, element: Element, cx: &mut ModelCx) -> Result<Vec<Element>> {
        let doc = self.describer();
        let attrs = Attrs::own(&doc, &element);
        if !attrs.has("count") {
            return Err(attrs.error("a replicate needs a count"));
        }
        let count = attrs.int("count", 1)?;
        if count < 1 {
            return Err(attrs.error(format!("count must be positive, got {count}")));
        }
        let count = count as usize;
        let offset = Vector3::from(attrs.floats::<3>("offset", [0.0; 3], false)?);
        let euler = attrs.floats::<3>("euler", [0.0; 3], false)?;
        let sep = element.attr("sep").unwrap_or_default().to_string();
        let compiler = self.compilers[cx.scope].clone();
        let size = element.children.iter().map(Element::size).sum::<usize>();
        self.count(count.saturating_mul(size), &element)?;
        let mut names = tree_names(&element.children);
        let digits = count.to_string().len();
        let mut position = Vector3::zeros();
        let mut frames = Vec::with_capacity(count);
        let mut copies: Vec<Vec<Element>> = vec![Vec::new(); cx.sections.len()];
        let inside = referencing_inside(&mut cx.sections, &mut names, Element::clone);
        for i in 0..count {
            let angles = euler.map(|a| compiler.angle(i as f64 * a));
            let quat = UnitQuaternion::new_normalize(orientation::euler(angles, compiler.eulerseq));
            let suffix = format!("{sep}{i:0digits$}");
            let mut frame = Element::new(
                "frame".into(),
                vec![
                    ("pos".into(), numbers(position.as_slice())),
                    ("quat".into(), numbers(&[quat.w, quat.i, quat.j, quat.k])),
                ],
                element.children.clone(),
                element.file,
                element.line,
            );
            frame.scope = element.scope;
            if let Some(class) = element.attr("childclass") {
                frame.set_attr("childclass", class.to_string());
            }
            for child in &mut frame.children {
                namespace_tree(child, "", &suffix, false);
            }
            frames.push(frame);
            for (section, list) in inside.iter().enumerate() {
                for &k in list {
                    let mut copy = cx.sections[section].children[k].clone();
                    namespace_reference(&mut copy, "", &suffix, false);
                    copies[section].push(copy);
                }
            }
            position += quat * offset;
        }
        for ((section, added), inside) in cx.sections.iter_mut().zip(copies).zip(&inside) {
            let touched = touching(section, &names);
            if let Some(&k) = touched.iter().find(|k| !inside.contains(k)) {
                let entry = &section.children[k];
                return Err(self.error(
                    entry,
                    format!(
                        "names elements of the replicate at {} and elements outside it; the \
                         replicate replaces the former by its replicas, so MuJoCo refuses this",
                        self.place(&element)
                    ),
                ));
            }
            let mut k = 0;
            section.children.retain(|_| {
                k += 1;
                !touched.contains(&(k - 1))
            });
            section.children.extend(added);
        }
        Ok(frames)
    }

    /// The frame holding what an `<attach>` inserts.
    fn attach(&mut self, element: &Element, cx: &mut ModelCx) -> Result<Element> {
        let Some(prefix) = element.attr("prefix") else {
            return Err(self.error(element, "an attach needs a prefix"));
        };
        if element.attr("body").is_some() && element.attr("frame").is_some() {
            return Err(self.error(element, "an attach names a body or a frame, not both"));
        }
        let Some(model) = element.attr("model") else {
            return self.self_attach(element, prefix, cx);
        };
        let (mut child, nested) = self.load_model(element, model, cx)?;
        if Attached::has_keys(&child, &nested) {
            let stamp = format!("{STAMP}{}", self.stamps);
            self.stamps += 1;
            stamp_joints(&mut child.root, &stamp);
            self.attached.push(Attached {
                stamp,
                prefix: prefix.to_string(),
                doc: child.clone(),
                nested,
            });
        }
        let (mut subtree, inherited) = select(&child.root, element)
            .map_err(|what| self.error(element, format!("{what} in model {model:?}")))?;
        for e in &mut subtree {
            namespace_tree(e, prefix, "", true);
        }
        let mut names = tree_names(&subtree);
        let scope = child.root.scope;
        let mut frame = Element::new(
            "frame".into(),
            vec![("childclass".into(), format!("{prefix}{inherited}"))],
            subtree,
            element.file,
            element.line,
        );
        frame.scope = scope;
        let mut sections: Vec<Element> = child
            .root
            .children
            .iter()
            .filter(|c| REFERENCING.contains(&c.tag.as_str()))
            .cloned()
            .collect();
        let inside = referencing_inside(&mut sections, &mut names, |e| {
            let mut e = e.clone();
            namespace_reference(&mut e, prefix, "", true);
            e
        });
        for (section, list) in sections.iter().zip(inside) {
            let mut kept = section.clone();
            kept.children = list
                .into_iter()
                .map(|k| {
                    let mut e = section.children[k].clone();
                    namespace_reference(&mut e, prefix, "", true);
                    e
                })
                .collect();
            // Into the sections, so that a replicate around this attach copies them.
            cx.sections.push(kept);
        }
        cx.added.extend(brought_along(&child, prefix));
        Ok(frame)
    }

    /// The frame of a self-attachment (an attach without a model): a copy
    /// of the body or frame it names, written before it in this model, with
    /// names prefixed (classes and meshes are this model's and stay), and
    /// copies of what refers to that subtree alone.
    fn self_attach(
        &mut self,
        element: &Element,
        prefix: &str,
        cx: &mut ModelCx,
    ) -> Result<Element> {
        if element.attr("body").is_none() && element.attr("frame").is_none() {
            return Err(self.error(element, "a self-attachment names a body or a frame"));
        }
        let (mut subtree, inherited) = select(&cx.written, element)
            .map_err(|what| self.error(element, format!("{what} in this model to self-attach")))?;
        let mut composed = false;
        for e in &subtree {
            e.visit(&mut |d| composed |= matches!(d.tag.as_str(), "replicate" | "attach"));
        }
        if composed {
            return Err(self.error(
                element,
                "self-attaching a subtree that holds a replicate or an attach is not read",
            ));
        }
        let mut names = tree_names(&subtree);
        let inside = referencing_inside(&mut cx.sections, &mut names, Element::clone);
        let mut copies: Vec<Vec<Element>> = vec![Vec::new(); cx.sections.len()];
        for (section, list) in inside.iter().enumerate() {
            for &k in list {
                let mut copy = cx.sections[section].children[k].clone();
                namespace_reference(&mut copy, prefix, "", false);
                copies[section].push(copy);
            }
        }
        for (section, added) in cx.sections.iter_mut().zip(copies) {
            section.children.extend(added);
        }
        for e in &mut subtree {
            namespace_tree(e, prefix, "", false);
        }
        self.count(subtree.iter().map(Element::size).sum(), element)?;
        let mut frame = Element::new(
            "frame".into(),
            vec![("childclass".into(), inherited)],
            subtree,
            element.file,
            element.line,
        );
        frame.scope = element.scope;
        Ok(frame)
    }

    /// The model an attach names, read and expanded, its elements in
    /// scope of a new compiler.
    fn load_model(
        &mut self,
        at: &Element,
        model: &str,
        cx: &ModelCx,
    ) -> Result<(Document, Vec<Attached>)> {
        let entry = cx
            .assets
            .iter()
            .find(|(name, _, _)| name.as_deref() == Some(model));
        let (file, asset) = match entry {
            Some((_, file, asset)) => (file.clone(), asset.clone()),
            None => {
                let unnamed: Vec<_> = cx.assets.iter().filter(|(n, ..)| n.is_none()).collect();
                let mut found = None;
                for (_, file, asset) in unnamed {
                    let doc = files::load_file(&cx.dir.join(file))?;
                    if doc.root.attr("model") == Some(model) {
                        found = Some((file.clone(), asset.clone()));
                        break;
                    }
                }
                found.ok_or_else(|| {
                    self.error(at, format!("no <asset><model> is named {model:?}"))
                })?
            }
        };
        if file.is_empty() {
            return Err(self.error(&asset, "an asset model needs a file"));
        }
        let path = cx.dir.join(&file);
        let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        if let Some(start) = self.stack.iter().position(|p| *p == key) {
            let mut chain: Vec<String> = self.stack[start..]
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            chain.push(key.display().to_string());
            let chain: Vec<&str> = chain.iter().map(String::as_str).collect();
            return Err(self.error(
                at,
                format!("attach cycle: {}", super::names::arrows(&chain)),
            ));
        }
        if self.stack.len() > MAX_INCLUDE_DEPTH {
            return Err(self.error(
                at,
                format!("attached models nest deeper than {MAX_INCLUDE_DEPTH}"),
            ));
        }
        let mut doc = files::load_file(&path).map_err(|e| match e {
            crate::error::Error::Mjcf { reason } => {
                mjcf_error(format!("{}: {reason}", self.describe(at)))
            }
            other => other,
        })?;
        if self.files.len() + doc.files.len() > MAX_FILES {
            return Err(self.error(
                at,
                format!("the model is read from more than {MAX_FILES} files"),
            ));
        }
        let compiler = Compiler::read(&doc)?;
        let scope = self.compilers.len();
        self.compilers.push(compiler);
        let offset = self.files.len();
        self.files.append(&mut doc.files);
        doc.root.visit_mut(&mut |e| {
            e.file += offset;
            e.scope = scope;
        });
        self.stack.push(key);
        let dir = doc.model_dir.clone();
        let outer = std::mem::take(&mut self.attached);
        self.model(&mut doc.root, scope, &dir)?;
        let nested = std::mem::replace(&mut self.attached, outer);
        self.stack.pop();
        Ok((doc, nested))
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

/// What an attach inserts from model `root`: the body or frame it names
/// (or the whole world body's content), with the class its content
/// inherits there.
fn select(root: &Element, attach: &Element) -> std::result::Result<(Vec<Element>, String), String> {
    let wanted = match (attach.attr("body"), attach.attr("frame")) {
        (Some(b), _) => Some(("body", b)),
        (None, Some(f)) => Some(("frame", f)),
        (None, None) => None,
    };
    let worldbodies = root.children_named("worldbody");
    let Some((tag, name)) = wanted else {
        let all = worldbodies
            .flat_map(|w| w.children.iter().cloned())
            .collect();
        return Ok((all, "main".into()));
    };
    for world in worldbodies {
        if let Some(found) = find(world, tag, name, "main") {
            return Ok(found);
        }
    }
    Err(format!("no {tag} is named {name:?}"))
}

/// The `tag` element named `name` below `element`, with the class it inherits.
fn find(element: &Element, tag: &str, name: &str, class: &str) -> Option<(Vec<Element>, String)> {
    for child in &element.children {
        if child.tag == tag && child.attr("name") == Some(name) {
            return Some((vec![child.clone()], class.to_string()));
        }
        if matches!(child.tag.as_str(), "body" | "frame") {
            let inner = child.attr("childclass").unwrap_or(class);
            if let Some(found) = find(child, tag, name, inner) {
                return Some(found);
            }
        }
    }
    None
}

/// Numbers as MJCF writes them, each exactly (shortest round trip).
fn numbers(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Stamps every joint of `root`'s world bodies with attribute `stamp`,
/// valued by the joint's position in document order (the `<joint>`s of
/// defaults, tendons and equalities are not joints of the tree).
fn stamp_joints(root: &mut Element, stamp: &str) {
    let mut k = 0usize;
    for worldbody in root.children.iter_mut().filter(|c| c.tag == "worldbody") {
        worldbody.visit_mut(&mut |e| {
            if e.tag == "joint" || e.tag == "freejoint" {
                e.set_attr(stamp, k.to_string());
                k += 1;
            }
        });
    }
}
