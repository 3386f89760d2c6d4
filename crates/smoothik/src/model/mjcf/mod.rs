//! MJCF import: a serial chain of a MuJoCo model as a [`Model`], read
//! without MuJoCo (checked against MuJoCo's own compiler in the tests).
//!
//! # What is read
//!
//! The document is parsed with `roxmltree` into one element tree, every
//! `<include file>` replaced by the file it names (`files.rs`: recursive,
//! with cycle detection, and bounds on size, depth and file count). Then, as
//! MuJoCo's compiler does:
//!
//! - `<replicate>` and `<attach>` (MuJoCo 3's model composition,
//!   `compose.rs`): expanded into frames with MuJoCo's suffixes and
//!   prefixes, an attached model's elements read with its own `<compiler>`
//!   and default classes;
//! - `<compiler>` (`compiler.rs`): `angle` (**degree** by default),
//!   `eulerseq`, `autolimits`, `meshdir`/`assetdir`, `strippath`;
//! - `<default>` classes with `class` and `childclass` (`defaults.rs`), a
//!   short list of numbers replacing only the first entries (`attrs.rs`);
//! - the body tree (`tree.rs`): body `pos` and `quat`, `axisangle`,
//!   `euler`, `xyaxes` or `zaxis` (`orientation.rs`), `<frame>`s composed
//!   in, `<joint>` (`joints.rs`: hinge and slide with `pos` and `axis` in the
//!   body frame, `range`, `limited`, `ref`), `<site>`s and `<geom>`s
//!   (`geoms.rs`);
//! - `<equality><joint>` (linear couplings become mimic joints,
//!   `couplings.rs`), `<equality><connect|weld>` and `<tendon>` (refused
//!   when they bind the chain, `loops.rs`);
//! - `<keyframe><key>` ([`Model::keyframes`], `keyframes.rs`);
//! - collision geoms, `<contact><exclude>` and parent-child filtering
//!   ([`MjcfImport::collision`], `collision.rs`).
//!
//! Everything else (inertials, actuators, sensors, visuals, cameras,
//! lights, options, assets other than meshes) is skipped unread.
//!
//! # The chain
//!
//! The chain runs from a base body ([`MjcfOptions::base`]; the world by
//! default) down to a tip ([`MjcfOptions::tip`]: a body or a `<site>`; by
//! default the single leaf body below the base, several leaves being an
//! error that lists them). The model's frame is the base body's frame (the
//! world frame by default), so that the model's FK equals MuJoCo's
//! `xpos`/`xmat` (or `site_xpos`/`site_xmat`) of the tip for a base at the
//! world. Each hinge or slide joint of the bodies between them is a joint of
//! the model ([`JointSpec`](crate::model::JointSpec)), whose variable is
//! MuJoCo's `qpos` of that joint: the joint moves its body by `qpos - ref`,
//! and the variable's limits are the joint's `range` (unbounded when not
//! limited). Bodies without joints are welded to their parent; several
//! joints of one body apply in order. A free joint at the root of the chain
//! is held at its XML pose (a warning says so); a ball joint on the chain
//! is an error. [`MjcfOptions::tool`] is a fixed transform after the tip.
//!
//! # Errors
//!
//! Never panics: malformed XML, a document type definition (no entity is
//! declared or expanded), a file larger than [`MAX_DOCUMENT_BYTES`] (all
//! files together too), include cycles (naming the files) and repeated
//! includes, attach cycles, compositions that would hold more than
//! [`MAX_EXPANDED_ELEMENTS`] elements, numbers that do not parse, unknown
//! classes, and what MuJoCo's compiler refuses of what is read are
//! [`Error::Mjcf`]; an unknown body,
//! site or joint is [`Error::UnknownMjcfName`], which lists at most five
//! close names. No content of a file that fails to parse reaches a message.

mod attrs;
mod chain;
mod collision;
mod compiler;
mod compose;
mod couplings;
mod defaults;
mod element;
mod files;
mod geoms;
mod joints;
mod keyframes;
mod loops;
mod names;
mod namespace;
mod orientation;
mod path;
mod tree;

use std::path::{Path, PathBuf};

pub use crate::model::urdf::MimicMode;
pub use collision::{AllowReason, AllowedPair, CollisionBody, CollisionGeom, MjcfCollision};
pub use compose::MAX_EXPANDED_ELEMENTS;
pub use files::{MAX_ELEMENT_DEPTH, MAX_FILES, MAX_INCLUDE_DEPTH};
pub use geoms::GeomShape;

use crate::error::{Error, Result};
use crate::model::{Model, Transform};

/// The largest MJCF model read: 64 MiB, over the main file and all its
/// includes together.
pub const MAX_DOCUMENT_BYTES: u64 = 64 << 20;

/// Options of an import: the chain's ends, the tool, mimic handling.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MjcfOptions {
    /// Body the chain starts at (its frame is the model's frame); `None`
    /// for the world.
    pub base: Option<String>,
    /// Body or site the chain ends at (`body:NAME` or `site:NAME` where a
    /// body and a site share the name); `None` for the single leaf body
    /// below the base.
    pub tip: Option<String>,
    /// Tool (TCP) frame in the tip's frame (identity by default).
    pub tool: Transform,
    /// What to do with `<equality><joint>` couplings ([`MimicMode::Follow`]).
    pub mimic: MimicMode,
    /// Folder that includes and mesh files of a model given as text are
    /// relative to (the current folder when `None`).
    pub dir: Option<PathBuf>,
}

impl MjcfOptions {
    /// Options with the given base and tip and the defaults otherwise.
    pub fn chain(base: Option<&str>, tip: Option<&str>) -> MjcfOptions {
        MjcfOptions {
            base: base.map(String::from),
            tip: tip.map(String::from),
            ..MjcfOptions::default()
        }
    }
}

/// The result of an import.
#[derive(Debug, Clone, PartialEq)]
pub struct MjcfImport {
    /// The chain's model (with the keyframes as [`Model::keyframes`]).
    pub model: Model,
    /// The collision geometry of the robot the chain belongs to.
    pub collision: MjcfCollision,
    /// What was accepted with a caveat, one sentence each.
    pub warnings: Vec<String>,
}

impl Model {
    /// Imports the chain of an MJCF model given as a file path or as the
    /// XML itself (text whose first non-blank character is `<`); see the
    /// [module documentation](crate::model::mjcf).
    pub fn from_mjcf(path_or_xml: &str, options: &MjcfOptions) -> Result<Model> {
        import_mjcf(path_or_xml, options).map(|i| i.model)
    }
}

/// [`Model::from_mjcf`] with the warnings and the collision geometry.
pub fn import_mjcf(path_or_xml: &str, options: &MjcfOptions) -> Result<MjcfImport> {
    if path_or_xml
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
    {
        import_mjcf_str(path_or_xml, options)
    } else {
        import_mjcf_file(Path::new(path_or_xml), options)
    }
}

/// Imports the MJCF model in file `path` (only regular files are read).
pub fn import_mjcf_file(path: impl AsRef<Path>, options: &MjcfOptions) -> Result<MjcfImport> {
    import(files::load_file(path.as_ref())?, options)
}

/// Imports an MJCF model given as text; includes are looked up in
/// [`MjcfOptions::dir`].
pub fn import_mjcf_str(xml: &str, options: &MjcfOptions) -> Result<MjcfImport> {
    if xml.len() as u64 > MAX_DOCUMENT_BYTES {
        return Err(Error::Mjcf {
            reason: format!(
                "the MJCF text is {} bytes, more than the {} MiB (MAX_DOCUMENT_BYTES) a model may have",
                xml.len(),
                MAX_DOCUMENT_BYTES >> 20
            ),
        });
    }
    let dir = options.dir.clone().unwrap_or_default();
    import(files::load_text(xml, &dir)?, options)
}

fn import(doc: element::Document, options: &MjcfOptions) -> Result<MjcfImport> {
    let mut warnings = Vec::new();
    let (doc, compilers, attached) = compose::expand(doc)?;
    let defaults = defaults::Defaults::read(&doc)?;
    let tree = tree::BodyTree::read(&doc, &defaults, &compilers)?;
    let path = path::ChainPath::select(
        &tree,
        options.base.as_deref(),
        options.tip.as_deref(),
        &mut warnings,
    )?;
    let cx = loops::Context {
        doc: &doc,
        defaults: &defaults,
        compilers: &compilers,
        tree: &tree,
        path: &path,
    };
    let roles = couplings::roles(&cx, options.mimic, &mut warnings)?;
    let tendon_limits = loops::check(&cx, &mut warnings)?;
    let limits = joint_limits(&path, &tendon_limits, &mut warnings)?;
    let name = doc.root.attr("model").unwrap_or("mjcf");
    let built = chain::build(
        name,
        &tree,
        &path,
        &roles,
        &limits,
        options.tool,
        &mut warnings,
    )?;
    let variable_joints: Vec<_> = path
        .joints
        .iter()
        .zip(&built.model_joint)
        .zip(&roles)
        .filter(|((_, m), role)| m.is_some() && matches!(role, couplings::Role::Own))
        .map(|(((_, j), _), _)| *j)
        .collect();
    let keys = keyframes::read(
        &doc,
        &tree,
        &attached,
        &compilers,
        &variable_joints,
        &mut warnings,
    )?;
    let collision = collision::read(&doc, &defaults, &compilers, &tree, &path, &built.frames)?;
    let model = built.model.with_keyframes(keys)?;
    Ok(MjcfImport {
        model,
        collision,
        warnings,
    })
}

/// Each chain joint's `qpos` limits: its `range` narrowed by the tendons
/// over it alone.
fn joint_limits(
    path: &path::ChainPath<'_, '_>,
    tendons: &[loops::TendonLimit],
    warnings: &mut Vec<String>,
) -> Result<Vec<Option<(f64, f64)>>> {
    let mut limits: Vec<Option<(f64, f64)>> = path.joints.iter().map(|(_, j)| j.limits).collect();
    for t in tendons {
        let name = &path.joints[t.joint].1.name;
        let (lo, hi) = limits[t.joint].unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        let narrowed = (lo.max(t.lower), hi.min(t.upper));
        if narrowed.0 >= narrowed.1 {
            return Err(Error::Mjcf {
                reason: format!(
                    "{} limits joint {name:?} to [{}, {}], which leaves its range [{lo}, {hi}] no motion",
                    t.source, t.lower, t.upper
                ),
            });
        }
        if narrowed != (lo, hi) {
            warnings.push(format!(
                "joint {name:?}: limits narrowed from [{lo}, {hi}] to [{}, {}] by {}, a limited \
                 tendon over it alone",
                narrowed.0, narrowed.1, t.source
            ));
            limits[t.joint] = Some(narrowed);
        }
    }
    Ok(limits)
}
