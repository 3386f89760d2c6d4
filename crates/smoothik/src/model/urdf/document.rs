//! A URDF document's text before its elements are read: what XML refuses
//! and the URDF tools accept (TinyXML's quirks, namespace prefixes used
//! without a declaration), the parse with document type definitions
//! refused, and the reader's error.

use roxmltree::{Document, ParsingOptions};

use crate::error::{Error, Result};

/// The error of a URDF that cannot be imported, with its reason (shared by
/// every file of the reader).
pub(super) fn urdf_error(reason: String) -> Error {
    Error::Urdf { reason }
}

/// Most namespace prefixes a document may use without declaring them
/// (each found costs one more parse of the document).
const MAX_UNDECLARED_PREFIXES: usize = 8;

/// The namespace given to a prefix the document uses without declaring it
/// (`drake:` in `<limit drake:acceleration="...">`): an unknown namespace,
/// so that its elements and attributes are read as unknown and ignored.
const UNDECLARED_NS: &str = "urn:smoothik:undeclared-prefix:";

/// Parses `xml` (document type definitions refused) and reads it with
/// `read`. A namespace prefix the document uses but never declares, which
/// XML refuses and urdfdom, Pinocchio and KDL accept (airo-models'
/// `<limit drake:acceleration="...">`), is declared on the root element as
/// an unknown namespace ([`UNDECLARED_NS`]) and the document parsed again,
/// with a warning; up to [`MAX_UNDECLARED_PREFIXES`] of them. The
/// declaration adds no line, so line numbers stay those of the file.
pub(super) fn with_document<T>(
    xml: &str,
    warnings: &mut Vec<String>,
    read: impl FnOnce(&Document<'_>, &str, &mut Vec<String>) -> Result<T>,
) -> Result<T> {
    let mut text = std::borrow::Cow::Borrowed(xml);
    let mut declared = 0;
    loop {
        let options = ParsingOptions {
            allow_dtd: false,
            ..ParsingOptions::default()
        };
        let err = match Document::parse_with_options(&text, options) {
            Ok(doc) => return read(&doc, &text, warnings),
            Err(e) => e,
        };
        let roxmltree::Error::UnknownNamespace(prefix, pos) = &err else {
            return Err(malformed(&err));
        };
        let declaration = format!(" xmlns:{prefix}=\"{UNDECLARED_NS}{prefix}\"");
        let Some(at) = root_name_end(&text).filter(|_| declared < MAX_UNDECLARED_PREFIXES) else {
            return Err(malformed(&err));
        };
        warnings.push(format!(
            "the namespace prefix '{prefix}' (line {}) is not declared; its elements and \
             attributes are not URDF and are ignored, as urdfdom does",
            pos.row
        ));
        let mut owned = String::with_capacity(text.len() + declaration.len());
        owned.push_str(&text[..at]);
        owned.push_str(&declaration);
        owned.push_str(&text[at..]);
        text = owned.into();
        declared += 1;
    }
}

/// The error of a document the XML parser refuses.
fn malformed(e: &roxmltree::Error) -> Error {
    let hint = match e {
        roxmltree::Error::DtdDetected => {
            " (document type definitions, and the entities they declare, are not accepted \
             in URDF)"
        }
        _ => "",
    };
    urdf_error(format!("malformed document: {e}{hint}"))
}

/// The byte offset just past the root element's name in its start tag,
/// skipping the XML declaration, processing instructions, comments and
/// white space before it; `None` when the text has no such tag.
fn root_name_end(xml: &str) -> Option<usize> {
    let bytes = xml.as_bytes();
    let mut i = 0;
    loop {
        i += xml[i..].find('<')?;
        let rest = &xml[i..];
        if rest.starts_with("<?") {
            i += rest.find("?>")? + 2;
        } else if rest.starts_with("<!--") {
            i += rest.find("-->")? + 3;
        } else if rest.starts_with("<!") {
            return None;
        } else {
            let name = rest[1..].find(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')?;
            return (name > 0 && bytes.len() > i + 1 + name).then_some(i + 1 + name);
        }
    }
}

/// What TinyXML (behind urdfdom and pybullet) accepts and XML does not,
/// found in shipped files: trailing NUL bytes (TinyXML reads C strings; as
/// pybullet_data's humanoid/humanoid.urdf), and an XML declaration after
/// blank lines or comments (as biped/biped2d_pybullet.urdf). The first are
/// cut, the second is blanked out (byte offsets, so lines, are kept), with a
/// warning.
pub(super) fn tolerate_quirks<'a>(
    xml: &'a str,
    warnings: &mut Vec<String>,
) -> std::borrow::Cow<'a, str> {
    let xml = xml.trim_end_matches(|c: char| c == '\0' || c.is_ascii_whitespace());
    let declaration = xml
        .find("<?xml")
        .filter(|&i| i > 0 && xml[i + 5..].starts_with(|c: char| c.is_ascii_whitespace()));
    let Some(start) = declaration else {
        return xml.into();
    };
    let end = xml[start..].find("?>").map_or(xml.len(), |e| start + e + 2);
    let line = xml[..start].matches('\n').count() + 1;
    warnings.push(format!(
        "the XML declaration is not at the start of the document (line {line}); it is ignored, \
         as urdfdom does"
    ));
    let blank: String = xml[start..end]
        .chars()
        .map(|c| if c == '\n' { '\n' } else { ' ' })
        .collect();
    format!("{}{blank}{}", &xml[..start], &xml[end..]).into()
}
