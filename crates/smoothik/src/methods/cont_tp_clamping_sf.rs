//! `cont_tp_clamping_sf`: [`super::cont_tp_clamping`] on the smoothly
//! filtered Jacobian `Ĵ = Σ h_{ν,σ0}(σ_i) u_i v_i^T` of section 5.4.1:
//! `Δθ = α [H e_1 + Ĵ^{(I-H)⊕} (e - Ĵ H e_1)]`. The filter keeps every
//! singular value of `Ĵ` at least `σ0`, so the continuous inverse stays
//! bounded at singularities (the thesis's Figure 41 and Table 1).
//! `joint_limit_error` chooses `e_1` as in `cont_tp_clamping` (centred by
//! default, or `-λ_jl θ` as printed at eq. (34)).

use super::base::{
    printed_limit_error, Scratch, Step, StepInput, ALPHA, BETA, JOINT_LIMIT_ERROR, LAMBDA_JL, NU,
    SIGMA0,
};
use super::cont_tp_clamping::{ContTpClamping, Inverted};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::smooth_filtered_matrix;

/// Registry entry of `cont_tp_clamping_sf`.
pub const INFO: MethodInfo = MethodInfo {
    id: "cont_tp_clamping_sf",
    description: "cont_tp_clamping on the smoothly filtered Jacobian",
    handles_limits: true,
    iterative: true,
    section: "5.4.1 + 5.3.9, eq. (34)",
    params: &[ALPHA, LAMBDA_JL, BETA, NU, SIGMA0, JOINT_LIMIT_ERROR],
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
    /// `e_1 = -λ_jl θ` as printed rather than `-λ_jl (θ - θ_mid)`
    /// (`joint_limit_error`).
    pub printed_limit_error: bool,
}

/// Builds `cont_tp_clamping_sf` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(ContTpClampingSf {
        alpha: p.value("alpha"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
        nu: p.value("nu"),
        sigma0: p.value("sigma0"),
        printed_limit_error: printed_limit_error(p),
    })
}

impl Method for ContTpClampingSf {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        out.sigma_min = s.svd.smallest();
        smooth_filtered_matrix(&s.svd, self.nu, self.sigma0, &mut s.task);
        let clamping = ContTpClamping {
            alpha: self.alpha,
            lambda_jl: self.lambda_jl,
            beta: self.beta,
            printed_limit_error: self.printed_limit_error,
        };
        clamping.step_on(input, Inverted::Filtered, s, out);
    }
}
