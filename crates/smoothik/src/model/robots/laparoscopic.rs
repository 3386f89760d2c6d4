//! The laparoscopic arm of thesis section 4.4.2.

use std::f64::consts::FRAC_PI_2;

use super::built_in;
use crate::model::dh::{Convention, DhRow};
use crate::model::Model;

/// The link dimensions the thesis leaves as symbols (`a`, `l2`, `l3`, `l4`) (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaparoscopicDims {
    /// Offset `a` of row 3.
    pub a: f64,
    /// Offset `l2` of row 3.
    pub l2: f64,
    /// Distance `l3` from the positioning arm to the passive joints (row 6).
    pub l3: f64,
    /// Distance `l4` from the passive joints to the wrist, through the trocar (row 8).
    pub l4: f64,
}

/// The dimensions used by [`laparoscopic`]. The thesis gives no numbers for
/// them; these are our choice, plausible for a bedside surgical arm.
pub const LAPAROSCOPIC: LaparoscopicDims = LaparoscopicDims {
    a: 0.05,
    l2: 0.3,
    l3: 0.35,
    l4: 0.3,
};

/// The 10-joint laparoscopic arm of thesis section 4.4.2 (standard DH, Figure 9):
/// joint 1 prismatic (vertical, offset 0.165 m), joints 2-5 the positioning
/// arm, joints 6-7 the passive joints that keep the instrument through the
/// trocar, joints 8-10 a spherical wrist.
///
/// Source: the DH table of thesis section 4.4.2, with the offsets on theta
/// (`-pi/2` on rows 2, 8, 9, 10; `+pi/2` on row 6). The thesis gives no
/// numbers for `a, l2, l3, l4`: we chose those of [`LAPAROSCOPIC`]
/// (0.05, 0.3, 0.35, 0.3 m). The thesis lists `[-pi/2, pi/2]` for every row,
/// which we keep for the revolute joints; for the prismatic joint 1 we use
/// `[-0.2, 0.2]` m, our choice.
pub fn laparoscopic() -> Model {
    let LaparoscopicDims { a, l2, l3, l4 } = LAPAROSCOPIC;
    let (lo, hi) = (-FRAC_PI_2, FRAC_PI_2);
    let rows = vec![
        DhRow::prismatic(0.0, 0.0, 0.165, 0.0, -0.2, 0.2),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, -FRAC_PI_2, lo, hi),
        DhRow::revolute(a, -FRAC_PI_2, l2, 0.0, lo, hi),
        DhRow::revolute(0.0, 0.0, 0.0, 0.0, lo, hi),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, 0.0, lo, hi),
        DhRow::revolute(0.0, -FRAC_PI_2, l3, FRAC_PI_2, lo, hi),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, 0.0, lo, hi),
        DhRow::revolute(0.0, FRAC_PI_2, l4, -FRAC_PI_2, lo, hi),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, -FRAC_PI_2, lo, hi),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, -FRAC_PI_2, lo, hi),
    ];
    let names = [
        "d1", "theta2", "theta3", "theta4", "theta5", "theta6", "theta7", "theta8", "theta9",
        "theta10",
    ];
    built_in("laparoscopic", Convention::Standard, &rows, &names)
}
