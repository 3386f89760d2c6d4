//! The conservative fitter: a mesh covered by at most `k` spheres or capsules.
//!
//! # Algorithm
//!
//! 1. **Samples**: the surface on a barycentric grid of spacing `h`
//!    ([`super::sample`]; every surface point lies within `h / √3` of one),
//!    thinned to one per cube of side `h / 2` (then every surface point lies
//!    within `(1/√3 + √3/2) h ≈ 1.44 h` of a kept sample).
//! 2. **Clusters**: `k` seeds by farthest-point traversal, then Lloyd
//!    iterations: each sample goes to its nearest centre, each centre moves to
//!    the smallest enclosing ball's of its samples ([`super::cluster`]).
//! 3. **Pieces**: each cluster's centre is moved inward, toward the medial
//!    axis, where that lowers `radius - depth` (how far the sphere can stick
//!    out of a closed mesh); its radius is the largest distance to its
//!    samples. Then six medial rounds: each sample goes to the sphere whose
//!    inscribed ball (its centre, radius its depth) it lies least outside,
//!    and the spheres are refitted, which turns patches of one face into
//!    slices across the link; the round of least total `radius - depth` is
//!    kept. For capsules, each cluster gets the capsule along its principal
//!    direction ([`super::capsule`]), and samples are reassigned to the
//!    nearest axis for a few rounds.
//! 4. **Shrink**: largest first, each piece is refitted to the samples that
//!    no other piece holds; a piece left with none is dropped, and while
//!    fewer than `k` remain the largest is split in two (two-means of its own
//!    samples) and the pieces shrink again. A cover has at most `k` pieces
//!    (fewer when splitting stops paying).
//! 5. **Certificate**: every triangle is proven inside the union by
//!    convexity, cut into quarters down to edges of `h` where needed, and any
//!    quarter left out makes the nearest piece grow ([`super::cover`]).
//! 6. **Margin**: every radius grows by `margin` and by a rounding slack of
//!    `1e-9 * max(1, diagonal)` m.
//!
//! # Guarantee
//!
//! After step 5 every point of every triangle (vertices, edges and faces,
//! not only the samples) lies in the union of the pieces; so after step 6
//! **every point within `margin` of the surface lies in the union** (a point
//! within `margin` of a surface point in a piece of radius `r` lies in the
//! same piece with radius `r + margin`). The interior of the mesh is not
//! claimed: an object wholly inside a link's mesh without touching its
//! surface may be missed, as a triangle-based exact check misses it too.
//! Steps 2-4 only make the cover tight; the proof rests on step 5 alone.

use nalgebra::{Point3, Vector3};

use super::capsule::fit_capsule;
use super::cluster::{self, Inward};
use super::cover::{certify, Certificate, Piece};
use super::geometry;
use super::sample::{surface_samples, thinned, Samples};
use super::trimesh::TriMesh;
use crate::collision::shape::Proxy;
use crate::error::{Error, Result};

/// The most pieces one cover may have.
pub const MAX_PIECES: usize = 1024;

/// The sample spacing when none is given, as a fraction of the bounding
/// box's diagonal.
pub const DEFAULT_SPACING_FRACTION: f64 = 1.0 / 64.0;

/// The shape of a cover's pieces.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PieceKind {
    /// Spheres (the default).
    #[default]
    Spheres,
    /// Capsules (a capsule may come out as a sphere, with a point core).
    Capsules,
}

/// How to fit a cover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// The most pieces, `1..=MAX_PIECES`.
    pub count: usize,
    /// How far beyond the surface the cover must reach \[m\], >= 0.
    pub margin: f64,
    /// The sample spacing `h` \[m\], > 0; `None` for the bounding box's
    /// diagonal times [`DEFAULT_SPACING_FRACTION`].
    pub spacing: Option<f64>,
    /// Spheres or capsules.
    pub kind: PieceKind,
    /// The most Lloyd iterations of step 2.
    pub iterations: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            count: 8,
            margin: 0.0,
            spacing: None,
            kind: PieceKind::Spheres,
            iterations: 16,
        }
    }
}

/// A fitted cover and what it took.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCover {
    /// The pieces, in the mesh frame \[m\]; radii include the margin.
    pub pieces: Vec<Piece>,
    /// The margin the radii include \[m\].
    pub margin: f64,
    /// The sample spacing used \[m\].
    pub spacing: f64,
    /// The number of samples clustered.
    pub samples: usize,
    /// What the certificate checked and repaired.
    pub certificate: Certificate,
}

impl MeshCover {
    /// The pieces as collision proxies (in the mesh frame): a point core is
    /// a [`Proxy::Sphere`], a segment a [`Proxy::Capsule`].
    pub fn proxies(&self) -> Vec<Proxy> {
        self.pieces.iter().map(Piece::to_proxy).collect()
    }
}

/// Covers `mesh` with at most `options.count` pieces (see the [module
/// doc](self) for the algorithm and its guarantee).
///
/// Errors: [`Error::ParameterOutOfRange`] naming `count`, `margin` or
/// `spacing` when out of range (a spacing that would draw more than
/// [`super::sample::MAX_SAMPLES`] samples too).
pub fn fit_cover(mesh: &TriMesh, options: &FitOptions) -> Result<MeshCover> {
    check_options(options)?;
    let diagonal = mesh.diagonal();
    let spacing = options
        .spacing
        .unwrap_or(diagonal * DEFAULT_SPACING_FRACTION)
        .max(f64::MIN_POSITIVE);
    let samples = if diagonal == 0.0 {
        Samples {
            points: vec![mesh.triangle(0)[0]],
            triangles: vec![0],
        }
    } else {
        thinned(surface_samples(mesh, spacing)?, 0.5 * spacing)
    };
    let normals = triangle_normals(mesh);
    let tolerance = 0.25 * spacing;
    let mut pieces = match options.kind {
        PieceKind::Spheres => sphere_pieces(mesh, &samples, &normals, options, tolerance),
        PieceKind::Capsules => capsule_pieces(mesh, &samples, &normals, options, tolerance),
    };
    let kind = options.kind;
    shrink(mesh, &mut pieces, &samples, &normals, kind, tolerance);
    for _ in 0..options.count {
        if pieces.len() >= options.count
            || !split_largest(mesh, &mut pieces, &samples, &normals, kind, tolerance)
        {
            break;
        }
        shrink(mesh, &mut pieces, &samples, &normals, kind, tolerance);
    }
    let certificate = certify(&mut pieces, mesh.corners(), spacing);
    let slack = 1e-9 * diagonal.max(1.0);
    for piece in &mut pieces {
        piece.radius += options.margin + slack;
    }
    Ok(MeshCover {
        pieces,
        margin: options.margin,
        spacing,
        samples: samples.points.len(),
        certificate,
    })
}

fn check_options(options: &FitOptions) -> Result<()> {
    let out_of_range = |name: &str, value: f64, reason: &str| Error::ParameterOutOfRange {
        name: name.into(),
        value,
        reason: reason.into(),
    };
    if !(1..=MAX_PIECES).contains(&options.count) {
        return Err(out_of_range(
            "count",
            options.count as f64,
            "must be between 1 and 1024 (MAX_PIECES)",
        ));
    }
    if !(options.margin.is_finite() && options.margin >= 0.0) {
        return Err(out_of_range(
            "margin",
            options.margin,
            "must be finite and >= 0",
        ));
    }
    match options.spacing {
        Some(h) if !(h.is_finite() && h > 0.0) => {
            Err(out_of_range("spacing", h, "must be finite and > 0"))
        }
        _ => Ok(()),
    }
}

/// Each triangle's outward unit normal by its winding (zero when degenerate).
fn triangle_normals(mesh: &TriMesh) -> Vec<Vector3<f64>> {
    mesh.corners()
        .map(|[a, b, c]| {
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len > 0.0 {
                n / len
            } else {
                Vector3::zeros()
            }
        })
        .collect()
}

/// Steps 2 and 3 for spheres: Lloyd clusters, then inward centres.
fn sphere_pieces(
    mesh: &TriMesh,
    samples: &Samples,
    normals: &[Vector3<f64>],
    options: &FitOptions,
    tolerance: f64,
) -> Vec<Piece> {
    let points = &samples.points;
    let mut centers = cluster::farthest_point_seeds(points, options.count);
    let mut labels = cluster::assign(points, &centers);
    for _ in 0..options.iterations {
        for (j, c) in centers.iter_mut().enumerate() {
            let members = members(points, &labels, j);
            if !members.is_empty() {
                *c = cluster::center(&members, None, tolerance);
            }
        }
        let next = cluster::assign(points, &centers);
        if next == labels {
            break;
        }
        labels = next;
    }
    let mut pieces = spheres_of(mesh, samples, normals, &labels, centers.len(), tolerance);
    let mut best = (f64::INFINITY, pieces.clone());
    for _ in 0..=MEDIAL_ROUNDS {
        let inscribed: Vec<(Point3<f64>, f64)> = pieces
            .iter()
            .map(|p| {
                let c = p.core.middle();
                (c, geometry::depth(mesh, &c))
            })
            .collect();
        let reach: f64 = pieces
            .iter()
            .zip(&inscribed)
            .map(|(p, (_, d))| p.radius - d)
            .sum();
        if reach < best.0 {
            best = (reach, pieces.clone());
        }
        let labels: Vec<usize> = points
            .iter()
            .map(|p| {
                (0..inscribed.len())
                    .min_by(|&i, &j| {
                        let cost = |k: usize| (p - inscribed[k].0).norm() - inscribed[k].1;
                        cost(i).total_cmp(&cost(j))
                    })
                    .unwrap_or(0)
            })
            .collect();
        pieces = spheres_of(mesh, samples, normals, &labels, inscribed.len(), tolerance);
    }
    best.1
}

/// Rounds of the medial assignment of step 3: each sample goes to the piece
/// whose inscribed ball (its centre, radius its depth) it lies least outside.
/// The round of least total reach (`sum of radius - depth`) is kept.
const MEDIAL_ROUNDS: usize = 6;

/// The inward sphere of each of the `n` clusters of `labels` (empty ones dropped).
fn spheres_of(
    mesh: &TriMesh,
    samples: &Samples,
    normals: &[Vector3<f64>],
    labels: &[usize],
    n: usize,
    tolerance: f64,
) -> Vec<Piece> {
    (0..n)
        .filter_map(|j| {
            let idx: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == j).collect();
            inward_sphere(mesh, samples, normals, &idx, tolerance)
        })
        .collect()
}

/// The sphere of the samples `idx` with its centre moved inward (`None` when empty).
fn inward_sphere(
    mesh: &TriMesh,
    samples: &Samples,
    normals: &[Vector3<f64>],
    idx: &[usize],
    tolerance: f64,
) -> Option<Piece> {
    if idx.is_empty() {
        return None;
    }
    let pts: Vec<Point3<f64>> = idx.iter().map(|&i| samples.points[i]).collect();
    let mean_normal = idx.iter().fold(Vector3::zeros(), |s, &i| {
        s + normals[samples.triangles[i] as usize]
    }) / idx.len() as f64;
    let inward = Inward { mesh, mean_normal };
    let c = cluster::center(&pts, Some(&inward), tolerance);
    Some(Piece::sphere(c, cluster::radius_about(&pts, &c)))
}

/// Steps 2 and 3 for capsules: the sphere clusters, each fitted with a
/// capsule, then three rounds of reassignment to the nearest axis.
fn capsule_pieces(
    mesh: &TriMesh,
    samples: &Samples,
    normals: &[Vector3<f64>],
    options: &FitOptions,
    tolerance: f64,
) -> Vec<Piece> {
    let points = &samples.points;
    let mut pieces = sphere_pieces(mesh, samples, normals, options, tolerance);
    for _ in 0..3 {
        let labels = nearest_core(points, &pieces);
        pieces = (0..pieces.len())
            .filter_map(|j| {
                let m = members(points, &labels, j);
                let anchor = pieces[j].core.middle();
                (!m.is_empty()).then(|| fit_capsule(&m, anchor, tolerance))
            })
            .collect();
    }
    pieces
}

/// Step 4: each piece, largest first, refitted to the samples no other holds.
fn shrink(
    mesh: &TriMesh,
    pieces: &mut Vec<Piece>,
    samples: &Samples,
    normals: &[Vector3<f64>],
    kind: PieceKind,
    tolerance: f64,
) {
    pieces.sort_by(|a, b| b.radius.total_cmp(&a.radius));
    let mut i = 0;
    while i < pieces.len() {
        let own = own_samples(pieces, i, &samples.points);
        let refit = match kind {
            PieceKind::Spheres => inward_sphere(mesh, samples, normals, &own, tolerance),
            PieceKind::Capsules => {
                let pts: Vec<Point3<f64>> = own.iter().map(|&s| samples.points[s]).collect();
                let anchor = pieces[i].core.middle();
                (!pts.is_empty()).then(|| fit_capsule(&pts, anchor, tolerance))
            }
        };
        match refit {
            // Keep the refit only where it is no larger (the refit's centre
            // search is approximate).
            Some(p) if p.radius <= pieces[i].radius => pieces[i] = p,
            Some(_) => {}
            None => {
                pieces.remove(i);
                continue;
            }
        }
        i += 1;
    }
}

/// Step 4's split: the largest piece replaced by two fitted to the two
/// clusters (farthest-point seeds, 8 Lloyd rounds) of the samples only it
/// holds. `false` when it holds fewer than two distinct samples alone.
fn split_largest(
    mesh: &TriMesh,
    pieces: &mut Vec<Piece>,
    samples: &Samples,
    normals: &[Vector3<f64>],
    kind: PieceKind,
    tolerance: f64,
) -> bool {
    let Some(i) = (0..pieces.len()).max_by(|&a, &b| pieces[a].radius.total_cmp(&pieces[b].radius))
    else {
        return false;
    };
    let own = own_samples(pieces, i, &samples.points);
    let pts: Vec<Point3<f64>> = own.iter().map(|&s| samples.points[s]).collect();
    let mut centers = cluster::farthest_point_seeds(&pts, 2);
    if centers.len() < 2 {
        return false;
    }
    let mut labels = cluster::assign(&pts, &centers);
    for _ in 0..8 {
        for (j, c) in centers.iter_mut().enumerate() {
            let m = members(&pts, &labels, j);
            if !m.is_empty() {
                *c = cluster::center(&m, None, tolerance);
            }
        }
        labels = cluster::assign(&pts, &centers);
    }
    let halves: Vec<Piece> = (0..2)
        .filter_map(|j| {
            let idx: Vec<usize> = own
                .iter()
                .zip(&labels)
                .filter(|(_, &l)| l == j)
                .map(|(&s, _)| s)
                .collect();
            match kind {
                PieceKind::Spheres => inward_sphere(mesh, samples, normals, &idx, tolerance),
                PieceKind::Capsules => {
                    let m: Vec<Point3<f64>> = idx.iter().map(|&s| samples.points[s]).collect();
                    (!m.is_empty()).then(|| fit_capsule(&m, centers[j], tolerance))
                }
            }
        })
        .collect();
    if halves.len() < 2 {
        return false;
    }
    pieces[i] = halves[0];
    pieces.push(halves[1]);
    true
}

/// The indices of the samples that piece `i` holds and no other piece does.
fn own_samples(pieces: &[Piece], i: usize, points: &[Point3<f64>]) -> Vec<usize> {
    (0..points.len())
        .filter(|&s| {
            let p = &points[s];
            pieces[i].contains(p)
                && !pieces
                    .iter()
                    .enumerate()
                    .any(|(j, other)| j != i && other.contains(p))
        })
        .collect()
}

/// The samples of cluster `j`.
fn members(points: &[Point3<f64>], labels: &[usize], j: usize) -> Vec<Point3<f64>> {
    points
        .iter()
        .zip(labels)
        .filter(|(_, &l)| l == j)
        .map(|(p, _)| *p)
        .collect()
}

/// The index of the piece whose core is nearest to each point.
fn nearest_core(points: &[Point3<f64>], pieces: &[Piece]) -> Vec<usize> {
    points
        .iter()
        .map(|p| {
            (0..pieces.len())
                .min_by(|&i, &j| {
                    pieces[i]
                        .core
                        .distance(p)
                        .total_cmp(&pieces[j].core.distance(p))
                })
                .unwrap_or(0)
        })
        .collect()
}
