//! `<default>` classes: nested trees of default attribute values.
//!
//! As MuJoCo's reader (`mjXReader::Default`): the top-level `<default>` is
//! the class `main` (it may not be renamed; several top-level `<default>`s
//! all add to `main`); a nested `<default class="c">` starts as a copy of
//! its parent's values and adds its own. Each class holds, per element kind
//! (`joint`, `geom`, `site`, `mesh`, `equality`, `tendon`), the list of
//! attribute assignments in the order they apply, parents' first (see
//! `attrs.rs` for how a list is read). An element uses its own `class`, or
//! else the `childclass` of the nearest enclosing `<body>` or `<frame>` that
//! has one, or else `main`. A class name used but not defined, and a class
//! defined twice, are errors.

use std::collections::HashMap;

use super::element::{mjcf_error, Document, Element};
use crate::error::Result;

/// The element kinds whose defaults are read.
const KINDS: &[&str] = &["joint", "geom", "site", "mesh", "equality", "tendon"];

/// The name of the top-level class.
pub(super) const MAIN: &str = "main";

/// One class: per element kind, the assignments that apply, in order.
#[derive(Debug, Clone, Default)]
pub(super) struct Class {
    /// The parent class (`None` for `main`).
    pub parent: Option<String>,
    assignments: HashMap<&'static str, Vec<(String, String)>>,
}

impl Class {
    /// The assignments of element kind `kind` (empty when the class sets none).
    pub fn of(&self, kind: &str) -> &[(String, String)] {
        self.assignments.get(kind).map_or(&[], Vec::as_slice)
    }
}

/// Every default class of a document.
#[derive(Debug, Clone)]
pub(super) struct Defaults {
    classes: HashMap<String, Class>,
    /// Class names in document order (for messages).
    order: Vec<String>,
}

impl Defaults {
    /// The classes of every top-level `<default>` of the document.
    pub fn read(doc: &Document) -> Result<Defaults> {
        let mut out = Defaults {
            classes: HashMap::from([(MAIN.to_string(), Class::default())]),
            order: vec![MAIN.to_string()],
        };
        for section in doc.root.children_named("default") {
            if section.scope != 0 {
                // The top-level class of an attached model (compose.rs).
                let name = section.attr("class").unwrap_or(MAIN);
                if !out.classes.contains_key(name) {
                    out.classes.insert(name.to_string(), Class::default());
                    out.order.push(name.to_string());
                }
                out.section(doc, section, name)?;
                continue;
            }
            if let Some(name) = section.attr("class") {
                if name != MAIN {
                    return Err(doc.error(
                        section,
                        "the top-level default class is \"main\" and cannot be renamed",
                    ));
                }
            }
            out.section(doc, section, MAIN)?;
        }
        Ok(out)
    }

    /// Adds the assignments of `section` to class `name`, then its nested classes.
    fn section(&mut self, doc: &Document, section: &Element, name: &str) -> Result<()> {
        for element in &section.children {
            let Some(kind) = KINDS.iter().find(|k| **k == element.tag) else {
                continue;
            };
            let class = self
                .classes
                .get_mut(name)
                .expect("class added before its section");
            class
                .assignments
                .entry(kind)
                .or_default()
                .extend(element.attributes().iter().cloned());
        }
        for nested in section.children_named("default") {
            let child = match nested.attr("class") {
                Some(c) if !c.is_empty() => c.to_string(),
                _ => return Err(doc.error(nested, "a nested <default> needs a class name")),
            };
            if self.classes.contains_key(&child) {
                return Err(doc.error(nested, format!("default class {child:?} is defined twice")));
            }
            let mut class = self.classes[name].clone();
            class.parent = Some(name.to_string());
            self.classes.insert(child.clone(), class);
            self.order.push(child.clone());
            self.section(doc, nested, &child)?;
        }
        Ok(())
    }

    /// The class named `name`; `element` (which names it) is in the message
    /// of an unknown class.
    pub fn class(&self, doc: &Document, element: &Element, name: &str) -> Result<&Class> {
        self.classes.get(name).ok_or_else(|| {
            let err =
                super::names::unknown("default class", name, self.order.iter().map(String::as_str));
            mjcf_error(format!(
                "{}: {}",
                doc.describe(element),
                strip_prefix(&err.to_string())
            ))
        })
    }

    /// The class of `element`: its own `class`, else `inherited` (the
    /// enclosing childclass, or `main`).
    pub fn class_of<'d>(
        &'d self,
        doc: &Document,
        element: &Element,
        inherited: &str,
    ) -> Result<&'d Class> {
        self.class(doc, element, element.attr("class").unwrap_or(inherited))
    }

    /// The class name an element's children inherit: its `childclass`
    /// (checked to exist), else `inherited`.
    pub fn childclass<'e>(
        &self,
        doc: &Document,
        element: &'e Element,
        inherited: &'e str,
    ) -> Result<&'e str> {
        match element.attr("childclass") {
            None => Ok(inherited),
            Some(name) => {
                self.class(doc, element, name)?;
                Ok(name)
            }
        }
    }

    /// Whether class `name` or one of its ancestors has a name containing
    /// `collision` (ignoring case): Menagerie's and dm_control's convention
    /// for the class of collision geoms.
    pub fn is_collision_class(&self, name: &str) -> bool {
        let mut current = Some(name);
        let mut steps = 0;
        while let Some(n) = current {
            if n.to_lowercase().contains("collision") {
                return true;
            }
            current = self.classes.get(n).and_then(|c| c.parent.as_deref());
            steps += 1;
            if steps > self.order.len() {
                break;
            }
        }
        false
    }
}

/// `unknown default class "x"; closest: ...` without the leading `MJCF: `.
fn strip_prefix(message: &str) -> &str {
    message.strip_prefix("MJCF: ").unwrap_or(message)
}
