//! Signed distances: the nearest pair with its gradient, and every pair
//! within an influence distance (the rows of a collision constraint).
//!
//! The gradient of a pair's distance with respect to `q` is
//! `n^T (J_a(p_a) - J_b(p_b))`: the normal against the difference of the
//! linear Jacobians of the witness points, each attached to its body (the
//! envelope theorem: the closest points may move on the surfaces, which
//! does not change the distance to first order). A world object has
//! `J_b = 0`.

use nalgebra::{Point3, Vector3};

use super::{Checker, CollisionWorkspace, PairContact, PairEnd};
use crate::collision::distance::{proxy_proxy, proxy_shape, Contact};
use crate::error::{check_length, Result};
use crate::model::{JointKind, Transform};

impl Checker {
    /// The least signed distance (m) over every checked pair at `q`, with
    /// its pair and contact; its gradient with respect to `q` is left in
    /// `ws.gradient` `(dof,)`. `None` when nothing is checked (no pair and
    /// no world), with a zero gradient.
    ///
    /// Errors: a `q` of the wrong length or not finite.
    pub fn distance(&self, ws: &mut CollisionWorkspace, q: &[f64]) -> Result<Option<PairContact>> {
        self.model.check_q(q)?;
        Ok(self.distance_unchecked(ws, self.model.base(), q))
    }

    /// [`Checker::distance`] with the chain's root at `base`, without
    /// checks: pairs whose proxies overlap are measured on the exact
    /// geometry when both ends have it ([`Checker::distance_within`] with a
    /// margin of 0).
    pub fn distance_unchecked(
        &self,
        ws: &mut CollisionWorkspace,
        base: &Transform,
        q: &[f64],
    ) -> Option<PairContact> {
        self.distance_within(ws, base, q, 0.0)
    }

    /// The least signed distance by the proxies alone (no exact narrow
    /// phase), as [`Checker::distance_unchecked`] otherwise.
    pub fn proxy_distance_unchecked(
        &self,
        ws: &mut CollisionWorkspace,
        base: &Transform,
        q: &[f64],
    ) -> Option<PairContact> {
        self.place(ws, base, q);
        let best = self.nearest_pair(ws);
        ws.gradient.fill(0.0);
        if let Some(pair) = &best {
            let mut gradient = std::mem::take(&mut ws.gradient);
            self.fill_gradient(ws, pair, &mut gradient);
            ws.gradient = gradient;
        }
        best
    }

    /// Every checked pair whose signed distance is below `influence` (m) at
    /// `q`, one per pair of links or link and object (its nearest proxies),
    /// appended to `out` (cleared first; it keeps its capacity, so a reused
    /// `out` does not allocate). The frames stay in `ws` for
    /// [`Checker::contact_gradient`].
    ///
    /// Errors: a `q` of the wrong length or not finite.
    pub fn contacts(
        &self,
        ws: &mut CollisionWorkspace,
        q: &[f64],
        influence: f64,
        out: &mut Vec<PairContact>,
    ) -> Result<()> {
        self.model.check_q(q)?;
        self.contacts_unchecked(ws, self.model.base(), q, influence, out);
        Ok(())
    }

    /// [`Checker::contacts`] with the chain's root at `base`, without checks.
    pub fn contacts_unchecked(
        &self,
        ws: &mut CollisionWorkspace,
        base: &Transform,
        q: &[f64],
        influence: f64,
        out: &mut Vec<PairContact>,
    ) {
        out.clear();
        self.place(ws, base, q);
        self.visit_pairs(ws, influence, &mut |pair| {
            if pair.contact.distance < influence {
                out.push(*pair);
            }
        });
    }

    /// The gradient `d distance / d q` `(dof,)` of a pair returned by the
    /// last query on `ws` (its frames are used), written into `out`.
    ///
    /// Errors: an `out` of the wrong length.
    pub fn contact_gradient(
        &self,
        ws: &CollisionWorkspace,
        pair: &PairContact,
        out: &mut [f64],
    ) -> Result<()> {
        check_length("gradient", out, self.model.dof())?;
        self.fill_gradient(ws, pair, out);
        Ok(())
    }

    /// [`Checker::contact_gradient`] without the length check.
    pub(super) fn fill_gradient(
        &self,
        ws: &CollisionWorkspace,
        pair: &PairContact,
        out: &mut [f64],
    ) {
        out.fill(0.0);
        let c = &pair.contact;
        let frame_of = |link: usize| self.collision.links()[link].frame;
        self.add_point_gradient(ws, frame_of(pair.link), &c.point_a, &c.normal, 1.0, out);
        if let PairEnd::Link(other) = pair.other {
            self.add_point_gradient(ws, frame_of(other), &c.point_b, &c.normal, -1.0, out);
        }
    }

    /// Adds `sign * normal^T J(point)` for a point riding on kinematic
    /// frame `frame` (moved by joints `0..frame`).
    fn add_point_gradient(
        &self,
        ws: &CollisionWorkspace,
        frame: usize,
        point: &Point3<f64>,
        normal: &Vector3<f64>,
        sign: f64,
        out: &mut [f64],
    ) {
        for (k, joint) in self.model.joints().iter().enumerate().take(frame) {
            let f = &ws.kinematics.frames[k + 1];
            let z = f.rotation * joint.axis.into_inner();
            let linear = match joint.kind {
                JointKind::Revolute => z.cross(&(point - f.translation.vector).coords),
                JointKind::Prismatic => z,
            };
            out[joint.variable] += sign * joint.multiplier * normal.dot(&linear);
        }
    }

    /// Calls `visit` with the nearest contact of every checked pair of
    /// links and of link and object whose bounding-volume lower bound is
    /// below `cut`.
    pub(super) fn visit_pairs(
        &self,
        ws: &mut CollisionWorkspace,
        cut: f64,
        visit: &mut dyn FnMut(&PairContact),
    ) {
        let r = &self.robot;
        for &(i, j) in &self.world.self_pairs {
            let (i, j) = (i as usize, j as usize);
            let bound = (ws.centers[i] - ws.centers[j]).norm() - r.radius[i] - r.radius[j];
            if bound >= cut {
                continue;
            }
            self.link_proxies(ws, i);
            self.link_proxies(ws, j);
            let ((si, ei), (sj, ej)) = (r.range[i], r.range[j]);
            let mut nearest: Option<Contact> = None;
            for a in &ws.proxies[si..ei] {
                for b in &ws.proxies[sj..ej] {
                    let c = proxy_proxy(a, b);
                    if nearest.map_or(true, |n| c.distance < n.distance) {
                        nearest = Some(c);
                    }
                }
            }
            if let Some(contact) = nearest {
                let pair = PairContact {
                    link: r.link[i],
                    other: PairEnd::Link(r.link[j]),
                    contact,
                };
                visit(&pair);
            }
        }
        let w = &self.world;
        for l in 0..r.len() {
            let c = ws.centers[l];
            let mut e = 0;
            while e < w.elements.len() {
                let object = w.elements[e].object;
                let mut nearest: Option<Contact> = None;
                // The elements of one object are consecutive.
                while e < w.elements.len() && w.elements[e].object == object {
                    let dx = ((c.x - w.cx[e]).abs() - w.hx[e]).max(0.0);
                    let dy = ((c.y - w.cy[e]).abs() - w.hy[e]).max(0.0);
                    let dz = ((c.z - w.cz[e]).abs() - w.hz[e]).max(0.0);
                    // Outside the element's box, the box distance bounds the
                    // distance from below; inside it, nothing does.
                    let outside = dx * dx + dy * dy + dz * dz;
                    let bound = if outside > 0.0 {
                        outside.sqrt() - r.radius[l]
                    } else {
                        f64::NEG_INFINITY
                    };
                    let limit = nearest.map_or(cut, |n| n.distance.min(cut));
                    if bound < limit && !w.skipped(l, object) {
                        let element = w.elements[e];
                        for p in self.link_proxies(ws, l) {
                            let contact = proxy_shape(p, &element.pose, &element.shape);
                            if nearest.map_or(true, |n| contact.distance < n.distance) {
                                nearest = Some(contact);
                            }
                        }
                    }
                    e += 1;
                }
                if let Some(contact) = nearest {
                    visit(&PairContact {
                        link: r.link[l],
                        other: PairEnd::Object(object),
                        contact,
                    });
                }
            }
        }
    }
}
