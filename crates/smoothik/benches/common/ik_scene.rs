//! The collision-free IK beds, shared by `examples/collision_ik_profile.rs`
//! and `tests/solve_collision_deferred.rs`: cuRobo's floor (a 4 x 4 x 0.2 m
//! box under the base) and, for `clutter`, eight seeded boxes of 8-25 cm
//! within the arm's reach (0.35-0.75 m from the base axis, 0-0.8 m above
//! the base), all in the world frame.

use nalgebra::{Rotation3, Translation3, Vector3};
use smoothik::collision::{Scene, Shape};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::{Model, Transform};

/// The floor under `model`'s base, `links` (the root and the first moving
/// link, which turns about the base's axis at a fixed height over the
/// floor) allowed to touch it, and with `clutter` the eight boxes.
pub fn ik_scene(model: &Model, links: [&str; 2], clutter: bool) -> Scene {
    let mut scene = Scene::new();
    let z = model.base().translation.vector.z;
    let floor = Transform::from_parts(Translation3::new(0.0, 0.0, z - 0.1), Rotation3::identity());
    let size = [4.0, 4.0, 0.2];
    scene
        .add_shape("floor", Shape::Box { size }, floor)
        .unwrap();
    for link in links {
        scene.set_allowed(link, "floor", true);
    }
    if clutter {
        add_clutter(&mut scene, z);
    }
    scene
}

/// Eight seeded boxes within reach of a base at height `z`.
fn add_clutter(scene: &mut Scene, z: f64) {
    let mut rng = SplitMix64::new(5);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    for i in 0..8 {
        let (a, d, h) = (u(-3.1, 3.1), u(0.35, 0.75), u(0.0, 0.8));
        let pose = Transform::from_parts(
            Translation3::new(d * a.cos(), d * a.sin(), z + h),
            Rotation3::from_axis_angle(&Vector3::z_axis(), u(-3.0, 3.0)),
        );
        let size = [u(0.08, 0.25), u(0.08, 0.25), u(0.08, 0.25)];
        scene
            .add_shape(&format!("box{i}"), Shape::Box { size }, pose)
            .unwrap();
    }
}
