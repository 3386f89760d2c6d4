//! The exact narrow phase: a pair the proxies call closer than the margin
//! is decided on the links' exact geometry
//! ([`crate::collision::ExactGeometry`]: triangle meshes and primitives)
//! when both ends have it (a world object's shapes are exact already).
//!
//! The proxies cover the exact geometry (the fitted covers hold every
//! point of the meshes), so a pair they call apart is apart, and they stay
//! the broad phase; only their hits are tested again. So the verdict is
//! the exact geometry's: colliding when its distance is below the margin
//! (touching or overlapping for a margin of 0; for a margin < 0, an
//! allowed overlap, any contact of the meshes counts, their depth not
//! being measured). An end without exact geometry keeps the proxies'
//! verdict.
//!
//! Distances ([`Checker::distance_within`]): when the nearest proxy pair is
//! closer than the margin, every pair closer than the margin is measured on
//! the exact geometry (when both ends have it), and the least distance over
//! the refined pairs and the proxies' distances of the others is reported;
//! a refined pair whose meshes touch keeps the proxies' (negative)
//! distance. The reported distance is never above the exact one (the
//! proxies' distances bound it from below), so it is no false negative.
//!
//! Unlike the proxies' closed forms, parry's mesh queries may allocate;
//! they only run on the proxies' hits.

use super::{Checker, CollisionWorkspace, PairContact, PairEnd};
use crate::collision::distance::Contact;
use crate::collision::exact::{ExactGap, ExactGeometry};
use crate::model::Transform;

impl Checker {
    /// Whether some link has exact geometry (the narrow phase runs).
    pub fn has_exact(&self) -> bool {
        self.collision.has_exact()
    }

    /// Collision link `link`'s exact geometry and world pose at the
    /// configuration last placed.
    fn exact_at(
        &self,
        ws: &CollisionWorkspace,
        link: usize,
    ) -> Option<(&ExactGeometry, Transform)> {
        let g = self.collision.exact(link)?;
        let l = &self.collision.links()[link];
        Some((g, ws.kinematics.frames[l.frame] * l.offset))
    }

    /// After the proxies of active links `i` and `j` were found closer than
    /// `limit`: whether the pair is closer than `limit` by the exact
    /// geometry (`true`, the proxies' verdict, when an end has none).
    pub(super) fn exact_pair_closer(
        &self,
        ws: &CollisionWorkspace,
        i: usize,
        j: usize,
        limit: f64,
    ) -> bool {
        let (a, b) = (self.robot.link[i], self.robot.link[j]);
        match (self.exact_at(ws, a), self.exact_at(ws, b)) {
            (Some((ga, pa)), Some((gb, pb))) => ga.closer_than(&pa, gb, &pb, limit),
            _ => true,
        }
    }

    /// After the proxies of active link `l` were found closer than `limit`
    /// to world element `e`: whether they are closer by the exact geometry.
    pub(super) fn exact_element_closer(
        &self,
        ws: &CollisionWorkspace,
        l: usize,
        e: usize,
        limit: f64,
    ) -> bool {
        let element = &self.world.elements[e];
        match self.exact_at(ws, self.robot.link[l]) {
            Some((g, at)) => g.closer_than_shape(&at, &element.shape, &element.pose, limit),
            None => true,
        }
    }

    /// The least signed distance at `q` (chain root at `base`) with every
    /// pair the proxies call closer than `margin` measured on the exact
    /// geometry (see the module's notes), its gradient in `ws.gradient`.
    /// Without exact geometry, or when no proxy pair is closer than
    /// `margin`, it is [`Checker::proxy_distance_unchecked`].
    pub fn distance_within(
        &self,
        ws: &mut CollisionWorkspace,
        base: &Transform,
        q: &[f64],
        margin: f64,
    ) -> Option<PairContact> {
        let nearest = self.proxy_distance_unchecked(ws, base, q)?;
        if nearest.contact.distance >= margin || !self.has_exact() {
            return Some(nearest);
        }
        let mut close = std::mem::take(&mut ws.exact_pairs);
        close.clear();
        self.visit_pairs(ws, margin, &mut |p| {
            if p.contact.distance < margin {
                close.push(*p);
            }
        });
        let mut best: Option<PairContact> = None;
        for p in &close {
            let refined = self.refined(ws, p);
            if best.map_or(true, |b| refined.contact.distance < b.contact.distance) {
                best = Some(refined);
            }
        }
        if let Some(b) = best.filter(|b| b.contact.distance >= margin) {
            // Every close pair is free by the exact geometry: the others,
            // by their proxies, may be nearer than the nearest refined one.
            let cut = b.contact.distance;
            let mut other: Option<PairContact> = None;
            self.visit_pairs(ws, cut, &mut |p| {
                let refined = close.iter().any(|c| c.link == p.link && c.other == p.other);
                if !refined && p.contact.distance < other.map_or(cut, |o| o.contact.distance) {
                    other = Some(*p);
                }
            });
            best = other.or(best);
        }
        ws.exact_pairs = close;
        let found = best.unwrap_or(nearest);
        let mut gradient = std::mem::take(&mut ws.gradient);
        self.fill_gradient(ws, &found, &mut gradient);
        ws.gradient = gradient;
        Some(found)
    }

    /// Replaces every contact of `contacts` (of the last query on `ws`)
    /// whose distance is below `below` by its exact one where both ends
    /// have exact geometry and it is apart there (the distance only grows:
    /// the proxies' is a lower bound). For bounds that hold for every point
    /// of the proxies, such as the certificates' motion bounds, which then
    /// hold for the exact geometry inside them.
    pub fn refine_contacts(
        &self,
        ws: &CollisionWorkspace,
        contacts: &mut [PairContact],
        below: f64,
    ) {
        if !self.has_exact() {
            return;
        }
        for c in contacts.iter_mut().filter(|c| c.contact.distance < below) {
            let refined = self.refined(ws, c);
            if refined.contact.distance > c.contact.distance {
                *c = refined;
            }
        }
    }

    /// `pair` (its proxies' nearest contact) measured on the exact geometry
    /// when both ends have it and it is apart there; as it is otherwise
    /// (its distance at most 0 when the exact geometry touches).
    fn refined(&self, ws: &CollisionWorkspace, pair: &PairContact) -> PairContact {
        let Some((ga, pa)) = self.exact_at(ws, pair.link) else {
            return *pair;
        };
        let gap = match pair.other {
            PairEnd::Link(b) => match self.exact_at(ws, b) {
                Some((gb, pb)) => ga.gap(&pa, gb, &pb),
                None => return *pair,
            },
            PairEnd::Object(o) => self.object_gap(ga, &pa, o),
        };
        match gap {
            Some(g) => PairContact {
                contact: contact_of(&g),
                ..*pair
            },
            None => {
                let mut out = *pair;
                out.contact.distance = out.contact.distance.min(0.0);
                out
            }
        }
    }

    /// The least gap between `g` at `at` and scene object `object` (every
    /// element of it the link is checked against); `None` when they touch.
    fn object_gap(&self, g: &ExactGeometry, at: &Transform, object: usize) -> Option<ExactGap> {
        let mut best: Option<ExactGap> = None;
        for e in self.world.elements.iter().filter(|e| e.object == object) {
            let gap = g.gap_to_shape(at, &e.shape, &e.pose)?;
            if best.map_or(true, |b| gap.distance < b.distance) {
                best = Some(gap);
            }
        }
        best
    }
}

/// An exact gap as a contact (normal from `b` to `a`).
fn contact_of(g: &ExactGap) -> Contact {
    let d = g.point_a - g.point_b;
    Contact {
        distance: g.distance,
        point_a: g.point_a,
        point_b: g.point_b,
        normal: d / d.norm(),
    }
}
