//! The boolean check: is any checked pair closer than a margin? It stops
//! at the first such pair.

use super::element::proxy_closer;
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
        let r = &self.robot;
        // The world first: in a cluttered scene most collisions are there,
        // and the check stops at the first.
        if self.world_closer(ws, margin) {
            return true;
        }
        for &(i, j) in &self.world.self_pairs {
            let (i, j) = (i as usize, j as usize);
            let limit = margin + ws.inflate[i] + ws.inflate[j];
            let gap = (ws.centers[i] - ws.centers[j]).norm() - r.radius[i] - r.radius[j];
            if gap >= limit {
                continue;
            }
            if self.pair_closer(ws, i, j, limit) {
                return true;
            }
        }
        false
    }

    /// Whether some link is closer than its margin to some world element:
    /// the elements whose boxes meet the box of the whole robot (every
    /// link's bounding sphere, grown by its margin) first, then each link's
    /// bounding sphere against each of them. (For one link at a time the
    /// scene's hierarchy is the faster filter, as the nearest-pair search
    /// uses it; for the whole arm in clutter, one pass over the elements'
    /// boxes costs fewer instructions: measured with `collision_profile`.)
    fn world_closer(&self, ws: &mut CollisionWorkspace, margin: f64) -> bool {
        let (r, w) = (&self.robot, &self.world);
        if w.elements.is_empty() {
            return false;
        }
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
        let mut near = std::mem::take(&mut ws.near);
        near.clear();
        for e in 0..w.elements.len() {
            let apart = (c.x - w.cx[e]).abs() > h.x + w.hx[e]
                || (c.y - w.cy[e]).abs() > h.y + w.hy[e]
                || (c.z - w.cz[e]).abs() > h.z + w.hz[e];
            if !apart {
                near.push(e as u32);
            }
        }
        let hit = (0..r.len()).any(|l| {
            let limit = margin + ws.inflate[l];
            let reach = r.radius[l] + limit;
            near.iter()
                .any(|&e| self.link_element_closer(ws, l, e as usize, reach, limit))
        });
        ws.near = near;
        hit
    }

    /// Whether active link `l` is closer than `limit` to world element `e`
    /// (`reach`: its bounding sphere's radius plus `limit`).
    fn link_element_closer(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        e: usize,
        reach: f64,
        limit: f64,
    ) -> bool {
        let w = &self.world;
        let c = ws.centers[l];
        let dx = ((c.x - w.cx[e]).abs() - w.hx[e]).max(0.0);
        let dy = ((c.y - w.cy[e]).abs() - w.hy[e]).max(0.0);
        let dz = ((c.z - w.cz[e]).abs() - w.hz[e]).max(0.0);
        // Outside the element's box, the box distance bounds the distance
        // from below; inside it, nothing does.
        let outside = dx * dx + dy * dy + dz * dz;
        if outside > 0.0 && (reach <= 0.0 || outside >= reach * reach) {
            return false;
        }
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
            if gap < margin && self.pair_closer(ws, i, j, margin) {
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
