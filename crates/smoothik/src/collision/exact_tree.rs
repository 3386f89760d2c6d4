//! The exact narrow phase's bottom layer: two triangle meshes by a
//! simultaneous traversal of their bounding-volume hierarchies (parry's
//! BVH, one triangle per leaf), then triangle against triangle.
//!
//! A pair of nodes is pruned by the separating-axis theorem on the two
//! node boxes as oriented boxes ([`BoxPair`]): each box in its own mesh's
//! frame, the 15 axes of Gottschalk, Lin and Manocha (OBBTree, SIGGRAPH
//! 1996). The separation of the two boxes' projections on any unit axis is
//! a lower bound of their distance, so a pair is pruned only when some
//! axis separates the boxes by more than the limit (the boolean query) or
//! than the least distance found so far (the distance query): an exact
//! prune, far tighter than the box of a rotated box (`Aabb::transform_by`,
//! loose by up to sqrt(3) at coarse levels). A surviving triangle pair is
//! tested the same way on its 11 axes ([`triangles_apart`]) before parry's
//! GJK, which decides the rest.
//!
//! Units: metres; poses are parry's (`Pose`), `a`'s frame the reference.

use nalgebra::Point3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Matrix, Pose, Vector};
use parry3d_f64::partitioning::BvhNode;
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{TriMesh as ParryMesh, Triangle};

use super::exact_hull::parts_closer;

/// The least distance (m) of two exact geometries, with witness points in
/// the world frame: `None` when they touch or overlap (no penetration depth
/// is computed for meshes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactGap {
    /// Distance (m), > 0.
    pub distance: f64,
    /// Witness point on the first geometry (world, m).
    pub point_a: Point3<f64>,
    /// Witness point on the second geometry (world, m).
    pub point_b: Point3<f64>,
}

/// How two parts relate within a distance cap.
pub(super) enum Gap {
    Touching,
    Apart(ExactGap),
    Beyond,
}

/// Added to every projection radius (m): floating-point rounding of the
/// projections (about 1e-16 relative on boxes of metres) can never turn an
/// overlap into a separation.
const SAT_EPS: f64 = 1e-12;

/// The relative pose of `b`'s frame in `a`'s, prepared for box tests:
/// `r[i][j]` the `i`-th coordinate of `b`'s axis `j` in `a`'s frame,
/// `abs_r` its absolute values, `len[i][j]` the length of the cross axis
/// `a_i x b_j` (`sqrt(1 - r_ij^2)`, rounded up), `t` `b`'s origin in `a`'s frame.
pub(super) struct BoxPair {
    r: [[f64; 3]; 3],
    abs_r: [[f64; 3]; 3],
    len: [[f64; 3]; 3],
    t: [f64; 3],
}

impl BoxPair {
    /// `pos12`: the pose of `b`'s frame in `a`'s.
    pub(super) fn new(pos12: &Pose) -> BoxPair {
        let m = Matrix::from_quat(pos12.rotation);
        let cols = [m.x_axis, m.y_axis, m.z_axis];
        let mut r = [[0.0; 3]; 3];
        for (j, c) in cols.iter().enumerate() {
            for (i, x) in [c.x, c.y, c.z].into_iter().enumerate() {
                r[i][j] = x;
            }
        }
        let abs_r = r.map(|row| row.map(f64::abs));
        // Over-estimated by 1e-6: `r` is orthonormal only to rounding, and a
        // longer axis asks for more separation (conservative).
        let len = r.map(|row| row.map(|x| ((1.0 - x * x).max(0.0).sqrt() + 1e-6).min(1.0)));
        let t = pos12.translation;
        BoxPair {
            r,
            abs_r,
            len,
            t: [t.x, t.y, t.z],
        }
    }

    /// Whether the box `(a_min, a_max)` (in `a`'s frame) and the box
    /// `(b_min, b_max)` (in `b`'s frame) are apart by more than `limit`
    /// (m, >= 0) along one of the 15 separating axes, and so in space.
    /// `false` means they may be closer than `limit` (or touch).
    pub(super) fn apart(&self, a: (Vector, Vector), b: (Vector, Vector), limit: f64) -> bool {
        let (r, ar, len) = (&self.r, &self.abs_r, &self.len);
        let ca = (a.0 + a.1) * 0.5;
        let ea = (a.1 - a.0) * 0.5;
        let cb = (b.0 + b.1) * 0.5;
        let eb = (b.1 - b.0) * 0.5;
        let (ea, eb) = ([ea.x, ea.y, ea.z], [eb.x, eb.y, eb.z]);
        let (ca, cb) = ([ca.x, ca.y, ca.z], [cb.x, cb.y, cb.z]);
        // b's centre relative to a's, in a's frame.
        let mut d = [0.0; 3];
        for (i, di) in d.iter_mut().enumerate() {
            *di = r[i][0] * cb[0] + r[i][1] * cb[1] + r[i][2] * cb[2] + self.t[i] - ca[i];
        }
        let grow = limit + SAT_EPS;
        // a's face normals.
        for i in 0..3 {
            let rb = eb[0] * ar[i][0] + eb[1] * ar[i][1] + eb[2] * ar[i][2];
            if d[i].abs() > ea[i] + rb + grow {
                return true;
            }
        }
        // b's face normals.
        for j in 0..3 {
            let ra = ea[0] * ar[0][j] + ea[1] * ar[1][j] + ea[2] * ar[2][j];
            let dj = d[0] * r[0][j] + d[1] * r[1][j] + d[2] * r[2][j];
            if dj.abs() > ra + eb[j] + grow {
                return true;
            }
        }
        // Cross axes a_i x b_j (not unit: every term carries its length,
        // and so does the limit).
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                let dl = d[i2] * r[i1][j] - d[i1] * r[i2][j];
                let ra = ea[i1] * ar[i2][j] + ea[i2] * ar[i1][j];
                let rb = eb[j1] * ar[i][j2] + eb[j2] * ar[i][j1];
                if dl.abs() > ra + rb + limit * len[i][j] + SAT_EPS {
                    return true;
                }
            }
        }
        false
    }

    fn nodes_apart(&self, a: &BvhNode, b: &BvhNode, limit: f64) -> bool {
        self.apart((a.mins(), a.maxs()), (b.mins(), b.maxs()), limit)
    }
}

/// Whether triangles `a` and `b` (`b` at `pos12` in `a`'s frame) are
/// apart by more than `limit` (m, >= 0) along one of the triangle pair's
/// separating axes: the two normals and the 9 cross products of their
/// edges (the projections of two convex sets on a unit axis are apart by
/// at most their distance). `false` leaves the pair to parry's GJK.
fn triangles_apart(a: &Triangle, pos12: &Pose, b: &Triangle, limit: f64) -> bool {
    let pa = [a.a, a.b, a.c];
    let pb = [*pos12 * b.a, *pos12 * b.b, *pos12 * b.c];
    // Any unit axis gives a lower bound, so the axis is normalized as
    // computed (a nearly degenerate cross product is still some unit axis);
    // a zero one (parallel edges, a degenerate triangle) separates nothing.
    let apart_along = |axis: Vector| {
        let len = axis.length();
        if len.is_nan() || len <= 1e-150 {
            return false;
        }
        let n = axis / len;
        let (mut lo_a, mut hi_a) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in &pa {
            let x = p.dot(n);
            (lo_a, hi_a) = (lo_a.min(x), hi_a.max(x));
        }
        let (mut lo_b, mut hi_b) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in &pb {
            let x = p.dot(n);
            (lo_b, hi_b) = (lo_b.min(x), hi_b.max(x));
        }
        (lo_b - hi_a).max(lo_a - hi_b) > limit + SAT_EPS
    };
    let ea = [pa[1] - pa[0], pa[2] - pa[1], pa[0] - pa[2]];
    let eb = [pb[1] - pb[0], pb[2] - pb[1], pb[0] - pb[2]];
    apart_along(ea[0].cross(ea[1]))
        || apart_along(eb[0].cross(eb[1]))
        || ea
            .iter()
            .any(|u| eb.iter().any(|v| apart_along(u.cross(*v))))
}

/// Whether meshes `a` at `pa` and `b` at `pb` are closer than `limit`
/// (m; touching or overlapping for `limit <= 0`): node pairs apart by more
/// than the limit by [`BoxPair::apart`] are pruned, surviving triangle
/// pairs tested by [`triangles_apart`], then by parry. parry's composite-against-composite query would
/// test every triangle of `a` inside `b`'s whole box against `b`.
pub(super) fn meshes_closer(
    pa: &Pose,
    a: &ParryMesh,
    pb: &Pose,
    b: &ParryMesh,
    limit: f64,
) -> bool {
    let pos12 = pa.inv_mul(pb);
    let boxes = BoxPair::new(&pos12);
    let grow = limit.max(0.0);
    let id = Pose::IDENTITY;
    a.bvh()
        .leaf_pairs(b.bvh(), |n1, n2| !boxes.nodes_apart(n1, n2, grow))
        .any(|(i, j)| {
            let (ta, tb) = (a.triangle(i), b.triangle(j));
            !triangles_apart(&ta, &pos12, &tb, grow) && parts_closer(&id, &ta, &pos12, &tb, limit)
        })
}

/// [`meshes_closer`]'s traversal for the least distance below `cap`,
/// pruned by the best found so far.
pub(super) fn meshes_gap(pa: &Pose, a: &ParryMesh, pb: &Pose, b: &ParryMesh, cap: f64) -> Gap {
    let pos12 = pa.inv_mul(pb);
    let boxes = BoxPair::new(&pos12);
    let id = Pose::IDENTITY;
    let best = std::cell::Cell::new(cap);
    let mut found = None;
    // Two lower bounds of a node pair's distance, each pruning what the
    // other misses: the separating axes' largest separation (tight for
    // boxes face to face, under the distance for boxes corner to corner),
    // and the Euclidean gap of `a`'s box to the box of `b`'s rotated box
    // (loose by the rotation, but Euclidean: it prunes the diagonal pairs
    // that an uncapped or large-cap query meets; without it the distance
    // queries of a whole arm ran 5-10 times slower).
    let pairs = a.bvh().leaf_pairs(b.bvh(), |n1, n2| {
        let limit = best.get();
        aabb_gap(&n1.aabb(), &n2.aabb().transform_by(&pos12)) < limit
            && !boxes.nodes_apart(n1, n2, limit)
    });
    for (i, j) in pairs {
        let (ta, tb) = (a.triangle(i), b.triangle(j));
        if triangles_apart(&ta, &pos12, &tb, best.get()) {
            continue;
        }
        match query::closest_points(&id, &ta, &pos12, &tb, best.get()) {
            Ok(ClosestPoints::WithinMargin(p, q)) => {
                let d = (p - q).length();
                if d <= 0.0 {
                    return Gap::Touching;
                }
                if d < best.get() {
                    best.set(d);
                    found = Some((p, q));
                }
            }
            Ok(ClosestPoints::Disjoint) => {}
            Ok(ClosestPoints::Intersecting) | Err(_) => return Gap::Touching,
        }
    }
    match found {
        Some((p, q)) => {
            let (p, q) = (*pa * p, *pa * q);
            Gap::Apart(ExactGap {
                distance: best.get(),
                point_a: Point3::new(p.x, p.y, p.z),
                point_b: Point3::new(q.x, q.y, q.z),
            })
        }
        None => Gap::Beyond,
    }
}

/// The least distance between two boxes (0 when they meet).
fn aabb_gap(a: &Aabb, b: &Aabb) -> f64 {
    (a.mins - b.maxs)
        .max(b.mins - a.maxs)
        .max(Vector::ZERO)
        .length()
}

#[cfg(test)]
mod tests {
    use super::{triangles_apart, BoxPair};
    use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
    use parry3d_f64::math::{Pose, Vector};
    use parry3d_f64::query;
    use parry3d_f64::shape::{Cuboid, Triangle};

    /// A uniform number in `[lo, hi)` (SplitMix64 steps).
    fn uniform(state: &mut u64, lo: f64, hi: f64) -> f64 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        lo + (hi - lo) * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A random box near the origin, some flat (a triangle's
    /// box in an axis plane).
    fn random_box(s: &mut u64) -> (Vector, Vector) {
        let mut v = || uniform(s, -0.1, 0.0);
        let lo = Vector::new(v(), v(), v());
        let mut size = [0.0; 3].map(|_| uniform(s, 0.0, 0.15));
        if uniform(s, 0.0, 1.0) < 0.2 {
            size[(uniform(s, 0.0, 3.0) as usize).min(2)] = 0.0;
        }
        (lo, lo + Vector::from(size))
    }

    /// The box test prunes only boxes farther apart than the limit (their
    /// exact distance by parry's GJK on two cuboids), everything the box of
    /// the rotated box prunes, and many pairs that one keeps.
    #[test]
    fn box_test_prunes_only_boxes_apart_by_the_limit() {
        let mut s = 29;
        let (mut apart, mut tighter, mut near) = (0, 0, 0);
        let n = 20_000;
        for k in 0..n {
            let (a, b) = (random_box(&mut s), random_box(&mut s));
            let mut v = |r: f64| {
                Vector::new(
                    uniform(&mut s, -r, r),
                    uniform(&mut s, -r, r),
                    uniform(&mut s, -r, r),
                )
            };
            let pose = Pose::new(v(0.15), v(3.2));
            let limit = [0.0, 0.0, 0.01, 0.05][k % 4];
            let cuboid = |(lo, hi): (Vector, Vector)| {
                (
                    Pose::from_translation((lo + hi) * 0.5),
                    Cuboid::new((hi - lo) * 0.5),
                )
            };
            let ((pa, ca), (pb, cb)) = (cuboid(a), cuboid(b));
            let d = query::distance(&pa, &ca, &(pose * pb), &cb)
                .unwrap()
                .distance;
            let pruned = BoxPair::new(&pose).apart(a, b, limit);
            let rotated = Aabb::new(b.0, b.1).transform_by(&pose);
            let aabb_pruned = !Aabb::new(a.0, a.1).loosened(limit).intersects(&rotated);
            assert!(
                !pruned || d > limit - 1e-9,
                "{k}: pruned at {d} for limit {limit}"
            );
            assert!(
                pruned || !aabb_pruned,
                "{k}: the rotated box prunes, the test not"
            );
            apart += usize::from(pruned);
            tighter += usize::from(pruned && !aabb_pruned);
            near += usize::from(pruned && d < limit + 0.01);
        }
        eprintln!("{apart} pruned of {n}, {tighter} only by the axes beyond a's faces, {near} within 1 cm above the limit");
        assert!(
            tighter > n / 20 && near > n / 100,
            "{apart} pruned, {tighter} tighter, {near} near"
        );
    }

    /// The triangle test prunes only triangles farther apart than the
    /// limit (parry's GJK distance), translated copies (parallel edges: zero
    /// cross products) and flat ones included, and prunes most far pairs.
    #[test]
    fn triangle_test_prunes_only_triangles_apart_by_the_limit() {
        let mut s = 31;
        let (mut pruned, mut near, n) = (0, 0, 20_000);
        for k in 0..n {
            let mut v = |r: f64| {
                let mut u = || uniform(&mut s, -r, r);
                Vector::new(u(), u(), u())
            };
            let a = Triangle::new(v(0.05), v(0.05), v(0.05));
            let pose = Pose::new(v(0.06), v(3.2));
            let b = match k % 4 {
                0 => a,                                                // a copy, moved by the pose only
                1 => Triangle::new(a.a, a.b, a.a + (a.b - a.a) * 0.5), // flat
                _ => Triangle::new(v(0.05), v(0.05), v(0.05)),
            };
            let pose = if k % 8 == 0 {
                Pose::from_translation(v(0.06))
            } else {
                pose
            };
            let limit = [0.0, 0.0, 0.005, 0.02][k % 4];
            let d = query::distance(&Pose::IDENTITY, &a, &pose, &b)
                .unwrap()
                .distance;
            let apart = triangles_apart(&a, &pose, &b, limit);
            assert!(
                !apart || d > limit - 1e-9,
                "{k}: pruned at {d} for limit {limit}"
            );
            pruned += usize::from(apart);
            near += usize::from(apart && d < limit + 0.005);
        }
        eprintln!("{pruned} pruned of {n}, {near} within 5 mm above the limit");
        assert!(
            pruned > n / 4 && near > n / 50,
            "{pruned} pruned, {near} near"
        );
    }
}
