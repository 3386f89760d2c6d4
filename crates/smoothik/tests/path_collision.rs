//! Path mode in a scene (issue 29 item 3): every node is collision-free,
//! every continuous step is certified, and the certificates hold under
//! dense sampling by an independent exact oracle (parry3d's GJK distance
//! on every checked pair of proxies, 101 points per certified step of at
//! most 0.25 rad, never nearer than the
//! step's reported clearance); through free space every step is
//! certified; an obstacle on the start's branch forces a break with reason
//! `collision` (UR5, refitted proxies); a path through an obstacle ends
//! with reason `collision` within its budget; margins, budgets and
//! cancellation bound the certificate work.

mod collision_oracle;
mod path_common;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use collision_oracle::Oracle;
use nalgebra::Vector3;
use path_common::{mid_range_start, trace};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Certifier, Checker, Scene, Shape};
use smoothik::error::Error;
use smoothik::kinematics::{fk, Goal, Workspace};
use smoothik::model::robots;
use smoothik::path::{solve_path_avoiding, BreakReason, PathCollision, PathOptions, PathResult};
use smoothik::solve::options::Cancel;
use smoothik::solve::Options;
use smoothik::{Model, Transform};

/// Points of each certified step checked by the oracle.
const DENSE: usize = 100;

/// Every row free by the oracle (at least the margin apart), every
/// continuous step certified, and every certified step at least its
/// clearance apart at `DENSE + 1` points by the oracle.
fn assert_certificates_hold(
    scene: &Scene,
    guard: &PathCollision,
    out: &PathResult,
    q0: Option<&[f64]>,
) {
    let checker = guard.certifier().checker();
    let mut oracle = Oracle::new(checker, scene);
    let c = out.collision.as_ref().expect("certificates");
    let mut q = vec![0.0; checker.model().dof()];
    for (row, qr) in out.q.iter().enumerate() {
        if out.steps[row].continuous && (row > 0 || q0.is_some()) {
            assert!(
                c.certified[row],
                "row {row}: a continuous step not certified"
            );
        }
        let unreached = out
            .rows
            .iter()
            .zip(&out.reached)
            .any(|(&r, &ok)| r == row && !ok);
        if !unreached {
            let d = oracle.distance(checker, qr);
            assert!(
                d > guard.margin() || d.is_infinite(),
                "row {row} collides: {d}"
            );
        }
        if !c.certified[row] {
            continue;
        }
        assert!(
            c.clearance[row] >= guard.margin(),
            "row {row}: clearance below the margin"
        );
        let from: &[f64] = match (row, q0) {
            (0, Some(q0)) => q0,
            (0, None) => qr,
            _ => &out.q[row - 1],
        };
        for i in 0..=DENSE {
            let t = i as f64 / DENSE as f64;
            for k in 0..q.len() {
                q[k] = from[k] + t * (qr[k] - from[k]);
            }
            let d = oracle.distance(checker, &q);
            assert!(
                d >= c.clearance[row] - 1e-9,
                "row {row} at {t}: the oracle's {d} < the clearance {}",
                c.clearance[row]
            );
        }
    }
}

fn sphere_at(p: Vector3<f64>, radius: f64) -> Scene {
    let mut scene = Scene::new();
    let pose = Transform::from_parts(p.into(), nalgebra::Rotation3::identity());
    scene
        .add_shape("obstacle", Shape::Sphere { radius }, pose)
        .unwrap();
    scene
}

fn budgeted(seconds: f64) -> PathOptions {
    PathOptions {
        time_budget: seconds,
        ..PathOptions::default()
    }
}

fn solve(
    model: &Model,
    goals: &[Goal],
    q0: Option<&[f64]>,
    path: &PathOptions,
    guard: &PathCollision,
) -> PathResult {
    solve_path_avoiding(model, goals, q0, &Options::default(), path, Some(guard)).unwrap()
}

/// The UR5 (refitted proxies) at an elbow-up start free of self-collision.
fn ur5() -> (Model, smoothik::collision::CollisionModel, Vec<f64>) {
    let model = robots::load("ur5").unwrap();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = vec![0.3, -1.2, 1.4, -1.6, -1.5, 0.2];
    (model, collision, q0)
}

/// The centre of the first proxy of link `name` at `q` (world frame).
fn proxy_centre(checker: &Checker, q: &[f64], name: &str) -> Vector3<f64> {
    let model = checker.model();
    let mut ws = Workspace::new(model);
    fk::update_frames(model, &mut ws, q);
    let link = checker
        .collision()
        .links()
        .iter()
        .find(|l| l.name.contains(name))
        .unwrap();
    let p = link
        .proxies_in_frame()
        .next()
        .unwrap()
        .transformed(&ws.frames[link.frame]);
    let (a, b) = p.ends();
    0.5 * (a.coords + b.coords)
}

#[test]
fn a_path_through_free_space_is_certified_on_every_step() {
    let model = robots::load("panda").unwrap();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = mid_range_start(&model, 3, 0.2);
    let goals = trace(&model, &q0, "line", 8);
    let scene = sphere_at(Vector3::new(-1.5, -1.5, 1.5), 0.1);
    let guard = PathCollision::new(&model, &collision, Some(&scene), true, 0.0).unwrap();
    let out = solve(&model, &goals, Some(&q0), &PathOptions::default(), &guard);
    let c = out.collision.as_ref().unwrap();
    assert!(
        out.reconfigurations.is_empty(),
        "{:?}",
        out.reconfigurations
    );
    assert!(c.certified.iter().all(|&x| x), "{:?}", c.certified);
    assert!(out.reached.iter().all(|&x| x) && out.complete);
    assert_certificates_hold(&scene, &guard, &out, Some(&q0));
}

#[test]
fn every_step_holds_the_margin() {
    let model = robots::load("panda").unwrap();
    let collision = builtin_collision(&model).unwrap().unwrap();
    let q0 = mid_range_start(&model, 3, 0.2);
    let goals = trace(&model, &q0, "circle", 10);
    // A sphere 6 cm from the forearm at the start: a margin of 2 cm holds.
    let plain = PathCollision::new(&model, &collision, None, true, 0.0).unwrap();
    let near =
        proxy_centre(plain.certifier().checker(), &q0, "link4") + Vector3::new(0.0, 0.0, 0.25);
    let scene = sphere_at(near, 0.05);
    // The world only: the Panda's own proxies come within 2 cm of each other.
    let guard = PathCollision::new(&model, &collision, Some(&scene), false, 0.02).unwrap();
    let out = solve(&model, &goals, Some(&q0), &budgeted(60.0), &guard);
    let c = out.collision.as_ref().unwrap();
    assert_eq!(c.margin, 0.02);
    assert!(c.certified.iter().any(|&x| x));
    assert_certificates_hold(&scene, &guard, &out, Some(&q0));
}

#[test]
fn an_obstacle_on_the_start_branch_forces_a_collision_break() {
    let (model, collision, q0) = ur5();
    let alone = PathCollision::new(&model, &collision, None, true, 0.0).unwrap();
    let mut ws = alone.workspace();
    assert!(
        alone.free(&mut ws, &q0),
        "the UR5's start collides with itself"
    );
    let goals = trace(&model, &q0, "line", 8);
    // A ball around the forearm at the start: the start's branch collides.
    let centre = proxy_centre(alone.certifier().checker(), &q0, "forearm");
    let scene = sphere_at(centre, 0.04);
    let guard = PathCollision::new(&model, &collision, Some(&scene), true, 0.0).unwrap();
    assert!(!guard.free(&mut guard.workspace(), &q0));
    let out = solve(&model, &goals, Some(&q0), &budgeted(60.0), &guard);
    assert!(
        out.reached.iter().all(|&x| x),
        "another branch is free: {:?}",
        out.reached
    );
    let first = out
        .reconfigurations
        .first()
        .expect("a break out of the colliding start");
    assert_eq!((first.row, first.reason), (0, BreakReason::Collision));
    assert!(!out.collision.as_ref().unwrap().certified[0]);
    assert_certificates_hold(&scene, &guard, &out, Some(&q0));
    // From a free start the same path avoids the ball with no break.
    let free = solve(&model, &goals, None, &budgeted(60.0), &guard);
    assert!(free.reached.iter().all(|&x| x));
    assert!(
        free.reconfigurations.is_empty(),
        "{:?}",
        free.reconfigurations
    );
    assert_certificates_hold(&scene, &guard, &free, None);
}

#[test]
fn a_path_through_an_obstacle_ends_with_reason_collision() {
    let (model, collision, q0) = ur5();
    let goals = trace(&model, &q0, "line", 8);
    // A ball around the tool's proxy at the middle waypoint: no
    // configuration reaches it free.
    let alone = PathCollision::new(&model, &collision, None, true, 0.0).unwrap();
    let plain = solve(&model, &goals, Some(&q0), &budgeted(60.0), &alone);
    let centre = proxy_centre(
        alone.certifier().checker(),
        &plain.q[plain.rows[4]],
        "wrist_3",
    );
    let scene = sphere_at(centre, 0.06);
    let guard = PathCollision::new(&model, &collision, Some(&scene), true, 0.0).unwrap();
    let out = solve(&model, &goals, Some(&q0), &budgeted(20.0), &guard);
    assert!(!out.reached[4], "the waypoint inside the ball is reached");
    assert!(
        out.reconfigurations
            .iter()
            .any(|r| r.reason == BreakReason::Collision),
        "{:?}",
        out.reconfigurations
    );
    assert_certificates_hold(&scene, &guard, &out, Some(&q0));
}

#[test]
fn the_budget_bounds_the_certificates_and_keeps_every_continuous_step_certified() {
    let (model, collision, q0) = ur5();
    let goals = trace(&model, &q0, "circle", 40);
    let guard = PathCollision::new(&model, &collision, None, true, 0.0).unwrap();
    let out = solve(&model, &goals, Some(&q0), &budgeted(1e-3), &guard);
    assert!(!out.complete);
    assert_eq!(out.collision.as_ref().unwrap().certified.len(), out.q.len());
    assert_certificates_hold(&Scene::new(), &guard, &out, Some(&q0));
}

#[test]
fn cancellation_stops_a_certificate_and_a_path() {
    let (model, collision, q0) = ur5();
    let guard = PathCollision::new(&model, &collision, None, true, 0.0).unwrap();
    let certifier: &Certifier = guard.certifier();
    let mut ws = guard.workspace();
    let mut q1 = q0.clone();
    q1[0] += 2.0;
    let asked = AtomicUsize::new(0);
    let stop = || asked.fetch_add(1, Ordering::Relaxed) >= 1;
    let r = certifier.certify_until(&mut ws, &q0, &q1, 0.0, &stop);
    assert!(matches!(r, Err(Error::Cancelled)), "{r:?}");
    // A caller's Ctrl-C half-way through the questions a whole run asks
    // (one thread: the same questions each run): an error, not a partial path.
    let goals = trace(&model, &q0, "circle", 40);
    let path = PathOptions {
        threads: Some(1),
        ..PathOptions::default()
    };
    let counted = |limit: usize| {
        let count = Arc::new(AtomicUsize::new(0));
        let seen = count.clone();
        let options = Options {
            cancel: Cancel::new(move || seen.fetch_add(1, Ordering::Relaxed) >= limit),
            ..Options::default()
        };
        let r = solve_path_avoiding(&model, &goals, Some(&q0), &options, &path, Some(&guard));
        (r, count.load(Ordering::Relaxed))
    };
    let (whole, asked) = counted(usize::MAX);
    assert!(whole.is_ok() && asked > 10, "{asked} questions");
    let (r, _) = counted(asked / 2);
    assert!(
        matches!(r, Err(Error::Cancelled)),
        "{:?}",
        r.map(|o| o.complete)
    );
}
