//! `pinv`: the Jacobian pseudoinverse method, section 5.3.1:
//! `Δθ = α J^† e`, with `J^† = Σ_{σ_i > tol} σ_i^{-1} v_i u_i^T`
//! (computed as `J^T (J J^T)^{-1}` when `J` is well conditioned, see
//! [`crate::linalg::PseudoInverse`]).

use super::base::{jacobian_sigma_min, Scratch, Step, StepInput, ALPHA};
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
        s.pinv.apply(input.jacobian, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = jacobian_sigma_min(input, s);
        if input.diagnostics {
            out.condition = pseudoinverse_gains(&s.svd).condition(&s.svd);
        }
    }
}
