//! URDF import and export: a serial chain of a URDF document as a [`Model`],
//! and a [`Model`] as a URDF document.
//!
//! # Import
//!
//! The document is parsed with `roxmltree` and only its kinematic elements
//! are read (see `parse.rs`): `<robot name version>`, `<link name>`, and each
//! `<joint>`'s `<origin>`, `<parent>`, `<child>`, `<axis>`, `<limit lower
//! upper>` and `<mimic>`. Visuals, collisions, inertials, materials and
//! textures, transmissions, gazebo tags and unknown elements are skipped
//! unread and never make an import fail. As urdfdom, a joint's first
//! `<origin>`, `<axis>`, `<limit>` or `<mimic>` is used; a second one is a
//! warning ([`UrdfImport::warnings`]). Elements and attributes in a
//! namespace (`xacro:`, `drake:`, ...) are never URDF ones: `<drake:origin>`
//! is not an `<origin>`, `drake:lower` not a `lower`; a prefix the document
//! uses without declaring it (`<limit drake:acceleration="...">`, which XML
//! refuses and urdfdom, Pinocchio and KDL accept) is declared as an unknown
//! namespace, with a warning (up to 8 such prefixes). A file is decoded by
//! its byte-order mark (UTF-8, UTF-16) or the encoding its XML declaration
//! names (ISO-8859-1 and every other label of the WHATWG Encoding
//! Standard), else read as UTF-8; text given as a string is already
//! decoded. The chain is the path of joints from a base link down to a tip
//! link:
//!
//! - **Defaults**: the base is the root of the tip (or the document's single
//!   root link when no tip is given); the tip is the single leaf link below
//!   the base. Several roots or several leaves are an [`Error::Urdf`] that
//!   lists them (a few dozen at most, then the count), so that the caller
//!   can pick one.
//! - **Fixed joints** are folded into the origin of the next moving joint,
//!   and those after the last moving joint into [`Model::flange`]. The base
//!   transform is the identity: the world frame is the base link's frame.
//! - **Revolute and prismatic joints** need a `<limit>`, whose bounds become
//!   the variable's limits. An omitted bound is 0 in URDF 1.0 and 1.1 (as
//!   urdfdom reads it) and infinite in URDF 1.2 (`<robot version="1.2">`),
//!   where a `<limit>` that gives neither bound makes the joint unbounded.
//!   A joint whose bounds are equal (so also a URDF 1.0 `<limit>` without
//!   lower and upper, as the wheels of centauro.urdf) cannot move: it is
//!   folded in as a fixed joint at that value, with a warning. `lower >
//!   upper` (pybullet's "no limit") is an [`Error::Urdf`] that says how to
//!   write an unbounded joint.
//! - **Continuous joints** are revolute joints without limits: their
//!   variables have limits `(-inf, inf)`. The crate never wraps them:
//!   solvers leave them unbounded and return whatever real angle they reach,
//!   so a reported angle may lie outside `(-pi, pi]`; a caller who wants that
//!   range wraps it with [`crate::kinematics::task::wrap_angle`].
//! - **Mimic joints** (`<mimic joint multiplier offset>`), with
//!   [`MimicMode::Follow`] (the default), have no variable of their own when
//!   their leader is a moving joint of the chain: their value is
//!   `multiplier * leader + offset` (defaults 1 and 0), and FK and Jacobians
//!   account for them. The leader may be before or after the follower; a
//!   mimic of a mimic is composed into a relation to the independent joint.
//!   A follower's own limits are enforced through its leader: the leader's
//!   limits are narrowed to the values that keep every follower within its
//!   `<limit>` (a warning says so), so that solvers respect them and
//!   [`Model::within_limits`] checks them; limits that leave the leader no
//!   range are an [`Error::Urdf`]. A follower whose leader is a moving joint
//!   off the chain (a gripper's second finger) becomes an independent joint
//!   with its own limits ([`MimicMode::Lock`] holds it at its offset
//!   instead), with a warning; [`MimicMode::Independent`] ignores `<mimic>`.
//!   A leader that is missing, fixed, or in a loop of mimics is an
//!   [`Error::Urdf`].
//! - **Tool**: [`UrdfOptions::tool`] is an extra fixed transform after the
//!   tip link (the TCP in the tip frame), stored as [`Model::tool`].
//!
//! Errors, never panics: malformed XML ([`Error::Urdf`] with the parser's
//! message; a document type definition, and with it any entity declaration
//! or external entity, is refused; elements nested more than 100 levels deep
//! are refused before parsing), numbers that do not parse ([`Error::Urdf`]
//! naming the element, its `name`, the attribute and the line; a xacro
//! expression such as `${x}`, or a xacro file, asks for xacro to be run
//! first), files that are not regular files or are larger than
//! [`MAX_DOCUMENT_BYTES`], unknown link names ([`Error::UnknownLink`],
//! listing the links), a base that is not an ancestor of the tip, a link
//! with two parents, a cycle, duplicate names, joints between undeclared
//! links, floating, planar or spherical joints on the chain, revolute or
//! prismatic joints without `<limit>`, a chain without moving joints (all
//! [`Error::Urdf`]), non-finite numbers ([`Error::NonFinite`],
//! [`Error::JointLimitsNonFinite`]) and a zero axis ([`Error::InvalidAxis`]).
//!
//! # Links and collision elements
//!
//! For collision geometry, [`import_urdf_links`] also places every link of
//! the document on the chain's frames (links off the chain through their
//! joints held at given values, or 0 within limits) and reads every
//! `<collision>` element (`geometry.rs`), in a pass of its own, so that a
//! kinematic import never reads them.
//!
//! # Export
//!
//! [`to_urdf`] writes any model as a URDF document whose import (with the
//! default base and tip) has the same forward kinematics, Jacobian and limits.

mod depth;
mod document;
mod export;
mod geometry;
mod import;
mod links;
mod mimic;
mod parse;
mod tree;

use std::io::Read;
use std::path::Path;

pub use export::to_urdf;
pub use geometry::{collisions, CollisionDecl, GeometryDecl};
pub use links::{import_urdf_links, LinkOptions, LinkPlacement, UrdfLinks};
pub(crate) use tree::arrows;

use crate::error::{Error, Result};
use crate::model::{Model, Transform};

/// The largest URDF document read, from a file or as text: 64 MiB (the
/// largest URDF files in the wild are a few MiB).
pub const MAX_DOCUMENT_BYTES: u64 = 64 << 20;

/// What to do with a mimic joint (see the [module documentation](self)).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum MimicMode {
    /// A mimic joint follows its leader when the leader is on the chain; a
    /// mimic joint whose leader is off the chain becomes an independent
    /// joint with its own limits (a warning says so). The default.
    #[default]
    Follow,
    /// Every mimic joint is an independent joint with its own limits
    /// (`<mimic>` is ignored).
    Independent,
    /// As `Follow`, except that a mimic joint whose leader is off the chain
    /// is held fixed at its offset (its value with the leader at 0), clamped
    /// into its own limits (a warning says so).
    Lock,
}

impl MimicMode {
    /// The mode named `name`: `"follow"`, `"independent"` or `"lock"`.
    pub fn from_name(name: &str) -> Result<MimicMode> {
        match name {
            "follow" => Ok(MimicMode::Follow),
            "independent" => Ok(MimicMode::Independent),
            "lock" => Ok(MimicMode::Lock),
            _ => Err(Error::Urdf {
                reason: format!(
                    "mimic={name:?} is not a mimic mode: use \"follow\" (the default), \
                     \"independent\" or \"lock\""
                ),
            }),
        }
    }
}

/// Options of [`from_urdf`] and [`from_urdf_str_with`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Link the chain starts at; `None` for the root above the tip.
    pub base_link: Option<String>,
    /// Link the chain ends at; `None` for the single leaf below the base.
    pub tip_link: Option<String>,
    /// Tool (TCP) frame in the tip link's frame (identity by default).
    pub tool: Transform,
    /// What to do with mimic joints ([`MimicMode::Follow`] by default).
    pub mimic: MimicMode,
}

impl UrdfOptions {
    /// Options with the given links, the identity tool and the default mimic mode.
    pub fn links(base_link: Option<&str>, tip_link: Option<&str>) -> UrdfOptions {
        UrdfOptions {
            base_link: base_link.map(String::from),
            tip_link: tip_link.map(String::from),
            ..UrdfOptions::default()
        }
    }
}

/// The result of an import: the model, and what was accepted with a caveat
/// (a duplicate `<axis>`, a locked joint, a mimic leader off the chain, a
/// leader's limits narrowed by its followers'), one sentence each.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfImport {
    /// The chain's model.
    pub model: Model,
    /// Warnings, in document order of the elements they name.
    pub warnings: Vec<String>,
}

/// Imports the chain from `base_link` to `tip_link` of a URDF document given
/// as text (see the [module documentation](self) for defaults and errors).
pub fn from_urdf_str(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<Model> {
    from_urdf_str_with(xml, &UrdfOptions::links(base_link, tip_link))
}

/// Imports the chain of the URDF document in file `path` (see
/// [`import_urdf_file`] for what files are read).
pub fn from_urdf_file(
    path: impl AsRef<Path>,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> Result<Model> {
    import_urdf_file(path, &UrdfOptions::links(base_link, tip_link)).map(|i| i.model)
}

/// Imports a URDF document given as text, with all options.
pub fn from_urdf_str_with(xml: &str, options: &UrdfOptions) -> Result<Model> {
    import_urdf_str(xml, options).map(|i| i.model)
}

/// Imports a URDF document given as text, with all options, and returns the
/// warnings with the model.
pub fn import_urdf_str(xml: &str, options: &UrdfOptions) -> Result<UrdfImport> {
    if xml.len() as u64 > MAX_DOCUMENT_BYTES {
        return Err(too_large("the URDF text", xml.len() as u64));
    }
    let xml = xml.trim_start_matches('\u{feff}');
    depth::check_depth(xml)?;
    let doc = parse::parse(xml)?;
    let request = import::ChainRequest {
        base_link: options.base_link.as_deref(),
        tip_link: options.tip_link.as_deref(),
        tool: options.tool,
        mimic: options.mimic,
    };
    let mut warnings = doc.warnings.clone();
    let model = import::chain_model(&doc, &request, &mut warnings)?;
    Ok(UrdfImport { model, warnings })
}

/// Imports the URDF document in file `path`, with all options and the
/// warnings. Only regular files (or links to them) of at most
/// [`MAX_DOCUMENT_BYTES`] are read; anything else, an unreadable file and a
/// `.xacro` file that is not plain URDF are an [`Error::Urdf`] naming it.
pub fn import_urdf_file(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<UrdfImport> {
    let path = path.as_ref();
    let xml = read_document(path)?;
    import_urdf_str(&xml, options).map_err(|e| xacro_hint(path, e))
}

/// Imports a URDF document given either as text (anything whose first
/// non-blank character is `<`) or as a file path: the entry point of the
/// bindings' `Robot.from_urdf(path_or_xml, ...)`.
pub fn from_urdf(path_or_xml: &str, options: &UrdfOptions) -> Result<Model> {
    import_urdf(path_or_xml, options).map(|i| i.model)
}

/// [`from_urdf`] with the warnings.
pub fn import_urdf(path_or_xml: &str, options: &UrdfOptions) -> Result<UrdfImport> {
    if looks_like_xml(path_or_xml) {
        import_urdf_str(path_or_xml, options)
    } else {
        import_urdf_file(Path::new(path_or_xml), options)
    }
}

/// Rejects XML text whose elements nest deeper than 100 levels, the guard run
/// before every URDF parse (the mesh reader runs it on COLLADA files too):
/// an [`Error::Urdf`] saying so.
pub fn check_xml_depth(xml: &str) -> Result<()> {
    depth::check_depth(xml)
}

/// The text of a URDF document given as text (first non-blank character
/// `<`) or as a file path, read with the limits of [`import_urdf_file`].
pub fn urdf_text(path_or_xml: &str) -> Result<String> {
    if looks_like_xml(path_or_xml) {
        Ok(path_or_xml.to_string())
    } else {
        read_document(Path::new(path_or_xml))
    }
}

fn looks_like_xml(text: &str) -> bool {
    text.trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
}

fn too_large(what: &str, size: u64) -> Error {
    Error::Urdf {
        reason: format!(
            "{what} is {size} bytes, more than the {} MiB (MAX_DOCUMENT_BYTES) a URDF \
             document may have",
            MAX_DOCUMENT_BYTES >> 20
        ),
    }
}

/// A `.xacro` file that failed to import: say that xacro must run first.
fn xacro_hint(path: &Path, err: Error) -> Error {
    let is_xacro = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"));
    match err {
        Error::Urdf { reason } if is_xacro && !reason.contains("run xacro first") => Error::Urdf {
            reason: format!(
                "{}: {reason} (this is a .xacro file: run xacro first, `xacro {} > robot.urdf`, \
                 and import its output)",
                path.display(),
                path.display()
            ),
        },
        other => other,
    }
}

fn read_document(path: &Path) -> Result<String> {
    read_bounded(path, MAX_DOCUMENT_BYTES).map_err(|why| match why {
        ReadFailure::TooLarge(size) => too_large(&format!("URDF file {}", path.display()), size),
        ReadFailure::Other(why) => Error::Urdf {
            reason: format!("cannot read URDF file {}: {why}", path.display()),
        },
    })
}

/// Why [`read_bounded`] read nothing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ReadFailure {
    /// The file has more bytes than allowed (this many, or more).
    TooLarge(u64),
    /// The file is missing, not a regular file, unreadable or not valid text in its encoding (why, in words).
    Other(String),
}

/// The text of the regular file (or link to one) at `path`, of at most
/// `limit` bytes (checked before reading, and while reading, in case the
/// file grows); shared with the MJCF reader.
pub(crate) fn read_bounded(path: &Path, limit: u64) -> std::result::Result<String, ReadFailure> {
    let other = |e: std::io::Error| ReadFailure::Other(e.to_string());
    let meta = std::fs::metadata(path).map_err(other)?;
    if !meta.is_file() {
        return Err(ReadFailure::Other(
            "not a regular file (only regular files are read)".into(),
        ));
    }
    if meta.len() > limit {
        return Err(ReadFailure::TooLarge(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(other)?;
    let mut bytes = Vec::new();
    // The file may grow after the check: read one byte past the cap at most.
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(other)?;
    if bytes.len() as u64 > limit {
        return Err(ReadFailure::TooLarge(bytes.len() as u64));
    }
    decode(&bytes).map_err(ReadFailure::Other)
}

/// The text of a URDF file's bytes, decoded by its byte-order mark (UTF-8,
/// UTF-16 LE or BE), else by the encoding its XML declaration names
/// (`<?xml version="1.0" encoding="ISO-8859-1"?>`: any label of the WHATWG
/// Encoding Standard, decoded by `encoding_rs`; ISO-8859-1 is read as its
/// superset windows-1252, as browsers do), else as UTF-8; a UTF-16
/// document without a mark is recognised by its first characters, as XML
/// 1.0 appendix F describes. Malformed text is refused, never replaced.
fn decode(bytes: &[u8]) -> std::result::Result<String, String> {
    use encoding_rs::{Encoding, UTF_16BE, UTF_16LE, UTF_8};
    let (encoding, body) = if let Some((encoding, bom)) = Encoding::for_bom(bytes) {
        (encoding, &bytes[bom..])
    } else if bytes.starts_with(&[0x3C, 0x00, 0x3F, 0x00]) {
        (UTF_16LE, bytes)
    } else if bytes.starts_with(&[0x00, 0x3C, 0x00, 0x3F]) {
        (UTF_16BE, bytes)
    } else {
        match declared_encoding(bytes) {
            None => (UTF_8, bytes),
            Some(label) => {
                let encoding = Encoding::for_label(label.as_bytes()).ok_or_else(|| {
                    format!(
                        "its XML declaration names the encoding \"{label}\", which is not known"
                    )
                })?;
                // A UTF-16 label on text that reads as ASCII: the bytes decide.
                let ascii = encoding == UTF_16LE || encoding == UTF_16BE;
                (if ascii { UTF_8 } else { encoding }, bytes)
            }
        }
    };
    encoding
        .decode_without_bom_handling_and_without_replacement(body)
        .map(std::borrow::Cow::into_owned)
        .ok_or_else(|| format!("not valid {} text", encoding.name()))
}

/// The `encoding` of an XML declaration at the start of `bytes` (read as
/// ASCII), `None` when there is no declaration or it names none.
fn declared_encoding(bytes: &[u8]) -> Option<String> {
    let head = &bytes[..bytes.len().min(512)];
    let head: String = head
        .iter()
        .take_while(|b| b.is_ascii())
        .map(|&b| b as char)
        .collect();
    let decl = head.strip_prefix("<?xml")?;
    let decl = &decl[..decl.find("?>")?];
    let at = decl.find("encoding")? + "encoding".len();
    let rest = decl[at..].trim_start().strip_prefix('=')?.trim_start();
    let quote = rest.chars().next().filter(|c| *c == '"' || *c == '\'')?;
    let value = &rest[1..];
    Some(value[..value.find(quote)?].trim().to_string())
}
