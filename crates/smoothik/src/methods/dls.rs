//! `dls`: damped least squares, section 5.3.3:
//! `Δθ = α J^T (J J^T + λ² I)^{-1} e = α Σ_i σ_i / (σ_i² + λ²) v_i u_i^T e`.
//! The thesis writes `J (J J^T + λ² I)^{-1}`; the transpose is intended (see
//! [`crate::linalg::damped`]). Computed by Cholesky of `J J^T + λ² I` when
//! well conditioned ([`crate::linalg::PseudoInverse::apply_damped`]).

use super::base::{jacobian_sigma_min, Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::Workspace;
use crate::linalg::damped_gains;

/// The damping factor `λ`.
pub const LAMBDA: ParamSpec = ParamSpec::real(
    "lambda",
    2e-4,
    0.0,
    false,
    f64::MAX,
    "damping factor λ (thesis section 5.4.1: 2e-4; larger values trade accuracy for robustness)",
);

/// Registry entry of `dls`.
pub const INFO: MethodInfo = MethodInfo {
    id: "dls",
    description: "damped least squares (damped pseudoinverse), damping lambda",
    handles_limits: false,
    iterative: true,
    section: "5.3.3",
    params: &[ALPHA, LAMBDA],
};

/// Damped least squares with step `α` and damping `λ`.
#[derive(Debug, Clone, Copy)]
pub struct Dls {
    /// Step size `α`.
    pub alpha: f64,
    /// Damping factor `λ`.
    pub lambda: f64,
}

/// Builds `dls` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Dls {
        alpha: p.value("alpha"),
        lambda: p.value("lambda"),
    })
}

impl Method for Dls {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.pinv
            .apply_damped(input.jacobian, self.lambda, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = jacobian_sigma_min(input, s);
        if input.diagnostics {
            out.condition = damped_gains(&s.svd, self.lambda).condition(&s.svd);
        }
    }
}
