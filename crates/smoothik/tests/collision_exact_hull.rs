//! The exact narrow phase's middle layer (`collision/exact.rs`: each
//! mesh's convex hull, grown by its slack, tested before its triangles)
//! keeps the meshes' verdict. One workspace is carried along random walks
//! of small joint steps with jumps (as a solver's successive checks are),
//! near contact and far from it, and every verdict is compared with an
//! independent oracle:
//!
//! - the blob arm of `exact_oracle` (always runs): brute force over every
//!   triangle pair, at margins 0 and 1 cm, near contact included;
//! - MotionBenchMaker's UR5 and Panda with their collision meshes, when
//!   the data is in `MBM_CACHE` or `~/.cache/smoothik/mbm`
//!   (`benchmarks/mbm/setup.sh`; skipped otherwise): each checked pair's
//!   mesh distance by `ExactGeometry::gap` (the distance query, not the
//!   boolean one the checker runs).

mod collision_mesh_common;
mod exact_oracle;
#[path = "../benches/common/mbm_robot.rs"]
mod mbm_robot;

use std::path::PathBuf;

use exact_oracle::{blob_arm, oracle_distance, soup_distance, soups};
use smoothik::collision::{Checker, CollisionModel};
use smoothik::kinematics::fk::fk_frames;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::Model;

/// A random walk of `n` configurations within the limits: steps of up to
/// `step` rad per joint, a fresh random configuration every 40th.
fn walk(model: &Model, seed: u64, n: usize, step: f64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut q = vec![0.0; model.dof()];
    let (lower, upper): (Vec<f64>, Vec<f64>) = (model.lower().collect(), model.upper().collect());
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        if k % 40 == 0 {
            rng.configuration(model, &mut q);
        } else {
            for (k, x) in q.iter_mut().enumerate() {
                let moved = *x + step * (2.0 * rng.next_f64() - 1.0);
                *x = moved.clamp(lower[k], upper[k]);
            }
        }
        out.push(q.clone());
    }
    out
}

/// Verdicts along walks: `(checked, near contact, colliding)` counts, each
/// verdict of the warm workspace asserted equal to `truth(q) < margin`.
fn compare(
    model: &Model,
    checker: &Checker,
    walks: &[Vec<Vec<f64>>],
    truth: impl Fn(&[f64]) -> f64,
) -> (usize, usize, usize) {
    let mut ws = checker.workspace();
    let (mut checked, mut near, mut hits) = (0, 0, 0);
    for q in walks.iter().flatten() {
        let d = truth(q);
        for margin in [0.0, 0.01] {
            if (d - margin).abs() < 1e-6 {
                continue; // within parry's GJK tolerance of the boundary
            }
            let hit = checker.in_collision(&mut ws, q, margin).unwrap();
            assert_eq!(
                hit,
                d < margin,
                "{}: q {q:?} margin {margin}: {d}",
                model.name()
            );
            checked += 1;
            hits += usize::from(hit);
            near += usize::from(d > margin && d < margin + 0.01);
        }
    }
    (checked, near, hits)
}

#[test]
fn blob_arm_verdicts_along_walks_are_the_meshes() {
    let arm = blob_arm();
    let checker = Checker::new(&arm.model, &arm.collision, None).unwrap();
    let walks: Vec<_> = (0..3)
        .map(|s| walk(&arm.model, 40 + s, 160, [0.01, 0.03, 0.1][s as usize]))
        .collect();
    let truth = |q: &[f64]| oracle_distance(&arm, &checker, &[], q);
    let (checked, near, hits) = compare(&arm.model, &checker, &walks, truth);
    eprintln!("{checked} verdicts, {near} within 1 cm of the margin, {hits} colliding");
    assert!(
        near >= 30 && hits >= 30,
        "{near} near, {hits} colliding of {checked}"
    );
}

/// The distance query (`ExactGeometry::gap`: the meshes' traversal pruned
/// by the oriented-box test against the least distance so far) equals
/// brute force on every checked pair of the blob arm along walks.
#[test]
fn blob_arm_pair_gaps_are_brute_force() {
    let arm = blob_arm();
    let checker = Checker::new(&arm.model, &arm.collision, None).unwrap();
    let (c, links) = (&arm.collision, arm.collision.links());
    let (mut pairs, mut near, mut touching) = (0, 0, 0);
    let walks = (0..3).flat_map(|s| walk(&arm.model, 40 + s, 160, [0.01, 0.03, 0.1][s as usize]));
    for q in walks {
        let (s, frames) = (soups(&arm, &q), fk_frames(&arm.model, &q).unwrap());
        for (a, b) in checker.self_pair_names() {
            let (i, j) = (c.link_index(&a).unwrap(), c.link_index(&b).unwrap());
            let (Some(ga), Some(gb)) = (c.exact(i), c.exact(j)) else {
                continue;
            };
            let pa = frames[links[i].frame] * links[i].offset;
            let pb = frames[links[j].frame] * links[j].offset;
            let got = ga.gap(&pa, gb, &pb).map_or(0.0, |g| g.distance);
            let truth = soup_distance(&s[i], &s[j]);
            assert!(
                (got - truth).abs() < 1e-6,
                "{a} / {b} at {q:?}: {got} vs {truth}"
            );
            pairs += 1;
            near += usize::from(truth > 0.0 && truth < 0.01);
            touching += usize::from(truth == 0.0);
        }
    }
    eprintln!("{pairs} pair distances, {near} within 1 cm, {touching} touching");
    assert!(
        near >= 10 && touching >= 10,
        "{near} near, {touching} touching"
    );
}

/// The least mesh distance over `checker`'s pairs at `q` (0 when some
/// pair's meshes touch), each pair by the distance query.
fn mesh_distance(model: &Model, collision: &CollisionModel, checker: &Checker, q: &[f64]) -> f64 {
    let frames = fk_frames(model, q).unwrap();
    let links = collision.links();
    let mut best = f64::INFINITY;
    for (a, b) in checker.self_pair_names() {
        let (i, j) = (
            collision.link_index(&a).unwrap(),
            collision.link_index(&b).unwrap(),
        );
        let (Some(ga), Some(gb)) = (collision.exact(i), collision.exact(j)) else {
            panic!("{a} / {b}: every MBM link has meshes");
        };
        let pa = frames[links[i].frame] * links[i].offset;
        let pb = frames[links[j].frame] * links[j].offset;
        best = best.min(ga.gap(&pa, gb, &pb).map_or(0.0, |g| g.distance));
    }
    best
}

fn mbm_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("MBM_CACHE")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/smoothik/mbm"))
        })?;
    dir.join("ur5/.complete").exists().then_some(dir)
}

#[test]
fn mbm_meshes_verdicts_along_walks_are_the_meshes() {
    let Some(dir) = mbm_dir() else {
        eprintln!("no MotionBenchMaker data (benchmarks/mbm/setup.sh): skipped");
        return;
    };
    for name in ["ur5", "panda"] {
        let (model, collision) = mbm_robot::mbm_robot(&dir, name);
        let checker = Checker::new(&model, &collision, None).unwrap();
        let walks: Vec<_> = (0..3)
            .map(|s| walk(&model, 70 + s, 80, [0.005, 0.02, 0.08][s as usize]))
            .collect();
        let truth = |q: &[f64]| mesh_distance(&model, &collision, &checker, q);
        let (checked, near, hits) = compare(&model, &checker, &walks, truth);
        eprintln!("{name}: {checked} verdicts, {near} within 1 cm of the margin, {hits} colliding");
        assert!(
            near >= 5 && hits >= 20,
            "{name}: {near} near, {hits} colliding"
        );
    }
}
