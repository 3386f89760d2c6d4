//! The shared beds of `tests/solve_collision.rs`: random scenes around a
//! built-in arm (world frame), the proxies placed at a configuration, the
//! exact oracle's least signed distance, goals and options.

use nalgebra::{Point3, Rotation3, Translation3, Vector3};
use smoothik::collision::{CollisionModel, Geometry, Proxy, Scene, Shape};
use smoothik::kinematics::fk::{fk_frames, tool_pose};
use smoothik::kinematics::Goal;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{CollisionCheck, Options};
use smoothik::{Model, Transform};

use crate::collision_oracle;

pub fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Transform {
    Transform::from_parts(
        Translation3::new(x, y, z),
        Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

/// The arm's reach from its base (m): the sum of its joint offsets and flange.
fn reach(model: &Model) -> f64 {
    model
        .joints()
        .iter()
        .map(|j| j.origin.translation.vector.norm())
        .sum::<f64>()
        + model.flange().translation.vector.norm()
}

/// A random scene around `model`: `n` objects (boxes, cylinders, spheres)
/// within its reach, and a floor 5 cm below the base that the root link may
/// touch (it stands on it).
pub fn random_scene(model: &Model, collision: &CollisionModel, seed: u64, n: usize) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let r = reach(model).max(0.3);
    let mut scene = Scene::new();
    for i in 0..n {
        let shape = match i % 3 {
            0 => Shape::Box {
                size: [u(0.04, 0.25), u(0.04, 0.25), u(0.04, 0.25)],
            },
            1 => Shape::Cylinder {
                radius: u(0.02, 0.1),
                length: u(0.05, 0.4),
            },
            _ => Shape::Sphere {
                radius: u(0.03, 0.12),
            },
        };
        let (a, e, d) = (u(-3.1, 3.1), u(-0.3, 1.2), u(0.35, 0.9) * r);
        let p = pose(
            d * a.cos() * e.cos(),
            d * a.sin() * e.cos(),
            d * e.sin(),
            u(-3.0, 3.0),
        );
        scene.add_shape(&format!("obj{i}"), shape, p).unwrap();
    }
    let base = model.base().translation.vector.z;
    let floor = Shape::HalfSpace {
        normal: [0.0, 0.0, 1.0],
        offset: base - 0.05,
    };
    scene
        .add_shape("floor", floor, Transform::identity())
        .unwrap();
    scene.set_allowed(&collision.links()[0].name, "floor", true);
    scene
}

/// The proxies of every link at `q` in the world frame (with `base` for
/// the chain's root).
fn world_proxies(
    model: &Model,
    collision: &CollisionModel,
    base: &Transform,
    q: &[f64],
) -> Vec<Vec<Proxy>> {
    let moved = model.with_base(*base);
    let frames = fk_frames(&moved, q).unwrap();
    collision
        .links()
        .iter()
        .map(|l| {
            l.proxies_in_frame()
                .map(|p| p.transformed(&frames[l.frame]))
                .collect()
        })
        .collect()
}

/// The least signed distance (m) over every checked pair at `q` by the
/// oracle: the robot's ACM and the scene's allowed pairs honoured, self
/// pairs unless `!self_collision`; pairs whose bounding spheres are
/// farther apart than `cut` are skipped (their distance exceeds it).
pub fn oracle_distance(
    model: &Model,
    collision: &CollisionModel,
    scene: &Scene,
    self_collision: bool,
    base: &Transform,
    q: &[f64],
    cut: f64,
) -> f64 {
    let links = collision.links();
    let proxies = world_proxies(model, collision, base, q);
    let mut best = f64::INFINITY;
    let far = |a: &Proxy, b: (Point3<f64>, f64)| {
        let (a0, a1) = a.ends();
        let (c, r) = (
            nalgebra::center(&a0, &a1),
            0.5 * (a1 - a0).norm() + a.radius(),
        );
        (c - b.0).norm() - r - b.1 > cut
    };
    for i in 0..links.len() {
        for j in i + 1..links.len() {
            let (a, b) = (&links[i].name, &links[j].name);
            if !self_collision || collision.acm().is_disabled(a, b) || scene.allows(a, b) {
                continue;
            }
            for pa in &proxies[i] {
                for pb in &proxies[j] {
                    let (b0, b1) = pb.ends();
                    let sphere = (
                        nalgebra::center(&b0, &b1),
                        0.5 * (b1 - b0).norm() + pb.radius(),
                    );
                    if !far(pa, sphere) {
                        best = best.min(collision_oracle::proxy_pair(pa, pb));
                    }
                }
            }
        }
    }
    for object in scene.objects() {
        let elements: Vec<(Transform, Shape)> = match &object.geometry {
            Geometry::Shape(s) => vec![(object.pose, *s)],
            Geometry::Shapes(parts) => parts.iter().map(|(p, s)| (object.pose * p, *s)).collect(),
            Geometry::Spheres { centers, radius } => centers
                .iter()
                .map(|c| {
                    let p = object.pose * Transform::translation(c.x, c.y, c.z);
                    (p, Shape::Sphere { radius: *radius })
                })
                .collect(),
        };
        for (l, link) in links.iter().enumerate() {
            if scene.allows(&link.name, &object.name) {
                continue;
            }
            for (p, shape) in &elements {
                let parry = collision_oracle::parry_shape(p, shape);
                for proxy in &proxies[l] {
                    best = best.min(collision_oracle::oracle(proxy, &parry));
                }
            }
        }
    }
    best
}

/// A goal of the robot's natural task at configuration `q`.
pub fn goal_at(model: &Model, q: &[f64]) -> Goal {
    let t = tool_pose(model, q);
    if model.is_planar() {
        let p = t.translation.vector;
        Goal::PlanarPosition(nalgebra::Vector2::new(p.x, p.y))
    } else if model.dof() < 6 {
        Goal::Position(t.translation.vector)
    } else {
        Goal::Pose(t)
    }
}

pub fn options_with(check: CollisionCheck) -> Options {
    Options {
        collision: Some(check),
        ..Options::default()
    }
}
