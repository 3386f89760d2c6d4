//! Franka Emika Panda.

use std::f64::consts::FRAC_PI_2;

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::transform::translation;
use crate::model::Model;

/// Franka Emika Panda, modified (Craig) DH with the flange 0.107 m beyond frame 7.
///
/// Source: Franka Control Interface documentation, "Robot and interface
/// specifications" (DH table: `a = 0, 0, 0, 0.0825, -0.0825, 0, 0.088`,
/// `d = 0.333, 0, 0.316, 0, 0.384, 0, 0`,
/// `alpha = 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2`; flange `d = 0.107`) and
/// its joint limits (rad): `±2.8973, ±1.7628, ±2.8973, [-3.0718, -0.0698],
/// ±2.8973, [-0.0175, 3.7525], ±2.8973`, and speed limits (rad/s,
/// [`Model::velocity_limits`]): `2.175` on joints 1-4, `2.61` on joints 5-7
/// (the same as the `<limit velocity>` of the Panda URDF in `tests/data`).
pub fn panda() -> Model {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let limits = [
        (-2.8973, 2.8973),
        (-1.7628, 1.7628),
        (-2.8973, 2.8973),
        (-3.0718, -0.0698),
        (-2.8973, 2.8973),
        (-0.0175, 3.7525),
        (-2.8973, 2.8973),
    ];
    let rows: Vec<DhRow> = (0..7)
        .map(|i| DhRow::revolute(a[i], alpha[i], d[i], 0.0, limits[i].0, limits[i].1))
        .collect();
    let names = [
        "panda_joint1",
        "panda_joint2",
        "panda_joint3",
        "panda_joint4",
        "panda_joint5",
        "panda_joint6",
        "panda_joint7",
    ];
    let model = built_in("panda", Convention::Modified, &rows, &names);
    let speeds = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61].map(Some);
    model
        .with_flange(translation(0.0, 0.0, 0.107))
        .with_velocity_limits(&speeds)
        .expect("published speeds are > 0")
}
