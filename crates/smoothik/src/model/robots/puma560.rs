//! Unimation PUMA 560.

use std::f64::consts::FRAC_PI_2;

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// Unimation PUMA 560, standard DH: `a = 0, 0.4318, 0.0203, 0, 0, 0` m,
/// `d = 0, 0, 0.15005, 0.4318, 0, 0` m, `alpha = pi/2, 0, -pi/2, pi/2, -pi/2, 0`.
///
/// Source: P. Corke, "A robotics toolbox for MATLAB" (the `puma560` model,
/// after Armstrong, Khatib and Burdick 1986), with its joint limits (deg):
/// `[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266]`.
pub fn puma560() -> Model {
    let a = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0];
    let d = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let deg = [
        (-160.0_f64, 160.0_f64),
        (-45.0, 225.0),
        (-225.0, 45.0),
        (-110.0, 170.0),
        (-100.0, 100.0),
        (-266.0, 266.0),
    ];
    let rows: Vec<DhRow> = (0..6)
        .map(|i| {
            let (lo, hi) = deg[i];
            DhRow::revolute(a[i], alpha[i], d[i], 0.0, lo.to_radians(), hi.to_radians())
        })
        .collect();
    let names = ["q1", "q2", "q3", "q4", "q5", "q6"];
    built_in("puma560", Convention::Standard, &rows, &names)
}
