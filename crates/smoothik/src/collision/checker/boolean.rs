//! The boolean check: is any checked pair closer than a margin? It stops
//! at the first such pair that the exact narrow phase confirms (`exact.rs`).

use super::element::proxy_closer;
use super::layout::box_clear;
use super::{Checker, CollisionWorkspace};
use crate::collision::distance::segment;
use crate::error::Result;
use crate::model::Transform;

impl Checker {
    /// Whether the robot at `q` is in collision with itself or the scene:
    /// some checked pair has a signed distance below `margin` (m) (0 for
    /// touching or overlapping; > 0 asks for clearance).
    ///
    /// Errors: a `q` of the wrong length or not finite.
    pub fn in_collision(
        &self,
        ws: &mut CollisionWorkspace,
        q: &[f64],
        margin: f64,
    ) -> Result<bool> {
        self.model.check_q(q)?;
        Ok(self.in_collision_unchecked(ws, self.model.base(), q, margin))
    }

    /// [`Checker::in_collision`] with the chain's root at `base` in the
    /// world, without checks (`q.len() == dof`, finite).
    pub fn in_collision_unchecked(
        &self,
        ws: &mut CollisionWorkspace,
        base: &Transform,
        q: &[f64],
        margin: f64,
    ) -> bool {
        self.place(ws, base, q);
        ws.inflate.fill(0.0);
        self.any_closer(ws, margin)
    }

    /// Whether some checked pair `(a, b)` is closer than `margin +
    /// ws.inflate[a] + ws.inflate[b]` (inflation per active link, 0 for the
    /// world), at the configuration last placed.
    pub(super) fn any_closer(&self, ws: &mut CollisionWorkspace, margin: f64) -> bool {
        // The world first: in a cluttered scene most collisions are there,
        // and the check stops at the first.
        if self.world_closer(ws, margin) {
            return true;
        }
        let pairs = self.world.self_pairs.iter().zip(&self.world.self_reach);
        for (&(i, j), &sum) in pairs {
            let (i, j) = (i as usize, j as usize);
            let limit = margin + ws.inflate[i] + ws.inflate[j];
            // Bounding spheres apart by `limit` or more: nothing to look at.
            let reach = sum + limit;
            let d2 = (ws.centers[i] - ws.centers[j]).norm_squared();
            if reach <= 0.0 || d2 >= reach * reach {
                continue;
            }
            if self.pair_closer(ws, i, j, limit) && self.exact_pair_closer(ws, i, j, limit) {
                return true;
            }
        }
        false
    }

    /// Whether some link is closer than its margin to some world element:
    /// the elements whose boxes meet the box of the whole robot (every
    /// link's bounding sphere, grown by its margin) are gathered once, then
    /// each link's bounding sphere is tested against each of their boxes.
    fn world_closer(&self, ws: &mut CollisionWorkspace, margin: f64) -> bool {
        if self.world.elements.is_empty() {
            return false;
        }
        let r = &self.robot;
        self.gather_near(ws, margin);
        let (near, boxes) = (
            std::mem::take(&mut ws.near),
            std::mem::take(&mut ws.near_boxes),
        );
        let hit = (0..r.len()).any(|l| {
            let limit = margin + ws.inflate[l];
            let reach = r.radius[l] + limit;
            let c = ws.centers[l].coords;
            near.iter().zip(&boxes).any(|(&e, b)| {
                !box_clear(b, &c, reach)
                    && self.link_element_closer(ws, l, e as usize, limit)
                    && self.exact_element_closer(ws, l, e as usize, limit)
            })
        });
        (ws.near, ws.near_boxes) = (near, boxes);
        hit
    }

    /// Into `ws.near` and `ws.near_boxes`: the world elements (and their
    /// boxes) that meet the box of the whole robot, every link's bounding
    /// sphere grown by `margin + ws.inflate[l]` (every element when that
    /// is not finite).
    pub(super) fn gather_near(&self, ws: &mut CollisionWorkspace, margin: f64) {
        let (r, w) = (&self.robot, &self.world);
        let (mut lo, mut hi) = (
            nalgebra::Vector3::repeat(f64::INFINITY),
            nalgebra::Vector3::repeat(f64::NEG_INFINITY),
        );
        for l in 0..r.len() {
            let reach = r.radius[l] + margin + ws.inflate[l];
            lo = lo.inf(&(ws.centers[l].coords.add_scalar(-reach)));
            hi = hi.sup(&(ws.centers[l].coords.add_scalar(reach)));
        }
        let (c, h) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
        let every = !(c.iter().chain(&h).all(|x| x.is_finite()));
        ws.near.clear();
        ws.near_boxes.clear();
        for (e, b) in w.boxes.iter().enumerate() {
            // `|`, not `||`: three compares and no branch between them.
            let apart = ((c.x - b[0]).abs() > h.x + b[3])
                | ((c.y - b[1]).abs() > h.y + b[4])
                | ((c.z - b[2]).abs() > h.z + b[5]);
            if every || !apart {
                ws.near.push(e as u32);
                ws.near_boxes.push(*b);
            }
        }
    }

    /// Whether active link `l` is closer than `limit` to world element `e`
    /// (after the cheap test of its bounding sphere against the element's box).
    fn link_element_closer(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        e: usize,
        limit: f64,
    ) -> bool {
        let w = &self.world;
        let element = &w.elements[e];
        if w.skipped(l, element.object) {
            return false;
        }
        if self.robot.spheres_only[l] {
            return self.spheres_element_closer(ws, l, e, limit);
        }
        let proxies = self.link_proxies(ws, l);
        proxies
            .iter()
            .any(|p| proxy_closer(p, &element.pose, &element.shape, limit))
    }

    /// The names of the checked link pairs, in the order of [`Checker::self_pair_hits`].
    pub fn self_pair_names(&self) -> Vec<(String, String)> {
        self.world
            .self_pairs
            .iter()
            .map(|&(i, j)| {
                let name = |l: u32| {
                    self.collision.links()[self.robot.link[l as usize]]
                        .name
                        .clone()
                };
                (name(i), name(j))
            })
            .collect()
    }

    /// Adds 1 to `hits[k]` for every checked link pair `k` closer than
    /// `margin` at `q` (no early exit; `q` unchecked, `hits` one per pair).
    pub fn self_pair_hits(
        &self,
        ws: &mut CollisionWorkspace,
        q: &[f64],
        margin: f64,
        hits: &mut [u32],
    ) {
        let base = *self.model.base();
        self.place(ws, &base, q);
        for (k, &(i, j)) in self.world.self_pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            let gap = (ws.centers[i] - ws.centers[j]).norm()
                - self.robot.radius[i]
                - self.robot.radius[j];
            if gap < margin
                && self.pair_closer(ws, i, j, margin)
                && self.exact_pair_closer(ws, i, j, margin)
            {
                hits[k] += 1;
            }
        }
    }

    /// Whether some proxy of active link `i` is closer than `limit` to
    /// some proxy of active link `j`: the sphere fast path when both are
    /// covered by spheres only.
    fn pair_closer(&self, ws: &mut CollisionWorkspace, i: usize, j: usize, limit: f64) -> bool {
        if self.robot.spheres_only[i] && self.robot.spheres_only[j] {
            self.spheres_closer(ws, i, j, limit)
        } else {
            self.links_closer(ws, i, j, limit)
        }
    }

    /// [`Checker::pair_closer`] on the general closed forms.
    fn links_closer(&self, ws: &mut CollisionWorkspace, i: usize, j: usize, limit: f64) -> bool {
        self.link_proxies(ws, i);
        self.link_proxies(ws, j);
        let (si, ei) = self.robot.range[i];
        let (sj, ej) = self.robot.range[j];
        let proxies = &ws.proxies;
        proxies[si..ei].iter().any(|a| {
            proxies[sj..ej].iter().any(|b| {
                let (a0, a1) = a.ends();
                let (b0, b1) = b.ends();
                let reach = limit + a.radius() + b.radius();
                // Quick reject on the segments' bounding spheres.
                let (ma, mb) = (nalgebra::center(&a0, &a1), nalgebra::center(&b0, &b1));
                let spread = 0.5 * ((a1 - a0).norm() + (b1 - b0).norm());
                if (ma - mb).norm() - spread >= reach {
                    return false;
                }
                let (s, t) = segment::segment_segment(&a0, &a1, &b0, &b1);
                let gap = (a0 + (a1 - a0) * s) - (b0 + (b1 - b0) * t);
                reach > 0.0 && gap.norm_squared() < reach * reach
            })
        })
    }
}
