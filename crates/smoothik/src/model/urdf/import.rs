//! Chain extraction: the joints from the base link to the tip link become
//! [`JointSpec`]s, with fixed joints folded into the next moving joint's
//! origin (or into the flange after the last moving joint).

use std::collections::HashMap;

use nalgebra::{Translation3, Vector3};
use urdf_rs::{Joint as UrdfJoint, JointLimit, JointType, Robot};

use super::tree::LinkTree;
use crate::error::{check_finite, Error, Result};
use crate::model::transform::rpy;
use crate::model::{JointKind, JointSpec, Mimic, Model, Transform};

/// Everything the chain needs from the caller: which links, and the tool.
pub(super) struct ChainRequest<'a> {
    pub base_link: Option<&'a str>,
    pub tip_link: Option<&'a str>,
    pub tool: Transform,
}

/// A mimic relation as written in the document, before the leader is resolved.
struct PendingMimic {
    follower: usize,
    leader: String,
    multiplier: f64,
    offset: f64,
}

fn urdf_error(reason: String) -> Error {
    Error::Urdf { reason }
}

/// Builds the model of the chain from the requested base to the requested tip.
pub(super) fn chain_model(robot: &Robot, request: &ChainRequest<'_>) -> Result<Model> {
    let tree = LinkTree::new(robot)?;
    let (base, tip) = select_links(&tree, request)?;
    let path = tree.path(base, tip)?;
    let mut specs = Vec::new();
    let mut mimics = Vec::new();
    let mut pending = Transform::identity();
    for &index in &path {
        let joint = &robot.joints[index];
        let origin = pending * joint_origin(joint)?;
        match moving_kind(joint)? {
            None => pending = origin,
            Some(kind) => {
                if let Some(m) = pending_mimic(joint, specs.len())? {
                    mimics.push(m);
                }
                specs.push(joint_spec(joint, kind, origin)?);
                pending = Transform::identity();
            }
        }
    }
    if specs.is_empty() {
        return Err(urdf_error(format!(
            "the chain from {base:?} to {tip:?} has no revolute, continuous or prismatic joint"
        )));
    }
    resolve_mimics(robot, &mut specs, &mimics, base, tip)?;
    let name = if robot.name.is_empty() {
        "urdf"
    } else {
        &robot.name
    };
    Model::new(name, Transform::identity(), specs, pending, request.tool)
}

/// The base and tip links: as requested, or the defaults (the root of the
/// tip, or the single root; the single leaf below the base).
fn select_links<'a>(tree: &LinkTree<'a>, request: &ChainRequest<'_>) -> Result<(&'a str, &'a str)> {
    let tip = request.tip_link.map(|t| tree.link(t)).transpose()?;
    let base = match (request.base_link, tip) {
        (Some(b), _) => tree.link(b)?,
        (None, Some(t)) => tree.root_of(t),
        (None, None) => single_root(tree)?,
    };
    let tip = match tip {
        Some(t) => t,
        None => single_leaf(tree, base)?,
    };
    if base == tip {
        return Err(urdf_error(format!(
            "base link and tip link are the same link {base:?}"
        )));
    }
    Ok((base, tip))
}

fn single_root<'a>(tree: &LinkTree<'a>) -> Result<&'a str> {
    match tree.roots().as_slice() {
        [root] => Ok(root),
        roots => Err(urdf_error(format!(
            "the document has several root links ({}): pass base_link",
            quoted(roots)
        ))),
    }
}

fn single_leaf<'a>(tree: &LinkTree<'a>, base: &'a str) -> Result<&'a str> {
    match tree.leaves_under(base).as_slice() {
        [leaf] => Ok(leaf),
        leaves => Err(urdf_error(format!(
            "link {base:?} has several leaf links below it ({}): pass tip_link",
            quoted(leaves)
        ))),
    }
}

/// `"a", "b", "c"`: names as the messages quote them.
fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The joint's `<origin>` as a transform; rejects non-finite numbers.
fn joint_origin(joint: &UrdfJoint) -> Result<Transform> {
    let (xyz, angles) = (&joint.origin.xyz.0, &joint.origin.rpy.0);
    check_finite(&format!("joint {} origin xyz", joint.name), xyz)?;
    check_finite(&format!("joint {} origin rpy", joint.name), angles)?;
    Ok(Transform::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        rpy(angles[0], angles[1], angles[2]),
    ))
}

/// `None` for a fixed joint, the motion for a moving one; an error for the
/// joint types a serial chain cannot hold.
fn moving_kind(joint: &UrdfJoint) -> Result<Option<JointKind>> {
    match joint.joint_type {
        JointType::Fixed => Ok(None),
        JointType::Revolute | JointType::Continuous => Ok(Some(JointKind::Revolute)),
        JointType::Prismatic => Ok(Some(JointKind::Prismatic)),
        JointType::Floating | JointType::Planar | JointType::Spherical => Err(urdf_error(format!(
            "joint {:?} is of type {:?}, which a serial chain cannot hold \
             (use revolute, continuous, prismatic or fixed)",
            joint.name, joint.joint_type
        ))),
    }
}

fn joint_spec(joint: &UrdfJoint, kind: JointKind, origin: Transform) -> Result<JointSpec> {
    let axis = &joint.axis.xyz.0;
    check_finite(&format!("joint {} axis", joint.name), axis)?;
    let limits = if joint.joint_type == JointType::Continuous || joint.mimic.is_some() {
        None
    } else {
        position_limits(joint)?
    };
    Ok(JointSpec {
        name: joint.name.clone(),
        kind,
        origin,
        axis: Vector3::new(axis[0], axis[1], axis[2]),
        offset: 0.0,
        limits,
        mimic: None,
    })
}

/// Limits of a revolute or prismatic joint: required (an absent `<limit>`
/// reads as all zeros); both infinite (URDF 1.2 `<limit/>`) means unbounded.
fn position_limits(joint: &UrdfJoint) -> Result<Option<(f64, f64)>> {
    let limit = &joint.limit;
    if *limit == JointLimit::default() {
        return Err(urdf_error(format!(
            "joint {:?} is {:?} but has no <limit lower upper> (revolute and prismatic \
             joints need one; use type=\"continuous\" for an unbounded revolute joint)",
            joint.name, joint.joint_type
        )));
    }
    let (lower, upper) = (limit.lower, limit.upper);
    for (what, value) in [("lower", lower), ("upper", upper)] {
        if value.is_nan() {
            return Err(Error::NonFinite {
                what: format!("joint {} limit {what}", joint.name),
                value,
            });
        }
    }
    if lower == f64::NEG_INFINITY && upper == f64::INFINITY {
        return Ok(None);
    }
    if !(lower.is_finite() && upper.is_finite()) {
        return Err(Error::JointLimitsNonFinite {
            joint: joint.name.clone(),
            lower,
            upper,
        });
    }
    Ok(Some((lower, upper)))
}

fn pending_mimic(joint: &UrdfJoint, follower: usize) -> Result<Option<PendingMimic>> {
    let Some(m) = &joint.mimic else {
        return Ok(None);
    };
    let multiplier = m.multiplier.unwrap_or(1.0);
    let offset = m.offset.unwrap_or(0.0);
    check_finite(
        &format!("joint {} mimic multiplier, offset", joint.name),
        &[multiplier, offset],
    )?;
    Ok(Some(PendingMimic {
        follower,
        leader: m.joint.clone(),
        multiplier,
        offset,
    }))
}

/// Points every mimic joint at its leader's index in the chain, composing
/// mimic-of-mimic relations so that each leader is an independent joint.
fn resolve_mimics(
    robot: &Robot,
    specs: &mut [JointSpec],
    mimics: &[PendingMimic],
    base: &str,
    tip: &str,
) -> Result<()> {
    let index_of: HashMap<&str, usize> = specs
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    let relation_of: HashMap<usize, &PendingMimic> =
        mimics.iter().map(|m| (m.follower, m)).collect();
    let mut resolved = Vec::with_capacity(mimics.len());
    for m in mimics {
        let (mut multiplier, mut offset) = (m.multiplier, m.offset);
        let mut followed = vec![specs[m.follower].name.clone()];
        let mut leader_name = m.leader.as_str();
        // Each step follows one more mimic relation; more steps than joints is a loop.
        loop {
            let leader = leader_index(robot, &index_of, leader_name, &followed, base, tip)?;
            followed.push(leader_name.to_string());
            match relation_of.get(&leader) {
                None => {
                    resolved.push((m.follower, leader, multiplier, offset));
                    break;
                }
                Some(next) if followed.len() <= specs.len() => {
                    offset += multiplier * next.offset;
                    multiplier *= next.multiplier;
                    leader_name = next.leader.as_str();
                }
                Some(_) => {
                    return Err(urdf_error(format!(
                        "mimic joints form a loop: {}",
                        followed.join(" -> ")
                    )))
                }
            }
        }
    }
    for (follower, leader, multiplier, offset) in resolved {
        check_finite(
            &format!("joint {} mimic (composed)", specs[follower].name),
            &[multiplier, offset],
        )?;
        specs[follower].mimic = Some(Mimic {
            leader,
            multiplier,
            offset,
        });
    }
    Ok(())
}

/// Index in the chain of the moving joint `name`, or why it cannot lead.
fn leader_index(
    robot: &Robot,
    index_of: &HashMap<&str, usize>,
    name: &str,
    followed: &[String],
    base: &str,
    tip: &str,
) -> Result<usize> {
    if let Some(&i) = index_of.get(name) {
        return Ok(i);
    }
    let chain = followed.join(" -> ");
    let why = match robot.joints.iter().find(|j| j.name == name) {
        None => "is not a joint of the document".to_string(),
        Some(j) if j.joint_type == JointType::Fixed => "is a fixed joint".to_string(),
        Some(_) => format!(
            "is not on the chain from {base:?} to {tip:?} (choose base_link and tip_link \
             so that the chain holds it)"
        ),
    };
    Err(urdf_error(format!(
        "mimic joint {chain} follows joint {name:?}, which {why}"
    )))
}
