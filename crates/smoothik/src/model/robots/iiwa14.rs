//! KUKA LBR iiwa 14 R820.

use std::f64::consts::FRAC_PI_2;

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// KUKA LBR iiwa 14 R820, standard DH: `d = 0.36, 0, 0.42, 0, 0.40, 0, 0.126` m,
/// `a = 0`, `alpha = -pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0`.
///
/// Source: KUKA LBR iiwa 14 R820 specification (link lengths 360, 420, 400,
/// 126 mm; joint limits ±170°, ±120°, ±170°, ±120°, ±170°, ±120°, ±175°); the
/// axis directions follow the iiwa URDF (joint 2 about +y, joint 4 about -y at `q = 0`).
pub fn iiwa14() -> Model {
    let d = [0.36, 0.0, 0.42, 0.0, 0.40, 0.0, 0.126];
    let alpha = [
        -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, 0.0,
    ];
    let deg = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0_f64];
    let rows: Vec<DhRow> = (0..7)
        .map(|i| {
            let lim = deg[i].to_radians();
            DhRow::revolute(0.0, alpha[i], d[i], 0.0, -lim, lim)
        })
        .collect();
    let names = ["a1", "a2", "a3", "a4", "a5", "a6", "a7"];
    built_in("iiwa14", Convention::Standard, &rows, &names)
}
