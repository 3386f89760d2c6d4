//! [`Checker`]: a robot's proxies and a scene compiled for queries.
//!
//! Build one per (robot, collision model, scene) and share it across
//! threads; each thread keeps a [`CollisionWorkspace`]. Every query first
//! runs forward kinematics into the workspace, then a broad phase (each
//! link's bounding sphere against the other links' and against the world
//! elements' axis-aligned boxes, gathered by one pass over them, or found
//! through a bounding volume hierarchy for the distances of large scenes)
//! and the closed forms of
//! [`crate::collision::distance`] on the pairs that survive it; links
//! covered by spheres only take the sphere fast paths (`spheres.rs`: each
//! sphere tested in its link's frame against a ball about the other side
//! first, so that only the survivors are moved to the world; boxes in their
//! own frames). Pairs that the robot's ACM or the scene allows are never
//! looked at (the pairs to check are listed once, when the checker is
//! built). No query allocates.
//!
//! - [`Checker::in_collision`]: whether any pair is closer than a margin
//!   (stops at the first confirmed: a pair the proxies call closer is
//!   tested again on the links' exact geometry when both ends have it,
//!   `exact.rs`);
//! - [`Checker::distance`]: the least signed distance, its pair, and its
//!   gradient with respect to `q`;
//! - [`Checker::contacts`]: every pair closer than an influence distance,
//!   each with its contact, for constraints in a solver loop
//!   ([`Checker::contact_gradient`] gives a pair's row);
//! - batches over many configurations (`batch.rs`), and the swept-volume
//!   bound for certifying a joint-space segment (`swept.rs`).

mod batch;
mod boolean;
mod bvh;
mod element;
mod exact;
mod groups;
mod layout;
mod nearest;
mod search;
mod spheres;
mod swept;

use std::sync::Arc;

use nalgebra::Point3;

pub use swept::EdgeCheck;

use super::distance::Contact;
use super::model::CollisionModel;
use super::scene::Scene;
use super::shape::Proxy;
use crate::error::Result;
use crate::kinematics::{fk, Workspace};
use crate::model::{Model, Transform};
use layout::{RobotLayout, WorldLayout};

/// The other side of a pair: a link of the robot or an object of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairEnd {
    /// Index among the collision model's links ([`CollisionModel::links`]).
    Link(usize),
    /// Index among the scene's objects ([`Scene::objects`]).
    Object(usize),
}

/// One checked pair and its contact: link `link` (its witness is
/// `contact.point_a`) against `other` (`contact.point_b`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact {
    /// The robot link (index among the collision model's links).
    pub link: usize,
    /// The other link or the scene object.
    pub other: PairEnd,
    /// Signed distance, witness points and normal, in the world frame.
    pub contact: Contact,
}

/// A robot's collision model and a scene, compiled for queries.
///
/// Immutable; clone it cheaply (the robot part is shared) or derive one
/// for another scene with [`Checker::with_scene`].
#[derive(Debug, Clone)]
pub struct Checker {
    model: Arc<Model>,
    collision: Arc<CollisionModel>,
    robot: Arc<RobotLayout>,
    world: WorldLayout,
}

/// Per-thread scratch of a [`Checker`]: the kinematic frames, the world
/// positions of the proxies, and the gradient of the last
/// [`Checker::distance`].
#[derive(Debug, Clone)]
pub struct CollisionWorkspace {
    /// Kinematics scratch (frames of the last query's configuration).
    pub kinematics: Workspace,
    /// Gradient of the last [`Checker::distance`] with respect to `q` [m/rad or 1], `(dof,)`.
    pub gradient: Vec<f64>,
    centers: Vec<Point3<f64>>,
    proxies: Vec<Proxy>,
    ready: Vec<bool>,
    inflate: Vec<f64>,
    /// Indices of the world elements near the whole robot (boolean check).
    near: Vec<u32>,
    /// Their boxes (centre, half extents), in the same order.
    near_boxes: Vec<[f64; 6]>,
    /// Lower bounds of every candidate pair (nearest-pair search).
    bounds: Vec<f64>,
    /// Per proxy: its centre in the world (m), for the spheres of links of
    /// spheres only that the last filter let through.
    wx: Vec<f64>,
    wy: Vec<f64>,
    wz: Vec<f64>,
    /// Sphere indices near the other side of a pair (scratch).
    near_a: Vec<u32>,
    near_b: Vec<u32>,
    /// The last sphere filter's survivors by group (`spheres.rs`).
    spans: Vec<spheres::Span>,
    /// Pairs the exact narrow phase measures (`exact.rs`).
    exact_pairs: Vec<PairContact>,
}

impl Checker {
    /// Compiles `collision` for `model` and `scene` (`None` for self-collision only).
    ///
    /// Errors: [`crate::Error::CollisionModelMismatch`] when the collision
    /// model was made for another number of kinematic frames.
    pub fn new(
        model: &Model,
        collision: &CollisionModel,
        scene: Option<&Scene>,
    ) -> Result<Checker> {
        collision.check_fits(model)?;
        let robot = RobotLayout::new(model, collision);
        let world = WorldLayout::new(&robot, scene);
        Ok(Checker {
            model: Arc::new(model.clone()),
            collision: Arc::new(collision.clone()),
            robot: Arc::new(robot),
            world,
        })
    }

    /// The same robot against another scene (the robot's layout is shared).
    pub fn with_scene(&self, scene: Option<&Scene>) -> Checker {
        Checker {
            model: Arc::clone(&self.model),
            collision: Arc::clone(&self.collision),
            robot: Arc::clone(&self.robot),
            world: WorldLayout::new(&self.robot, scene),
        }
    }

    /// A workspace for this checker's robot.
    pub fn workspace(&self) -> CollisionWorkspace {
        let n = self.robot.len();
        CollisionWorkspace {
            kinematics: Workspace::new(&self.model),
            gradient: vec![0.0; self.model.dof()],
            centers: vec![Point3::origin(); n],
            proxies: self.robot.proxies.clone(),
            ready: vec![false; n],
            inflate: vec![0.0; n],
            bounds: Vec::with_capacity(self.world.self_pairs.len() + self.world.elements.len()),
            near: Vec::with_capacity(self.world.elements.len()),
            near_boxes: Vec::with_capacity(self.world.elements.len()),
            wx: vec![0.0; self.robot.proxies.len()],
            wy: vec![0.0; self.robot.proxies.len()],
            wz: vec![0.0; self.robot.proxies.len()],
            near_a: Vec::with_capacity(self.robot.proxies.len()),
            near_b: Vec::with_capacity(self.robot.proxies.len()),
            spans: Vec::with_capacity(self.robot.groups.len() + 1),
            exact_pairs: Vec::new(),
        }
    }

    /// The robot's kinematic model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The collision model.
    pub fn collision(&self) -> &CollisionModel {
        &self.collision
    }

    /// Number of link pairs checked (after the robot's ACM and the scene's allowed pairs).
    pub fn n_self_pairs(&self) -> usize {
        self.world.self_pairs.len()
    }

    /// Number of world elements (shapes, and one per point of a point cloud).
    pub fn n_world_elements(&self) -> usize {
        self.world.elements.len()
    }

    /// The name of a pair's end: a link's or a scene object's.
    pub fn name(&self, end: PairEnd) -> &str {
        match end {
            PairEnd::Link(i) => &self.collision.links()[i].name,
            PairEnd::Object(i) => &self.world.objects[i],
        }
    }

    /// Runs forward kinematics for `q` with the world pose `base` of the
    /// chain's root, and places the link bounding spheres.
    fn place(&self, ws: &mut CollisionWorkspace, base: &Transform, q: &[f64]) {
        fk::update_frames_from(&self.model, &mut ws.kinematics, base, q);
        let frames = &ws.kinematics.frames;
        for ((slot, &f), c) in ws
            .centers
            .iter_mut()
            .zip(&self.robot.frame)
            .zip(&self.robot.center)
        {
            // Written out: nalgebra's generic product costs several times the 9 multiply-adds.
            let (m, t) = (frames[f].rotation.matrix(), &frames[f].translation.vector);
            *slot = Point3::new(
                m[(0, 0)] * c.x + m[(0, 1)] * c.y + m[(0, 2)] * c.z + t.x,
                m[(1, 0)] * c.x + m[(1, 1)] * c.y + m[(1, 2)] * c.z + t.y,
                m[(2, 0)] * c.x + m[(2, 1)] * c.y + m[(2, 2)] * c.z + t.z,
            );
        }
        ws.ready.fill(false);
    }

    /// The world positions of link `l`'s proxies, computed once per query.
    #[inline]
    fn link_proxies<'w>(&self, ws: &'w mut CollisionWorkspace, l: usize) -> &'w [Proxy] {
        let (start, end) = self.robot.range[l];
        if !ws.ready[l] {
            let frame = ws.kinematics.frames[self.robot.frame[l]];
            for (dst, src) in ws.proxies[start..end]
                .iter_mut()
                .zip(&self.robot.proxies[start..end])
            {
                *dst = src.transformed(&frame);
            }
            ws.ready[l] = true;
        }
        &ws.proxies[start..end]
    }
}
