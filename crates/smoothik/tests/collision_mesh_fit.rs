//! The conservative fitter: every cover holds the whole surface pushed out
//! by the margin (checked on a grid three times finer than the fitter's and
//! on every vertex), on random blobs and triangle soups, on boxes and
//! cylinders of known geometry, for spheres and capsules; covers are as
//! tight as the known geometry allows; bad options are typed errors.

mod collision_mesh_common;

use collision_mesh_common::{blob_mesh, box_mesh, coverage_failures, cylinder_mesh};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use smoothik::collision::mesh::geometry::depth;
use smoothik::collision::mesh::{fit_cover, FitOptions, MeshCover, PieceKind, TriMesh};
use smoothik::Error;

fn fit(mesh: &TriMesh, count: usize, margin: f64, kind: PieceKind) -> MeshCover {
    let options = FitOptions {
        count,
        margin,
        kind,
        ..FitOptions::default()
    };
    fit_cover(mesh, &options).expect("valid options")
}

fn assert_sound(mesh: &TriMesh, cover: &MeshCover, count: usize) {
    assert!(!cover.pieces.is_empty() && cover.pieces.len() <= count);
    let failures = coverage_failures(mesh, cover);
    assert!(
        failures.is_empty(),
        "{} points outside the cover, e.g. {}",
        failures.len(),
        failures[0]
    );
}

/// How far the cover reaches outside a closed mesh at most: the largest
/// `radius - depth(centre)` over spheres [m].
fn reach_outside(mesh: &TriMesh, cover: &MeshCover) -> f64 {
    cover
        .pieces
        .iter()
        .map(|p| match p.core {
            smoothik::collision::mesh::Core::Point(c) => p.radius - depth(mesh, &c),
            smoothik::collision::mesh::Core::Segment(a, b) => {
                p.radius - depth(mesh, &a).min(depth(mesh, &b))
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn one_sphere_is_the_smallest_enclosing_ball_of_a_box_and_a_cylinder() {
    let b = box_mesh([0.3, 0.2, 0.1]);
    let cover = fit(&b, 1, 0.0, PieceKind::Spheres);
    assert_sound(&b, &cover, 1);
    let exact = 0.5 * (0.3f64.powi(2) + 0.2f64.powi(2) + 0.1f64.powi(2)).sqrt();
    assert!(
        (cover.pieces[0].radius - exact).abs() < 0.01 * exact,
        "{:?}",
        cover.pieces
    );
    let c = cylinder_mesh(0.05, 0.4, 32);
    let cover = fit(&c, 1, 0.0, PieceKind::Spheres);
    assert_sound(&c, &cover, 1);
    let exact = (0.05f64.powi(2) + 0.2f64.powi(2)).sqrt();
    assert!(
        (cover.pieces[0].radius - exact).abs() < 0.01 * exact,
        "{:?}",
        cover.pieces
    );
}

#[test]
fn spheres_along_a_cylinder_stick_out_little() {
    // 8 equal slabs on the axis: spheres of radius sqrt(0.05² + 0.025²) =
    // 0.0559 m; the end ones, centred 0.025 m inside the caps, reach 0.0309 m
    // beyond them. The fitted cover must do at least about as well.
    let c = cylinder_mesh(0.05, 0.4, 32);
    let cover = fit(&c, 8, 0.0, PieceKind::Spheres);
    assert_sound(&c, &cover, 8);
    let reach = reach_outside(&c, &cover);
    assert!(
        reach < 1.1 * 0.0309,
        "reach outside {reach}: {:?}",
        cover.pieces
    );
    // More spheres never reach farther out here than one does.
    assert!(reach < reach_outside(&c, &fit(&c, 1, 0.0, PieceKind::Spheres)));
}

#[test]
fn one_capsule_is_the_cylinder_itself() {
    let c = cylinder_mesh(0.05, 0.4, 32);
    let cover = fit(&c, 1, 0.0, PieceKind::Capsules);
    assert_sound(&c, &cover, 1);
    let piece = cover.pieces[0];
    assert!((piece.radius - 0.05).abs() < 0.002, "{piece:?}");
    let smoothik::collision::mesh::Core::Segment(a, b) = piece.core else {
        panic!("a capsule, got {piece:?}");
    };
    // Axis along z, ends at the caps: the capsule holds the caps' rims exactly.
    assert!((b - a).normalize().z.abs() > 0.999);
    assert!(((b - a).norm() - 0.4).abs() < 0.01, "{a} {b}");
}

#[test]
fn the_margin_is_added_to_every_radius_and_holds() {
    let b = box_mesh([0.2, 0.1, 0.05]);
    for margin in [0.0, 0.005, 0.02] {
        let cover = fit(&b, 6, margin, PieceKind::Spheres);
        assert_eq!(cover.margin, margin);
        assert_sound(&b, &cover, 6);
    }
}

#[test]
fn the_certificate_repairs_what_the_samples_miss() {
    // A coarse spacing leaves gaps between samples that only the
    // certificate closes; the cover must still hold the finer grid.
    let b = blob_mesh(2, |d| 0.1 + 0.04 * (3.0 * d.x).sin() * d.y);
    let options = FitOptions {
        count: 12,
        spacing: Some(0.05),
        ..FitOptions::default()
    };
    let cover = fit_cover(&b, &options).unwrap();
    assert!(cover.certificate.repairs > 0, "{:?}", cover.certificate);
    assert_sound(&b, &cover, 12);
}

#[test]
fn fitting_is_deterministic() {
    let b = blob_mesh(2, |d| 0.1 + 0.03 * d.x * d.z);
    let a = fit(&b, 10, 0.01, PieceKind::Spheres);
    let c = fit(&b, 10, 0.01, PieceKind::Spheres);
    assert_eq!(a, c);
}

#[test]
fn bad_options_are_typed_errors_naming_the_field() {
    let b = box_mesh([0.1; 3]);
    let cases = [
        (
            "count",
            FitOptions {
                count: 0,
                ..FitOptions::default()
            },
        ),
        (
            "count",
            FitOptions {
                count: 5000,
                ..FitOptions::default()
            },
        ),
        (
            "margin",
            FitOptions {
                margin: -0.1,
                ..FitOptions::default()
            },
        ),
        (
            "margin",
            FitOptions {
                margin: f64::NAN,
                ..FitOptions::default()
            },
        ),
        (
            "spacing",
            FitOptions {
                spacing: Some(0.0),
                ..FitOptions::default()
            },
        ),
        (
            "spacing",
            FitOptions {
                spacing: Some(1e-7),
                ..FitOptions::default()
            },
        ),
    ];
    for (field, options) in cases {
        match fit_cover(&b, &options) {
            Err(Error::ParameterOutOfRange { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: expected ParameterOutOfRange, got {other:?}"),
        }
    }
}

#[test]
fn a_degenerate_mesh_of_one_point_gets_one_sphere_of_the_margin() {
    let p = Point3::new(0.1, 0.2, 0.3);
    let mesh = TriMesh::new("point", vec![p, p, p], vec![[0, 1, 2]]).unwrap();
    let cover = fit(&mesh, 4, 0.01, PieceKind::Spheres);
    assert_sound(&mesh, &cover, 4);
    assert!(cover.pieces.iter().all(|s| s.radius < 0.0101));
}

/// A random triangle soup: `n` triangles with corners in a 0.3 m cube.
fn soup() -> impl Strategy<Value = TriMesh> {
    let corner = prop::array::uniform3(-0.15..0.15f64);
    prop::collection::vec(prop::array::uniform3(corner), 1..12).prop_map(|tris| {
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for t in tris {
            let base = vertices.len() as u32;
            vertices.extend(t.iter().map(|c| Point3::from(Vector3::from(*c))));
            triangles.push([base, base + 1, base + 2]);
        }
        TriMesh::new("soup", vertices, triangles).unwrap()
    })
}

/// A random star-shaped blob: radius `0.1 (1 + a x + b y z + c sin(f z))`.
fn blob() -> impl Strategy<Value = TriMesh> {
    (-0.5..0.5f64, -0.5..0.5f64, -0.3..0.3f64, 1.0..6.0f64).prop_map(|(a, b, c, f)| {
        blob_mesh(2, move |d| {
            0.1 * (1.0 + a * d.x + b * d.y * d.z + c * (f * d.z).sin())
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn every_soup_is_covered(mesh in soup(), count in 1usize..10, margin in 0.0..0.02f64, capsules: bool) {
        let kind = if capsules { PieceKind::Capsules } else { PieceKind::Spheres };
        let cover = fit(&mesh, count, margin, kind);
        assert_sound(&mesh, &cover, count);
    }

    #[test]
    fn every_blob_is_covered(mesh in blob(), count in 1usize..24, margin in 0.0..0.02f64, capsules: bool) {
        let kind = if capsules { PieceKind::Capsules } else { PieceKind::Spheres };
        let cover = fit(&mesh, count, margin, kind);
        assert_sound(&mesh, &cover, count);
    }
}
