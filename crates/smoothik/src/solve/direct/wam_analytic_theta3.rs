//! `wam_analytic_theta3`: the WAM's closed-form IK with `theta3` fixed at the
//! start's value and searched outward (the thesis's "Analytical theta3",
//! after its reference 11), registered as a direct method.

use super::wam_analytic;
use crate::analytic;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::methods::{MethodInfo, Params};
use crate::model::Model;
use crate::solve::{IkResult, Options};

/// Registry description of `wam_analytic_theta3`.
pub const INFO: MethodInfo = MethodInfo {
    id: "wam_analytic_theta3",
    description: "WAM closed form: theta3 fixed at the start's value, searched outward",
    handles_limits: true,
    iterative: false,
    section: "4.4.3 (after reference 11)",
    params: &[],
};

/// The direct solver of `wam_analytic_theta3`.
pub fn solve(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    params: &Params,
) -> Result<IkResult> {
    wam_analytic::solve_with(
        model,
        goal,
        q0,
        options,
        params,
        analytic::wam_analytic_theta3,
    )
}
