//! The capsule of one cluster: its axis along the points' principal
//! direction, through the line that needs the least radius, and its ends as
//! close together as the radius allows.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use super::cover::{Core, Piece};

/// The capsule holding every point of `points` whose axis is parallel to
/// their principal direction (the covariance's largest eigenvector) through
/// `anchor`, moved across the axis by a pattern search that lowers the
/// radius, down to steps of `tolerance` \[m\]. `points` must not be empty.
///
/// For the line chosen and its radius `r = max_i d_i` (`d_i` the points'
/// distances to the line, `t_i` their coordinates along it), the ends are
/// `t0 = min_i (t_i + s_i)` and `t1 = max_i (t_i - s_i)`, `s_i = sqrt(r² -
/// d_i²)`: point `i` lies in the capsule exactly when the segment reaches
/// within `s_i` of `t_i`. When `t0 > t1` every point lies within `r` of the
/// axis point at `(t0 + t1) / 2`, and the capsule is a sphere.
pub fn fit_capsule(points: &[Point3<f64>], anchor: Point3<f64>, tolerance: f64) -> Piece {
    let axis = principal_direction(points);
    let (u, v) = perpendiculars(&axis);
    let radius_at = |a: &Point3<f64>| line_radius(points, a, &axis);
    let mut a = anchor;
    let mut best = radius_at(&a);
    let mut step = best.max(tolerance);
    while step >= tolerance {
        let trial = [u, -u, v, -v, u + v, u - v, -u + v, -u - v]
            .iter()
            .map(|d| a + d.normalize() * step)
            .map(|p| (radius_at(&p), p))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        match trial {
            Some((r, p)) if r < best => {
                best = r;
                a = p;
            }
            _ => step *= 0.5,
        }
    }
    let r = best;
    let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        let w = p - a;
        let t = w.dot(&axis);
        let d2 = (w - axis * t).norm_squared();
        let s = (r * r - d2).max(0.0).sqrt();
        t0 = t0.min(t + s);
        t1 = t1.max(t - s);
    }
    let core = if t0 >= t1 {
        Core::Point(a + axis * (0.5 * (t0 + t1)))
    } else {
        Core::Segment(a + axis * t0, a + axis * t1)
    };
    let mut piece = Piece { core, radius: r };
    // The ends come from square roots: make the radius hold every point exactly.
    piece.radius = piece.radius_for(points);
    piece
}

/// The unit direction of largest spread of `points` (x for a single point).
pub fn principal_direction(points: &[Point3<f64>]) -> Vector3<f64> {
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n;
    let cov = points.iter().fold(Matrix3::zeros(), |s, p| {
        let d = p.coords - mean;
        s + d * d.transpose()
    }) / n;
    let eig = SymmetricEigen::new(cov);
    let i = eig.eigenvalues.imax();
    let dir = eig.eigenvectors.column(i).into_owned();
    let norm = dir.norm();
    if norm > 0.0 && norm.is_finite() {
        dir / norm
    } else {
        Vector3::x()
    }
}

/// Two unit vectors perpendicular to `axis` and to each other.
fn perpendiculars(axis: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = axis.cross(&helper).normalize();
    (u, axis.cross(&u))
}

/// The largest distance from `points` to the line through `a` along unit `axis` \[m\].
fn line_radius(points: &[Point3<f64>], a: &Point3<f64>, axis: &Vector3<f64>) -> f64 {
    points
        .iter()
        .map(|p| {
            let w = p - a;
            (w - axis * w.dot(axis)).norm_squared()
        })
        .fold(0.0, f64::max)
        .sqrt()
}
