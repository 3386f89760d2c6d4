//! Exact geometry of a link ([`ExactGeometry`]): its collision meshes as
//! triangle meshes and its collision primitives as they are, in the
//! link's frame, for the checker's narrow phase (`checker/exact.rs`).
//!
//! The proxies (spheres and capsules) that cover a link are the broad
//! phase: they hold every point of the link's geometry, so a pair they call
//! apart is apart. A pair they call closer than the margin is decided here,
//! on the geometry the proxies were made from (what MoveIt's and
//! MotionBenchMaker's judges check: a triangle mesh against a triangle mesh
//! or a primitive). A triangle mesh has no closed form, so the queries go
//! through parry3d-f64 (BVH over the triangles, GJK per triangle pair),
//! each pair of meshes first by their convex hulls (`exact_hull.rs`): hulls
//! apart by the limit mean meshes apart by it.
//!
//! As for triangle-based checkers (coal, FCL), a mesh is its surface: an
//! object wholly inside a closed mesh, touching no triangle, is not seen.
//!
//! Units: metres; poses are rigid [`Transform`]s.

use std::sync::Arc;

use nalgebra::{Point3, Rotation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{
    Ball, Capsule, Cuboid, Cylinder, HalfSpace, Shape as ParryShape, SharedShape,
};

use super::exact_hull::{hull_closer_than_shape, hull_of, hulls_closer, parts_closer, Hull};
pub use super::exact_tree::ExactGap;
use super::exact_tree::{meshes_closer, meshes_gap, Gap};
use super::mesh::TriMesh;
use super::shape::{Proxy, Shape};
use crate::model::Transform;

/// The collision geometry of one link, exact: triangle meshes and
/// primitives (spheres, capsules, boxes, cylinders), each at a pose in the
/// link's frame. Immutable and shared ([`Arc`] parts), `Send + Sync`.
///
/// Two values are equal when they share their parts (the same meshes read
/// once), not when their triangles happen to agree.
#[derive(Clone, Default)]
pub struct ExactGeometry {
    parts: Vec<(Transform, SharedShape)>,
    /// Per part: for a triangle mesh, its convex hull and the most any
    /// vertex lies outside it (m, the hull's numerical slack); `None` for
    /// a primitive (convex already) or a mesh without a hull.
    hulls: Vec<Option<Hull>>,
    triangles: usize,
}

impl std::fmt::Debug for ExactGeometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactGeometry")
            .field("parts", &self.parts.len())
            .field("triangles", &self.triangles)
            .finish()
    }
}

impl PartialEq for ExactGeometry {
    fn eq(&self, other: &ExactGeometry) -> bool {
        self.parts.len() == other.parts.len()
            && self
                .parts
                .iter()
                .zip(&other.parts)
                .all(|((pa, a), (pb, b))| pa == pb && Arc::ptr_eq(&a.0, &b.0))
    }
}

/// Farthest a distance query looks (m): beyond it, pairs are reported at
/// this distance (no robot pair the proxies call close is that far apart).
const FAR: f64 = 1e3;

impl ExactGeometry {
    /// An empty geometry (add parts with [`ExactGeometry::push_mesh`] and
    /// [`ExactGeometry::push_shape`]).
    pub fn new() -> ExactGeometry {
        ExactGeometry::default()
    }

    /// Adds `mesh` (vertices in its own frame, m) at `pose` in the link's
    /// frame. The triangle mesh is built once and shared by every clone.
    pub fn push_mesh(&mut self, pose: Transform, mesh: &TriMesh) {
        self.push_shared(pose, shared_mesh(mesh), mesh.triangles().len());
    }

    /// Adds an already built triangle mesh ([`shared_mesh`]) of `triangles`
    /// triangles at `pose` in the link's frame.
    /// Its convex hull is built here, once per part.
    pub fn push_shared(&mut self, pose: Transform, shape: SharedShape, triangles: usize) {
        self.hulls.push(shape.as_trimesh().and_then(hull_of));
        self.parts.push((pose, shape));
        self.triangles += triangles;
    }

    /// Adds the primitive `shape` (its own frame: centred, axis `z`) at
    /// `pose` in the link's frame.
    pub fn push_shape(&mut self, pose: Transform, shape: &Shape) {
        let (local, part) = parry_shape(shape);
        self.parts.push((pose * local, part));
        self.hulls.push(None);
    }

    /// Adds a proxy (a sphere or capsule in the link's frame) as exact
    /// geometry: for links whose collision elements are spheres and
    /// capsules, which their proxies are exactly.
    pub fn push_proxy(&mut self, proxy: &Proxy) {
        let shape = match *proxy {
            Proxy::Sphere { radius, .. } => SharedShape::ball(radius),
            Proxy::Capsule { a, b, radius } => SharedShape::capsule(vec(&a), vec(&b), radius),
        };
        let at = match *proxy {
            Proxy::Sphere { center, .. } => Transform::translation(center.x, center.y, center.z),
            Proxy::Capsule { .. } => Transform::identity(),
        };
        self.parts.push((at, shape));
        self.hulls.push(None);
    }

    /// Number of parts (meshes and primitives).
    pub fn n_parts(&self) -> usize {
        self.parts.len()
    }

    /// Number of its meshes that keep a convex hull (the narrow phase's
    /// middle layer: meshes whose hulls are apart are apart).
    pub fn n_hulls(&self) -> usize {
        self.hulls.iter().flatten().count()
    }

    /// Number of triangles over its meshes.
    pub fn n_triangles(&self) -> usize {
        self.triangles
    }

    /// Whether it has no parts.
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Whether this geometry at `at` (its link's world pose) and `other` at
    /// `other_at` are closer than `limit` (m): they overlap or touch, or
    /// (for `limit > 0`) some points are less than `limit` apart. For
    /// `limit < 0` (an allowed overlap) the depth of overlapping meshes is
    /// not known, so any contact counts (conservative).
    pub fn closer_than(
        &self,
        at: &Transform,
        other: &ExactGeometry,
        other_at: &Transform,
        limit: f64,
    ) -> bool {
        self.parts.iter().zip(&self.hulls).any(|((pa, a), ha)| {
            let pose_a = pose(&(at * pa));
            other.parts.iter().zip(&other.hulls).any(|((pb, b), hb)| {
                let pose_b = pose(&(other_at * pb));
                hulls_closer(&pose_a, ha, a, &pose_b, hb, b, limit)
                    && shapes_closer(&pose_a, &**a, &pose_b, &**b, limit)
            })
        })
    }

    /// Whether this geometry at `at` and the world `shape` at `shape_at`
    /// are closer than `limit` (m), as [`ExactGeometry::closer_than`].
    pub fn closer_than_shape(
        &self,
        at: &Transform,
        shape: &Shape,
        shape_at: &Transform,
        limit: f64,
    ) -> bool {
        let (local, b) = WorldPart::of(shape);
        let pose_b = pose(&(shape_at * local));
        self.parts.iter().zip(&self.hulls).any(|((pa, a), ha)| {
            let pose_a = pose(&(at * pa));
            hull_closer_than_shape(&pose_a, ha, &pose_b, b.shape(), limit)
                && shapes_closer(&pose_a, &**a, &pose_b, b.shape(), limit)
        })
    }

    /// The least distance between this geometry at `at` and `other` at
    /// `other_at`, with its witness points; `None` when they touch or
    /// overlap.
    pub fn gap(
        &self,
        at: &Transform,
        other: &ExactGeometry,
        other_at: &Transform,
    ) -> Option<ExactGap> {
        let mut best: Option<ExactGap> = None;
        for ((pa, a), ha) in self.parts.iter().zip(&self.hulls) {
            let pose_a = pose(&(at * pa));
            for ((pb, b), hb) in other.parts.iter().zip(&other.hulls) {
                let cap = best.map_or(FAR, |g| g.distance);
                let pose_b = pose(&(other_at * pb));
                if !hulls_closer(&pose_a, ha, a, &pose_b, hb, b, cap) {
                    continue; // apart by the cap or more: nothing nearer here
                }
                match shapes_gap(&pose_a, &**a, &pose_b, &**b, cap) {
                    Gap::Touching => return None,
                    Gap::Apart(g) if best.map_or(true, |b| g.distance < b.distance) => {
                        best = Some(g)
                    }
                    _ => {}
                }
            }
        }
        best
    }

    /// [`ExactGeometry::gap`] against the world `shape` at `shape_at`.
    pub fn gap_to_shape(
        &self,
        at: &Transform,
        shape: &Shape,
        shape_at: &Transform,
    ) -> Option<ExactGap> {
        let (local, b) = WorldPart::of(shape);
        let pose_b = pose(&(shape_at * local));
        let mut best: Option<ExactGap> = None;
        for ((pa, a), ha) in self.parts.iter().zip(&self.hulls) {
            let cap = best.map_or(FAR, |g| g.distance);
            let pose_a = pose(&(at * pa));
            if !hull_closer_than_shape(&pose_a, ha, &pose_b, b.shape(), cap) {
                continue;
            }
            match shapes_gap(&pose_a, &**a, &pose_b, b.shape(), cap) {
                Gap::Touching => return None,
                Gap::Apart(g) if best.map_or(true, |b| g.distance < b.distance) => best = Some(g),
                _ => {}
            }
        }
        best
    }
}

/// The triangle mesh of `mesh` for parry (built once; share the result).
pub fn shared_mesh(mesh: &TriMesh) -> SharedShape {
    let vertices = mesh.vertices().iter().map(vec).collect();
    // `TriMesh::new` refuses only an empty index list, which a `TriMesh` of
    // ours never has; a refusal leaves a mesh of no triangles out.
    SharedShape::trimesh(vertices, mesh.triangles().to_vec())
        .unwrap_or_else(|_| SharedShape::ball(0.0))
}

fn shapes_closer(pa: &Pose, a: &dyn ParryShape, pb: &Pose, b: &dyn ParryShape, limit: f64) -> bool {
    if let (Some(ma), Some(mb)) = (a.as_trimesh(), b.as_trimesh()) {
        return meshes_closer(pa, ma, pb, mb, limit);
    }
    parts_closer(pa, a, pb, b, limit)
}

fn shapes_gap(pa: &Pose, a: &dyn ParryShape, pb: &Pose, b: &dyn ParryShape, cap: f64) -> Gap {
    if let (Some(ma), Some(mb)) = (a.as_trimesh(), b.as_trimesh()) {
        return meshes_gap(pa, ma, pb, mb, cap);
    }
    match query::closest_points(pa, a, pb, b, cap) {
        Ok(ClosestPoints::WithinMargin(p, q)) => {
            let distance = (p - q).length();
            if distance > 0.0 {
                Gap::Apart(ExactGap {
                    distance,
                    point_a: Point3::new(p.x, p.y, p.z),
                    point_b: Point3::new(q.x, q.y, q.z),
                })
            } else {
                Gap::Touching
            }
        }
        Ok(ClosestPoints::Disjoint) => Gap::Beyond,
        Ok(ClosestPoints::Intersecting) | Err(_) => Gap::Touching,
    }
}

/// A smoothik shape as parry's, with the pose of parry's frame in the
/// shape's (parry's cylinders stand along `y`, ours along `z`).
fn parry_shape(shape: &Shape) -> (Transform, SharedShape) {
    let (local, part) = WorldPart::of(shape);
    let shared = match part {
        WorldPart::Ball(b) => SharedShape::new(b),
        WorldPart::Capsule(c) => SharedShape::new(c),
        WorldPart::Cuboid(c) => SharedShape::new(c),
        WorldPart::Cylinder(c) => SharedShape::new(c),
        WorldPart::HalfSpace(h) => SharedShape::new(h),
    };
    (local, shared)
}

/// A primitive as a parry shape by value (no allocation: the world
/// objects' queries build it per call), with its pose in the primitive's
/// frame (parry's cylinder axis is `y`, ours `z`; a half-space sits at
/// its offset).
enum WorldPart {
    Ball(Ball),
    Capsule(Capsule),
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    HalfSpace(HalfSpace),
}

impl WorldPart {
    fn of(shape: &Shape) -> (Transform, WorldPart) {
        let id = Transform::identity();
        match *shape {
            Shape::Sphere { radius } => (id, WorldPart::Ball(Ball::new(radius))),
            Shape::Capsule { radius, length } => {
                (id, WorldPart::Capsule(Capsule::new_z(0.5 * length, radius)))
            }
            Shape::Box { size } => (
                id,
                WorldPart::Cuboid(Cuboid::new(Vector::new(
                    0.5 * size[0],
                    0.5 * size[1],
                    0.5 * size[2],
                ))),
            ),
            Shape::Cylinder { radius, length } => (
                Transform::from_parts(
                    Default::default(),
                    Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
                ),
                WorldPart::Cylinder(Cylinder::new(0.5 * length, radius)),
            ),
            Shape::HalfSpace { normal, offset } => {
                let n = Vector3::from(normal);
                let t = n * offset;
                (
                    Transform::translation(t.x, t.y, t.z),
                    WorldPart::HalfSpace(HalfSpace::new(Vector::new(n.x, n.y, n.z))),
                )
            }
        }
    }

    fn shape(&self) -> &dyn ParryShape {
        match self {
            WorldPart::Ball(b) => b,
            WorldPart::Capsule(c) => c,
            WorldPart::Cuboid(c) => c,
            WorldPart::Cylinder(c) => c,
            WorldPart::HalfSpace(h) => h,
        }
    }
}

fn vec(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// A rigid transform as parry's pose.
fn pose(t: &Transform) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&t.rotation);
    let v = t.translation.vector;
    Pose::from_parts(
        Vector::new(v.x, v.y, v.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}
