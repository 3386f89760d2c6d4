//! The collision geometry of the robot a chain belongs to: its collision
//! geoms, each fixed to a frame of the model, and the body pairs MuJoCo
//! never checks against each other.
//!
//! The robot's bodies are the base body (unless it is the world) and every
//! body below it, or, for a chain from the world, the body tree the chain
//! starts in. A body on the chain moves with the last chain joint above it;
//! a body off the chain (a finger, a camera mount) is held at the pose the
//! XML gives it (its joints at their `ref`), fixed to the frame of its
//! nearest chain ancestor; a body below a free joint off the chain is not
//! part of the robot. World geoms (floors, tables) and other trees
//! (objects, another arm) are the scene, not the robot. The collision core
//! turns these into a [`crate::collision::CollisionModel`] (its `mjcf.rs`).
//!
//! Pairs left out ([`AllowedPair`]), as MuJoCo's collision filter
//! (`mj_collision`) leaves them out: bodies of one weld group (no joint
//! between them), a body and its parent's weld group (parent-child
//! filtering, unless `<option><flag filterparent="disable">`), each
//! `<contact><exclude body1 body2>`, and bodies fixed to the same frame of
//! the model (they cannot move relative to each other in this model).

use std::collections::HashMap;

use super::compiler::{mesh_name, Compilers};
use super::defaults::{Defaults, MAIN};
use super::element::Document;
use super::geoms::GeomShape;
use super::joints::JointType;
use super::path::ChainPath;
use super::tree::BodyTree;
use super::{attrs::Attrs, chain::BodyFrames};
use crate::error::Result;
use crate::model::Transform;

/// One collision geom of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionGeom {
    /// The geom's name, or `BODY/geom<k>` (its index in the body) when unnamed.
    pub name: String,
    /// Shape and size.
    pub shape: GeomShape,
    /// Pose in its body's frame.
    pub pose: Transform,
    /// MuJoCo's `contype` bit mask (two geoms can touch when `contype1 &
    /// conaffinity2` or `contype2 & conaffinity1` is not 0).
    pub contype: i64,
    /// MuJoCo's `conaffinity` bit mask.
    pub conaffinity: i64,
}

/// One body of the robot that has collision geoms.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionBody {
    /// The body's name (`body<i>` with MuJoCo's body id when unnamed).
    pub name: String,
    /// The kinematic frame the body rides on: 0 for the chain's root
    /// frame, `i >= 1` for the frame of model joint `i - 1` after its
    /// motion (as [`crate::Workspace`] numbers frames).
    pub frame: usize,
    /// The body's frame in that kinematic frame.
    pub offset: Transform,
    /// Its collision geoms.
    pub geoms: Vec<CollisionGeom>,
}

/// Why a body pair is never checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllowReason {
    /// No joint between them: one rigid weld group (MuJoCo never checks it).
    Welded,
    /// One is in the weld group of the other's parent (MuJoCo's
    /// parent-child filtering).
    Adjacent,
    /// A `<contact><exclude>` names them.
    Excluded,
    /// They ride on the same kinematic frame of the model (bodies off the
    /// chain are held at their XML pose), so their distance never changes.
    Rigid,
}

/// A body pair never checked, by indices into [`MjcfCollision::bodies`] (`a < b`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AllowedPair {
    /// First body.
    pub a: usize,
    /// Second body.
    pub b: usize,
    /// The first reason that applies, in the order of [`AllowReason`].
    pub reason: AllowReason,
}

/// The robot's collision geometry.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MjcfCollision {
    /// Bodies with at least one collision geom, in MuJoCo's body order.
    pub bodies: Vec<CollisionBody>,
    /// Body pairs never checked (the allowed-collision matrix).
    pub allowed: Vec<AllowedPair>,
}

/// Reads the collision geometry of the robot of `path`.
pub(super) fn read(
    doc: &Document,
    defaults: &Defaults,
    compilers: &Compilers,
    tree: &BodyTree<'_>,
    path: &ChainPath<'_, '_>,
    frames: &BodyFrames,
) -> Result<MjcfCollision> {
    let meshes = mesh_assets(doc, defaults, compilers)?;
    let placed = place_bodies(tree, path, frames);
    let mut out = MjcfCollision::default();
    let mut index_of: HashMap<usize, usize> = HashMap::new();
    for &(body, joint, offset) in &placed {
        let name = match tree.bodies[body].name.as_str() {
            "" => format!("body{body}"),
            n => n.to_string(),
        };
        let mut geoms = Vec::new();
        for (k, geom) in tree.bodies[body].geoms.iter().enumerate() {
            if !geom.collision {
                continue;
            }
            let mut shape = geom.shape.clone();
            if let GeomShape::Mesh { name, file, scale } = &mut shape {
                if let Some((path, s)) = meshes.get(name.as_str()) {
                    *file = path.clone();
                    *scale = *s;
                }
            }
            geoms.push(CollisionGeom {
                name: geom
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("{name}/geom{k}")),
                shape,
                pose: geom.pose,
                contype: geom.masks.0,
                conaffinity: geom.masks.1,
            });
        }
        if geoms.is_empty() {
            continue;
        }
        index_of.insert(body, out.bodies.len());
        out.bodies.push(CollisionBody {
            name,
            frame: joint.map_or(0, |j| j + 1),
            offset,
            geoms,
        });
    }
    out.allowed = allowed_pairs(doc, tree, &out, &index_of)?;
    Ok(out)
}

/// Every body of the robot with the model joint it moves with and its pose
/// in that joint's frame, in MuJoCo's body order.
fn place_bodies(
    tree: &BodyTree<'_>,
    path: &ChainPath<'_, '_>,
    frames: &BodyFrames,
) -> Vec<(usize, Option<usize>, Transform)> {
    let root = if path.base == 0 {
        path.bodies[0]
    } else {
        path.base
    };
    let mut placed: HashMap<usize, (Option<usize>, Transform)> =
        frames.iter().map(|&(b, j, t)| (b, (j, t))).collect();
    if path.base != 0 {
        placed.insert(path.base, (None, Transform::identity()));
    }
    let mut out = Vec::new();
    for body in root..tree.bodies.len() {
        if !tree.is_at_or_above(root, body) {
            continue;
        }
        if !placed.contains_key(&body) {
            let Some(parent) = tree.bodies[body].parent else {
                continue;
            };
            let Some(&(joint, pose)) = placed.get(&parent) else {
                continue;
            };
            if tree.bodies[body]
                .joints
                .iter()
                .any(|j| j.kind == JointType::Free)
            {
                continue;
            }
            placed.insert(body, (joint, pose * tree.bodies[body].pose));
        }
        let (joint, pose) = placed[&body];
        out.push((body, joint, pose));
    }
    out
}

/// A mesh asset: its file (resolved with meshdir), if any, and its scale.
type MeshAsset = (Option<std::path::PathBuf>, [f64; 3]);

/// Mesh assets by name.
fn mesh_assets(
    doc: &Document,
    defaults: &Defaults,
    compilers: &Compilers,
) -> Result<HashMap<String, MeshAsset>> {
    let mut out = HashMap::new();
    for asset in doc.root.children_named("asset") {
        for mesh in asset.children_named("mesh") {
            let class = defaults.class_of(doc, mesh, MAIN)?;
            let attrs = Attrs::new(doc, mesh, class.of("mesh"));
            let file = attrs.text("file");
            let name = match (mesh.attr("name"), file) {
                (Some(n), _) => n.to_string(),
                (None, Some(f)) => mesh_name(f),
                (None, None) => continue,
            };
            let scale = attrs.floats::<3>("scale", [1.0; 3], false)?;
            let path = file.map(|f| compilers.of(mesh).mesh_path(f));
            out.insert(name, (path, scale));
        }
    }
    Ok(out)
}

/// The body pairs never checked (see the module documentation).
fn allowed_pairs(
    doc: &Document,
    tree: &BodyTree<'_>,
    collision: &MjcfCollision,
    index_of: &HashMap<usize, usize>,
) -> Result<Vec<AllowedPair>> {
    let filter_parent = filter_parent(doc)?;
    let weld = |b: usize| -> usize {
        let mut current = b;
        loop {
            let body = &tree.bodies[current];
            if current == 0 || !body.joints.is_empty() || body.mocap {
                return current;
            }
            current = body.parent.unwrap_or(0);
        }
    };
    let weld_parent = |w: usize| tree.bodies[w].parent.map_or(0, weld);
    let mut excluded: Vec<(usize, usize)> = Vec::new();
    for section in doc.root.children_named("contact") {
        for exclude in section.children_named("exclude") {
            let ends = (
                exclude.attr("body1").and_then(|n| tree.body(n)),
                exclude.attr("body2").and_then(|n| tree.body(n)),
            );
            if let (Some(a), Some(b)) = ends {
                excluded.push((a, b));
            }
        }
    }
    let bodies: Vec<(usize, usize)> = index_of.iter().map(|(&b, &i)| (i, b)).collect();
    let mut by_index: Vec<usize> = vec![0; collision.bodies.len()];
    for (i, b) in bodies {
        by_index[i] = b;
    }
    let mut out = Vec::new();
    for a in 0..by_index.len() {
        for b in a + 1..by_index.len() {
            let (ba, bb) = (by_index[a], by_index[b]);
            let (wa, wb) = (weld(ba), weld(bb));
            let reason = if wa == wb {
                Some(AllowReason::Welded)
            } else if filter_parent
                && wa != 0
                && wb != 0
                && (wa == weld_parent(wb) || wb == weld_parent(wa))
            {
                Some(AllowReason::Adjacent)
            } else if excluded
                .iter()
                .any(|&(x, y)| (x, y) == (ba, bb) || (x, y) == (bb, ba))
            {
                Some(AllowReason::Excluded)
            } else if collision.bodies[a].frame == collision.bodies[b].frame {
                Some(AllowReason::Rigid)
            } else {
                None
            };
            if let Some(reason) = reason {
                out.push(AllowedPair { a, b, reason });
            }
        }
    }
    Ok(out)
}

/// Whether MuJoCo's parent-child filtering is on (`<option><flag filterparent>`).
fn filter_parent(doc: &Document) -> Result<bool> {
    let mut on = true;
    for option in doc.root.children_named("option") {
        for flag in option.children_named("flag") {
            let attrs = Attrs::own(doc, flag);
            on = attrs.keyword(
                "filterparent",
                &["enable", "disable"],
                if on { "enable" } else { "disable" },
            )? == "enable";
        }
    }
    Ok(on)
}
