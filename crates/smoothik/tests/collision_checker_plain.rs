//! The `Checker`'s fast paths (bounding spheres, sphere arrays, boxes in
//! their own frames, bound and prune) against the plain pairwise
//! evaluation written here from the public pieces: FK, every proxy of
//! every checked pair of links and of link and scene element through the
//! closed forms of `collision::distance`, with the robot's ACM and the
//! scene's allowed pairs. On random configurations and random scenes, for
//! every built-in robot (spheres: panda, ur5, iiwa14; capsules: the DH
//! robots) and a Panda with a link of spheres and a capsule mixed: the
//! same boolean at several margins, the same least distance to 1e-12, the
//! same pair and the same gradient. The batch check (rows in parallel)
//! gives each row's single check, which gives the plain distance's sign,
//! for a checker built with the scene and one compiled for it from the
//! robot's bare checker (`with_scene`, as the Python binding does).

use nalgebra::{Point3, Rotation3, Translation3, Unit, Vector3};
use proptest::prelude::*;
use smoothik::collision::acm_sample::sample_configuration;
use smoothik::collision::distance::{proxy_proxy, proxy_shape, Contact};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{
    Checker, CollisionModel, Geometry, PairContact, PairEnd, Proxy, Scene, Shape,
};
use smoothik::kinematics::fk_frames;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::{Model, Transform};

/// A random pose within `reach` of the base, at any orientation.
fn random_pose(rng: &mut SplitMix64, reach: f64) -> Transform {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let axis = Vector3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0) + 1e-3);
    Transform::from_parts(
        Translation3::new(u(-reach, reach), u(-reach, reach), u(-0.2, reach)),
        Rotation3::from_axis_angle(&Unit::new_normalize(axis), u(-3.1, 3.1)),
    )
}

/// A random scene: boxes, balls, cylinders, capsules, a tilted floor, a
/// slab, a point cloud of 5 to 150 points, an object of two boxes; some
/// link-object and link-link pairs allowed by the scene.
fn random_scene(seed: u64, links: &[&str], reach: f64) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let mut scene = Scene::new();
    let n_boxes = 5 + (rng.next_f64() * 45.0) as usize;
    for i in 0..n_boxes + 6 {
        let mut s = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
        let shape = match i.checked_sub(n_boxes) {
            None => Shape::Box {
                size: [s(0.02, 0.3), s(0.02, 0.3), s(0.02, 0.3)],
            },
            Some(0 | 1) => Shape::Sphere {
                radius: s(0.02, 0.15),
            },
            Some(2 | 3) => Shape::Cylinder {
                radius: s(0.02, 0.1),
                length: s(0.05, 0.4),
            },
            Some(_) => Shape::Capsule {
                radius: s(0.02, 0.1),
                length: s(0.05, 0.4),
            },
        };
        let pose = random_pose(&mut rng, reach);
        scene.add_shape(&format!("o{i}"), shape, pose).unwrap();
    }
    let tilt = [
        0.1 * (rng.next_f64() - 0.5),
        0.1 * (rng.next_f64() - 0.5),
        1.0,
    ];
    let floor = Shape::HalfSpace {
        normal: tilt,
        offset: -0.3 - 0.5 * rng.next_f64(),
    };
    scene
        .add_shape("floor", floor, Transform::identity())
        .unwrap();
    // From 5 to 150 points: the scene's element count falls on either side
    // of the nearest-pair search's switch from one pass over the boxes to
    // the hierarchy (64 elements).
    let n_points = 5 + (rng.next_f64() * 145.0) as usize;
    let spread = 0.1 + 0.5 * rng.next_f64();
    let centers = (0..n_points)
        .map(|_| Point3::new(spread * rng.next_f64(), spread * rng.next_f64(), 0.0))
        .collect();
    let cloud = Geometry::Spheres {
        centers,
        radius: 0.02,
    };
    scene
        .add("cloud", cloud, random_pose(&mut rng, reach))
        .unwrap();
    // A slab below the base, wider than the robot's reach.
    let slab = Shape::Box {
        size: [3.0, 2.5, 0.1],
    };
    let depth = -0.35 - 0.3 * rng.next_f64();
    scene
        .add_shape("slab", slab, Transform::translation(0.1, -0.2, depth))
        .unwrap();
    let small = Shape::Box {
        size: [0.1, 0.05, 0.05],
    };
    let parts = Geometry::Shapes(vec![
        (Transform::identity(), small),
        (random_pose(&mut rng, 0.1), small),
    ]);
    scene
        .add("pair", parts, random_pose(&mut rng, reach))
        .unwrap();
    let names: Vec<String> = scene.names().iter().map(|s| s.to_string()).collect();
    for _ in 0..4 {
        let link = links[(rng.next_f64() * links.len() as f64) as usize];
        let object = &names[(rng.next_f64() * names.len() as f64) as usize];
        scene.set_allowed(link, object, true);
        let other = links[(rng.next_f64() * links.len() as f64) as usize];
        scene.set_allowed(link, other, true);
    }
    scene
}

/// The pieces of a scene object, in the world.
fn elements(geometry: &Geometry, pose: &Transform) -> Vec<(Transform, Shape)> {
    match geometry {
        Geometry::Shape(s) => vec![(*pose, *s)],
        Geometry::Shapes(parts) => parts.iter().map(|(p, s)| (pose * p, *s)).collect(),
        Geometry::Spheres { centers, radius } => centers
            .iter()
            .map(|c| {
                let at = pose * Transform::translation(c.x, c.y, c.z);
                (at, Shape::Sphere { radius: *radius })
            })
            .collect(),
    }
}

/// Every checked proxy pair's contact at `q`, as `(link, other, contact)`.
fn plain_contacts(
    model: &Model,
    collision: &CollisionModel,
    scene: Option<&Scene>,
    q: &[f64],
) -> Vec<(usize, PairEnd, Contact)> {
    let frames = fk_frames(model, q).unwrap();
    let links = collision.links();
    let world: Vec<Vec<Proxy>> = links
        .iter()
        .map(|l| {
            let f = &frames[l.frame];
            l.proxies_in_frame().map(|p| p.transformed(f)).collect()
        })
        .collect();
    let allows = |a: &str, b: &str| scene.is_some_and(|s| s.allows(a, b));
    let mut out = Vec::new();
    for i in 0..links.len() {
        for j in (i + 1)..links.len() {
            let (a, b) = (&links[i].name, &links[j].name);
            if collision.acm().is_disabled(a, b) || allows(a, b) {
                continue;
            }
            for pa in &world[i] {
                for pb in &world[j] {
                    out.push((i, PairEnd::Link(j), proxy_proxy(pa, pb)));
                }
            }
        }
    }
    let Some(scene) = scene else {
        return out;
    };
    for (o, object) in scene.objects().iter().enumerate() {
        let parts = elements(&object.geometry, &object.pose);
        for (i, link) in links.iter().enumerate() {
            if scene.allows(&link.name, &object.name) {
                continue;
            }
            for (pose, shape) in &parts {
                for p in &world[i] {
                    out.push((i, PairEnd::Object(o), proxy_shape(p, pose, shape)));
                }
            }
        }
    }
    out
}

/// The fast paths against the plain evaluation at `q`.
fn agree(checker: &Checker, scene: Option<&Scene>, q: &[f64]) -> Result<(), TestCaseError> {
    let (model, collision) = (checker.model(), checker.collision());
    let all = plain_contacts(model, collision, scene, q);
    let mut ws = checker.workspace();
    let fast = checker.distance(&mut ws, q).unwrap();
    let name = model.name();
    let Some((k, best)) = all
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .2.distance.total_cmp(&b.1 .2.distance))
    else {
        prop_assert!(fast.is_none(), "{name}: nothing checked, yet {fast:?}");
        return Ok(());
    };
    let fast = fast.expect("a pair is checked");
    let d = best.2.distance;
    prop_assert!(
        (fast.contact.distance - d).abs() <= 1e-12,
        "{name} q={q:?}: fast {} plain {d}",
        fast.contact.distance
    );
    // The pair and its gradient, unless another proxy pair ties within 1e-9.
    let runner_up = all
        .iter()
        .enumerate()
        .filter(|&(m, _)| m != k)
        .map(|(_, c)| c.2.distance)
        .fold(f64::INFINITY, f64::min);
    if runner_up - d > 1e-9 {
        prop_assert_eq!(
            (fast.link, fast.other),
            (best.0, best.1),
            "{} q={:?}",
            name,
            q
        );
        let plain = PairContact {
            link: best.0,
            other: best.1,
            contact: best.2,
        };
        let mut g = vec![0.0; model.dof()];
        checker.contact_gradient(&ws, &plain, &mut g).unwrap();
        for (a, b) in ws.gradient.iter().zip(&g) {
            prop_assert!(
                (a - b).abs() <= 1e-12,
                "{name}: gradient {:?} vs {g:?}",
                ws.gradient
            );
        }
    }
    for margin in [-0.02, 0.0, 0.01, 0.05, 0.2] {
        if (d - margin).abs() > 1e-9 {
            let hit = checker.in_collision(&mut ws, q, margin).unwrap();
            prop_assert_eq!(
                hit,
                d < margin,
                "{} q={:?} margin {}: d {} between {} and {:?} (scene: {})",
                name,
                q,
                margin,
                d,
                best.0,
                best.1,
                scene.is_some()
            );
        }
    }
    Ok(())
}

/// Every built-in robot, and a Panda whose hand-side link mixes a capsule
/// into its spheres (the general paths beside the sphere paths).
fn robots_under_test() -> Vec<(Model, CollisionModel)> {
    let mut out: Vec<(Model, CollisionModel)> = robots::all()
        .into_iter()
        .map(|m| {
            let c = builtin_collision(&m).unwrap().unwrap();
            (m, c)
        })
        .collect();
    let panda = robots::panda();
    let c = builtin_collision(&panda).unwrap().unwrap();
    let link = c.links()[5].clone();
    let mut mixed = link.proxies.clone();
    mixed.push(Proxy::Capsule {
        a: Point3::new(0.0, 0.0, -0.1),
        b: Point3::new(0.0, 0.05, 0.05),
        radius: 0.04,
    });
    let c = c.with_link_proxies(&link.name, mixed).unwrap();
    out.push((panda, c));
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    #[test]
    fn the_fast_paths_agree_with_the_plain_pairwise_evaluation(seed in 0u64..1 << 40) {
        for (model, collision) in robots_under_test() {
            let names = collision.link_names();
            let scene = random_scene(seed, &names, 0.8);
            let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
            let bare = checker.with_scene(None);
            let mut q = vec![0.0; model.dof()];
            for i in 0..8 {
                sample_configuration(&model, seed, i, &mut q);
                agree(&checker, Some(&scene), &q)?;
                agree(&bare, None, &q)?;
            }
        }
    }

    #[test]
    fn the_batch_gives_each_rows_check_and_the_plain_distances_sign(seed in 0u64..1 << 40) {
        for (model, collision) in robots_under_test() {
            let names = collision.link_names();
            let scene = random_scene(seed ^ 0x5eed, &names, 0.8);
            let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
            let compiled = Checker::new(&model, &collision, None)
                .unwrap()
                .with_scene(Some(&scene));
            let (dof, n) = (model.dof(), 12);
            let mut qs = vec![0.0; n * dof];
            for (i, q) in qs.chunks_mut(dof).enumerate() {
                sample_configuration(&model, seed, 100 + i as u64, q);
            }
            let plain: Vec<f64> = (qs.chunks(dof))
                .map(|q| {
                    (plain_contacts(&model, &collision, Some(&scene), q).iter())
                        .map(|c| c.2.distance)
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            let mut ws = checker.workspace();
            for margin in [0.0, 0.03] {
                let (mut batch, mut via) = (vec![false; n], vec![false; n]);
                checker.in_collision_batch(&qs, &[], margin, &mut batch).unwrap();
                compiled.in_collision_batch(&qs, &[], margin, &mut via).unwrap();
                prop_assert_eq!(&batch, &via, "{}: with_scene differs", model.name());
                for ((q, &hit), &d) in qs.chunks(dof).zip(&batch).zip(&plain) {
                    prop_assert_eq!(hit, checker.in_collision(&mut ws, q, margin).unwrap());
                    if (d - margin).abs() > 1e-9 {
                        prop_assert_eq!(hit, d < margin, "{} q={:?}: d {}", model.name(), q, d);
                    }
                }
            }
        }
    }
}
