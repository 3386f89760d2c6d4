//! The `Checker`'s queries on every built-in robot against random scenes:
//! gradients against finite differences, the boolean check against the
//! distance, batches against single calls, per-row bases against moved
//! models, the ACM and the scene's allowed pairs honoured, and the edge
//! certificate sound under dense sampling.

use nalgebra::{Rotation3, Translation3, Vector3};
use smoothik::collision::acm_sample::sample_configuration;
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Checker, CollisionModel, EdgeCheck, PairEnd, Reason, Scene, Shape};
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::{Model, Transform};

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Transform {
    Transform::from_parts(
        Translation3::new(x, y, z),
        Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

/// A cluttered scene around the robot's workspace: `n` boxes, a sphere, a
/// cylinder, a capsule and a floor 0.8 m below the base (below every built-in's pedestal).
fn clutter(seed: u64, n: usize, reach: f64) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let mut scene = Scene::new();
    for i in 0..n {
        let size = [u(0.05, 0.3), u(0.05, 0.3), u(0.05, 0.3)];
        let p = pose(
            u(-reach, reach),
            u(-reach, reach),
            u(0.0, reach),
            u(-3.0, 3.0),
        );
        scene
            .add_shape(&format!("box{i}"), Shape::Box { size }, p)
            .unwrap();
    }
    let s = Shape::Sphere { radius: 0.08 };
    scene
        .add_shape("ball", s, pose(0.4, 0.3, 0.5, 0.0))
        .unwrap();
    let c = Shape::Cylinder {
        radius: 0.05,
        length: 0.4,
    };
    scene
        .add_shape("post", c, pose(-0.4, 0.3, 0.3, 0.0))
        .unwrap();
    let k = Shape::Capsule {
        radius: 0.04,
        length: 0.3,
    };
    scene
        .add_shape("rod", k, pose(0.3, -0.4, 0.6, 1.0))
        .unwrap();
    let floor = Shape::HalfSpace {
        normal: [0.0, 0.0, 1.0],
        offset: -0.8,
    };
    scene
        .add_shape("floor", floor, Transform::identity())
        .unwrap();
    scene
}

fn real_robots() -> Vec<(Model, CollisionModel)> {
    ["panda", "ur5", "iiwa14", "wam", "puma560"]
        .iter()
        .map(|n| {
            let m = robots::load(n).unwrap();
            let c = builtin_collision(&m).unwrap().unwrap();
            (m, c)
        })
        .collect()
}

#[test]
fn every_builtin_has_a_collision_model_with_adjacent_pairs_disabled() {
    for model in robots::all() {
        let c = builtin_collision(&model)
            .unwrap()
            .expect("every built-in has proxies");
        c.check_fits(&model).unwrap();
        assert!(c.n_proxies() > 0, "{}", model.name());
        for link in c.links() {
            if let Some(p) = link.parent {
                let parent = &c.links()[p];
                if !link.proxies.is_empty() && !parent.proxies.is_empty() {
                    let pair = c
                        .acm()
                        .get(&link.name, &parent.name)
                        .expect("adjacent disabled");
                    assert_eq!(pair.reason, Reason::Adjacent);
                }
            }
        }
        // Sampled "always" pairs record their counts.
        for (_, _, p) in c.acm().iter() {
            if p.reason == Reason::Always {
                assert_eq!(p.samples, p.colliding);
                assert!(p.samples > 0);
            }
        }
    }
}

#[test]
fn the_gradient_matches_finite_differences() {
    for (model, collision) in real_robots() {
        let mut scene = clutter(3, 6, 0.9);
        scene.remove("floor").unwrap();
        let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
        let mut ws = checker.workspace();
        let mut q = vec![0.0; model.dof()];
        let mut checked = 0;
        for i in 0..300u64 {
            sample_configuration(&model, 5, i, &mut q);
            let Some(nearest) = checker.distance(&mut ws, &q).unwrap() else {
                continue;
            };
            // A capsule whose axis is inside a box or a cylinder (deeper than
            // its radius, 35 mm at least here) can have its deepest point at
            // a crossing of two faces, where the gradient given is one face's
            // (a subgradient): documented, and left out here.
            let world = matches!(nearest.other, PairEnd::Object(_));
            if world && nearest.contact.distance < -0.03 {
                continue;
            }
            let g = ws.gradient.clone();
            let h = 1e-6;
            let mut fd = vec![0.0; q.len()];
            let mut same_pair = true;
            for k in 0..q.len() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                let dp = checker.distance(&mut ws, &qp).unwrap().unwrap();
                let dm = checker.distance(&mut ws, &qm).unwrap().unwrap();
                same_pair &= dp.link == nearest.link && dp.other == nearest.other;
                same_pair &= dm.link == nearest.link && dm.other == nearest.other;
                fd[k] = (dp.contact.distance - dm.contact.distance) / (2.0 * h);
            }
            // Where the nearest pair switches, or the witness jumps at a
            // kink, the distance is not differentiable: skip those.
            let err = g
                .iter()
                .zip(&fd)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let scale = fd.iter().map(|x| x.abs()).fold(1.0, f64::max);
            if !same_pair || err > 1e-4 * scale && kinked(&checker, &q) {
                continue;
            }
            assert!(
                err < 1e-5 * scale,
                "{} q={q:?}: gradient {g:?} vs finite differences {fd:?}",
                model.name()
            );
            checked += 1;
        }
        println!("{}: {checked} of 300 configurations checked", model.name());
        assert!(
            checked > 100,
            "{}: only {checked} configurations checked",
            model.name()
        );
    }
}

/// Whether the nearest distance at `q` is at a kink (its one-sided slopes differ).
fn kinked(checker: &Checker, q: &[f64]) -> bool {
    let mut ws = checker.workspace();
    let d0 = checker
        .distance(&mut ws, q)
        .unwrap()
        .unwrap()
        .contact
        .distance;
    (0..q.len()).any(|k| {
        let h = 1e-7;
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[k] += h;
        qm[k] -= h;
        let dp = checker
            .distance(&mut ws, &qp)
            .unwrap()
            .unwrap()
            .contact
            .distance;
        let dm = checker
            .distance(&mut ws, &qm)
            .unwrap()
            .unwrap()
            .contact
            .distance;
        ((dp - d0) / h - (d0 - dm) / h).abs() > 1e-3
    })
}

#[test]
fn the_boolean_check_agrees_with_the_distance_and_the_contacts() {
    for (model, collision) in real_robots() {
        let scene = clutter(9, 10, 1.0);
        let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
        let mut ws = checker.workspace();
        let mut q = vec![0.0; model.dof()];
        let mut contacts = Vec::new();
        let (mut hits, mut free) = (0, 0);
        for i in 0..500u64 {
            sample_configuration(&model, 17, i, &mut q);
            let d = checker
                .distance(&mut ws, &q)
                .unwrap()
                .unwrap()
                .contact
                .distance;
            for margin in [0.0, 0.02, 0.1] {
                if (d - margin).abs() < 1e-9 {
                    continue;
                }
                let hit = checker.in_collision(&mut ws, &q, margin).unwrap();
                assert_eq!(
                    hit,
                    d < margin,
                    "{} q={q:?} margin {margin}: d = {d}",
                    model.name()
                );
                hits += hit as usize;
                free += !hit as usize;
            }
            checker.contacts(&mut ws, &q, 0.1, &mut contacts).unwrap();
            let least = contacts
                .iter()
                .map(|c| c.contact.distance)
                .fold(f64::INFINITY, f64::min);
            if d < 0.1 {
                assert!(
                    (least - d).abs() < 1e-12,
                    "{}: contacts miss the nearest",
                    model.name()
                );
            } else {
                assert!(contacts.is_empty());
            }
        }
        assert!(
            hits > 20 && free > 20,
            "{}: {hits} hits, {free} free",
            model.name()
        );
    }
}

#[test]
fn batches_and_per_row_bases_match_single_calls() {
    let (model, collision) = real_robots().swap_remove(0);
    let scene = clutter(4, 30, 0.8);
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let n = 700;
    let dof = model.dof();
    let mut qs = vec![0.0; n * dof];
    let mut bases = Vec::new();
    for i in 0..n {
        sample_configuration(&model, 8, i as u64, &mut qs[i * dof..(i + 1) * dof]);
        bases.push(pose(
            0.1 * (i % 5) as f64,
            -0.05 * (i % 3) as f64,
            0.0,
            0.3 * (i % 7) as f64,
        ));
    }
    let mut out = vec![false; n];
    checker
        .in_collision_batch(&qs, &bases, 0.0, &mut out)
        .unwrap();
    let mut distances = vec![0.0; n];
    let mut gradients = vec![0.0; n * dof];
    checker
        .distance_batch(&qs, &bases, &mut distances, &mut gradients)
        .unwrap();
    let mut ws = checker.workspace();
    for i in 0..n {
        let q = &qs[i * dof..(i + 1) * dof];
        let moved = model.with_base(bases[i]);
        let single = Checker::new(&moved, &collision, Some(&scene)).unwrap();
        let mut ws2 = single.workspace();
        assert_eq!(
            out[i],
            single.in_collision(&mut ws2, q, 0.0).unwrap(),
            "row {i}"
        );
        let d = single
            .distance(&mut ws2, q)
            .unwrap()
            .unwrap()
            .contact
            .distance;
        assert!((d - distances[i]).abs() < 1e-12, "row {i}");
        assert!(ws2
            .gradient
            .iter()
            .zip(&gradients[i * dof..])
            .all(|(a, b)| (a - b).abs() < 1e-12));
        let _ = checker.in_collision(&mut ws, q, 0.0).unwrap();
    }
    assert!(out.iter().any(|&x| x) && out.iter().any(|&x| !x));
}

#[test]
fn the_acm_and_the_scenes_allowed_pairs_are_honoured() {
    let (model, collision) = real_robots().swap_remove(0);
    let mut scene = Scene::new();
    // A box around the hand: in collision until the scene allows it.
    let q = model.middle();
    let tool = smoothik::kinematics::fk(&model, &q).unwrap();
    scene
        .add_shape(
            "held",
            Shape::Box {
                size: [0.1, 0.1, 0.1],
            },
            tool,
        )
        .unwrap();
    let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
    let mut ws = checker.workspace();
    assert!(checker.in_collision(&mut ws, &q, 0.0).unwrap());
    let nearest = checker.distance(&mut ws, &q).unwrap().unwrap();
    assert!(matches!(nearest.other, PairEnd::Object(0)));
    for link in collision.link_names() {
        scene.set_allowed(link, "held", true);
    }
    let checker = checker.with_scene(Some(&scene));
    assert!(!checker.in_collision(&mut ws, &q, 0.0).unwrap());
    // Every pair the robot's ACM disables is never reported.
    let bare = Checker::new(&model, &collision, None).unwrap();
    let mut contacts = Vec::new();
    let mut qq = vec![0.0; model.dof()];
    for i in 0..200 {
        sample_configuration(&model, 2, i, &mut qq);
        bare.contacts(&mut ws, &qq, 1.0, &mut contacts).unwrap();
        for c in &contacts {
            let PairEnd::Link(other) = c.other else {
                panic!("no world")
            };
            let (a, b) = (
                &collision.links()[c.link].name,
                &collision.links()[other].name,
            );
            assert!(
                !collision.acm().is_disabled(a, b),
                "{a} {b} is disabled but checked"
            );
        }
    }
    // A scene can also allow a link pair the robot's ACM checks.
    let mut scene2 = Scene::new();
    for i in 0..collision.links().len() {
        for j in 0..i {
            scene2.set_allowed(&collision.links()[i].name, &collision.links()[j].name, true);
        }
    }
    assert_eq!(bare.with_scene(Some(&scene2)).n_self_pairs(), 0);
}

#[test]
fn certified_edges_are_free_under_dense_sampling() {
    for (model, collision) in real_robots() {
        let mut scene = clutter(21, 15, 0.8);
        scene.remove("floor").unwrap();
        let checker = Checker::new(&model, &collision, Some(&scene)).unwrap();
        let mut ws = checker.workspace();
        let dof = model.dof();
        let (mut a, mut b, mut q) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
        let (mut certified, mut colliding) = (0, 0);
        for i in 0..200u64 {
            sample_configuration(&model, 40, 2 * i, &mut a);
            sample_configuration(&model, 40, 2 * i + 1, &mut b);
            for (x, y) in b.iter_mut().zip(&a) {
                *x = y + 0.15 * (*x - y);
            }
            match checker.certify_edge(&mut ws, &a, &b, 0.0, 12).unwrap() {
                EdgeCheck::Certified { .. } => {
                    certified += 1;
                    for s in 0..=400 {
                        let t = s as f64 / 400.0;
                        for k in 0..dof {
                            q[k] = a[k] + t * (b[k] - a[k]);
                        }
                        assert!(
                            !checker.in_collision(&mut ws, &q, 0.0).unwrap(),
                            "{}: certified edge collides at {t}",
                            model.name()
                        );
                    }
                }
                EdgeCheck::Colliding { at } => {
                    colliding += 1;
                    for k in 0..dof {
                        q[k] = a[k] + at * (b[k] - a[k]);
                    }
                    assert!(checker.in_collision(&mut ws, &q, 0.0).unwrap());
                }
                EdgeCheck::Uncertified { .. } => {}
            }
        }
        println!(
            "{}: {certified} certified, {colliding} colliding of 200",
            model.name()
        );
        assert!(
            certified >= 5 && colliding > 10,
            "{}: {certified} certified, {colliding} colliding",
            model.name()
        );
    }
}

/// The built-ins' ACM keeps its file's pairs (`self_collision_ignore`,
/// proven never to meet) beside the sampled Always pairs, and a built-in
/// arm is mostly free of self-collision within its limits (the mesh covers
/// are tight enough to be used: at the middle of the ranges, and in at
/// least half of seeded random in-limit configurations).
#[test]
fn builtin_proxies_keep_their_files_pairs_and_leave_the_arms_mostly_free() {
    use smoothik::collision::Reason;
    let iiwa = robots::load("iiwa14").unwrap();
    let c = builtin_collision(&iiwa).unwrap().unwrap();
    let pair = c.acm().get("lbr_iiwa_link_5", "lbr_iiwa_link_7");
    assert!(
        pair.is_some(),
        "the file's self_collision_ignore pair was dropped"
    );
    assert_ne!(pair.unwrap().reason, Reason::Always);
    for (model, collision) in real_robots() {
        let checker = Checker::new(&model, &collision, None).unwrap();
        let mut ws = checker.workspace();
        let mid: Vec<f64> = model
            .variables()
            .iter()
            .map(|v| 0.5 * (v.lower + v.upper))
            .collect();
        assert!(
            !checker.in_collision(&mut ws, &mid, 0.0).unwrap(),
            "{}: in self-collision at the middle of its ranges",
            model.name()
        );
        let mut q = vec![0.0; model.dof()];
        let free = (0..400u64)
            .filter(|&i| {
                sample_configuration(&model, 5, i, &mut q);
                !checker.in_collision(&mut ws, &q, 0.0).unwrap()
            })
            .count();
        assert!(free >= 200, "{}: only {free} of 400 free", model.name());
    }
}
