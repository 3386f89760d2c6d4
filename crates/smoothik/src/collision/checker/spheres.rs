//! The fast paths of links covered by spheres only (the fitted built-ins,
//! spherized URDFs, cuRobo sphere files): the spheres' world centres as
//! coordinate arrays, each sphere first tested against the other side's
//! bounding sphere, squared distances where they decide, and a square root
//! only for a candidate nearest pair.
//!
//! Each answer is the one the general closed forms give on the same
//! spheres (`tests/collision_checker_plain.rs` compares them on random
//! configurations and scenes).

use nalgebra::Vector3;

use super::element::{sphere_shape_closer, sphere_shape_distance};
use super::{Checker, CollisionWorkspace};

impl Checker {
    /// The world centres of active link `l`'s spheres, computed once per query.
    #[inline]
    pub(super) fn place_spheres(&self, ws: &mut CollisionWorkspace, l: usize) {
        if ws.placed[l] {
            return;
        }
        let r = &self.robot;
        let f = &ws.kinematics.frames[r.frame[l]];
        let (m, t) = (f.rotation.matrix(), f.translation.vector);
        let (start, end) = r.range[l];
        for k in start..end {
            let (x, y, z) = (r.sx[k], r.sy[k], r.sz[k]);
            ws.wx[k] = m[(0, 0)] * x + m[(0, 1)] * y + m[(0, 2)] * z + t.x;
            ws.wy[k] = m[(1, 0)] * x + m[(1, 1)] * y + m[(1, 2)] * z + t.y;
            ws.wz[k] = m[(2, 0)] * x + m[(2, 1)] * y + m[(2, 2)] * z + t.z;
        }
        ws.placed[l] = true;
    }

    /// Sphere `k`'s world centre (placed).
    #[inline]
    fn sphere_center(ws: &CollisionWorkspace, k: usize) -> Vector3<f64> {
        Vector3::new(ws.wx[k], ws.wy[k], ws.wz[k])
    }

    /// Into `out`: the spheres of active link `l` closer than `cut` to the
    /// bounding sphere of active link `other` (a bound on their distance
    /// to anything of `other`).
    fn spheres_near(
        &self,
        ws: &CollisionWorkspace,
        l: usize,
        other: usize,
        cut: f64,
        out: &mut Vec<u32>,
    ) {
        let r = &self.robot;
        let c = ws.centers[other];
        out.clear();
        let (start, end) = r.range[l];
        for k in start..end {
            let reach = r.sr[k] + r.radius[other] + cut;
            let (dx, dy, dz) = (ws.wx[k] - c.x, ws.wy[k] - c.y, ws.wz[k] - c.z);
            if reach > 0.0 && dx * dx + dy * dy + dz * dz < reach * reach {
                out.push(k as u32);
            }
        }
    }

    /// Whether some sphere of active link `i` is closer than `limit` to
    /// some sphere of active link `j` (both covered by spheres only).
    pub(super) fn spheres_closer(
        &self,
        ws: &mut CollisionWorkspace,
        i: usize,
        j: usize,
        limit: f64,
    ) -> bool {
        self.place_spheres(ws, i);
        self.place_spheres(ws, j);
        let (mut near_i, mut near_j) = (
            std::mem::take(&mut ws.near_a),
            std::mem::take(&mut ws.near_b),
        );
        self.spheres_near(ws, i, j, limit, &mut near_i);
        if !near_i.is_empty() {
            self.spheres_near(ws, j, i, limit, &mut near_j);
        } else {
            near_j.clear();
        }
        let sr = &self.robot.sr;
        let hit = near_i.iter().any(|&a| {
            let a = a as usize;
            near_j.iter().any(|&b| {
                let b = b as usize;
                let reach = sr[a] + sr[b] + limit;
                let d = Self::sphere_center(ws, a) - Self::sphere_center(ws, b);
                reach > 0.0 && d.norm_squared() < reach * reach
            })
        });
        (ws.near_a, ws.near_b) = (near_i, near_j);
        hit
    }

    /// Whether some sphere of active link `l` (covered by spheres only) is
    /// closer than `limit` to world element `e`.
    pub(super) fn spheres_element_closer(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        e: usize,
        limit: f64,
    ) -> bool {
        self.place_spheres(ws, l);
        let (r, w) = (&self.robot, &self.world);
        let (local, element) = (&w.local[e], &w.elements[e]);
        let (start, end) = r.range[l];
        (start..end).any(|k| {
            let c = Self::sphere_center(ws, k);
            sphere_shape_closer(local, &c, r.sr[k], &element.pose, &element.shape, limit)
        })
    }

    /// The nearest pair of spheres of active links `i` and `j` (covered by
    /// spheres only) if it is nearer than `cut`: its distance and the two
    /// spheres' indices among the proxies.
    pub(super) fn spheres_nearest(
        &self,
        ws: &mut CollisionWorkspace,
        i: usize,
        j: usize,
        mut cut: f64,
    ) -> Option<(f64, usize, usize)> {
        self.place_spheres(ws, i);
        self.place_spheres(ws, j);
        let (mut near_i, mut near_j) = (
            std::mem::take(&mut ws.near_a),
            std::mem::take(&mut ws.near_b),
        );
        self.spheres_near(ws, i, j, cut, &mut near_i);
        self.spheres_near(ws, j, i, cut, &mut near_j);
        let sr = &self.robot.sr;
        let mut best = None;
        for &a in &near_i {
            let a = a as usize;
            let ca = Self::sphere_center(ws, a);
            for &b in &near_j {
                let b = b as usize;
                let reach = sr[a] + sr[b] + cut;
                let d2 = (ca - Self::sphere_center(ws, b)).norm_squared();
                if reach > 0.0 && d2 < reach * reach {
                    let d = d2.sqrt() - sr[a] - sr[b];
                    if d < cut {
                        cut = d;
                        best = Some((d, a, b));
                    }
                }
            }
        }
        (ws.near_a, ws.near_b) = (near_i, near_j);
        best
    }

    /// The sphere of active link `l` (covered by spheres only) nearest to
    /// world element `e` if it is nearer than `cut`: its distance and index.
    pub(super) fn spheres_element_nearest(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        e: usize,
        mut cut: f64,
    ) -> Option<(f64, usize)> {
        self.place_spheres(ws, l);
        let (r, w) = (&self.robot, &self.world);
        let (local, element) = (&w.local[e], &w.elements[e]);
        let (start, end) = r.range[l];
        let mut best = None;
        for k in start..end {
            let c = Self::sphere_center(ws, k);
            let d = sphere_shape_distance(local, &c, r.sr[k], &element.pose, &element.shape);
            if d < cut {
                cut = d;
                best = Some((d, k));
            }
        }
        best
    }
}
