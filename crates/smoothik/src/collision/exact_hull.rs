//! The exact narrow phase's middle layer: a triangle mesh's convex hull
//! ([`Hull`]), which holds the mesh, so that meshes whose hulls are apart
//! by a limit are apart by it without a traversal of their triangles; and
//! the test of two convex parts (primitives, hulls, triangles) against a
//! limit, which `exact.rs` runs on both.
//!
//! Units: metres; poses are parry's (`Pose`), in the world frame.

use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Shape as ParryShape, SharedShape, TriMesh as ParryMesh};

/// A mesh's convex hull, which holds the mesh up to `slack` (m): meshes
/// whose hulls are apart by more than the limit plus both slacks are apart
/// by more than the limit (the cheap middle layer of the narrow phase).
#[derive(Clone)]
pub(super) struct Hull {
    shape: SharedShape,
    slack: f64,
}

/// Hulls of more corners are not kept (the cap chosen by callgrind counts on
/// the MBM meshes, docs/collision.md): GJK's support mapping scans every
/// corner, and on a fine mesh (the UR5's 43,000-triangle force sensor,
/// whose hull is over the cap) the hull test costs more than the
/// hierarchy's traversal it would save.
const HULL_MAX_CORNERS: usize = 1024;

/// The convex hull of `mesh` and its slack (the most a vertex lies
/// outside it, by a point query on every vertex): `None` when parry builds
/// none (a flat or degenerate mesh), which leaves the part to its mesh.
pub(super) fn hull_of(mesh: &ParryMesh) -> Option<Hull> {
    let shape = SharedShape::convex_hull(mesh.vertices())?;
    let corners = shape.as_convex_polyhedron()?.points().len();
    if corners > HULL_MAX_CORNERS {
        return None;
    }
    let slack = mesh
        .vertices()
        .iter()
        .map(|v| shape.distance_to_local_point(*v, true))
        .fold(0.0, f64::max);
    Some(Hull { shape, slack })
}

/// Whether parts `a` at `pa` and `b` at `pb` may be closer than `limit`
/// by their hulls (a part without one stands for itself): `false` only
/// when the hulls, grown by their slacks, are apart by `limit` or more,
/// and so the parts inside them.
pub(super) fn hulls_closer(
    pa: &Pose,
    ha: &Option<Hull>,
    a: &SharedShape,
    pb: &Pose,
    hb: &Option<Hull>,
    b: &SharedShape,
    limit: f64,
) -> bool {
    // A primitive is convex and stands for itself; a mesh without a hull
    // leaves the pair to the meshes' traversal (parry's mesh-against-shape
    // query would test every triangle inside the other's box).
    if ha.is_none() && hb.is_none() {
        return true;
    }
    let (Some((sa, slack_a)), Some((sb, slack_b))) = (convex(ha, a), convex(hb, b)) else {
        return true;
    };
    parts_closer(pa, sa, pb, sb, limit.max(0.0) + slack_a + slack_b)
}

/// A part as a convex shape with its slack: its hull, or itself when it
/// is a primitive; `None` for a mesh without a hull.
fn convex<'s>(h: &'s Option<Hull>, s: &'s SharedShape) -> Option<(&'s dyn ParryShape, f64)> {
    match h {
        Some(h) => Some((&*h.shape, h.slack)),
        None => s.as_trimesh().is_none().then_some((&**s, 0.0)),
    }
}

/// [`hulls_closer`] for a part's hull against a world primitive.
pub(super) fn hull_closer_than_shape(
    pa: &Pose,
    ha: &Option<Hull>,
    pb: &Pose,
    b: &dyn ParryShape,
    limit: f64,
) -> bool {
    ha.as_ref().map_or(true, |h| {
        parts_closer(pa, &*h.shape, pb, b, limit.max(0.0) + h.slack)
    })
}

pub(super) fn parts_closer(
    pa: &Pose,
    a: &dyn ParryShape,
    pb: &Pose,
    b: &dyn ParryShape,
    limit: f64,
) -> bool {
    if limit > 0.0 {
        match query::closest_points(pa, a, pb, b, limit) {
            Ok(ClosestPoints::Intersecting) => true,
            Ok(ClosestPoints::WithinMargin(p, q)) => (p - q).length() < limit,
            Ok(ClosestPoints::Disjoint) => false,
            // Every pair of parry shapes used here is supported; were one
            // not, the pair keeps the proxies' verdict (colliding).
            Err(_) => true,
        }
    } else {
        query::intersection_test(pa, a, pb, b).map_or(true, |i| i.intersecting)
    }
}
