//! `cont_tp_clamping`: task priority with the continuous inverse of Mansard
//! et al., section 5.3.9, eqs. (29)-(34). With `J_1 = I`, `e_1 = -λ_jl (θ - θ_mid)`
//! and the joint-limit activation `H = diag(h_i)` of eq. (28),
//! `Δθ_1 = I^{H⊕} e_1 = H e_1` and eq. (34) becomes
//!
//! `Δθ = α [H e_1 + J^{(I-H)⊕} (e - J H e_1)]`,
//!
//! where `J^{(I-H)⊕}` is the continuous inverse of eq. (31) with joint
//! activation `1 - h_i` (a joint in the middle of its range is fully
//! available to the goal, one at its limit not at all). The operator is
//! continuous in `H`, so joints enter and leave the limit task smoothly.
//! `α` multiplies the whole step (the thesis runs it with `α = 1`).
//!
//! `e_1` at eq. (34): the thesis writes `e_1 = -λ_jl θ` (thesis line 1274),
//! the middle of a range centred on zero. `joint_limit_error` chooses:
//! `centred` (default) `e_1 = -λ_jl (θ - θ_mid)`, toward the middle of each
//! joint's own range; `printed` `e_1 = -λ_jl θ`, toward `θ = 0`
//! ([`super::base::JOINT_LIMIT_ERROR`]). They differ only on off-centre
//! ranges (the WAM's joints 4 and 5), where `printed` pushes a joint in its
//! band toward 0 rather than away from the nearer limit.
//!
//! The thesis prints `H` as "the same matrix as defined in (22)", i.e.
//! `diag(1 - h_i)`; read so, a joint in mid-range would be closed to the goal
//! (`J^{0⊕} = 0`) and nothing would converge, so `H` is the activation of
//! eq. (28) (Mansard et al.), which gives Δθ_1 = 0 away from the limits as the
//! text of section 5.3.6 says.
//!
//! WAM, Table 3 (ours ~78 % within limits, thesis 29.5 %): the gap comes
//! from `β` and `λ_jl`, which section 6 does not state, not from the
//! operator. From `q = 0` on 200 pose goals (1e-4 (m), 1e-3 (rad), 1000
//! iterations, no stall window): defaults (`β = 0.1`, `λ_jl = 0.5`) 83.5 %;
//! `β = 0.2` (Figure 29) 61.5 %; `λ_jl = 0.1` (the low end of the thesis's
//! 0.1 to 0.5) 50.0 %; both 24.5 % (`cont_tp_clamping_sf` 25.5 %, thesis 29.9 %);
//! both with the printed `f_β` and `e_1 = -λ_jl θ` 30.5 %. The literal
//! readings alone cost ~10 points each (printed `f_β` 72.5 %, `e_1 = -λ_jl θ`
//! 73.5 %). The 4R (1000 goals) falls to 90.8 % with `β = 0.2, λ_jl = 0.1`
//! (thesis 98.7 %), so the defaults keep fitting Table 1.

use super::base::{
    activations, decompose_operator, jacobian_sigma_min, joint_limit_error, operator_condition,
    printed_limit_error, Scratch, Step, StepInput, ALPHA, BETA, JOINT_LIMIT_ERROR, LAMBDA_JL,
};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::{MAX_DOF, MAX_TASK};
use crate::linalg::{ContinuousInverse, InverseMatrix, TaskMatrix};

/// Registry entry of `cont_tp_clamping`.
pub const INFO: MethodInfo = MethodInfo {
    id: "cont_tp_clamping",
    description:
        "task priority with the continuous inverse: joint limits first, continuously activated",
    handles_limits: true,
    iterative: true,
    section: "5.3.9, eqs. (29)-(34)",
    params: &[ALPHA, LAMBDA_JL, BETA, JOINT_LIMIT_ERROR],
};

/// Continuous task-priority clamping.
#[derive(Debug, Clone, Copy)]
pub struct ContTpClamping {
    /// Step size `α`.
    pub alpha: f64,
    /// Joint-limit task gain `λ_jl`.
    pub lambda_jl: f64,
    /// Activation band `β`.
    pub beta: f64,
    /// `e_1 = -λ_jl θ` as printed rather than `-λ_jl (θ - θ_mid)`
    /// (`joint_limit_error`).
    pub printed_limit_error: bool,
}

/// Builds `cont_tp_clamping` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(ContTpClamping {
        alpha: p.value("alpha"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
        printed_limit_error: printed_limit_error(p),
    })
}

impl Method for ContTpClamping {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        out.sigma_min = jacobian_sigma_min(input, s);
        self.step_on(input, Inverted::Jacobian, s, out);
    }
}

/// The matrix whose continuous inverse eq. (34) takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inverted {
    /// The task Jacobian `J` of the input.
    Jacobian,
    /// The filtered `Ĵ`, already written to the scratch's `task` matrix
    /// (`cont_tp_clamping_sf`).
    Filtered,
}

impl ContTpClamping {
    /// Eq. (34) with `J` or `Ĵ` (`inverted`): activations, `H e_1`, the
    /// continuous-inverse step scaled by `α`, and the operator's condition
    /// when diagnostics are on; `out.sigma_min` is the caller's.
    pub(crate) fn step_on(
        &self,
        input: &StepInput<'_>,
        inverted: Inverted,
        s: &mut Scratch,
        out: &mut Step,
    ) {
        let n = input.dof();
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let mut he1 = [0.0; MAX_DOF];
        limit_motion(
            input,
            &out.activation[..n],
            self.lambda_jl,
            self.printed_limit_error,
            &mut he1[..n],
        );
        let j = match inverted {
            Inverted::Jacobian => input.jacobian,
            Inverted::Filtered => &s.task,
        };
        continuous_priority_step(
            j,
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

/// `out = H e_1`: the joint-limit task's motion, `h_i (-λ_jl (θ_i - θ_mid))`,
/// or `h_i (-λ_jl θ_i)` with `printed` (eq. (34) as printed; see
/// [`joint_limit_error`]). Shared with `cont_tp_clamping_sf` and `smooth`.
pub fn limit_motion(
    input: &StepInput<'_>,
    h: &[f64],
    lambda_jl: f64,
    printed: bool,
    out: &mut [f64],
) {
    joint_limit_error(input.model, input.q, lambda_jl, printed, out);
    for (o, &hi) in out.iter_mut().zip(h) {
        *o *= hi;
    }
}

/// `dq = H e_1 + K (e - J H e_1)` with `K = J^{(I-H)⊕}` written to `k`
/// (eq. (34)); `j` is the Jacobian used (`J`, or the filtered `Ĵ`), `h` the
/// activations, `he1 = H e_1`. Shared with `cont_tp_clamping_sf`.
pub fn continuous_priority_step(
    j: &TaskMatrix,
    e: &[f64],
    h: &[f64],
    he1: &[f64],
    continuous: &mut ContinuousInverse,
    k: &mut InverseMatrix,
    dq: &mut [f64],
) {
    let (m, n) = (j.rows(), j.cols());
    let mut free = [0.0; MAX_DOF];
    for (f, &hi) in free[..n].iter_mut().zip(h) {
        *f = 1.0 - hi;
    }
    continuous.compute(j, &free[..n], k);
    let mut residual = [0.0; MAX_TASK];
    j.mul_vec(he1, &mut residual);
    for (r, &ei) in residual[..m].iter_mut().zip(e) {
        *r = ei - *r;
    }
    k.mul_vec(&residual[..m], dq);
    for (d, &x) in dq[..n].iter_mut().zip(he1) {
        *d += x;
    }
}
