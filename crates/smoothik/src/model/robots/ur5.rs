//! Universal Robots UR5 (CB3).

use std::f64::consts::{FRAC_PI_2, PI};

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// Universal Robots UR5 (CB3 series), standard DH:
/// `d = 0.089159, 0, 0, 0.10915, 0.09465, 0.0823` m,
/// `a = 0, -0.425, -0.39225, 0, 0, 0` m, `alpha = pi/2, 0, 0, pi/2, -pi/2, 0`.
///
/// Source: Universal Robots, "DH parameters for calculations of kinematics and
/// dynamics" (UR5 CB3), and the UR5 data sheet's joint range of ±360° and
/// speed of 180 °/s (π rad/s, [`Model::velocity_limits`]) on every joint.
pub fn ur5() -> Model {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let rows: Vec<DhRow> = (0..6)
        .map(|i| DhRow::revolute(a[i], alpha[i], d[i], 0.0, -2.0 * PI, 2.0 * PI))
        .collect();
    let names = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    built_in("ur5", Convention::Standard, &rows, &names)
        .with_velocity_limits(&[Some(PI); 6])
        .expect("published speeds are > 0")
}
