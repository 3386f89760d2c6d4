//! The edge certificate of `collision::certificate` on every built-in robot
//! against random scenes: its motion bound holds for every point of every
//! link, every certified segment is free by dense sampling (the checker at
//! 201 points, parry3d-f64's exact distances at 21, both at least the
//! reported clearance), a colliding verdict collides where it says, and it
//! proves segments with fewer collision queries than the lever bound of
//! `Checker::certify_edge`.

mod collision_oracle;

use collision_oracle::{random_scene, Oracle};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use smoothik::collision::acm_sample::sample_configuration;
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Certifier, Checker, EdgeCheck};
use smoothik::kinematics::{fk, Workspace};
use smoothik::model::robots;
use smoothik::Model;

fn robot(index: usize) -> (Model, smoothik::collision::CollisionModel) {
    let names = robots::names();
    let m = robots::load(names[index % names.len()]).unwrap();
    let c = builtin_collision(&m).unwrap().unwrap();
    (m, c)
}

/// `b` moved towards `a` to the fraction `f` of the way.
fn shorten(a: &[f64], b: &mut [f64], f: f64) {
    for (x, y) in b.iter_mut().zip(a) {
        *x = y + f * (*x - y);
    }
}

fn lerp(a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    for k in 0..a.len() {
        out[k] = a[k] + t * (b[k] - a[k]);
    }
}

/// Points of link `l`'s proxies in the world at the frames of `ws`: the
/// axis ends and points on the spheres about them.
fn link_points(
    collision: &smoothik::collision::CollisionModel,
    ws: &Workspace,
    l: usize,
) -> Vec<Point3<f64>> {
    let link = &collision.links()[l];
    let frame = ws.frames[link.frame];
    let dirs = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
        Vector3::new(1.0, 1.0, 1.0).normalize(),
    ];
    let mut out = Vec::new();
    for p in link.proxies_in_frame() {
        let p = p.transformed(&frame);
        let (a, b) = p.ends();
        for e in [a, b, nalgebra::center(&a, &b)] {
            out.push(e);
            for d in &dirs {
                out.push(e + d * p.radius());
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

    /// No point of any link moves farther than `B_l(delta)` from where it is
    /// at `q(s)`, over `|sigma - s| <= delta`.
    #[test]
    fn the_local_bound_holds_for_every_point_of_every_link(
        which in 0usize..9,
        seed in 0u64..1000,
        s in 0.0f64..1.0,
        delta in 0.001f64..0.6,
        scale in 0.05f64..1.0,
    ) {
        let (model, collision) = robot(which);
        let checker = Checker::new(&model, &collision, None).unwrap();
        let certifier = Certifier::new(checker);
        let mut cws = certifier.workspace();
        let dof = model.dof();
        let (mut a, mut b) = (vec![0.0; dof], vec![0.0; dof]);
        sample_configuration(&model, seed, 0, &mut a);
        sample_configuration(&model, seed, 1, &mut b);
        shorten(&a, &mut b, scale);
        let mut bound = vec![0.0; collision.links().len()];
        certifier.local_bounds(&mut cws, &a, &b, s, delta, &mut bound).unwrap();
        let (mut w0, mut w1) = (Workspace::new(&model), Workspace::new(&model));
        let mut q = vec![0.0; dof];
        lerp(&a, &b, s, &mut q);
        fk::update_frames(&model, &mut w0, &q);
        for i in 0..=20 {
            // On the segment (the lever bounds hold within the limits).
            let sigma = (s - delta + 2.0 * delta * i as f64 / 20.0).clamp(0.0, 1.0);
            lerp(&a, &b, sigma, &mut q);
            fk::update_frames(&model, &mut w1, &q);
            for (l, &b) in bound.iter().enumerate() {
                let p0 = link_points(&collision, &w0, l);
                let p1 = link_points(&collision, &w1, l);
                for (x, y) in p0.iter().zip(&p1) {
                    let moved = (x - y).norm();
                    prop_assert!(
                        moved <= b + 1e-12,
                        "{} link {l}: moved {moved} > bound {b}", model.name()
                    );
                }
            }
        }
    }

    /// Certified segments are free everywhere, by the checker and by parry,
    /// at distances at least the reported clearance; colliding verdicts
    /// collide where they say.
    #[test]
    fn certified_segments_are_free_under_dense_sampling_and_the_exact_check(
        which in 0usize..9,
        scene_seed in 0u64..10_000,
        edge_seed in 0u64..10_000,
        scale in 0.02f64..0.6,
        wide in proptest::bool::ANY,
    ) {
        let (model, collision) = robot(which);
        let reach = model.joints().iter().map(|j| j.origin.translation.vector.norm()).sum::<f64>();
        let scene = random_scene(scene_seed, 12, 0.8 * reach.max(0.3), -0.2 * reach);
        let margin = if wide { 0.01 } else { 0.0 };
        let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
        let certifier = Certifier::new(checker.clone());
        let mut oracle = Oracle::new(&checker, &scene);
        let mut cws = certifier.workspace();
        let mut ws = checker.workspace();
        let dof = model.dof();
        let (mut a, mut b, mut q) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
        for e in 0..6u64 {
            sample_configuration(&model, edge_seed, 2 * e, &mut a);
            sample_configuration(&model, edge_seed, 2 * e + 1, &mut b);
            shorten(&a, &mut b, scale);
            let cert = certifier.certify(&mut cws, &a, &b, margin).unwrap();
            match cert.verdict {
                EdgeCheck::Certified { .. } => {
                    prop_assert!(cert.clearance >= margin, "{cert:?}");
                    prop_assert!(cert.least >= cert.clearance);
                    for i in 0..=200 {
                        let t = i as f64 / 200.0;
                        lerp(&a, &b, t, &mut q);
                        prop_assert!(!checker.in_collision(&mut ws, &q, margin).unwrap(),
                            "{}: certified segment collides at {t}", model.name());
                        let d = checker.distance(&mut ws, &q).unwrap().map_or(f64::INFINITY, |p| p.contact.distance);
                        prop_assert!(d >= cert.clearance - 1e-12, "{}: {d} below the clearance {}", model.name(), cert.clearance);
                        if i % 10 == 0 {
                            let exact = oracle.distance(&checker, &q);
                            // parry's GJK stops within about 1e-6 of the distance.
                            prop_assert!(exact >= cert.clearance.min(1.0) - 1e-5,
                                "{}: parry {exact} against the clearance {} at {t}", model.name(), cert.clearance);
                        }
                    }
                }
                EdgeCheck::Colliding { at } => {
                    lerp(&a, &b, at, &mut q);
                    prop_assert!(checker.in_collision(&mut ws, &q, margin).unwrap());
                    prop_assert!(oracle.distance(&checker, &q) < margin + 1e-5);
                    prop_assert!(cert.least < margin);
                }
                EdgeCheck::Uncertified { .. } => {}
            }
        }
    }
}

/// The checker of the first random scene (15 shapes, seeds from 7 on) that
/// leaves a self-collision-free configuration of the robot free: an object
/// swallowing the base would leave no free segment to compare.
fn free_scene_checker(model: &Model, collision: &smoothik::collision::CollisionModel) -> Checker {
    let bare = Checker::new(model, collision, None).unwrap();
    let mut ws = bare.workspace();
    let mut q = vec![0.0; model.dof()];
    let free = (0..1000u64).any(|i| {
        sample_configuration(model, 3, i, &mut q);
        !bare.in_collision(&mut ws, &q, 0.0).unwrap()
    });
    assert!(free, "{}: no self-collision-free sample", model.name());
    (7u64..107)
        .map(|seed| bare.with_scene(Some(&random_scene(seed, 15, 0.8, 0.0))))
        .find(|c| !c.in_collision(&mut ws, &q, 0.0).unwrap())
        .unwrap_or_else(|| panic!("{}: no scene leaves a free configuration", model.name()))
}

/// Against the lever bound of `Checker::certify_edge` on the same
/// segments near obstacles, with the same budget of queries: at least as
/// many certified, with fewer collision queries on those both certify (its
/// every halving asks two).
#[test]
fn the_measured_bound_needs_fewer_queries_than_the_lever_bound() {
    for name in ["panda", "ur5", "iiwa14", "wam", "puma560"] {
        let model = robots::load(name).unwrap();
        let collision = builtin_collision(&model).unwrap().unwrap();
        let checker = free_scene_checker(&model, &collision);
        // The lever bound's budget: up to 2^12 pieces of two queries each.
        let mut certifier = Certifier::new(checker.clone());
        certifier.max_samples = 1 << 13;
        let (mut ws, mut cws) = (checker.workspace(), certifier.workspace());
        let dof = model.dof();
        let (mut a, mut b) = (vec![0.0; dof], vec![0.0; dof]);
        let (mut ours, mut levers, mut both_ours, mut both_levers) = (0, 0, 0usize, 0usize);
        for i in 0..150u64 {
            sample_configuration(&model, 40, 2 * i, &mut a);
            sample_configuration(&model, 40, 2 * i + 1, &mut b);
            shorten(&a, &mut b, 0.15);
            if checker.in_collision(&mut ws, &a, 0.0).unwrap()
                || checker.in_collision(&mut ws, &b, 0.0).unwrap()
            {
                continue;
            }
            let new = certifier.certify(&mut cws, &a, &b, 0.0).unwrap();
            let old = checker.certify_edge(&mut ws, &a, &b, 0.0, 12).unwrap();
            ours += usize::from(new.certified());
            if let EdgeCheck::Certified { pieces } = old {
                levers += 1;
                if new.certified() {
                    both_ours += new.samples;
                    // Each certified piece took two queries, and each halving above it two more.
                    both_levers += 2 * (2 * pieces - 1);
                }
            }
            if let (EdgeCheck::Colliding { .. }, true) = (old, new.certified()) {
                panic!("{name}: the lever bound found a collision on a certified segment");
            }
        }
        println!("{name}: certified {ours} (lever bound {levers}); queries {both_ours} against {both_levers}");
        assert!(levers >= 5, "{name}: too few segments certified to compare");
        assert!(ours >= levers, "{name}: {ours} certified against {levers}");
        assert!(
            both_ours < both_levers,
            "{name}: {both_ours} queries against {both_levers}"
        );
    }
}
