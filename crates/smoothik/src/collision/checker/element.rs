//! One world element prepared for the hot loop: its inverse pose and a
//! closed form of its shape against a robot sphere, with the cheap tests
//! of a proxy against any shape.
//!
//! A sphere of centre `c` (world) and radius `r` against a box is the point
//! `R^T (c - t)` against an axis-aligned box in the box's frame (the
//! transposed rotation is stored, so the change of frame is one
//! matrix-vector product); against a sphere, the distance of the centres;
//! against a half-space, the plane's equation in the world frame. Every
//! other shape takes the general closed forms of
//! [`crate::collision::distance`].

use nalgebra::{Matrix3, Point3, Vector3};

use crate::collision::distance::{point, proxy_shape, segment_shape_local};
use crate::collision::shape::{Proxy, Shape};
use crate::model::Transform;

/// The shape of an element in the form its sphere test uses.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Kind {
    /// A box of half extents `half` about the element's origin, in its frame.
    Box { half: Vector3<f64> },
    /// A ball about the element's origin.
    Sphere { radius: f64 },
    /// The half-space `normal . x <= offset`, in the world frame.
    HalfSpace { normal: Vector3<f64>, offset: f64 },
    /// Any other shape: the general closed forms.
    Other,
}

/// A world element's inverse pose and shape, for sphere tests.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Local {
    /// The element's rotation transposed (world to element frame).
    pub rt: Matrix3<f64>,
    /// The element's origin in the world (m).
    pub t: Vector3<f64>,
    pub kind: Kind,
}

impl Local {
    pub(crate) fn new(shape: &Shape, pose: &Transform) -> Local {
        let t = pose.translation.vector;
        let kind = match *shape {
            Shape::Box { size } => Kind::Box {
                half: Vector3::from(size) * 0.5,
            },
            Shape::Sphere { radius } => Kind::Sphere { radius },
            Shape::HalfSpace { normal, offset } => {
                let normal = pose.rotation * Vector3::from(normal);
                Kind::HalfSpace {
                    normal,
                    offset: offset + normal.dot(&t),
                }
            }
            _ => Kind::Other,
        };
        Local {
            rt: pose.rotation.matrix().transpose(),
            t,
            kind,
        }
    }

    /// The signed distance (m) of the sphere `(c, r)` (world) to the
    /// element when it has a closed form here, `None` for [`Kind::Other`].
    #[inline]
    pub(crate) fn sphere_distance(&self, c: &Vector3<f64>, r: f64) -> Option<f64> {
        match self.kind {
            Kind::Box { half } => {
                let q = (self.rt * (c - self.t)).abs() - half;
                let outside = q.sup(&Vector3::zeros()).norm();
                Some(outside + q.max().min(0.0) - r)
            }
            Kind::Sphere { radius } => Some((c - self.t).norm() - radius - r),
            Kind::HalfSpace { normal, offset } => Some(normal.dot(c) - offset - r),
            Kind::Other => None,
        }
    }

    /// Whether the sphere `(c, r)` (world) is closer than `limit` to the
    /// element, `None` for [`Kind::Other`]. No square root where a square
    /// compares.
    #[inline]
    pub(crate) fn sphere_closer(&self, c: &Vector3<f64>, r: f64, limit: f64) -> Option<bool> {
        let reach = r + limit;
        match self.kind {
            Kind::Box { half } => {
                let q = (self.rt * (c - self.t)).abs() - half;
                if q.x > 0.0 || q.y > 0.0 || q.z > 0.0 {
                    let o = q.sup(&Vector3::zeros());
                    Some(reach > 0.0 && o.norm_squared() < reach * reach)
                } else {
                    Some(q.max() < reach)
                }
            }
            Kind::Sphere { radius } => {
                let reach = reach + radius;
                Some(reach > 0.0 && (c - self.t).norm_squared() < reach * reach)
            }
            Kind::HalfSpace { normal, offset } => Some(normal.dot(c) - offset < reach),
            Kind::Other => None,
        }
    }
}

/// The signed distance (m) of the sphere `(c, r)` (world) to `shape` at `pose`.
#[inline]
pub(crate) fn sphere_shape_distance(
    local: &Local,
    c: &Vector3<f64>,
    r: f64,
    pose: &Transform,
    shape: &Shape,
) -> f64 {
    local.sphere_distance(c, r).unwrap_or_else(|| {
        let sphere = Proxy::Sphere {
            center: Point3::from(*c),
            radius: r,
        };
        proxy_shape(&sphere, pose, shape).distance
    })
}

/// Whether the sphere `(c, r)` (world) is closer than `limit` to `shape` at `pose`.
#[inline]
pub(crate) fn sphere_shape_closer(
    local: &Local,
    c: &Vector3<f64>,
    r: f64,
    pose: &Transform,
    shape: &Shape,
    limit: f64,
) -> bool {
    local.sphere_closer(c, r, limit).unwrap_or_else(|| {
        let sphere = Proxy::Sphere {
            center: Point3::from(*c),
            radius: r,
        };
        proxy_closer(&sphere, pose, shape, limit)
    })
}

/// Whether proxy `p` (world) is closer than `limit` to `shape` at `pose`:
/// the cheap tests first (a sphere about the segment, its ends), the
/// closed form only when they do not decide.
#[inline]
pub(crate) fn proxy_closer(p: &Proxy, pose: &Transform, shape: &Shape, limit: f64) -> bool {
    let (a, b) = p.ends();
    let p0 = pose.inverse_transform_point(&a);
    let d = pose.inverse_transform_point(&b) - p0;
    let reach = limit + p.radius();
    let near = |q: &Point3<f64>| -> f64 {
        match *shape {
            Shape::Box { size } => point::aabb_distance(q, &(Vector3::from(size) * 0.5)),
            _ => segment_shape_local(q, &Vector3::zeros(), shape).1.distance,
        }
    };
    let half = 0.5 * d.norm();
    if half == 0.0 {
        return near(&p0) < reach;
    }
    if near(&(p0 + d * 0.5)) - half >= reach {
        return false;
    }
    if near(&p0) < reach || near(&(p0 + d)) < reach {
        return true;
    }
    segment_shape_local(&p0, &d, shape).1.distance < reach
}
