//! `tp_clamping`: task priority with joint limits first, section 5.3.6,
//! eqs. (21)-(23).
//!
//! Task 1 (joint limits): `J_1 = H_m = diag(h_i)` with `h_i` the activation
//! of eq. (28) (0 mid-range, 1 at a limit; eq. (22) writes `diag(1 - h_β)`
//! with the `f_β` printed in eq. (28), which is `1 - h` inside the band, see
//! [`super::base::band_function`]) and `e_1 = -λ_jl (θ - θ_mid)`
//! (`joint_limit_error = "printed"`: `-λ_jl θ` as the thesis writes it,
//! [`super::base::JOINT_LIMIT_ERROR`]). Task 2 (the
//! goal): `J_2 = J`, `e_2 = e`. The step is eq. (21) for two tasks
//! (eq. (23) with its evident typos fixed: the pseudoinverse applies to the
//! product `J_2 P_1`, and the second task's error is `e_2`):
//!
//! `Δθ = α [Δθ_1 + (J_2 P_1)^† (e_2 - J_2 Δθ_1)]`, `P_1 = I - J_1^† J_1`,
//!
//! with the first task's step chosen by `limit_step`:
//!
//! - `pinv` (default): `Δθ_1 = J_1^† e_1`, eq. (21) (thesis line 974,
//!   "`Δθ_1 = J_1^⋆ e_1`, ⋆ commonly pseudoinverse"): `e_1,i / h_i` for every
//!   joint in the band. A joint that has just entered the band (tiny `h_i`)
//!   gets a huge push, leaves its range and is then pulled back by
//!   `-λ_jl (θ - θ_mid)` per step: the chaotic, many-step solves of the
//!   thesis's Table 1 (mean time of the solved cases 21 times the
//!   pseudoinverse's). From `q = 0`, 1000 Table 1 goals (1000 iterations, no
//!   stall rule, as the thesis): 90.9 % solved, all within limits (thesis
//!   93.7 % solved, 89.1 % within); from random starts 91.5 % (thesis, its
//!   Table 2 read one row up: 94.7 %, 90.8 % within). With the default stall
//!   rule (200 iterations without progress) 83.2 % from `q = 0`.
//! - `scaled`: `Δθ_1 = J_1 e_1 = h_i e_1,i`, eq. (23) as printed. Smooth, but
//!   it stalls where the limit task and the goal balance: 75.5 % of the same
//!   goals from `q = 0`, 52.3 % from random starts.
//!
//! `J_1^†` and `P_1` use the pseudoinverse's rank tolerance (`n ε max_i h_i`),
//! so `P_1` is binary (0 for every joint in the band): joints entering the
//! band leave the position task abruptly, the discontinuity the thesis shows
//! in its Figure 28 and that `cont_tp_clamping` removes.

use super::base::{
    activations, jacobian_sigma_min, joint_limit_error, printed_limit_error,
    pseudoinverse_condition, Scratch, Step, StepInput, ALPHA, BETA, JOINT_LIMIT_ERROR, LAMBDA_JL,
};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::{MAX_DOF, MAX_TASK};

/// Registry entry of `tp_clamping`.
pub const INFO: MethodInfo = MethodInfo {
    id: "tp_clamping",
    description: "task priority: joint-limit task first, the goal on its (binary) kernel",
    handles_limits: true,
    iterative: true,
    section: "5.3.6, eqs. (21)-(23)",
    params: &[ALPHA, LAMBDA_JL, BETA, LIMIT_STEP, JOINT_LIMIT_ERROR],
};

/// How the joint-limit task's step `Δθ_1` is computed.
pub const LIMIT_STEP: ParamSpec = ParamSpec::choice(
    "limit_step",
    0,
    &["pinv", "scaled"],
    "joint-limit task step: pinv (J1^+ e1, eq. (21); default) or scaled (J1 e1, eq. (23) as printed)",
);

/// Task-priority clamping.
#[derive(Debug, Clone, Copy)]
pub struct TpClamping {
    /// Step size `α`.
    pub alpha: f64,
    /// Joint-limit task gain `λ_jl`.
    pub lambda_jl: f64,
    /// Activation band `β`.
    pub beta: f64,
    /// `Δθ_1 = J_1^† e_1` (eq. (21)) rather than `J_1 e_1` (eq. (23)).
    pub pinv_limit_step: bool,
    /// `e_1 = -λ_jl θ` as printed rather than `-λ_jl (θ - θ_mid)`
    /// (`joint_limit_error`).
    pub printed_limit_error: bool,
}

/// Builds `tp_clamping` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(TpClamping {
        alpha: p.value("alpha"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
        pinv_limit_step: p.choice("limit_step") != Some("scaled"),
        printed_limit_error: printed_limit_error(p),
    })
}

impl Method for TpClamping {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let (j, n, m) = (input.jacobian, input.dof(), input.jacobian.rows());
        out.sigma_min = jacobian_sigma_min(input, s);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let h = &out.activation;
        let mut dq1 = [0.0; MAX_DOF];
        joint_limit_error(
            input.model,
            input.q,
            self.lambda_jl,
            self.printed_limit_error,
            &mut dq1[..n],
        );
        // J_1^† (or J_1) e_1, and J_2 P_1: the columns of joints in the band removed.
        let tol = n as f64 * f64::EPSILON * h[..n].iter().fold(0.0, |a: f64, &b| a.max(b));
        s.task.copy_from(j);
        for (c, (d, &hi)) in dq1[..n].iter_mut().zip(h).enumerate() {
            if hi > tol {
                *d = if self.pinv_limit_step {
                    *d / hi
                } else {
                    *d * hi
                };
                s.task.scale_column(c, 0.0);
            } else {
                *d = 0.0;
            }
        }
        let mut residual = [0.0; MAX_TASK];
        j.mul_vec(&dq1[..n], &mut residual);
        for (r, &e) in residual[..m].iter_mut().zip(input.error) {
            *r = e - *r;
        }
        s.pinv.apply(&s.task, &residual[..m], &mut out.dq);
        for (d, &d1) in out.dq[..n].iter_mut().zip(&dq1[..n]) {
            *d += d1;
        }
        out.scale(n, self.alpha);
        out.condition = pseudoinverse_condition(&s.task, &mut s.svd2, input.diagnostics);
    }
}
