//! Constraints a serial chain cannot hold: `<equality><connect>`,
//! `<equality><weld>` and `<tendon>`s, refused when they bind the chain.
//!
//! The rule: such an element is refused only when it constrains the motion
//! of the selected chain, and its message names the element and the chain
//! joints involved; one elsewhere in the model (a gripper's tendon, another
//! arm's weld) does not stop the import of a chain it does not touch.
//!
//! - A `connect` or `weld` (active, by its own `active` or its class's)
//!   binds the chain when a chain joint moves one of its two bodies (or
//!   sites' bodies) relative to the other, and the other body cannot follow
//!   by itself: a mocap body (a motion target, as the end-effector welds of
//!   the ALOHA scenes) or a body below a free joint off the chain (a
//!   floating object) can, so welds to them are skipped with a warning.
//! - A `tendon` (`fixed` over joints, `spatial` through sites and geoms)
//!   constrains motion when it is limited (`limited`, or a `range` with
//!   autolimits) or an active `<equality><tendon>` names it; one that
//!   constrains nothing only transmits an actuator's force and is skipped
//!   with a warning. A constraining fixed tendon over chain joints only is
//!   refused when it couples two or more of them (or holds one); over one
//!   chain joint alone, `lower <= coef * qpos <= upper` becomes that joint's
//!   limits ([`TendonLimit`], Adroit's wrist and finger tendons); with joints
//!   off the chain too, those joints can follow and it is skipped with a
//!   warning. A constraining spatial tendon is refused when it runs through
//!   bodies that a chain joint moves relative to each other.

use std::collections::{HashMap, HashSet};

use super::attrs::Attrs;
use super::compiler::Compilers;
use super::defaults::{Defaults, MAIN};
use super::element::{Document, Element};
use super::path::ChainPath;
use super::tree::BodyTree;
use crate::error::{list_names, Result};

/// Everything the checks read.
pub(super) struct Context<'a, 'd> {
    pub doc: &'d Document,
    pub defaults: &'d Defaults,
    pub compilers: &'a Compilers,
    pub tree: &'a BodyTree<'d>,
    pub path: &'a ChainPath<'a, 'd>,
}

impl Context<'_, '_> {
    /// The attributes of an element of `<equality>` or `<tendon>`, whose
    /// defaults are those of `kind` in its class.
    pub fn attrs<'e>(&'e self, element: &'e Element, kind: &str) -> Result<Attrs<'e>> {
        let class = self.defaults.class_of(self.doc, element, MAIN)?;
        Ok(Attrs::new(self.doc, element, class.of(kind)))
    }

    /// `"a", "b"`: the names of chain joints `ks`.
    pub fn joint_list(&self, ks: &[usize]) -> String {
        list_names(
            ks.iter()
                .map(|&k| format!("{:?}", self.path.joints[k].1.name))
                .collect::<Vec<_>>(),
        )
    }
}

/// A limit that a limited fixed tendon over one chain joint alone puts on
/// that joint: `lower <= qpos <= upper` \[rad or m\].
#[derive(Debug, Clone, PartialEq)]
pub(super) struct TendonLimit {
    /// The chain joint (index into the chain's joints).
    pub joint: usize,
    /// Lower bound on its `qpos`.
    pub lower: f64,
    /// Upper bound on its `qpos`.
    pub upper: f64,
    /// The tendon, for the warning.
    pub source: String,
}

/// Refuses every connect, weld and tendon that binds the chain; warns of
/// those skipped; returns the joint limits of single-joint tendons.
pub(super) fn check(cx: &Context<'_, '_>, warnings: &mut Vec<String>) -> Result<Vec<TendonLimit>> {
    let mut limits = Vec::new();
    let held_tendons = held_tendons(cx)?;
    for section in cx.doc.root.children_named("equality") {
        for element in &section.children {
            if matches!(element.tag.as_str(), "connect" | "weld") {
                check_body_pair(cx, element, warnings)?;
            }
        }
    }
    for section in cx.doc.root.children_named("tendon") {
        for element in &section.children {
            if matches!(element.tag.as_str(), "fixed" | "spatial") {
                check_tendon(cx, element, &held_tendons, &mut limits, warnings)?;
            }
        }
    }
    Ok(limits)
}

/// Names of the tendons an active `<equality><tendon>` holds.
fn held_tendons(cx: &Context<'_, '_>) -> Result<HashSet<String>> {
    let mut out = HashSet::new();
    for section in cx.doc.root.children_named("equality") {
        for element in section.children_named("tendon") {
            if cx.attrs(element, "equality")?.boolean("active", true)? {
                out.extend(
                    ["tendon1", "tendon2"]
                        .iter()
                        .filter_map(|a| element.attr(a))
                        .map(String::from),
                );
            }
        }
    }
    Ok(out)
}

fn check_body_pair(
    cx: &Context<'_, '_>,
    element: &Element,
    warnings: &mut Vec<String>,
) -> Result<()> {
    let attrs = cx.attrs(element, "equality")?;
    if !attrs.boolean("active", true)? {
        return Ok(());
    }
    let sites = site_bodies(cx.tree);
    let body_of = |body_attr: &str, site_attr: &str| -> Option<usize> {
        match (element.attr(body_attr), element.attr(site_attr)) {
            (Some(b), _) => cx.tree.body(b),
            (None, Some(s)) => sites.get(s).copied(),
            (None, None) => None,
        }
    };
    let (Some(first), second) = (body_of("body1", "site1"), body_of("body2", "site2")) else {
        return Ok(());
    };
    let second = second.unwrap_or(0);
    let separating = cx.path.separating(cx.tree, &[first, second], false);
    if separating.is_empty() {
        return Ok(());
    }
    let names = (&cx.tree.bodies[first].name, &cx.tree.bodies[second].name);
    let here = cx.doc.describe(element);
    for (moved, other) in [(first, second), (second, first)] {
        let moved_by_chain = separating.iter().any(|&k| cx.path.moves(cx.tree, k, moved));
        if moved_by_chain && cx.tree.can_follow(other, &cx.path.bodies) {
            warnings.push(format!(
                "{here} ties body {:?} to body {:?}, which moves by itself (a mocap body or a \
                 floating object): a motion target, not a loop of the chain; skipped",
                cx.tree.bodies[moved].name, cx.tree.bodies[other].name
            ));
            return Ok(());
        }
    }
    Err(cx.doc.error(
        element,
        format!(
            "ties body {:?} to body {:?}, which chain joints {} move relative to each other: a \
             serial chain cannot hold this closed loop (choose a chain it does not bind, or set \
             active=\"false\")",
            names.0,
            names.1,
            cx.joint_list(&separating)
        ),
    ))
}

fn check_tendon(
    cx: &Context<'_, '_>,
    element: &Element,
    held: &HashSet<String>,
    out: &mut Vec<TendonLimit>,
    warnings: &mut Vec<String>,
) -> Result<()> {
    let attrs = cx.attrs(element, "tendon")?;
    let limited = attrs.keyword("limited", &["false", "true", "auto"], "auto")?;
    let [lower, upper] = attrs.floats::<2>("range", [0.0, 0.0], false)?;
    let is_limited = limited == "true"
        || (limited == "auto" && cx.compilers.of(element).autolimits && lower < upper);
    let is_held = element.attr("name").is_some_and(|n| held.contains(n));
    let here = cx.doc.describe(element);
    if element.tag == "spatial" {
        let involved = spatial_joints(cx, element);
        if involved.is_empty() {
            return Ok(());
        }
        if !(is_limited || is_held) {
            warnings.push(passive(&here, "spatial tendon", &cx.joint_list(&involved)));
            return Ok(());
        }
        return Err(binds(cx, element, "spatial tendon", &involved, is_held));
    }
    let (on_chain, off_chain) = fixed_joints(cx, element)?;
    if on_chain.is_empty() {
        return Ok(());
    }
    let ks: Vec<usize> = on_chain.iter().map(|&(k, _)| k).collect();
    if !(is_limited || is_held) {
        warnings.push(passive(&here, "fixed tendon", &cx.joint_list(&ks)));
        return Ok(());
    }
    if !off_chain.is_empty() {
        warnings.push(format!(
            "{here} (fixed tendon) couples chain joints {} with joints {} off the chain, which \
             follow them: skipped",
            cx.joint_list(&ks),
            list_names(
                off_chain
                    .iter()
                    .map(|n| format!("{n:?}"))
                    .collect::<Vec<_>>()
            )
        ));
        return Ok(());
    }
    match on_chain.as_slice() {
        [(k, coef)] if !is_held && *coef != 0.0 => {
            let (a, b) = (lower / coef, upper / coef);
            out.push(TendonLimit {
                joint: *k,
                lower: a.min(b),
                upper: a.max(b),
                source: here,
            });
            Ok(())
        }
        _ => Err(binds(cx, element, "fixed tendon", &ks, is_held)),
    }
}

/// The warning of a tendon that constrains nothing.
fn passive(here: &str, kind: &str, joints: &str) -> String {
    format!(
        "{here} ({kind}) runs over chain joints {joints} but neither limits nor holds their motion \
         (it only transmits an actuator's force): skipped"
    )
}

/// The error of a tendon that couples chain joints.
fn binds(
    cx: &Context<'_, '_>,
    element: &Element,
    kind: &str,
    ks: &[usize],
    held: bool,
) -> crate::error::Error {
    let why = if held {
        "an <equality><tendon> holds its length"
    } else {
        "its length is limited"
    };
    cx.doc.error(
        element,
        format!(
            "is a {kind} over chain joints {}, and {why}: it couples their motion, which a serial \
             chain cannot hold (choose a chain it does not touch)",
            cx.joint_list(ks)
        ),
    )
}

/// The chain joints of a fixed tendon with their summed coefficients, and
/// the names of its other (off-chain) joints.
type FixedJoints = (Vec<(usize, f64)>, Vec<String>);

/// Splits a fixed tendon's joints into chain joints and others.
fn fixed_joints(cx: &Context<'_, '_>, element: &Element) -> Result<FixedJoints> {
    let (mut on, mut off): (Vec<(usize, f64)>, Vec<String>) = (Vec::new(), Vec::new());
    for entry in element.children_named("joint") {
        let Some(name) = entry.attr("joint") else {
            continue;
        };
        let coef = Attrs::own(cx.doc, entry).float("coef", 0.0)?;
        match cx.path.joint_named(name) {
            Some(k) if cx.path.joints[k].1.kind != super::joints::JointType::Free => {
                match on.iter_mut().find(|(j, _)| *j == k) {
                    Some(slot) => slot.1 += coef,
                    None => on.push((k, coef)),
                }
            }
            _ => off.push(name.to_string()),
        }
    }
    Ok((on, off))
}

/// The chain joints that move the sites and geoms of a spatial tendon
/// relative to each other.
fn spatial_joints(cx: &Context<'_, '_>, element: &Element) -> Vec<usize> {
    let sites = site_bodies(cx.tree);
    let geoms = geom_bodies(cx.tree);
    let bodies: Vec<usize> = element
        .children
        .iter()
        .filter_map(|c| match c.tag.as_str() {
            "site" => c.attr("site").and_then(|s| sites.get(s).copied()),
            "geom" => c.attr("geom").and_then(|g| geoms.get(g).copied()),
            _ => None,
        })
        .collect();
    cx.path.separating(cx.tree, &bodies, false)
}

/// Body of every named site.
pub(super) fn site_bodies(tree: &BodyTree<'_>) -> HashMap<String, usize> {
    let mut out = HashMap::new();
    for (b, body) in tree.bodies.iter().enumerate() {
        for site in &body.sites {
            out.entry(site.name.clone()).or_insert(b);
        }
    }
    out
}

fn geom_bodies(tree: &BodyTree<'_>) -> HashMap<String, usize> {
    let mut out = HashMap::new();
    for (b, body) in tree.bodies.iter().enumerate() {
        for geom in &body.geoms {
            if let Some(name) = &geom.name {
                out.entry(name.clone()).or_insert(b);
            }
        }
    }
    out
}
