//! The closed-form signed distances of `collision::distance` against an
//! independent oracle built on parry3d-f64's exact point projections (a
//! dense scan and a ternary search along the proxy's axis, to 1e-9), on
//! random pairs of every kind that occurs: sphere and capsule proxies
//! against sphere, capsule, box, cylinder and half-space, at random poses,
//! apart and overlapping. Apart, parry's GJK agrees too (to 1e-4: its own
//! tolerance leaves errors of 1e-5); overlapping, our depth (that of the
//! proxy axis's deepest point) is never deeper than EPA's penetration depth.

mod collision_oracle;

use collision_oracle::{oracle, parry_proxy, parry_shape, v};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Segment, SharedShape};
use smoothik::collision::distance::{proxy_proxy, proxy_shape, Contact};
use smoothik::collision::{Proxy, Shape};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::Transform;

fn uniform(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.next_f64()
}

fn random_pose(rng: &mut SplitMix64, spread: f64) -> Transform {
    let axis = Vector3::new(
        uniform(rng, -1.0, 1.0),
        uniform(rng, -1.0, 1.0),
        uniform(rng, -1.0, 1.0),
    );
    let rotation = UnitQuaternion::from_scaled_axis(axis * 3.0).to_rotation_matrix();
    let t = Vector3::new(
        uniform(rng, -spread, spread),
        uniform(rng, -spread, spread),
        uniform(rng, -spread, spread),
    );
    Transform::from_parts(t.into(), rotation)
}

fn random_shape(rng: &mut SplitMix64, kind: usize) -> Shape {
    match kind {
        0 => Shape::Sphere {
            radius: uniform(rng, 0.02, 0.3),
        },
        1 => Shape::Capsule {
            radius: uniform(rng, 0.02, 0.2),
            length: uniform(rng, 0.0, 0.6),
        },
        2 => Shape::Box {
            size: [
                uniform(rng, 0.02, 0.8),
                uniform(rng, 0.02, 0.8),
                uniform(rng, 0.02, 0.8),
            ],
        },
        3 => Shape::Cylinder {
            radius: uniform(rng, 0.02, 0.4),
            length: uniform(rng, 0.02, 0.8),
        },
        _ => Shape::HalfSpace {
            normal: [0.0, 0.0, 1.0],
            offset: uniform(rng, -0.2, 0.2),
        },
    }
}

fn random_proxy(rng: &mut SplitMix64, capsule: bool, spread: f64) -> Proxy {
    let pose = random_pose(rng, spread);
    let radius = uniform(rng, 0.02, 0.2);
    if capsule {
        Proxy::capsule_at(&pose, radius, uniform(rng, 0.0, 0.6))
    } else {
        Proxy::Sphere {
            center: pose * Point3::origin(),
            radius,
        }
    }
}

/// parry's own GJK/EPA answer, for a looser cross-check (its tolerances
/// leave errors of about 1e-5).
fn gjk(a: &(Pose, SharedShape), b: &(Pose, SharedShape)) -> f64 {
    let d = query::distance(&a.0, a.1.as_ref(), &b.0, b.1.as_ref())
        .unwrap()
        .distance;
    if d > 0.0 {
        return d;
    }
    query::contact(&a.0, a.1.as_ref(), &b.0, b.1.as_ref(), 0.0)
        .unwrap()
        .map_or(0.0, |c| c.dist)
}

/// The contact's own consistency: unit normal, distance along it, and the
/// witness points on each surface.
fn check_contact(c: &Contact, what: &str) {
    assert!(
        (c.normal.norm() - 1.0).abs() < 1e-12,
        "{what}: normal not unit"
    );
    let along = c.normal.dot(&(c.point_a - c.point_b));
    assert!(
        (along - c.distance).abs() < 1e-9,
        "{what}: distance {} but witness gap {along}",
        c.distance
    );
}

const NAMES: [&str; 5] = ["sphere", "capsule", "box", "cylinder", "halfspace"];

#[test]
fn proxy_against_every_shape_matches_the_oracle_to_1e_9() {
    let mut rng = SplitMix64::new(7);
    let mut worst = [[0.0f64; 5]; 2];
    let mut overlapping = [[0usize; 5]; 2];
    for i in 0..20_000 {
        let capsule = i % 2 == 1;
        let kind = (i / 2) % 5;
        let proxy = random_proxy(&mut rng, capsule, 0.5);
        let pose = random_pose(&mut rng, 0.3);
        let shape = random_shape(&mut rng, kind).checked("shape").unwrap();
        let ours = proxy_shape(&proxy, &pose, &shape);
        let what = format!("case {i}: {proxy:?} vs {shape:?} at {pose:?}");
        check_contact(&ours, &what);
        let theirs = oracle(&proxy, &parry_shape(&pose, &shape));
        let loose = gjk(&parry_proxy(&proxy), &parry_shape(&pose, &shape));
        // Apart, every definition agrees with GJK. Overlapping, ours is the
        // depth of the axis's deepest point: never deeper than EPA's
        // penetration depth (the least translation that separates).
        if ours.distance > 1e-6 {
            assert!(
                (ours.distance - loose).abs() < 1e-4,
                "{what}: ours {} oracle {theirs} GJK {loose}",
                ours.distance
            );
        } else if kind != 4 && loose < 0.0 {
            assert!(
                ours.distance >= loose - 1e-4,
                "{what}: ours {} EPA {loose}",
                ours.distance
            );
        }
        let err = (ours.distance - theirs).abs();
        worst[capsule as usize][kind] = worst[capsule as usize][kind].max(err);
        overlapping[capsule as usize][kind] += (theirs < 0.0) as usize;
        assert!(err < 1e-9, "{what}: ours {} oracle {theirs}", ours.distance);
    }
    for (c, row) in worst.iter().enumerate() {
        for (k, w) in row.iter().enumerate() {
            let name = if c == 1 { "capsule" } else { "sphere" };
            println!(
                "{name} vs {}: worst {w:.1e}, {} overlapping of 2000",
                NAMES[k], overlapping[c][k]
            );
            assert!(overlapping[c][k] > 100, "too few overlapping cases");
        }
    }
}

#[test]
fn proxy_pairs_match_the_oracle_to_1e_9() {
    let mut rng = SplitMix64::new(11);
    for i in 0..10_000 {
        let a = random_proxy(&mut rng, i % 2 == 0, 0.4);
        let b = random_proxy(&mut rng, i % 3 != 0, 0.4);
        let ours = proxy_proxy(&a, &b);
        check_contact(&ours, &format!("case {i}"));
        let (b0, b1) = b.ends();
        let segment = SharedShape::new(Segment::new(v(&b0.coords), v(&b1.coords)));
        let theirs = oracle(&a, &(Pose::IDENTITY, segment)) - b.radius();
        assert!(
            (ours.distance - theirs).abs() < 1e-9,
            "case {i}: {a:?} {b:?}: ours {} oracle {theirs}",
            ours.distance
        );
    }
}
