//! The pieces of a mesh cover (spheres and capsules, each the set of points
//! within a radius of a point or a segment) and the exact certificate that a
//! triangle lies inside their union.
//!
//! # The certificate
//!
//! A piece is convex, so a triangle whose three corners lie in one piece lies
//! in that piece whole. [`certify`] checks each triangle of the mesh that way
//! and, when no piece holds all three corners, cuts it into four (at its
//! edges' midpoints) and checks the quarters, down to quarters whose longest
//! edge is at most `min_edge`. A quarter that still fits no piece is
//! *repaired*: the piece that needs the least growth grows its radius to hold
//! all three corners. Radii only grow, so a certified part stays certified,
//! and when the pass ends **every point of every triangle lies in the union**
//! (no sampling gap: the proof is by convexity). A work budget bounds the
//! cuts; past it, quarters are repaired at the size they have (still sound,
//! less tight).

use nalgebra::Point3;

use super::sample::longest_edge;
use crate::collision::shape::Proxy;

/// The core of a cover piece: the piece is the set of points within its
/// radius of this point or segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Core {
    /// A sphere's centre \[m\].
    Point(Point3<f64>),
    /// A capsule's axis segment, from one end to the other \[m\].
    Segment(Point3<f64>, Point3<f64>),
}

impl Core {
    /// The centre, or the segment's midpoint \[m\].
    pub fn middle(&self) -> Point3<f64> {
        match self {
            Core::Point(c) => *c,
            Core::Segment(a, b) => nalgebra::center(a, b),
        }
    }

    /// The distance from `p` to the core \[m\].
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        match self {
            Core::Point(c) => (p - c).norm(),
            Core::Segment(a, b) => {
                let ab = b - a;
                let len2 = ab.norm_squared();
                let t = if len2 > 0.0 {
                    ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - (a + ab * t)).norm()
            }
        }
    }
}

/// A sphere or capsule: every point within `radius` of `core`, in the mesh frame \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// The centre or the axis segment.
    pub core: Core,
    /// The radius \[m\], >= 0.
    pub radius: f64,
}

impl Piece {
    /// A sphere of centre `center` and radius `radius` \[m\].
    pub fn sphere(center: Point3<f64>, radius: f64) -> Piece {
        Piece {
            core: Core::Point(center),
            radius,
        }
    }

    /// The piece as a collision proxy (radii are > 0 after the fitter's slack).
    pub fn to_proxy(&self) -> Proxy {
        match self.core {
            Core::Point(center) => Proxy::Sphere {
                center,
                radius: self.radius,
            },
            Core::Segment(a, b) => Proxy::Capsule {
                a,
                b,
                radius: self.radius,
            },
        }
    }

    /// Whether `p` lies in the piece.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.core.distance(p) <= self.radius
    }

    /// The radius the piece needs to hold every point of `points` (at least its own).
    pub fn radius_for(&self, points: &[Point3<f64>]) -> f64 {
        points
            .iter()
            .map(|p| self.core.distance(p))
            .fold(self.radius, f64::max)
    }
}

/// What [`certify`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Certificate {
    /// Triangles and quarters checked.
    pub checked: usize,
    /// Quarters that fitted no piece and made one grow.
    pub repairs: usize,
}

/// Most triangles and quarters one [`certify`] pass checks before it stops
/// cutting (and repairs at the size reached).
const WORK_BUDGET: usize = 20_000_000;

/// Grows `pieces` until every triangle in `triangles` lies in their union
/// (see the [module doc](self)); `min_edge` \[m\] is the size below which a
/// triangle is no longer cut. `pieces` must not be empty.
pub fn certify<I>(pieces: &mut [Piece], triangles: I, min_edge: f64) -> Certificate
where
    I: IntoIterator<Item = [Point3<f64>; 3]>,
{
    assert!(!pieces.is_empty(), "a cover needs at least one piece");
    let mut report = Certificate::default();
    let mut stack: Vec<([Point3<f64>; 3], usize)> = Vec::new();
    let mut hint = 0;
    for triangle in triangles {
        stack.push((triangle, hint));
        while let Some((t, h)) = stack.pop() {
            report.checked += 1;
            if let Some(j) = holder(pieces, &t, h) {
                hint = j;
                continue;
            }
            let over_budget = report.checked > WORK_BUDGET;
            if over_budget || longest_edge(&t) <= min_edge {
                let j = least_growth(pieces, &t);
                pieces[j].radius = pieces[j].radius_for(&t);
                report.repairs += 1;
                hint = j;
                continue;
            }
            for quarter in quarters(&t) {
                stack.push((quarter, h));
            }
        }
    }
    report
}

/// A piece holding all three corners of `t` (tried first: `hint`).
fn holder(pieces: &[Piece], t: &[Point3<f64>; 3], hint: usize) -> Option<usize> {
    let holds = |j: usize| t.iter().all(|p| pieces[j].contains(p));
    if hint < pieces.len() && holds(hint) {
        return Some(hint);
    }
    (0..pieces.len()).find(|&j| holds(j))
}

/// The piece whose radius grows least to hold `t`.
fn least_growth(pieces: &[Piece], t: &[Point3<f64>; 3]) -> usize {
    (0..pieces.len())
        .min_by(|&i, &j| {
            let gi = pieces[i].radius_for(t) - pieces[i].radius;
            let gj = pieces[j].radius_for(t) - pieces[j].radius;
            gi.total_cmp(&gj)
        })
        .expect("at least one piece")
}

/// The four quarters of `[a, b, c]`, cut at the edges' midpoints.
fn quarters([a, b, c]: &[Point3<f64>; 3]) -> [[Point3<f64>; 3]; 4] {
    let ab = nalgebra::center(a, b);
    let bc = nalgebra::center(b, c);
    let ca = nalgebra::center(c, a);
    [[*a, ab, ca], [ab, *b, bc], [ca, bc, *c], [ab, bc, ca]]
}

/// The points of `points` that lie in no piece (empty for a sound cover).
pub fn uncovered(pieces: &[Piece], points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    points
        .iter()
        .filter(|p| !pieces.iter().any(|s| s.contains(p)))
        .copied()
        .collect()
}
