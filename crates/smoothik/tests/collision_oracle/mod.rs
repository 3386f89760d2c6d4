//! The exact proxy oracle shared by the collision tests: parry3d-f64's
//! exact point projections, minimised densely along a proxy's axis (no
//! code shared with the closed forms under test); and an exact check of
//! every pair a checker checks (its self pairs by name, every link against
//! every scene object the scene does not allow), by parry's GJK distance
//! between the shapes (0 when they touch or overlap), for scenes of shapes
//! only (no point clouds); and random scenes.
#![allow(dead_code)]

use nalgebra::{Point3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, HalfSpace, Segment, SharedShape};
use smoothik::collision::{Checker, Geometry, Proxy, Scene, Shape};
use smoothik::kinematics::{fk, Workspace};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::Transform;

pub fn v(p: &Vector3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

pub fn parry_pose(t: &Transform) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&t.rotation);
    let rot = parry3d_f64::math::Rotation::from_xyzw(q.i, q.j, q.k, q.w);
    Pose::from_parts(v(&t.translation.vector), rot)
}

/// The parry shape and pose of one of ours (parry's cylinder is along y).
pub fn parry_shape(pose: &Transform, shape: &Shape) -> (Pose, SharedShape) {
    let p = parry_pose(pose);
    match *shape {
        Shape::Sphere { radius } => (p, SharedShape::new(Ball::new(radius))),
        Shape::Capsule { radius, length } => {
            (p, SharedShape::new(Capsule::new_z(0.5 * length, radius)))
        }
        Shape::Box { size } => (
            p,
            SharedShape::new(Cuboid::new(Vector::new(
                0.5 * size[0],
                0.5 * size[1],
                0.5 * size[2],
            ))),
        ),
        Shape::Cylinder { radius, length } => {
            let y_to_z = nalgebra::Rotation3::from_axis_angle(
                &Vector3::x_axis(),
                std::f64::consts::FRAC_PI_2,
            );
            let t = pose * Transform::from_parts(nalgebra::Translation3::identity(), y_to_z);
            (
                parry_pose(&t),
                SharedShape::new(Cylinder::new(0.5 * length, radius)),
            )
        }
        Shape::HalfSpace { normal, offset } => {
            let n = pose.rotation * Vector3::from(normal);
            let origin = pose * Point3::from(Vector3::from(normal) * offset);
            let plane = Pose::from_translation(v(&origin.coords));
            (plane, SharedShape::new(HalfSpace::new(v(&n).normalize())))
        }
    }
}

pub fn parry_proxy(p: &Proxy) -> (Pose, SharedShape) {
    let (a, b) = p.ends();
    (
        Pose::IDENTITY,
        SharedShape::new(Capsule::new(v(&a.coords), v(&b.coords), p.radius())),
    )
}

/// parry's signed distance from a world point to a shape: its exact point
/// projection onto the boundary, negative when the point is inside.
/// parry 0.31 projects points inside a cylinder wrongly (deeper than the
/// half-length), so there the depth is the elementary `min(R - rho, H - |z|)`.
pub fn signed_point(shape: &(Pose, SharedShape), p: &Point3<f64>) -> f64 {
    let proj = shape.1.project_point(&shape.0, v(&p.coords), false);
    let gap = (proj.point - v(&p.coords)).length();
    if !proj.is_inside {
        return gap;
    }
    if let Some(c) = shape.1.as_cylinder() {
        let local = shape.0.inverse_transform_point(v(&p.coords));
        let rho = local.x.hypot(local.z);
        return -(c.radius - rho).min(c.half_height - local.y.abs());
    }
    -gap
}

/// The oracle: the least over the proxy's segment of parry's signed point
/// distance to the other shape, minus the proxy's radius. The signed
/// distance to a convex shape is convex along the segment, so a dense scan
/// (201 points) brackets the minimum and a ternary search finishes it;
/// neither step shares code with the closed forms under test.
pub fn oracle(proxy: &Proxy, shape: &(Pose, SharedShape)) -> f64 {
    let (a, b) = proxy.ends();
    let f = |t: f64| signed_point(shape, &(a + (b - a) * t));
    const N: usize = 200;
    let (mut best, mut k) = (f64::INFINITY, 0);
    for i in 0..=N {
        let value = f(i as f64 / N as f64);
        if value < best {
            best = value;
            k = i;
        }
    }
    let (mut lo, mut hi) = (
        k.saturating_sub(1) as f64 / N as f64,
        (k + 1).min(N) as f64 / N as f64,
    );
    for _ in 0..120 {
        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if f(m1) < f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    best.min(f(0.5 * (lo + hi))) - proxy.radius()
}

/// The exact signed distance of two proxies (world frame, m): `a`'s axis
/// scanned against `b`'s segment, less `b`'s radius.
pub fn proxy_pair(a: &Proxy, b: &Proxy) -> f64 {
    let (b0, b1) = b.ends();
    let segment = SharedShape::new(Segment::new(v(&b0.coords), v(&b1.coords)));
    oracle(a, &(Pose::IDENTITY, segment)) - b.radius()
}

fn gap(a: &(Pose, SharedShape), b: &(Pose, SharedShape)) -> f64 {
    query::distance(&a.0, a.1.as_ref(), &b.0, b.1.as_ref())
        .unwrap()
        .distance
}

/// The pairs a checker checks, as indices: self pairs of collision-model
/// links, and (link, object) pairs.
pub struct Oracle {
    self_pairs: Vec<(usize, usize)>,
    world: Vec<(usize, usize)>,
    objects: Vec<Vec<(Pose, SharedShape)>>,
    ws: Workspace,
}

impl Oracle {
    /// The oracle of `checker` built on `scene` (the same scene).
    pub fn new(checker: &Checker, scene: &Scene) -> Oracle {
        let collision = checker.collision();
        let self_pairs = checker
            .self_pair_names()
            .iter()
            .map(|(a, b)| {
                (
                    collision.link_index(a).unwrap(),
                    collision.link_index(b).unwrap(),
                )
            })
            .collect();
        let mut world = Vec::new();
        for (l, link) in collision.links().iter().enumerate() {
            for (o, object) in scene.objects().iter().enumerate() {
                if !link.proxies.is_empty() && !scene.allows(&link.name, &object.name) {
                    world.push((l, o));
                }
            }
        }
        let objects = scene
            .objects()
            .iter()
            .map(|o| match &o.geometry {
                Geometry::Shape(s) => vec![parry_shape(&o.pose, s)],
                Geometry::Shapes(parts) => parts
                    .iter()
                    .map(|(p, s)| parry_shape(&(o.pose * p), s))
                    .collect(),
                Geometry::Spheres { .. } => panic!("the oracle takes no point clouds"),
            })
            .collect();
        Oracle {
            self_pairs,
            world,
            objects,
            ws: Workspace::new(checker.model()),
        }
    }

    /// parry's least distance over every checked pair at `q` (0 when some
    /// pair touches or overlaps; inf when nothing is checked).
    pub fn distance(&mut self, checker: &Checker, q: &[f64]) -> f64 {
        fk::update_frames(checker.model(), &mut self.ws, q);
        let links: Vec<Vec<(Pose, SharedShape)>> = checker
            .collision()
            .links()
            .iter()
            .map(|l| {
                let frame = self.ws.frames[l.frame];
                l.proxies_in_frame()
                    .map(|p| parry_proxy(&p.transformed(&frame)))
                    .collect()
            })
            .collect();
        let least = |a: &[(Pose, SharedShape)], b: &[(Pose, SharedShape)]| {
            a.iter()
                .flat_map(|x| b.iter().map(move |y| gap(x, y)))
                .fold(f64::INFINITY, f64::min)
        };
        let mut best = f64::INFINITY;
        for &(i, j) in &self.self_pairs {
            best = best.min(least(&links[i], &links[j]));
        }
        for &(l, o) in &self.world {
            best = best.min(least(&links[l], &self.objects[o]));
        }
        best
    }
}

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Transform {
    Transform::from_parts(
        nalgebra::Translation3::new(x, y, z),
        nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

/// A random scene of `n` shapes (boxes, spheres, capsules, cylinders) in
/// the box `[-reach, reach]^2 x [lo, lo + reach]` around the base.
pub fn random_scene(seed: u64, n: usize, reach: f64, lo: f64) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
    let mut scene = Scene::new();
    for i in 0..n {
        let kind = (u(0.0, 4.0) as usize).min(3);
        let shape = match kind {
            0 => Shape::Box {
                size: [u(0.04, 0.25), u(0.04, 0.25), u(0.04, 0.25)],
            },
            1 => Shape::Sphere {
                radius: u(0.03, 0.12),
            },
            2 => Shape::Capsule {
                radius: u(0.02, 0.08),
                length: u(0.05, 0.3),
            },
            _ => Shape::Cylinder {
                radius: u(0.02, 0.1),
                length: u(0.05, 0.4),
            },
        };
        let p = pose(
            u(-reach, reach),
            u(-reach, reach),
            u(lo, lo + reach),
            u(-3.0, 3.0),
        );
        let tilt = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), u(-1.0, 1.0));
        let p = p * Transform::from_parts(nalgebra::Translation3::identity(), tilt);
        scene.add_shape(&format!("obj{i}"), shape, p).unwrap();
    }
    scene
}
