//! What the controller's collision-limit tests share: the Panda, a wall
//! ahead of its tool, a controller pulling the tool, streams and distances.
#![allow(dead_code)]

use std::sync::Arc;

use nalgebra::{Rotation3, Translation3, Vector3};
use smoothik::collision::robots::builtin_collision;
use smoothik::collision::{Checker, CollisionModel, CollisionWorkspace, PairEnd, Scene, Shape};
use smoothik::control::collision_limit::CollisionLimit;
use smoothik::control::{ControlOptions, Controller, Limit, Task};
use smoothik::kinematics;
use smoothik::model::robots;
use smoothik::{Model, Transform};

pub const DT: f64 = 0.01;
pub const TICKS: usize = 1000;
/// The Panda's "ready" configuration.
pub const READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

pub fn at(x: f64, y: f64, z: f64) -> Transform {
    Transform::from_parts(Translation3::new(x, y, z), Rotation3::identity())
}

pub fn panda() -> (Model, Arc<CollisionModel>) {
    let model = robots::panda();
    let collision = builtin_collision(&model).unwrap().unwrap();
    (model, Arc::new(collision))
}

/// A wall `thick` m thick across the tool's way, its near face `gap` m
/// ahead of the tool at `q`, and the floor.
pub fn wall_ahead(model: &Model, q: &[f64], gap: f64, thick: f64) -> Scene {
    let tool = kinematics::fk(model, q).unwrap().translation.vector;
    let mut scene = Scene::new();
    let wall = Shape::Box {
        size: [thick, 0.8, 0.8],
    };
    let face = tool.x + gap + thick / 2.0;
    scene.add_shape("wall", wall, at(face, 0.0, 0.4)).unwrap();
    let floor = Shape::HalfSpace {
        normal: [0.0, 0.0, 1.0],
        offset: -0.1,
    };
    scene
        .add_shape("floor", floor, Transform::identity())
        .unwrap();
    scene
}

/// A controller pulling the tool to `target` under the model's speeds,
/// the ranges, optionally an acceleration limit, and the collision limit.
pub fn controller(
    model: &Model,
    limit: CollisionLimit,
    target: Transform,
    acceleration: Option<f64>,
) -> Controller {
    let tasks = vec![
        vec![Task::frame("tool", target)],
        vec![Task::posture(READY.to_vec(), 1.0)],
    ];
    let mut limits = vec![Limit::position(), Limit::ModelVelocity];
    if let Some(a) = acceleration {
        limits.push(Limit::Acceleration(vec![a; model.dof()]));
    }
    limits.push(Limit::Collision(limit));
    Controller::new(model, tasks, &limits, ControlOptions::default()).unwrap()
}

/// The proxies' least distance at `q` over the whole scene (self and world).
pub fn least(checker: &Checker, ws: &mut CollisionWorkspace, q: &[f64]) -> f64 {
    checker.distance(ws, q).unwrap().unwrap().contact.distance
}

/// The proxies' least distance at `q` to the scene's first object (the wall).
pub fn to_wall(checker: &Checker, ws: &mut CollisionWorkspace, q: &[f64]) -> f64 {
    let mut pairs = Vec::new();
    checker.contacts(ws, q, 10.0, &mut pairs).unwrap();
    pairs
        .iter()
        .filter(|p| p.other == PairEnd::Object(0))
        .map(|p| p.contact.distance)
        .fold(f64::INFINITY, f64::min)
}

/// A stream from `q0` of `ticks` ticks, with the distances before each
/// tick and after the last: (least over every pair, to the wall, commands).
pub fn stream(
    ctl: &mut Controller,
    checker: &Checker,
    q0: &[f64],
    ticks: usize,
) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    stream_dt(ctl, checker, q0, ticks, DT)
}

/// [`stream`] with ticks of `dt` \[s\].
pub fn stream_dt(
    ctl: &mut Controller,
    checker: &Checker,
    q0: &[f64],
    ticks: usize,
    dt: f64,
) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let mut ws = checker.workspace();
    let mut q = q0.to_vec();
    let mut ds = vec![least(checker, &mut ws, &q)];
    let mut walls = vec![to_wall(checker, &mut ws, &q)];
    let mut dqs = Vec::new();
    for _ in 0..ticks {
        let dq = ctl.step(&q, dt).unwrap();
        for (qi, v) in q.iter_mut().zip(&dq) {
            *qi += v * dt;
        }
        ds.push(least(checker, &mut ws, &q));
        walls.push(to_wall(checker, &mut ws, &q));
        dqs.push(dq);
    }
    (ds, walls, dqs)
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The tool's target 25 cm beyond the wall's near face, which is 12 cm ahead.
pub fn behind_wall(model: &Model) -> (Scene, Transform) {
    let scene = wall_ahead(model, &READY, 0.12, 0.04);
    let mut target = kinematics::fk(model, &READY).unwrap();
    target.translation.vector += Vector3::new(0.25, 0.0, 0.0);
    (scene, target)
}
