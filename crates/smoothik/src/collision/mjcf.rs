//! [`CollisionModel::from_mjcf`]: the collision model of an MJCF import
//! ([`MjcfCollision`]): one [`CollisionLink`] per MuJoCo body with
//! collision geoms, its geoms as proxies, and MuJoCo's collision filter as
//! the ACM.
//!
//! Geoms become proxies that cover them: a sphere is a sphere and a capsule
//! a capsule (Menagerie's usual collision shapes); a cylinder is covered by
//! the capsule of its radius and axis; a box by the capsule along its
//! longest axis whose radius is the half-diagonal of its cross-section; an
//! ellipsoid (radii `a >= b >= c`) by the capsule of radius `b` along its
//! longest axis from `-(a - b)` to `a - b` (or the sphere of radius `a`
//! when `a = b`). Covers err on the side of caution: a pair the core
//! reports apart is apart. A mesh with a file goes to the core's mesh hook
//! ([`super::mesh_hook::mesh_proxies`]), which covers it with fitted
//! spheres; a mesh it cannot read, planes, height fields and SDFs are
//! listed in [`MjcfProxies::skipped`] (the reader's error in
//! [`MjcfProxies::warnings`]). Geoms of zero size are skipped as well.
//!
//! The ACM: MuJoCo's parent-child filtering and weld groups become
//! `Adjacent`, `<contact><exclude>` pairs `User`, and bodies on the same
//! kinematic frame `Rigid`. Links have no parent in the link tree, so that
//! the core's own adjacency rule (MoveIt's, which looks through links
//! without geometry) adds nothing MuJoCo does not filter.

use nalgebra::{Point3, Vector3};

use super::acm::{Acm, DisabledPair, Reason};
use super::exact_import::ExactParts;
use super::link::CollisionLink;
use super::mesh_hook::{mesh_proxies, MeshOptions};
use super::model::CollisionModel;
use super::shape::{Proxy, Shape};
use crate::error::Result;
use crate::model::mjcf::{AllowReason, GeomShape, MjcfCollision};
use crate::model::{Model, Transform};

/// A collision model read from MJCF, with the geoms it could not cover.
#[derive(Debug, Clone, PartialEq)]
pub struct MjcfProxies {
    /// The collision model (links named after their bodies).
    pub model: CollisionModel,
    /// `"geom (type)"` for each collision geom left out.
    pub skipped: Vec<String>,
    /// What the mesh reader said: a mesh it could not read (that geom is
    /// then in [`MjcfProxies::skipped`]) or parts of a file it passed over.
    pub warnings: Vec<String>,
}

impl CollisionModel {
    /// The collision model of `collision`, the collision geometry imported
    /// with `model` (see the [module documentation](self)). Errors: a link
    /// or proxy the core refuses ([`crate::Error::NonFinite`],
    /// [`crate::Error::InvalidShape`], [`crate::Error::CollisionModelMismatch`]).
    pub fn from_mjcf(model: &Model, collision: &MjcfCollision) -> Result<MjcfProxies> {
        let mut skipped = Vec::new();
        let mut warnings = Vec::new();
        let mut exact = ExactParts::new(collision.bodies.len());
        let links: Vec<CollisionLink> = collision
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let mut link = CollisionLink::new(body.name.clone(), body.frame, body.offset);
                for geom in &body.geoms {
                    if let Some(proxy) = cover(&geom.shape, &geom.pose) {
                        link.proxies.push(proxy);
                        match exact_shape(&geom.shape) {
                            Some(shape) => exact.shape(b, &geom.pose, &shape),
                            None => exact.inexact(b),
                        }
                        continue;
                    }
                    match mesh(&geom.shape, &body.name, &mut warnings) {
                        Some(proxies) => {
                            link.proxies
                                .extend(proxies.iter().map(|p| p.transformed(&geom.pose)));
                            if let GeomShape::Mesh {
                                file: Some(file),
                                scale,
                                ..
                            } = &geom.shape
                            {
                                exact.mesh(b, &geom.pose, file, *scale, &body.name)?;
                            }
                        }
                        None => skipped.push(format!("{} ({})", geom.name, type_name(&geom.shape))),
                    }
                }
                Ok(link)
            })
            .collect::<Result<_>>()?;
        let mut acm = Acm::new();
        for pair in &collision.allowed {
            let reason = match pair.reason {
                AllowReason::Welded | AllowReason::Adjacent => Reason::Adjacent,
                AllowReason::Excluded => Reason::User,
                AllowReason::Rigid => Reason::Rigid,
            };
            let (a, b) = (
                &collision.bodies[pair.a].name,
                &collision.bodies[pair.b].name,
            );
            acm.disable(a, b, DisabledPair::because(reason));
        }
        let built = exact.apply(CollisionModel::new(
            model.name(),
            model.n_joints() + 1,
            links,
        )?)?;
        Ok(MjcfProxies {
            model: built.with_acm(&acm)?,
            skipped,
            warnings,
        })
    }
}

/// The proxies of a mesh geom from the collision core's mesh hook (in the
/// geom's frame), `None` when the geom is no mesh with a file or its file
/// cannot be read (the reader's error is then one of `warnings`: one
/// unreadable mesh leaves that geom out, not the whole model).
fn mesh(shape: &GeomShape, body: &str, warnings: &mut Vec<String>) -> Option<Vec<Proxy>> {
    let GeomShape::Mesh {
        file: Some(file),
        scale,
        ..
    } = shape
    else {
        return None;
    };
    match mesh_proxies(file, *scale, body, &MeshOptions::default(), warnings) {
        Ok(proxies) => proxies,
        Err(e) => {
            warnings.push(e.to_string());
            None
        }
    }
}

/// A primitive geom as it is (its own frame: centred, axis `z`), for the
/// exact narrow phase; `None` for an ellipsoid (no exact form here) and
/// for meshes and the rest (not primitives).
fn exact_shape(shape: &GeomShape) -> Option<Shape> {
    Some(match *shape {
        GeomShape::Sphere { radius } => Shape::Sphere { radius },
        GeomShape::Capsule {
            radius,
            half_length,
        } => Shape::Capsule {
            radius,
            length: 2.0 * half_length,
        },
        GeomShape::Cylinder {
            radius,
            half_length,
        } => Shape::Cylinder {
            radius,
            length: 2.0 * half_length,
        },
        GeomShape::Box { half_extents: h } => Shape::Box {
            size: [2.0 * h[0], 2.0 * h[1], 2.0 * h[2]],
        },
        _ => None?,
    })
}

/// The proxy that covers a geom at `pose` (in its link's frame), if any.
fn cover(shape: &GeomShape, pose: &Transform) -> Option<Proxy> {
    let capsule = |axis: Vector3<f64>, half: f64, radius: f64| {
        if half <= 0.0 {
            return Proxy::Sphere {
                center: pose * Point3::origin(),
                radius,
            };
        }
        Proxy::Capsule {
            a: pose * Point3::from(-axis * half),
            b: pose * Point3::from(axis * half),
            radius,
        }
    };
    let proxy = match *shape {
        GeomShape::Sphere { radius } => capsule(Vector3::z(), 0.0, radius),
        GeomShape::Capsule {
            radius,
            half_length,
        }
        | GeomShape::Cylinder {
            radius,
            half_length,
        } => capsule(Vector3::z(), half_length, radius),
        GeomShape::Box { half_extents: h } => {
            let long = longest(h);
            let (o1, o2) = ((long + 1) % 3, (long + 2) % 3);
            capsule(unit(long), h[long], h[o1].hypot(h[o2]))
        }
        GeomShape::Ellipsoid { radii: r } => {
            let long = longest(r);
            let (o1, o2) = ((long + 1) % 3, (long + 2) % 3);
            let b = r[o1].max(r[o2]);
            capsule(unit(long), r[long] - b, b)
        }
        GeomShape::Mesh { .. } | GeomShape::Other { .. } => return None,
    };
    (proxy.radius() > 0.0).then_some(proxy)
}

fn longest(v: [f64; 3]) -> usize {
    (0..3).fold(0, |best, i| if v[i] > v[best] { i } else { best })
}

fn unit(axis: usize) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[axis] = 1.0;
    v
}

fn type_name(shape: &GeomShape) -> &str {
    match shape {
        GeomShape::Mesh { .. } => "mesh",
        GeomShape::Other { kind } => kind,
        GeomShape::Sphere { .. } => "sphere of radius 0",
        GeomShape::Capsule { .. } | GeomShape::Cylinder { .. } => "capsule or cylinder of radius 0",
        GeomShape::Box { .. } | GeomShape::Ellipsoid { .. } => "box or ellipsoid of size 0",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    /// Points of the shape's surface, sampled (a box's corners and faces,
    /// an ellipsoid's and a cylinder's rim and poles).
    fn surface(shape: &GeomShape) -> Vec<Point3<f64>> {
        let mut out = Vec::new();
        for i in 0..12 {
            for j in 0..=6 {
                let (t, s) = (i as f64 / 12.0 * std::f64::consts::TAU, j as f64 / 6.0);
                let (u, v) = (t.cos(), t.sin());
                out.push(match *shape {
                    GeomShape::Box { half_extents: h } => {
                        Point3::new(h[0] * u.signum(), h[1] * v.signum(), h[2] * (2.0 * s - 1.0))
                    }
                    GeomShape::Ellipsoid { radii: r } => {
                        let phi = s * std::f64::consts::PI;
                        Point3::new(r[0] * phi.sin() * u, r[1] * phi.sin() * v, r[2] * phi.cos())
                    }
                    GeomShape::Cylinder {
                        radius,
                        half_length,
                    } => Point3::new(radius * u, radius * v, half_length * (2.0 * s - 1.0)),
                    _ => Point3::origin(),
                });
            }
        }
        out
    }

    fn distance_to_axis(proxy: &Proxy, p: &Point3<f64>) -> f64 {
        let (a, b) = proxy.ends();
        let ab = b - a;
        let t = if ab.norm() > 0.0 {
            ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (a + ab * t)).norm()
    }

    #[test]
    fn covers_contain_the_shapes_they_stand_for() {
        let pose = Transform::from_parts(
            [0.1, -0.2, 0.3].into(),
            Rotation3::from_euler_angles(0.3, -0.4, 1.0),
        );
        let shapes = [
            GeomShape::Box {
                half_extents: [0.1, 0.3, 0.05],
            },
            GeomShape::Box {
                half_extents: [0.2, 0.2, 0.2],
            },
            GeomShape::Ellipsoid {
                radii: [0.05, 0.1, 0.3],
            },
            GeomShape::Ellipsoid {
                radii: [0.2, 0.2, 0.1],
            },
            GeomShape::Cylinder {
                radius: 0.04,
                half_length: 0.2,
            },
        ];
        for shape in shapes {
            let proxy = cover(&shape, &pose).unwrap();
            for p in surface(&shape) {
                let d = distance_to_axis(&proxy, &(pose * p));
                assert!(
                    d <= proxy.radius() + 1e-12,
                    "{shape:?}: {d} > {}",
                    proxy.radius()
                );
            }
        }
        assert!(cover(&GeomShape::Sphere { radius: 0.0 }, &pose).is_none());
        let mesh = GeomShape::Mesh {
            name: "m".into(),
            file: None,
            scale: [1.0; 3],
        };
        assert!(cover(&mesh, &pose).is_none());
    }
}
