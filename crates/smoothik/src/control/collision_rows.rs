//! The collision limit's rows at the proxies' level: one row per pair of
//! *proxies* (a link's sphere or capsule against a proxy of another link,
//! or against one part of a scene object) closer than the influence
//! distance, within the link pairs that the [`crate::collision::Checker`]
//! finds close.
//!
//! A link pair's distance is the least over its proxies' pairs, a minimum
//! of smooth functions: where two proxies of a link are about as near (a
//! hand resting on a wall's edge with two of its spheres), the nearest
//! switches from tick to tick, and a row built on the nearest alone makes
//! the command alternate between the two gradients (the chatter measured
//! on the Panda: 436 sign changes of joint speeds in 200 ticks at rest).
//! The constraint `min_k d_k >= d_s` is the intersection of the
//! constraints `d_k >= d_s`, each smooth, so one row per proxy pair keeps
//! the feasible set without switching.
//!
//! A scene object's parts: its shape, each of its shapes, or, for a point
//! cloud, each proxy's nearest point. Objects may move: a twist per object
//! (linear velocity of its origin and angular velocity, world frame, [m/s]
//! and [rad/s]) predicts its pose after the tick.

use nalgebra::{Point3, Rotation3, Translation3, Vector3};

use crate::collision::distance::{proxy_proxy, proxy_shape, Contact};
use crate::collision::{CollisionModel, Geometry, PairContact, PairEnd, Proxy, Scene};
use crate::model::Transform;

/// The velocity of a scene object: `linear` of its origin \[m/s\] and
/// `angular` \[rad/s\], both in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectVelocity {
    /// Velocity of the object's origin \[m/s\].
    pub linear: Vector3<f64>,
    /// Angular velocity about the object's origin \[rad/s\].
    pub angular: Vector3<f64>,
}

impl ObjectVelocity {
    /// Whether the object rests.
    pub fn is_zero(&self) -> bool {
        self.linear == Vector3::zeros() && self.angular == Vector3::zeros()
    }

    /// The pose `pose` after `dt` \[s\] at this velocity.
    pub fn advance(&self, pose: &Transform, dt: f64) -> Transform {
        if self.is_zero() {
            return *pose;
        }
        let turn = Rotation3::new(self.angular * dt);
        Transform::from_parts(
            Translation3::from(pose.translation.vector + self.linear * dt),
            turn * pose.rotation,
        )
    }

    /// The velocity \[m/s\] of the point `p` (world frame) riding on the
    /// object at `pose`.
    pub fn at(&self, pose: &Transform, p: &Point3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(&(p - pose.translation.vector).coords)
    }
}

/// The other end of a proxy pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum ProxyEnd {
    /// Proxy `1` of link `0`.
    Link(usize, usize),
    /// Part `1` (a shape of the object, or a point of a cloud) of object `0`.
    Object(usize, usize),
}

/// A pair of proxies: proxy `proxy` of link `link` against `other`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct ProxyPair {
    pub link: usize,
    pub proxy: usize,
    pub other: ProxyEnd,
}

impl ProxyPair {
    /// The link pair, for [`crate::collision::Checker::contact_gradient`].
    pub fn ends(&self, contact: Contact) -> PairContact {
        let other = match self.other {
            ProxyEnd::Link(b, _) => PairEnd::Link(b),
            ProxyEnd::Object(o, _) => PairEnd::Object(o),
        };
        PairContact {
            link: self.link,
            other,
            contact,
        }
    }
}

/// What the proxy rows read: the robot's links, the scene, the objects'
/// velocities (one per object, or none) and the frames of a configuration.
pub(super) struct World<'a> {
    pub collision: &'a CollisionModel,
    pub scene: Option<&'a Scene>,
    pub velocities: &'a [ObjectVelocity],
    pub frames: &'a [Transform],
}

impl World<'_> {
    /// Proxy `i` of link `l` in the world.
    fn proxy(&self, l: usize, i: usize) -> Proxy {
        let link = &self.collision.links()[l];
        link.proxies[i].transformed(&(self.frames[link.frame] * link.offset))
    }

    /// Object `o`'s pose, advanced by its velocity for `ahead` \[s\].
    fn object_pose(&self, o: usize, ahead: f64) -> Option<Transform> {
        let object = self.scene?.objects().get(o)?;
        Some(match self.velocities.get(o) {
            Some(v) if ahead > 0.0 => v.advance(&object.pose, ahead),
            _ => object.pose,
        })
    }

    /// Part `j` of object `o` against proxy `a`, the object advanced by
    /// `ahead` \[s\]; `None` for a part that does not exist.
    fn object_contact(&self, a: &Proxy, o: usize, j: usize, ahead: f64) -> Option<Contact> {
        let pose = self.object_pose(o, ahead)?;
        match &self.scene?.objects()[o].geometry {
            Geometry::Shape(s) if j == 0 => Some(proxy_shape(a, &pose, s)),
            Geometry::Shapes(parts) => parts.get(j).map(|(at, s)| proxy_shape(a, &(pose * at), s)),
            Geometry::Spheres { centers, radius } => centers.get(j).map(|c| {
                let ball = Proxy::Sphere {
                    center: pose * c,
                    radius: *radius,
                };
                proxy_proxy(a, &ball)
            }),
            Geometry::Shape(_) => None,
        }
    }

    /// The contact of `pair` at these frames, scene objects advanced by
    /// their velocities for `ahead` \[s\] (0: as they are).
    pub fn contact(&self, pair: &ProxyPair, ahead: f64) -> Option<Contact> {
        let a = self.proxy(pair.link, pair.proxy);
        match pair.other {
            ProxyEnd::Link(b, j) => Some(proxy_proxy(&a, &self.proxy(b, j))),
            ProxyEnd::Object(o, j) => self.object_contact(&a, o, j, ahead),
        }
    }

    /// The rate \[m/s\] at which object motion changes `pair`'s distance
    /// (`-n . u_b`, `u_b` the velocity of the object's witness point; 0
    /// for a link pair or a resting object).
    pub fn drift(&self, pair: &ProxyPair, contact: &Contact) -> f64 {
        let ProxyEnd::Object(o, _) = pair.other else {
            return 0.0;
        };
        match (self.velocities.get(o), self.object_pose(o, 0.0)) {
            (Some(v), Some(pose)) if !v.is_zero() => {
                -contact.normal.dot(&v.at(&pose, &contact.point_b))
            }
            _ => 0.0,
        }
    }

    /// Every proxy pair of the link pairs `close` whose distance is below
    /// `influence` \[m\], appended to `out` (cleared first).
    pub fn proxy_contacts(
        &self,
        close: &[PairContact],
        influence: f64,
        out: &mut Vec<(ProxyPair, Contact)>,
    ) {
        out.clear();
        let links = self.collision.links();
        for pair in close {
            for i in 0..links[pair.link].proxies.len() {
                let a = self.proxy(pair.link, i);
                let mut keep = |other: ProxyEnd, c: Option<Contact>| {
                    if let Some(c) = c.filter(|c| c.distance < influence) {
                        let p = ProxyPair {
                            link: pair.link,
                            proxy: i,
                            other,
                        };
                        out.push((p, c));
                    }
                };
                match pair.other {
                    PairEnd::Link(b) => {
                        for j in 0..links[b].proxies.len() {
                            keep(
                                ProxyEnd::Link(b, j),
                                Some(proxy_proxy(&a, &self.proxy(b, j))),
                            );
                        }
                    }
                    PairEnd::Object(o) => {
                        for j in self.parts_near(&a, o) {
                            keep(ProxyEnd::Object(o, j), self.object_contact(&a, o, j, 0.0));
                        }
                    }
                }
            }
        }
    }

    /// The parts of object `o` to pair with proxy `a`: every shape, or a
    /// point cloud's point nearest the proxy.
    fn parts_near(&self, a: &Proxy, o: usize) -> std::ops::Range<usize> {
        let Some(object) = self.scene.and_then(|s| s.objects().get(o)) else {
            return 0..0;
        };
        match &object.geometry {
            Geometry::Shape(_) => 0..1,
            Geometry::Shapes(parts) => 0..parts.len(),
            Geometry::Spheres { centers, radius } => {
                let nearest = centers
                    .iter()
                    .map(|c| {
                        let ball = Proxy::Sphere {
                            center: object.pose * c,
                            radius: *radius,
                        };
                        proxy_proxy(a, &ball).distance
                    })
                    .enumerate()
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .map(|(j, _)| j);
                nearest.map_or(0..0, |j| j..j + 1)
            }
        }
    }
}
