//! The collision benchmarks' workload, shared by `benches/collision.rs` and
//! `examples/collision_profile.rs`: the Panda's built-in proxies against 50
//! seeded boxes, and 1,024 seeded configurations within the limits.

use nalgebra::{Rotation3, Translation3, Vector3};
use smoothik::collision::acm_sample::{sample_configuration, unit_sample};
use smoothik::collision::{Scene, Shape};
use smoothik::{Model, Transform};

/// 50 boxes in and around the Panda's workspace (clutter: sides 4-20 cm,
/// centres 0.35-1.0 m from the base axis, 0-1 m high), seeded.
pub fn fifty_boxes() -> Scene {
    let mut scene = Scene::new();
    let mut k = 0u64;
    let mut u = |lo: f64, hi: f64| {
        k += 1;
        lo + (hi - lo) * unit_sample(7, k, 0)
    };
    for i in 0..50 {
        let (r, angle) = (u(0.35, 1.0), u(-3.1, 3.1));
        let pose = Transform::from_parts(
            Translation3::new(r * angle.cos(), r * angle.sin(), u(0.0, 1.0)),
            Rotation3::from_axis_angle(&Vector3::z_axis(), u(-1.0, 1.0)),
        );
        let size = [u(0.04, 0.2), u(0.04, 0.2), u(0.04, 0.2)];
        scene
            .add_shape(&format!("box{i}"), Shape::Box { size }, pose)
            .unwrap();
    }
    scene
}

/// `n` seeded configurations within the limits, row-major `n x dof`.
pub fn configurations(model: &Model, n: usize) -> Vec<f64> {
    let dof = model.dof();
    let mut qs = vec![0.0; n * dof];
    for (i, row) in qs.chunks_mut(dof).enumerate() {
        sample_configuration(model, 11, i as u64, row);
    }
    qs
}
