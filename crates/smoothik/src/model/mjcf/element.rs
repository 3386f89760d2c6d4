//! The assembled MJCF document: one owned element tree, in which every
//! `<include>` has been replaced by the elements of the file it names (see
//! `files.rs`), and the names of the files it was read from.

use std::path::PathBuf;

use crate::error::Error;

/// One XML element: its tag, attributes in document order, child elements
/// (text, comments and processing instructions are dropped), and where it
/// was written.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Element {
    /// The tag (namespaces are not used by MJCF and are dropped).
    pub tag: String,
    attributes: Vec<(String, String)>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// Index of the file in [`Document::files`].
    pub file: usize,
    /// 1-based line of the start tag in that file.
    pub line: u32,
    /// The model it comes from: 0 for the main one, `k` for the `k`-th
    /// model attached into it (`compose.rs`), whose `<compiler>` applies.
    pub scope: usize,
}

impl Element {
    /// An element with the given content.
    pub fn new(
        tag: String,
        attributes: Vec<(String, String)>,
        children: Vec<Element>,
        file: usize,
        line: u32,
    ) -> Element {
        Element {
            tag,
            attributes,
            children,
            file,
            line,
            scope: 0,
        }
    }

    /// Sets attribute `name` to `value` (replacing a value written before).
    pub fn set_attr(&mut self, name: &str, value: String) {
        match self.attributes.iter_mut().find(|(n, _)| n == name) {
            Some((_, v)) => *v = value,
            None => self.attributes.push((name.to_string(), value)),
        }
    }

    /// Applies `f` to this element and every element below it.
    pub fn visit_mut(&mut self, f: &mut impl FnMut(&mut Element)) {
        f(self);
        for child in &mut self.children {
            child.visit_mut(f);
        }
    }

    /// The number of elements of this element's subtree (itself included).
    pub fn size(&self) -> usize {
        1 + self.children.iter().map(Element::size).sum::<usize>()
    }

    /// Applies `f` to this element and every element below it.
    pub fn visit(&self, f: &mut impl FnMut(&Element)) {
        f(self);
        for child in &self.children {
            child.visit(f);
        }
    }

    /// The value of attribute `name`, if written.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Every attribute, in document order.
    pub fn attributes(&self) -> &[(String, String)] {
        &self.attributes
    }

    /// The child elements with tag `tag`, in document order.
    pub fn children_named<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }
}

/// A parsed MJCF model: the root `<mujoco>` element with every include
/// resolved, and the files it was read from.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Document {
    /// The root element (`<mujoco>`).
    pub root: Element,
    /// Display names of the files read: index 0 is the main file (or
    /// `"the MJCF text"` for a document given as text), then every include.
    pub files: Vec<String>,
    /// The folder of the main file (or the folder given for a text), the
    /// base of relative `meshdir`, `assetdir` and mesh file names.
    pub model_dir: PathBuf,
}

impl Document {
    /// `<joint name="j1"> (arm.xml line 12)`: the way every message names an element.
    pub fn describe(&self, element: &Element) -> String {
        let place = self.place(element);
        match element.attr("name") {
            Some(name) => format!("<{} name=\"{name}\"> ({place})", element.tag),
            None => format!("<{}> ({place})", element.tag),
        }
    }

    /// `arm.xml line 12`.
    pub fn place(&self, element: &Element) -> String {
        let file = self.files.get(element.file).map_or("?", String::as_str);
        format!("{file} line {}", element.line)
    }

    /// The error of `element`, whose description starts the message.
    pub fn error(&self, element: &Element, what: impl std::fmt::Display) -> Error {
        mjcf_error(format!("{}: {what}", self.describe(element)))
    }
}

/// The error of an MJCF document that cannot be imported (shared by every
/// file of the reader).
pub(super) fn mjcf_error(reason: String) -> Error {
    Error::Mjcf { reason }
}
