//! Barrett WAM, thesis section 4.4.3.

use std::f64::consts::FRAC_PI_2;

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// The WAM's elbow offset `a` (m) (`a3 = +a`, `a4 = -a`).
pub const WAM_A: f64 = 0.045;
/// The WAM's upper-arm length `d3` (m).
pub const WAM_D3: f64 = 0.55;
/// The WAM's forearm length `d5` (m).
pub const WAM_D5: f64 = 0.3;
/// The WAM's wrist-to-flange distance `d7` (m).
pub const WAM_D7: f64 = 0.06;

const NAMES: [&str; 7] = ["j1", "j2", "j3", "j4", "j5", "j6", "j7"];

fn wam_rows(limits: [(f64, f64); 7]) -> Vec<DhRow> {
    let a = [0.0, 0.0, WAM_A, -WAM_A, 0.0, 0.0, 0.0];
    let alpha = [
        -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, 0.0,
    ];
    let d = [0.0, 0.0, WAM_D3, 0.0, WAM_D5, 0.0, WAM_D7];
    (0..7)
        .map(|i| DhRow::revolute(a[i], alpha[i], d[i], 0.0, limits[i].0, limits[i].1))
        .collect()
}

/// Barrett WAM 7-DOF arm, standard DH table of thesis section 4.4.3
/// (`a3 = 0.045`, `a4 = -0.045`, `d3 = 0.55`, `d5 = 0.3`, `d7 = 0.06` m) with
/// the thesis's limits `±2.6, ±2.0, ±2.8, [-0.9, 3.1], [-4.8, 1.3], ±1.6, ±2.2` rad.
/// At `q = 0` the tool is at `(0, 0, 0.91)` m.
pub fn wam() -> Model {
    let limits = [
        (-2.6, 2.6),
        (-2.0, 2.0),
        (-2.8, 2.8),
        (-0.9, 3.1),
        (-4.8, 1.3),
        (-1.6, 1.6),
        (-2.2, 2.2),
    ];
    built_in("wam", Convention::Standard, &wam_rows(limits), &NAMES)
}

/// Barrett WAM with the manufacturer's joint limits (Barrett Technology, WAM
/// arm user manual): as [`wam`] but `J5 in [-4.76, 1.24]` and `J7 in [-3.0, 3.0]` rad.
pub fn wam_barrett() -> Model {
    let limits = [
        (-2.6, 2.6),
        (-2.0, 2.0),
        (-2.8, 2.8),
        (-0.9, 3.1),
        (-4.76, 1.24),
        (-1.6, 1.6),
        (-3.0, 3.0),
    ];
    built_in(
        "wam_barrett",
        Convention::Standard,
        &wam_rows(limits),
        &NAMES,
    )
}
