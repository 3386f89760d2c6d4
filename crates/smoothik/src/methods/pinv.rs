//! `pinv`: the Jacobian pseudoinverse method, section 5.3.1:
//! `Δθ = α J^† e`, with `J^† = Σ_{σ_i > tol} σ_i^{-1} v_i u_i^T`.

use super::base::{Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::pseudoinverse_gains;

/// Registry entry of `pinv`.
pub const INFO: MethodInfo = MethodInfo {
    id: "pinv",
    description: "Jacobian pseudoinverse, fixed step alpha",
    handles_limits: false,
    iterative: true,
    section: "5.3.1",
    params: &[ALPHA],
};

/// The pseudoinverse method with step `α`.
#[derive(Debug, Clone, Copy)]
pub struct Pinv {
    /// Step size `α`.
    pub alpha: f64,
}

/// Builds `pinv` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Pinv {
        alpha: p.value("alpha"),
    })
}

impl Method for Pinv {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        let gains = pseudoinverse_gains(&s.svd);
        gains.apply(&s.svd, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }
}
