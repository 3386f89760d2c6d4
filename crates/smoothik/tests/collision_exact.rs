//! The exact narrow phase (`collision/checker/exact.rs`): a planar arm of
//! three links and a base whose collision meshes (random star-shaped blobs,
//! a box, or fine icospheres) are written as STL files next to a URDF that
//! names them, imported as smoothik imports any URDF (fitted covers plus
//! the meshes kept as exact geometry), and checked against independent
//! oracles on random configurations and random scenes of boxes:
//!
//! - brute force over every triangle pair (`exact_oracle`): the checker's
//!   verdict is the meshes' at margins 0 and 1 cm, the covers alone call
//!   colliding everything the meshes do (they stay the broad phase), and
//!   their false positives are gone;
//! - icospheres against the closed-form distances of the spheres they
//!   tessellate (outside the tessellation's tolerance);
//! - IK answers goals the covers alone refuse, free by the brute force;
//! - the sampled ACM does not disable a pair whose covers always overlap
//!   but whose meshes are apart.

mod collision_mesh_common;
mod exact_oracle;

use collision_mesh_common::{blob_mesh, scratch_dir, write_binary_stl};
use exact_oracle::{arm, blob_arm, oracle_distance, random_scene, soup_distance, soups, LINKS};
use nalgebra::{Point3, Vector3};
use smoothik::collision::acm_sample::{sample_acm, SampleOptions};
use smoothik::collision::{Checker, CollisionModel, Reason, Scene, Shape};
use smoothik::kinematics::fk::{fk_frames, tool_pose};
use smoothik::kinematics::Goal;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{solve, CollisionCheck, Options, Status};
use smoothik::Transform;

#[test]
fn verdicts_are_the_meshes_and_the_covers_stay_the_broad_phase() {
    let arm = blob_arm();
    let covers = arm.collision.without_exact();
    assert!(!covers.has_exact());
    let (mut collisions, mut removed, mut checked) = (0, 0, 0);
    for seed in 0..3 {
        let (scene, boxes) = random_scene(seed, 3);
        let exact = Checker::new(&arm.model, &arm.collision, Some(&scene)).unwrap();
        let loose = Checker::new(&arm.model, &covers, Some(&scene)).unwrap();
        assert_eq!(exact.n_self_pairs(), 3, "base-l2, base-l3, l1-l3");
        let (mut we, mut wl) = (exact.workspace(), loose.workspace());
        let mut rng = SplitMix64::new(100 + seed);
        let mut q = vec![0.0; arm.model.dof()];
        for _ in 0..120 {
            rng.configuration(&arm.model, &mut q);
            let truth = oracle_distance(&arm, &exact, &boxes, &q);
            for margin in [0.0, 0.01] {
                if (truth - margin).abs() < 1e-6 {
                    continue; // within parry's GJK tolerance of the boundary
                }
                let hit = exact.in_collision(&mut we, &q, margin).unwrap();
                let proxies = loose.in_collision(&mut wl, &q, margin).unwrap();
                assert_eq!(
                    hit,
                    truth < margin,
                    "q {q:?} margin {margin}: oracle {truth}"
                );
                assert!(!hit || proxies, "exact hit the covers miss at {q:?}");
                checked += 1;
                collisions += usize::from(hit);
                removed += usize::from(proxies && !hit);
            }
            let d = exact
                .distance(&mut we, &q)
                .unwrap()
                .unwrap()
                .contact
                .distance;
            assert!(d <= truth + 1e-6, "reported {d} above the meshes' {truth}");
            assert_eq!(d >= 0.0, truth > 0.0 || d == 0.0, "{d} against {truth}");
        }
    }
    eprintln!("{collisions} hits, {removed} false positives removed, of {checked}");
    assert!(
        collisions >= 20 && removed >= 20,
        "{collisions} hits, {removed} false positives removed of {checked}"
    );
}

#[test]
fn icospheres_agree_with_the_spheres_they_tessellate() {
    const R: f64 = 0.05;
    let sphere = blob_mesh(3, |_| R);
    // The tessellation lies inside the sphere, at most `eps` below it.
    let eps = sphere
        .corners()
        .map(|t| {
            let n = (t[1] - t[0]).cross(&(t[2] - t[0])).normalize();
            R - n.dot(&t[0].coords).abs()
        })
        .fold(0.0, f64::max);
    assert!(eps > 0.0 && eps < 1e-3, "tolerance {eps}");
    let origins = [
        (0.05, 0.0, 0.0),
        (0.2, 0.0, 0.0),
        (0.06, 0.0, 0.0),
        (0.2, 0.0, 0.0),
    ];
    let joints: Vec<f64> = LINKS.iter().map(|l| l.1).collect();
    let arm = arm("spheres", vec![sphere.clone(); 4], &origins, &joints, 4);
    let (scene, boxes) = random_scene(7, 4);
    let checker = Checker::new(&arm.model, &arm.collision, Some(&scene)).unwrap();
    let mut ws = checker.workspace();
    let mut rng = SplitMix64::new(11);
    let mut q = vec![0.0; arm.model.dof()];
    let (mut decided, mut hits) = (0, 0);
    for _ in 0..300 {
        rng.configuration(&arm.model, &mut q);
        let frames = fk_frames(&arm.model, &q).unwrap();
        let c = &arm.collision;
        let centre = |k: usize| {
            let l = &c.links()[k];
            frames[l.frame] * l.offset * arm.origins[k] * Point3::origin()
        };
        let mut truth = f64::INFINITY;
        for (a, b) in checker.self_pair_names() {
            let (i, j) = (c.link_index(&a).unwrap(), c.link_index(&b).unwrap());
            truth = truth.min((centre(i) - centre(j)).norm() - 2.0 * R);
        }
        for k in 0..4 {
            for (size, pose) in &boxes {
                let p = pose.inverse_transform_point(&centre(k));
                let h = Vector3::from(*size) * 0.5;
                let out = Vector3::new(
                    (p.x.abs() - h.x).max(0.0),
                    (p.y.abs() - h.y).max(0.0),
                    (p.z.abs() - h.z).max(0.0),
                );
                let inside = (p.x.abs() - h.x)
                    .max(p.y.abs() - h.y)
                    .max(p.z.abs() - h.z)
                    .min(0.0);
                truth = truth.min(out.norm() + inside - R);
            }
        }
        for margin in [0.0, 0.01] {
            let hit = checker.in_collision(&mut ws, &q, margin).unwrap();
            if truth > margin + 1e-9 {
                assert!(
                    !hit,
                    "spheres {truth} apart, margin {margin}: called colliding"
                );
                decided += 1;
            } else if truth + 2.0 * eps < margin - 1e-9 {
                assert!(hit, "spheres {truth} apart, margin {margin}: called free");
                decided += 1;
                hits += 1;
            }
        }
    }
    eprintln!("{decided} decided, {hits} hits");
    assert!(decided > 500 && hits > 30, "{decided} decided, {hits} hits");
}

#[test]
fn ik_answers_goals_the_covers_refuse() {
    let arm = blob_arm();
    let (scene, boxes) = random_scene(3, 3);
    let covers = arm.collision.without_exact();
    let exact_check = CollisionCheck::build(&arm.model, &arm.collision, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    let cover_check = CollisionCheck::build(&arm.model, &covers, Some(&scene), true, 0.0)
        .unwrap()
        .unwrap();
    let exact = Checker::new(&arm.model, &arm.collision, Some(&scene)).unwrap();
    let (mut we, mut wc) = (exact.workspace(), cover_check.checker().workspace());
    let mut rng = SplitMix64::new(5);
    let mut q = vec![0.0; arm.model.dof()];
    let (mut goals, mut answered, mut refused_by_covers) = (0, 0, 0);
    let mid = arm.model.middle();
    while goals < 12 {
        rng.configuration(&arm.model, &mut q);
        // Goals whose own configuration is free by the meshes and
        // colliding by the covers.
        if !exact_check
            .checker()
            .in_collision(&mut we, &q, 0.0)
            .unwrap()
            && cover_check
                .checker()
                .in_collision(&mut wc, &q, 0.0)
                .unwrap()
        {
            goals += 1;
            let goal = Goal::Pose(tool_pose(&arm.model, &q));
            for (check, exact_on) in [(&exact_check, true), (&cover_check, false)] {
                let options = Options {
                    collision: Some(check.clone()),
                    ..Options::default()
                };
                let res = solve(&arm.model, &goal, "auto", &mid, &options).unwrap();
                if exact_on && res.converged {
                    answered += 1;
                    let truth = oracle_distance(&arm, &exact, &boxes, &res.q);
                    assert!(truth > 0.0, "answer at mesh distance {truth}");
                    assert!(res.distance.is_some_and(|d| d >= 0.0 && d <= truth + 1e-6));
                }
                if !exact_on && res.status == Status::Collision {
                    refused_by_covers += 1;
                }
            }
        }
    }
    eprintln!("{answered} of {goals} answered, {refused_by_covers} refused by the covers");
    assert!(
        answered >= 10,
        "{answered} of {goals} answered with the meshes"
    );
    assert!(
        refused_by_covers >= 1,
        "the covers refused {refused_by_covers} of {goals}"
    );
}

#[test]
fn the_sampled_acm_keeps_a_pair_whose_meshes_are_apart() {
    // l2 (a 10 cm cube about joint 2's axis, which here is joint 1's) turns
    // in place beside the base's 4 cm cube 8 cm away: the meshes stay at
    // least 9 mm apart, the one-sphere covers always overlap.
    let meshes = vec![
        exact_oracle::box_mesh([0.04, 0.04, 0.04]),
        exact_oracle::box_mesh([0.02, 0.02, 0.02]),
        exact_oracle::box_mesh([0.1, 0.1, 0.1]),
        exact_oracle::box_mesh([0.02, 0.02, 0.02]),
    ];
    let origins = [
        (0.1, 0.0, 0.0),
        (0.0, 0.0, 0.4),
        (0.0, 0.0, 0.0),
        (0.0, 0.0, 0.6),
    ];
    let arm = arm("acm", meshes, &origins, &[0.0, 0.0, 0.0, 0.12], 1);
    let options = SampleOptions {
        samples: 400,
        ..SampleOptions::default()
    };
    let pair = |acm: &smoothik::collision::Acm| acm.get("base", "l2").map(|p| p.reason);
    let covers = sample_acm(&arm.model, &arm.collision.without_exact(), &options).unwrap();
    assert_eq!(
        pair(&covers),
        Some(Reason::Always),
        "the covers always overlap"
    );
    let exact = sample_acm(&arm.model, &arm.collision, &options).unwrap();
    assert_eq!(pair(&exact), None, "the meshes are apart: {exact:?}");
    let checker = Checker::new(&arm.model, &arm.collision, None).unwrap();
    let mut rng = SplitMix64::new(1);
    let mut q = vec![0.0; arm.model.dof()];
    for _ in 0..20 {
        rng.configuration(&arm.model, &mut q);
        let s = soups(&arm, &q);
        assert!(soup_distance(&s[0], &s[2]) > 0.009, "{q:?}");
    }
    assert!(checker.n_self_pairs() >= 1);
}

/// An MJCF arm whose hand is a mesh and a box (both exact) and whose
/// forearm holds an ellipsoid (no exact form): the hand keeps exact
/// geometry, the forearm its covers only.
#[test]
fn mjcf_meshes_and_boxes_are_exact_and_an_ellipsoid_is_not() {
    let dir = scratch_dir("exact-mjcf");
    write_binary_stl(
        &exact_oracle::box_mesh([0.1, 0.1, 0.1]),
        &dir.join("hand.stl"),
    );
    let xml = format!(
        r#"<mujoco><compiler meshdir="{}"/><asset><mesh name="hand" file="hand.stl"/></asset>
  <worldbody><body name="fore"><joint name="j1" axis="0 0 1"/>
    <geom type="ellipsoid" size="0.1 0.05 0.04" pos="0.2 0 0"/>
    <body name="hand" pos="0.5 0 0"><joint name="j2" axis="0 0 1"/>
      <geom type="mesh" mesh="hand"/><geom type="box" size="0.3 0.01 0.01" pos="0.3 0 0"/>
      <site name="tcp" pos="0.6 0 0"/></body></body></worldbody></mujoco>"#,
        dir.display()
    );
    let imported = smoothik::model::mjcf::import_mjcf_str(
        &xml,
        &smoothik::model::mjcf::MjcfOptions::chain(None, Some("tcp")),
    )
    .unwrap();
    let built = CollisionModel::from_mjcf(&imported.model, &imported.collision).unwrap();
    let c = built.model;
    assert!(built.skipped.is_empty(), "{:?}", built.skipped);
    let hand = c.exact(c.link_index("hand").unwrap()).expect("hand exact");
    assert_eq!((hand.n_parts(), hand.n_triangles()), (2, 12));
    assert!(c.exact(c.link_index("fore").unwrap()).is_none());
    // A world box 3 mm beside the thin box geom: within its covering
    // capsule (radius 14.1 mm, 4.1 mm beyond the faces), apart from the box.
    let mut scene = Scene::new();
    let at = Transform::translation(0.5 + 0.3, 0.01 + 0.003 + 0.01, 0.0);
    scene
        .add_shape("near", Shape::Box { size: [0.02; 3] }, at)
        .unwrap();
    let q = [0.0, 0.0];
    let exact = Checker::new(&imported.model, &c, Some(&scene)).unwrap();
    let covers = Checker::new(&imported.model, &c.without_exact(), Some(&scene)).unwrap();
    assert!(covers
        .in_collision(&mut covers.workspace(), &q, 0.0)
        .unwrap());
    assert!(!exact.in_collision(&mut exact.workspace(), &q, 0.0).unwrap());
    assert!(exact
        .in_collision(&mut exact.workspace(), &q, 0.006)
        .unwrap());
    let d = exact.distance(&mut exact.workspace(), &q).unwrap().unwrap();
    assert!((d.contact.distance - 0.003).abs() < 1e-6, "{d:?}");
}

/// Segments through configurations the covers call colliding and the
/// meshes free: both certificates prove them on the meshes (the covers
/// alone call them colliding), and no sample of a certified segment
/// collides by the brute force.
#[test]
fn certificates_prove_segments_the_covers_call_colliding() {
    use smoothik::collision::{Certifier, EdgeCheck};
    let arm = blob_arm();
    let (scene, boxes) = random_scene(1, 3);
    let exact = Checker::new(&arm.model, &arm.collision, Some(&scene)).unwrap();
    let covers = Checker::new(&arm.model, &arm.collision.without_exact(), Some(&scene)).unwrap();
    let (certifier, loose) = (
        Certifier::new(exact.clone()),
        Certifier::new(covers.clone()),
    );
    let (mut we, mut wc) = (certifier.workspace(), loose.workspace());
    let (mut cw, mut ce) = (covers.workspace(), exact.workspace());
    let mut rng = SplitMix64::new(9);
    let (mut q0, mut q1) = (vec![0.0; 3], vec![0.0; 3]);
    let mut proved = 0;
    for _ in 0..400 {
        rng.configuration(&arm.model, &mut q0);
        let truth = oracle_distance(&arm, &exact, &boxes, &q0);
        if truth < 0.004 || !covers.in_collision(&mut cw, &q0, 0.0).unwrap() {
            continue;
        }
        for (x, a) in q1.iter_mut().zip(&q0) {
            *x = a + 0.002;
        }
        let cert = certifier.certify(&mut we, &q0, &q1, 0.0).unwrap();
        assert!(matches!(
            loose.certify(&mut wc, &q0, &q1, 0.0).unwrap().verdict,
            EdgeCheck::Colliding { .. }
        ));
        let halving = exact.certify_edge(&mut ce, &q0, &q1, 0.0, 12).unwrap();
        if let EdgeCheck::Certified { .. } = cert.verdict {
            proved += 1;
            assert!(
                matches!(halving, EdgeCheck::Certified { .. }),
                "{halving:?}"
            );
            for k in 0..=4 {
                let s = f64::from(k) / 4.0;
                let q: Vec<f64> = q0.iter().zip(&q1).map(|(a, b)| a + s * (b - a)).collect();
                assert!(oracle_distance(&arm, &exact, &boxes, &q) > 0.0);
            }
        }
    }
    assert!(proved >= 5, "{proved} segments proved");
}
