//! MuJoCo's name spaces for composed models (`mjCBase::NameSpace` and the
//! `NameSpace` of each element kind): which names a replica or an attached
//! subtree renames, which elements refer to it, and the renaming itself
//! (used by `compose.rs`).
//!
//! A tree element's `name` gets the prefix and suffix; from another model
//! its `class`, `childclass` and a geom's `mesh` too (MuJoCo renames classes
//! and assets only across models). A referencing element (an `<equality>`,
//! `<tendon>` or `<contact>` entry) is renamed with every reference it or
//! its children hold (`REFERENCES`).

use std::collections::{HashMap, HashSet};

use super::compiler::mesh_name;
use super::element::{Document, Element};

/// Body-tree elements whose names references point at, by kind.
const TREE_KINDS: &[(&str, &str)] = &[
    ("body", "body"),
    ("joint", "joint"),
    ("freejoint", "joint"),
    ("site", "site"),
    ("geom", "geom"),
];

/// Body-tree elements whose `name` gets a prefix or suffix.
const NAMED_TREE_TAGS: &[&str] = &[
    "body",
    "joint",
    "freejoint",
    "geom",
    "site",
    "camera",
    "light",
    "frame",
];

/// Attributes of referencing elements (and of their children) that name a
/// tree element or a tendon, with the kind they name.
pub(super) const REFERENCES: &[(&str, &str)] = &[
    ("joint", "joint"),
    ("joint1", "joint"),
    ("joint2", "joint"),
    ("body1", "body"),
    ("body2", "body"),
    ("site", "site"),
    ("site1", "site"),
    ("site2", "site"),
    ("sidesite", "site"),
    ("geom", "geom"),
    ("geom1", "geom"),
    ("geom2", "geom"),
    ("tendon1", "tendon"),
    ("tendon2", "tendon"),
];

/// Sections of referencing elements, in the order they are copied (tendons
/// before the equalities that may hold them).
pub(super) const REFERENCING: &[&str] = &["contact", "tendon", "equality"];

/// Names by kind (`body`, `joint`, `site`, `geom`, `tendon`).
pub(super) type Names = HashMap<&'static str, HashSet<String>>;

/// The default classes and mesh assets of an attached model, renamed with
/// `prefix`: its top-level class becomes `prefix` + `main`.
pub(super) fn brought_along(child: &Document, prefix: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut defaults: Vec<Element> = child.root.children_named("default").cloned().collect();
    // The child's own top-level class, even when only models it attached
    // brought classes (theirs are not its own).
    if !defaults.iter().any(|d| d.scope == child.root.scope) {
        let mut empty = Element::new("default".into(), Vec::new(), Vec::new(), child.root.file, 0);
        empty.scope = child.root.scope;
        defaults.insert(0, empty);
    }
    for mut section in defaults {
        if section.scope == child.root.scope {
            section.set_attr("class", format!("{prefix}main"));
        } else {
            // The top-level class of a model the child attached itself.
            prefix_attr(&mut section, "class", prefix, "");
        }
        for element in &mut section.children {
            rename_classes(element, prefix);
        }
        out.push(section);
    }
    for asset in child.root.children_named("asset") {
        let mut meshes = asset.clone();
        meshes.children.retain(|m| m.tag == "mesh");
        for mesh in &mut meshes.children {
            let name = match (mesh.attr("name"), mesh.attr("file")) {
                (Some(n), _) => n.to_string(),
                (None, Some(f)) => mesh_name(f),
                (None, None) => continue,
            };
            mesh.set_attr("name", format!("{prefix}{name}"));
            class_with_prefix(mesh, prefix);
        }
        if !meshes.children.is_empty() {
            out.push(meshes);
        }
    }
    out
}

/// Prefixes the class names of a `<default>` tree and the meshes its
/// geoms name.
fn rename_classes(element: &mut Element, prefix: &str) {
    match element.tag.as_str() {
        "default" => {
            prefix_attr(element, "class", prefix, "");
            for child in &mut element.children {
                rename_classes(child, prefix);
            }
        }
        "geom" => prefix_attr(element, "mesh", prefix, ""),
        _ => {}
    }
}

/// The names of the tree elements in `elements`, by kind.
pub(super) fn tree_names(elements: &[Element]) -> Names {
    let mut out = Names::new();
    for element in elements {
        element.visit(&mut |e| {
            if let (Some((_, kind)), Some(name)) =
                (TREE_KINDS.iter().find(|(t, _)| *t == e.tag), e.attr("name"))
            {
                out.entry(kind).or_default().insert(name.to_string());
            }
        });
    }
    out
}

/// The references of a referencing element (and of its children).
fn references(element: &Element) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    element.visit(&mut |e| {
        for (attr, kind) in REFERENCES {
            if let Some(v) = e.attr(attr) {
                out.push((*kind, v.to_string()));
            }
        }
    });
    out
}

/// Per section, the entries all of whose references (as `rename` gives
/// them) are among `names`; the tendons among them are added to `names`.
pub(super) fn referencing_inside(
    sections: &mut [Element],
    names: &mut Names,
    rename: impl Fn(&Element) -> Element,
) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); sections.len()];
    for tag in REFERENCING {
        for (s, section) in sections.iter().enumerate().filter(|(_, s)| s.tag == *tag) {
            for (k, entry) in section.children.iter().enumerate() {
                let renamed = rename(entry);
                let refs = references(&renamed);
                let inside = !refs.is_empty()
                    && refs
                        .iter()
                        .all(|(kind, v)| names.get(kind).is_some_and(|n| n.contains(v)));
                if inside {
                    out[s].push(k);
                    if section.tag == "tendon" {
                        if let Some(name) = entry.attr("name") {
                            names.entry("tendon").or_default().insert(name.to_string());
                        }
                    }
                }
            }
        }
    }
    out
}

/// The entries of `section` with a reference among `names`.
pub(super) fn touching(section: &Element, names: &Names) -> HashSet<usize> {
    section
        .children
        .iter()
        .enumerate()
        .filter(|(_, e)| {
            references(e)
                .iter()
                .any(|(kind, v)| names.get(kind).is_some_and(|n| n.contains(v)))
        })
        .map(|(k, _)| k)
        .collect()
}

/// Renames a tree element and everything below it: names (and, from
/// another model, classes and mesh references) get `prefix` and `suffix`.
pub(super) fn namespace_tree(element: &mut Element, prefix: &str, suffix: &str, other_model: bool) {
    element.visit_mut(&mut |e| {
        if NAMED_TREE_TAGS.contains(&e.tag.as_str()) {
            prefix_attr(e, "name", prefix, suffix);
        }
        if e.tag == "camera" || e.tag == "light" {
            prefix_attr(e, "target", prefix, suffix);
        }
        if other_model {
            prefix_attr(e, "class", prefix, suffix);
            prefix_attr(e, "childclass", prefix, suffix);
            if e.tag == "geom" {
                prefix_attr(e, "mesh", prefix, suffix);
            }
        }
    });
}

/// Renames a referencing element: its name and references get `prefix`
/// and `suffix`; from another model, its class is made explicit and
/// prefixed too.
pub(super) fn namespace_reference(
    element: &mut Element,
    prefix: &str,
    suffix: &str,
    other_model: bool,
) {
    prefix_attr(element, "name", prefix, suffix);
    if other_model {
        class_with_prefix(element, prefix);
    }
    element.visit_mut(&mut |e| {
        for (attr, _) in REFERENCES {
            prefix_attr(e, attr, prefix, suffix);
        }
    });
}

/// Gives an element of an attached model its class explicitly, prefixed
/// (`prefix` + `main` where it wrote none).
fn class_with_prefix(element: &mut Element, prefix: &str) {
    let class = element.attr("class").unwrap_or("main").to_string();
    element.set_attr("class", format!("{prefix}{class}"));
}

pub(super) fn prefix_attr(element: &mut Element, attr: &str, prefix: &str, suffix: &str) {
    if let Some(v) = element.attr(attr).filter(|v| !v.is_empty()) {
        let renamed = format!("{prefix}{v}{suffix}");
        element.set_attr(attr, renamed);
    }
}
