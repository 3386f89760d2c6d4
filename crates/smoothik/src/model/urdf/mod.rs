//! URDF import and export: a serial chain of a URDF document as a [`Model`],
//! and a [`Model`] as a URDF document.
//!
//! # Import
//!
//! The document is parsed with `urdf-rs`; the chain is the path of joints
//! from a base link down to a tip link:
//!
//! - **Defaults**: the base is the root of the tip (or the document's single
//!   root link when no tip is given); the tip is the single leaf link below
//!   the base. Several roots or several leaves are an [`Error::Urdf`] that
//!   lists them, so that the caller can pick one.
//! - **Fixed joints** are folded into the origin of the next moving joint,
//!   and those after the last moving joint into [`Model::flange`]. The base
//!   transform is the identity: the world frame is the base link's frame.
//! - **Revolute and prismatic joints** need position limits (`<limit lower
//!   upper>`), which become the variable's limits. A `<limit>` that gives
//!   neither bound in a URDF 1.2 document (where omitted bounds mean
//!   infinity) makes the joint unbounded.
//! - **Continuous joints** are revolute joints without limits: their
//!   variables have limits `(-inf, inf)`. The crate never wraps them:
//!   solvers leave them unbounded and return whatever real angle they reach,
//!   so a reported angle may lie outside `(-pi, pi]`; a caller who wants that
//!   range wraps it with [`crate::kinematics::task::wrap_angle`].
//! - **Mimic joints** (`<mimic joint multiplier offset>`) have no variable of
//!   their own: their value is `multiplier * leader + offset` (defaults 1 and
//!   0), and FK and Jacobians account for them. The leader may be anywhere on
//!   the chain, before or after the follower; a mimic of a mimic is composed
//!   into a relation to the independent joint. A leader that is not a moving
//!   joint of the chain (not on it, fixed, missing, or a loop of mimics) is
//!   an [`Error::Urdf`]: the chain's solver could not move it. Limits of
//!   mimic joints are not read (they follow from the leader's).
//! - **Tool**: [`UrdfOptions::tool`] is an extra fixed transform after the
//!   tip link (the TCP in the tip frame), stored as [`Model::tool`].
//!
//! Errors, never panics: malformed XML ([`Error::Urdf`] with the parser's
//! message; elements nested more than 100 levels deep are refused before
//! parsing, as the parser would overflow the stack), unknown link names ([`Error::UnknownLink`], listing every link),
//! a base that is not an ancestor of the tip, a link with two parents, a
//! cycle, duplicate names, joints between undeclared links, floating, planar
//! or spherical joints on the chain, revolute or prismatic joints without
//! limits, a chain without moving joints (all [`Error::Urdf`]), non-finite
//! numbers ([`Error::NonFinite`], [`Error::JointLimitsNonFinite`]), a zero
//! axis ([`Error::InvalidAxis`]) and inverted limits
//! ([`Error::JointLimitsInverted`]).
//!
//! # Export
//!
//! [`to_urdf`] writes any model as a URDF document whose import (with the
//! default base and tip) has the same forward kinematics, Jacobian and limits.

mod depth;
mod export;
mod import;
mod tree;

use std::path::Path;

pub use export::to_urdf;

use crate::error::{Error, Result};
use crate::model::{Model, Transform};

/// Options of [`from_urdf`] and [`from_urdf_str_with`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Link the chain starts at; `None` for the root above the tip.
    pub base_link: Option<String>,
    /// Link the chain ends at; `None` for the single leaf below the base.
    pub tip_link: Option<String>,
    /// Tool (TCP) frame in the tip link's frame (identity by default).
    pub tool: Transform,
}

impl UrdfOptions {
    /// Options with the given links and the identity tool.
    pub fn links(base_link: Option<&str>, tip_link: Option<&str>) -> UrdfOptions {
        UrdfOptions {
            base_link: base_link.map(String::from),
            tip_link: tip_link.map(String::from),
            tool: Transform::identity(),
        }
    }
}

/// Imports the chain from `base_link` to `tip_link` of a URDF document given
/// as text (see the [module documentation](self) for defaults and errors).
pub fn from_urdf_str(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<Model> {
    from_urdf_str_with(xml, &UrdfOptions::links(base_link, tip_link))
}

/// Imports the chain of the URDF document in file `path`; an unreadable file
/// is an [`Error::Urdf`] naming it.
pub fn from_urdf_file(
    path: impl AsRef<Path>,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> Result<Model> {
    let xml = read_document(path.as_ref())?;
    from_urdf_str(&xml, base_link, tip_link)
}

/// Imports a URDF document given as text, with all options.
pub fn from_urdf_str_with(xml: &str, options: &UrdfOptions) -> Result<Model> {
    let xml = xml.trim_start_matches('\u{feff}');
    depth::check_depth(xml)?;
    let robot = urdf_rs::read_from_string(xml).map_err(|e| Error::Urdf {
        reason: format!("malformed document: {e}"),
    })?;
    let request = import::ChainRequest {
        base_link: options.base_link.as_deref(),
        tip_link: options.tip_link.as_deref(),
        tool: options.tool,
    };
    import::chain_model(&robot, &request)
}

/// Imports a URDF document given either as text (anything whose first
/// non-blank character is `<`) or as a file path: the entry point of the
/// bindings' `Robot.from_urdf(path_or_xml, ...)`.
pub fn from_urdf(path_or_xml: &str, options: &UrdfOptions) -> Result<Model> {
    if looks_like_xml(path_or_xml) {
        from_urdf_str_with(path_or_xml, options)
    } else {
        from_urdf_str_with(&read_document(Path::new(path_or_xml))?, options)
    }
}

fn looks_like_xml(text: &str) -> bool {
    text.trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
}

fn read_document(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::Urdf {
        reason: format!("cannot read URDF file {}: {e}", path.display()),
    })
}
