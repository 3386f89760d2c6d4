//! Planar arms of thesis sections 4.1.1 and 5.3.

use std::f64::consts::{FRAC_PI_2, PI};

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// 3R planar arm with links 0.4, 0.3, 0.2 m (standard DH, all `alpha = 0`),
/// joints limited to `[-pi, pi]`.
///
/// Source: the 3R manipulator of thesis section 4.1.1 (the thesis gives no
/// lengths; these continue the 4R arm of section 5.3).
pub fn planar3r() -> Model {
    let rows: Vec<DhRow> = [0.4, 0.3, 0.2]
        .iter()
        .map(|&a| DhRow::revolute(a, 0.0, 0.0, 0.0, -PI, PI))
        .collect();
    built_in("planar3r", Convention::Standard, &rows, &["q1", "q2", "q3"])
}

/// 4R planar arm of thesis section 5.3: links 0.4, 0.3, 0.2, 0.1 m (standard
/// DH, all `alpha = 0`), every joint limited to `[-pi/2, pi/2]`.
pub fn planar4r() -> Model {
    let rows: Vec<DhRow> = [0.4, 0.3, 0.2, 0.1]
        .iter()
        .map(|&a| DhRow::revolute(a, 0.0, 0.0, 0.0, -FRAC_PI_2, FRAC_PI_2))
        .collect();
    built_in(
        "planar4r",
        Convention::Standard,
        &rows,
        &["q1", "q2", "q3", "q4"],
    )
}
