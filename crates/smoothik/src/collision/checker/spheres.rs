//! The fast paths of links covered by spheres only (the fitted built-ins,
//! spherized URDFs, cuRobo sphere files): the spheres as coordinate arrays
//! in their link's frame, each first tested there against a ball about
//! the other side (its bounding sphere, or the ball about a world
//! element's centre that holds it), so that only the few spheres that
//! survive are moved to the world; squared distances where they decide,
//! and a square root only for a candidate nearest pair. A link of many
//! spheres is tested group by group (`groups.rs`): a group's spheres only
//! when the ball holding them is near.
//!
//! Each answer is the one the general closed forms give on the same
//! spheres (`tests/collision_checker_plain.rs` compares them on random
//! configurations and scenes).

use nalgebra::{Point3, Vector3};

use super::element::{sphere_shape_closer, sphere_shape_distance};
use super::layout::RobotLayout;
use super::{Checker, CollisionWorkspace};
use crate::model::Transform;

impl Checker {
    /// Into `out`: the spheres of active link `l` that may be closer than
    /// `cut` (m) to the ball of centre `c` (world) and radius `radius` (m),
    /// decided in the link's frame (the ball's centre is moved there, not
    /// the spheres); each survivor's world centre is left in `ws.wx`,
    /// `ws.wy`, `ws.wz`.
    fn spheres_near_ball(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        c: &Point3<f64>,
        radius: f64,
        cut: f64,
        out: &mut Vec<u32>,
    ) {
        let r = &self.robot;
        let f = &ws.kinematics.frames[r.frame[l]];
        let p = f.inverse_transform_point(c);
        let world = (&mut ws.wx[..], &mut ws.wy[..], &mut ws.wz[..]);
        out.clear();
        ws.spans.clear();
        let (g0, g1) = r.group_range[l];
        if g0 == g1 {
            // Few spheres: the flat loop (and no spans).
            spheres_in_span(r, r.range[l], f, &p, radius + cut, world, out);
            return;
        }
        let (wx, wy, wz) = world;
        for g in &r.groups[g0..g1] {
            // A group's ball holds its spheres: apart from the ball, every
            // one of them is apart too.
            let reach = g.r + radius + cut;
            let (dx, dy, dz) = (g.x - p.x, g.y - p.y, g.z - p.z);
            if reach > 0.0 && dx * dx + dy * dy + dz * dz < reach * reach {
                let lo = out.len() as u32;
                let world = (&mut *wx, &mut *wy, &mut *wz);
                spheres_in_span(r, (g.start, g.end), f, &p, radius + cut, world, out);
                if out.len() as u32 > lo {
                    let c = (f * Point3::new(g.x, g.y, g.z)).coords;
                    ws.spans.push(Span {
                        c,
                        r: g.r,
                        lo,
                        hi: out.len() as u32,
                    });
                }
            }
        }
    }

    /// Into `out`: the spheres of active link `l` that may be closer than
    /// `cut` to active link `other` (its bounding sphere bounds their
    /// distance to anything of it), placed.
    fn spheres_near(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        other: usize,
        cut: f64,
        out: &mut Vec<u32>,
    ) {
        let (c, radius) = (ws.centers[other], self.robot.radius[other]);
        self.spheres_near_ball(ws, l, &c, radius, cut, out);
    }

    /// Into `out`: the spheres of active link `l` that may be closer than
    /// `cut` to world element `e` (the ball about its centre that holds
    /// it), placed.
    fn spheres_near_element(
        &self,
        ws: &mut CollisionWorkspace,
        l: usize,
        e: usize,
        cut: f64,
        out: &mut Vec<u32>,
    ) {
        let w = &self.world;
        let c = Point3::from(w.elements[e].pose.translation.vector);
        self.spheres_near_ball(ws, l, &c, w.ball[e], cut, out);
    }

    /// Sphere `k`'s world centre (placed by [`Checker::spheres_near_ball`]).
    #[inline]
    fn sphere_center(ws: &CollisionWorkspace, k: usize) -> Vector3<f64> {
        Vector3::new(ws.wx[k], ws.wy[k], ws.wz[k])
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
        let flat = self.robot.group_range[j].0 == self.robot.group_range[j].1;
        let hit = if flat {
            // Link j's one span is its bounding ball, which every sphere
            // of near_i already meets.
            near_i.iter().any(|&a| {
                let a = a as usize;
                let ca = Self::sphere_center(ws, a);
                near_j.iter().any(|&b| {
                    let b = b as usize;
                    let reach = sr[a] + sr[b] + limit;
                    let d = ca - Self::sphere_center(ws, b);
                    reach > 0.0 && d.norm_squared() < reach * reach
                })
            })
        } else {
            // `ws.spans`: link j's survivors by group, each with its ball.
            near_i.iter().any(|&a| {
                let a = a as usize;
                let ca = Self::sphere_center(ws, a);
                ws.spans.iter().any(|g| {
                    let reach = sr[a] + g.r + limit;
                    if !(reach > 0.0 && (ca - g.c).norm_squared() < reach * reach) {
                        return false;
                    }
                    near_j[g.lo as usize..g.hi as usize].iter().any(|&b| {
                        let b = b as usize;
                        let reach = sr[a] + sr[b] + limit;
                        let d = ca - Self::sphere_center(ws, b);
                        reach > 0.0 && d.norm_squared() < reach * reach
                    })
                })
            })
        };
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
        let mut near = std::mem::take(&mut ws.near_a);
        self.spheres_near_element(ws, l, e, limit, &mut near);
        let (r, w) = (&self.robot, &self.world);
        let (local, element) = (&w.local[e], &w.elements[e]);
        let hit = near.iter().any(|&k| {
            let k = k as usize;
            let c = Self::sphere_center(ws, k);
            !w.box_clear(&c, r.sr[k] + limit, e)
                && sphere_shape_closer(local, &c, r.sr[k], &element.pose, &element.shape, limit)
        });
        ws.near_a = near;
        hit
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
        let (mut near_i, mut near_j) = (
            std::mem::take(&mut ws.near_a),
            std::mem::take(&mut ws.near_b),
        );
        self.spheres_near(ws, i, j, cut, &mut near_i);
        if !near_i.is_empty() {
            self.spheres_near(ws, j, i, cut, &mut near_j);
        } else {
            near_j.clear();
        }
        let sr = &self.robot.sr;
        // A link without groups: one span, held by its bounding sphere
        // (which prunes as `cut` shrinks).
        let all = [Span {
            c: ws.centers[j].coords,
            r: self.robot.radius[j],
            lo: 0,
            hi: near_j.len() as u32,
        }];
        let flat = self.robot.group_range[j].0 == self.robot.group_range[j].1;
        let spans: &[Span] = if flat { &all } else { &ws.spans };
        let mut best = None;
        for &a in &near_i {
            let a = a as usize;
            let ca = Self::sphere_center(ws, a);
            // Link j's survivors by group, each with its ball.
            for g in spans {
                let reach = sr[a] + g.r + cut;
                if !(reach > 0.0 && (ca - g.c).norm_squared() < reach * reach) {
                    continue;
                }
                for &b in &near_j[g.lo as usize..g.hi as usize] {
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
        let mut near = std::mem::take(&mut ws.near_a);
        self.spheres_near_element(ws, l, e, cut, &mut near);
        let (r, w) = (&self.robot, &self.world);
        let (local, element) = (&w.local[e], &w.elements[e]);
        let mut best = None;
        for &k in &near {
            let k = k as usize;
            let c = Self::sphere_center(ws, k);
            if w.box_clear(&c, r.sr[k] + cut, e) {
                continue;
            }
            let d = sphere_shape_distance(local, &c, r.sr[k], &element.pose, &element.shape);
            if d < cut {
                cut = d;
                best = Some((d, k));
            }
        }
        ws.near_a = near;
        best
    }
}

/// Into `out`: the spheres `start..end` (proxy indices) of one link whose
/// centre is nearer to `p` (the link's frame) than their radius plus
/// `reach`; each survivor's world centre (`f`: the link's frame in the
/// world) is left in `world` (x, y, z arrays over the proxies).
#[inline(always)]
fn spheres_in_span(
    r: &RobotLayout,
    (start, end): (usize, usize),
    f: &Transform,
    p: &Point3<f64>,
    reach: f64,
    (wx, wy, wz): (&mut [f64], &mut [f64], &mut [f64]),
    out: &mut Vec<u32>,
) {
    let (m, t) = (f.rotation.matrix(), &f.translation.vector);
    let local = r.sx[start..end]
        .iter()
        .zip(&r.sy[start..end])
        .zip(&r.sz[start..end])
        .zip(&r.sr[start..end]);
    for (k, (((&x, &y), &z), &sr)) in (start..).zip(local) {
        let reach = sr + reach;
        let (dx, dy, dz) = (x - p.x, y - p.y, z - p.z);
        if reach > 0.0 && dx * dx + dy * dy + dz * dz < reach * reach {
            wx[k] = m[(0, 0)] * x + m[(0, 1)] * y + m[(0, 2)] * z + t.x;
            wy[k] = m[(1, 0)] * x + m[(1, 1)] * y + m[(1, 2)] * z + t.y;
            wz[k] = m[(2, 0)] * x + m[(2, 1)] * y + m[(2, 2)] * z + t.z;
            out.push(k as u32);
        }
    }
}

/// Some spheres of one link that survived a filter, `lo..hi` in its list of
/// survivors, and a ball that holds them (world frame, m): their group's.
#[derive(Debug, Clone, Copy)]
pub(super) struct Span {
    c: Vector3<f64>,
    r: f64,
    lo: u32,
    hi: u32,
}
