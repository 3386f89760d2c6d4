//! `tp_clamping`: task priority with joint limits first, section 5.3.6,
//! eqs. (21)-(23).
//!
//! Task 1 (joint limits): `J_1 = H_m = diag(h_i)` with `h_i` the activation
//! of eq. (28) (0 mid-range, 1 at a limit; eq. (22) writes `diag(1 - h_β)`
//! with the `f_β` printed in eq. (28), which is `1 - h` inside the band, see
//! [`super::base::band_function`]) and `e_1 = -λ_jl (θ - θ_mid)`. Task 2 (the
//! goal): `J_2 = J`, `e_2 = e`. The step, eq. (23) with its evident typos
//! fixed (the pseudoinverse applies to the product `J_2 P_1` as in eq. (21),
//! and the second task's error is `e_2`):
//!
//! `Δθ = α [J_1 e_1 + (J_2 P_1)^† (e_2 - J_2 J_1 e_1)]`, `P_1 = I - J_1^† J_1`.
//!
//! `P_1` is binary (0 for every joint with `h_i > 0`), so joints entering the
//! band leave the position task abruptly: the discontinuity the thesis
//! shows in its Figure 28 and that `cont_tp_clamping` removes.

use super::base::{
    activations, jacobian_sigma_min, joint_limit_error, pseudoinverse_condition, Scratch, Step,
    StepInput, ALPHA, BETA, LAMBDA_JL,
};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::{MAX_DOF, MAX_TASK};

/// Registry entry of `tp_clamping`.
pub const INFO: MethodInfo = MethodInfo {
    id: "tp_clamping",
    description: "task priority: joint-limit task first, the goal on its (binary) kernel",
    handles_limits: true,
    iterative: true,
    section: "5.3.6, eqs. (21)-(23)",
    params: &[ALPHA, LAMBDA_JL, BETA],
};

/// Task-priority clamping.
#[derive(Debug, Clone, Copy)]
pub struct TpClamping {
    /// Step size `α`.
    pub alpha: f64,
    /// Joint-limit task gain `λ_jl`.
    pub lambda_jl: f64,
    /// Activation band `β`.
    pub beta: f64,
}

/// Builds `tp_clamping` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(TpClamping {
        alpha: p.value("alpha"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
    })
}

impl Method for TpClamping {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let (j, n, m) = (input.jacobian, input.dof(), input.jacobian.rows());
        out.sigma_min = jacobian_sigma_min(input, s);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let h = &out.activation;
        let mut dq1 = [0.0; MAX_DOF];
        joint_limit_error(input.model, input.q, self.lambda_jl, &mut dq1[..n]);
        for (d, &hi) in dq1[..n].iter_mut().zip(h) {
            *d *= hi;
        }
        // J_2 P_1: the columns of joints in the band removed.
        s.task.copy_from(j);
        for (c, &hi) in h[..n].iter().enumerate() {
            if hi > 0.0 {
                s.task.scale_column(c, 0.0);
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
