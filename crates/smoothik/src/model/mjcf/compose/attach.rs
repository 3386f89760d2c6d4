//! `<attach>` expanded into a frame (see the [parent module](super)): the
//! attached model read and expanded, or a self-attachment's copy, names
//! prefixed, with what refers to the subtree alone.

use super::{Attached, Composer, ModelCx, STAMP};
use crate::error::Result;
use crate::model::mjcf::compiler::Compiler;
use crate::model::mjcf::element::{mjcf_error, Document, Element};
use crate::model::mjcf::files::{self, MAX_FILES, MAX_INCLUDE_DEPTH};
use crate::model::mjcf::namespace::{
    brought_along, namespace_reference, namespace_tree, referencing_inside, tree_names, REFERENCING,
};

impl Composer {
    /// The frame holding what an `<attach>` inserts.
    pub(super) fn attach(&mut self, element: &Element, cx: &mut ModelCx) -> Result<Element> {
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
                format!(
                    "attach cycle: {}",
                    crate::model::mjcf::names::arrows(&chain)
                ),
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
