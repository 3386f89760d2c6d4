//! `cont_tp_clamping_sf`: [`super::cont_tp_clamping`] on the smoothly
//! filtered Jacobian `Ĵ = Σ h_{ν,σ0}(σ_i) u_i v_i^T` of section 5.4.1:
//! `Δθ = α [H e_1 + Ĵ^{(I-H)⊕} (e - Ĵ H e_1)]`. The filter keeps every
//! singular value of `Ĵ` at least `σ0`, so the continuous inverse stays
//! bounded at singularities (the thesis's Figure 41 and Table 1).

use super::base::{
    activations, decompose_operator, operator_condition, Scratch, Step, StepInput, ALPHA, BETA,
    LAMBDA_JL, NU, SIGMA0,
};
use super::cont_tp_clamping::{continuous_priority_step, limit_motion};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::MAX_DOF;
use crate::linalg::smooth_filtered_matrix;

/// Registry entry of `cont_tp_clamping_sf`.
pub const INFO: MethodInfo = MethodInfo {
    id: "cont_tp_clamping_sf",
    description: "cont_tp_clamping on the smoothly filtered Jacobian",
    handles_limits: true,
    iterative: true,
    section: "5.4.1 + 5.3.9, eq. (34)",
    params: &[ALPHA, LAMBDA_JL, BETA, NU, SIGMA0],
};

/// Continuous task-priority clamping on the filtered Jacobian.
#[derive(Debug, Clone, Copy)]
pub struct ContTpClampingSf {
    /// Step size `α`.
    pub alpha: f64,
    /// Joint-limit task gain `λ_jl`.
    pub lambda_jl: f64,
    /// Activation band `β`.
    pub beta: f64,
    /// Filter shape factor `ν`.
    pub nu: f64,
    /// Filter floor `σ0`.
    pub sigma0: f64,
}

/// Builds `cont_tp_clamping_sf` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(ContTpClampingSf {
        alpha: p.value("alpha"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
        nu: p.value("nu"),
        sigma0: p.value("sigma0"),
    })
}

impl Method for ContTpClampingSf {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let n = input.dof();
        s.svd.compute(input.jacobian);
        out.sigma_min = s.svd.smallest();
        smooth_filtered_matrix(&s.svd, self.nu, self.sigma0, &mut s.task);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let mut he1 = [0.0; MAX_DOF];
        limit_motion(input, &out.activation[..n], self.lambda_jl, &mut he1[..n]);
        continuous_priority_step(
            &s.task,
            input.error,
            &out.activation[..n],
            &he1[..n],
            &mut s.continuous,
            &mut s.inverse,
            &mut out.dq,
        );
        out.scale(n, self.alpha);
        if input.diagnostics {
            decompose_operator(&s.inverse, &mut s.task2, &mut s.svd2);
            out.condition = operator_condition(&s.svd2);
        }
    }
}
