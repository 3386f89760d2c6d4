//! Clustering of surface samples for the fitter: farthest-point seeds, the
//! assignment of points to the nearest core, and each cluster's centre.
//!
//! A cluster's centre is sought to make `max_i |p_i - c| - depth(c)` small,
//! where `depth` is how deep `c` lies inside the mesh
//! ([`super::geometry::depth`]). The first term is the radius needed to hold
//! the cluster; the whole bounds how far the sphere can reach outside a
//! closed mesh (the sphere of radius `r` about `c` lies within `r - depth(c)`
//! of the ball of radius `depth(c)` about `c`, which is inside the mesh). So
//! centres move from the smallest enclosing ball's toward the medial axis,
//! where a sphere that holds a patch of the surface sticks out least. None
//! of this bears on soundness: the certificate ([`super::cover`]) decides
//! the radii.

use nalgebra::{Point3, Vector3};

use super::geometry;
use super::trimesh::TriMesh;

/// Seeds by farthest-point traversal (Gonzalez): the point farthest from the
/// samples' mean, then repeatedly the point farthest from the seeds so far.
/// Deterministic; a 2-approximation of the best k-centre radius. Returns at
/// most `k` seeds (fewer when the points are fewer distinct positions).
pub fn farthest_point_seeds(points: &[Point3<f64>], k: usize) -> Vec<Point3<f64>> {
    if points.is_empty() {
        return Vec::new();
    }
    let mean = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / points.len() as f64;
    let start = argmax(points.iter().map(|p| (p.coords - mean).norm_squared())).unwrap_or(0);
    let mut seeds = vec![points[start]];
    let mut nearest: Vec<f64> = points
        .iter()
        .map(|p| (p - seeds[0]).norm_squared())
        .collect();
    while seeds.len() < k {
        let far = argmax(nearest.iter().copied()).unwrap_or(0);
        if nearest[far] == 0.0 {
            break;
        }
        let seed = points[far];
        seeds.push(seed);
        for (d, p) in nearest.iter_mut().zip(points) {
            *d = d.min((p - seed).norm_squared());
        }
    }
    seeds
}

/// The index of the largest value (the first of equal ones).
fn argmax(values: impl Iterator<Item = f64>) -> Option<usize> {
    values
        .enumerate()
        .fold(None, |best: Option<(usize, f64)>, (i, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((i, v)),
        })
        .map(|(i, _)| i)
}

/// The index of the nearest of `centers` to each point.
pub fn assign(points: &[Point3<f64>], centers: &[Point3<f64>]) -> Vec<usize> {
    points
        .iter()
        .map(|p| {
            (0..centers.len())
                .min_by(|&i, &j| {
                    (p - centers[i])
                        .norm_squared()
                        .total_cmp(&(p - centers[j]).norm_squared())
                })
                .unwrap_or(0)
        })
        .collect()
}

/// The radius that holds `points` about `c` \[m\].
pub fn radius_about(points: &[Point3<f64>], c: &Point3<f64>) -> f64 {
    points
        .iter()
        .map(|p| (p - c).norm_squared())
        .fold(0.0, f64::max)
        .sqrt()
}

/// The 14 search directions: the axes and the cube's diagonals.
fn directions() -> [Vector3<f64>; 14] {
    let d = 1.0 / 3f64.sqrt();
    [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
        Vector3::new(d, d, d),
        Vector3::new(d, d, -d),
        Vector3::new(d, -d, d),
        Vector3::new(d, -d, -d),
        Vector3::new(-d, d, d),
        Vector3::new(-d, d, -d),
        Vector3::new(-d, -d, d),
        Vector3::new(-d, -d, -d),
    ]
}

/// Where to look for a deeper centre: the mesh (for [`geometry::depth`]) and
/// the cluster's mean outward normal (not unit; its length says how much the
/// cluster's normals agree).
pub struct Inward<'a> {
    /// The mesh the cluster was sampled from.
    pub mesh: &'a TriMesh,
    /// The mean of the cluster's samples' outward unit normals.
    pub mean_normal: Vector3<f64>,
}

/// Normals that agree less than this (mean length) give no inward direction.
const MIN_AGREEMENT: f64 = 0.3;

/// Candidate depths tried along the inward direction, as fractions of the
/// enclosing radius.
const DEPTH_STEPS: usize = 8;

/// The centre of the cluster `points` (see the [module doc](self)).
///
/// First the smallest enclosing ball, approximately: Bădoiu-Clarkson steps
/// toward the farthest point, then a pattern search over the axes and diagonals whose
/// step halves down to `tolerance` \[m\]. Then, with `inward` given and the
/// cluster's normals agreeing, the centres `c0 - n t` for `t` in
/// `(0, r0]` in `DEPTH_STEPS` steps are tried, and the one of least
/// `radius - depth` is kept. `points` must not be empty.
pub fn center(points: &[Point3<f64>], inward: Option<&Inward<'_>>, tolerance: f64) -> Point3<f64> {
    let c0 = enclosing_center(points, tolerance);
    let Some(inward) = inward else {
        return c0;
    };
    let agreement = inward.mean_normal.norm();
    if agreement < MIN_AGREEMENT {
        return c0;
    }
    let n = inward.mean_normal / agreement;
    let r0 = radius_about(points, &c0);
    let cost = |c: &Point3<f64>| radius_about(points, c) - geometry::depth(inward.mesh, c);
    (0..=DEPTH_STEPS)
        .map(|i| c0 - n * (r0 * i as f64 / DEPTH_STEPS as f64))
        .map(|c| (cost(&c), c))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(c0, |(_, c)| c)
}

/// The centre of an approximately smallest ball holding `points`.
fn enclosing_center(points: &[Point3<f64>], tolerance: f64) -> Point3<f64> {
    let (lo, hi) = points
        .iter()
        .fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let mut c = nalgebra::center(&lo, &hi);
    for i in 1..=64 {
        let far = points
            .iter()
            .max_by(|a, b| (*a - c).norm_squared().total_cmp(&(*b - c).norm_squared()))
            .expect("a cluster has points");
        c += (far - c) / (i as f64 + 1.0);
    }
    let mut best = radius_about(points, &c);
    let mut step = 0.5 * (hi - lo).norm().max(tolerance);
    while step >= tolerance {
        let trial = directions()
            .iter()
            .map(|d| c + d * step)
            .map(|p| (radius_about(points, &p), p))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match trial {
            Some((value, p)) if value < best => {
                best = value;
                c = p;
            }
            _ => step *= 0.5,
        }
    }
    c
}
