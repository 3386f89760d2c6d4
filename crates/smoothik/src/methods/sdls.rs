//! `sdls`: selectively damped least squares (Buss and Kim), section 5.3.4.
//!
//! With `J = Σ σ_i u_i v_i^T` and the column norms `|J_j|`, for every
//! `σ_i ≠ 0`: `M_i = σ_i^{-1} Σ_j |v_{j,i}| |J_j|` (eq. (19)),
//! `γ_i = min(1, 1/M_i) γ_max`, `w_i = σ_i^{-1} v_i (u_i^T e)`, clamped to
//! `|w_i|_∞ <= γ_i`; then `Δθ̂ = Σ w_i`, clamped to `|Δθ̂|_∞ <= γ_max`.
//! The trace records the `γ_i` (0 for a zero singular value).

use super::base::{clamp_max_abs, column_norms, motion_bound, Scratch, Step, StepInput, GAMMA_MAX};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::{axpy, dot, MAX_DOF};
use crate::linalg::{pseudoinverse_gains, Svd};

/// Registry entry of `sdls`.
pub const INFO: MethodInfo = MethodInfo {
    id: "sdls",
    description:
        "selectively damped least squares (Buss and Kim): per-direction bound on the joint change",
    handles_limits: false,
    iterative: true,
    section: "5.3.4, eq. (19)",
    params: &[GAMMA_MAX],
};

/// Selectively damped least squares with largest joint change `γ_max`.
#[derive(Debug, Clone, Copy)]
pub struct Sdls {
    /// Largest joint change `γ_max` \[rad\].
    pub gamma_max: f64,
}

/// Builds `sdls` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Sdls {
        gamma_max: p.value("gamma_max"),
    })
}

impl Method for Sdls {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        let mut rho = [0.0; MAX_DOF];
        column_norms(input.jacobian, &mut rho);
        let n = input.dof();
        let gains = pseudoinverse_gains(&s.svd);
        selectively_damped_sum(
            &s.svd,
            gains.as_slice(),
            &rho[..n],
            input.error,
            self.gamma_max,
            out,
        );
        clamp_max_abs(&mut out.dq[..n], self.gamma_max);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }

    fn step_width(&self, task_dim: usize) -> usize {
        task_dim
    }
}

/// `out.dq = Σ_i w_i`, each `w_i = g_i v_i (u_i^T e)` clamped to
/// `|w_i|_∞ <= γ_i = min(1, 1/M_i) γ_max` with `M_i = g_i Σ_j |v_{j,i}| ρ_j`;
/// `g_i` are the gains of the inverse operator on `svd`'s triplets (`1/σ_i`
/// for sdls). Records the `γ_i` in `out.gains`. Shared with `smooth`.
pub fn selectively_damped_sum(
    svd: &Svd,
    g: &[f64],
    rho: &[f64],
    e: &[f64],
    gamma_max: f64,
    out: &mut Step,
) {
    let n = rho.len();
    out.dq[..n].fill(0.0);
    for (i, &gi) in g.iter().enumerate() {
        if gi == 0.0 {
            out.gains[i] = 0.0;
            continue;
        }
        let v = svd.v(i);
        let bound = motion_bound(gi, v, rho);
        let gamma = if bound > 1.0 {
            gamma_max / bound
        } else {
            gamma_max
        };
        let mut w = [0.0; MAX_DOF];
        axpy(gi * dot(svd.u(i), e), v, &mut w[..n]);
        clamp_max_abs(&mut w[..n], gamma);
        axpy(1.0, &w[..n], &mut out.dq[..n]);
        out.gains[i] = gamma;
    }
    out.n_gains = g.len();
}
