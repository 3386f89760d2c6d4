//! `smooth_filter`: the thesis's smooth eigenvalue filtering, section 5.4.1:
//! `Δθ = α Ĵ^† e`, `Ĵ^† = Σ_i h(σ_i)^{-1} v_i u_i^T`,
//! `h(σ) = (σ³ + ν σ² + 2σ + 2σ0) / (σ² + ν σ + 2)` (see
//! [`crate::linalg::smooth_filter()`]). The filtered Jacobian has singular
//! values at least `σ0`, so the gains stay below `1/σ0` and the method can
//! leave an exactly singular start.
//!
//! That first step is a leap: at `q = 0` the 4R arm is stretched along `x`,
//! `σ_2 = 0` with `u_2 = x`, so `Δθ = (e_x / σ0) v_2 + ...`, 200 `e_x` (rad)
//! along whatever unit `v_2` the SVD picks in the kernel of `J`: tens of
//! radians for most goals. The answer is then found near that spot, so its
//! joint values are whole turns away from the range: of 1000 Table 1 goals
//! 100 % are solved but 0.0 % within the limits as returned, 42.8 % with
//! each angle taken modulo 2π (the thesis: 36.9 %; `pinv` 48.7 % and 56.5 %,
//! thesis 54.8 %). Summing only over `i <= rank(J)` would not leap (about
//! `pinv`'s 50 %) but would not move at all toward the horizontal goal of
//! Figure 38, which the thesis says it reaches; and the WAM's Table 3 (from
//! its singular `q = 0`: thesis 0.2 % within, ours 0.0 %; `pinv` 8.1 %
//! against our 8.0 %, 36 % modulo 2π) shows the thesis compared raw joint
//! values there. So the 4R's 36.9 % is not reproduced; `σ0` near 0.3 instead
//! of the thesis's 0.005 would give it (0.2: 27.6 %, 0.5: 58.9 %).

use super::base::{Scratch, Step, StepInput, ALPHA, NU, SIGMA0};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::smooth_filter_gains;

/// Registry entry of `smooth_filter`.
pub const INFO: MethodInfo = MethodInfo {
    id: "smooth_filter",
    description: "pseudoinverse of the smoothly filtered Jacobian (singular values lifted to at least sigma0)",
    handles_limits: false,
    iterative: true,
    section: "5.4.1",
    params: &[ALPHA, NU, SIGMA0],
};

/// The smooth-filter method.
#[derive(Debug, Clone, Copy)]
pub struct SmoothFilter {
    /// Step size `α`.
    pub alpha: f64,
    /// Shape factor `ν`.
    pub nu: f64,
    /// Floor `σ0`.
    pub sigma0: f64,
}

/// Builds `smooth_filter` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(SmoothFilter {
        alpha: p.value("alpha"),
        nu: p.value("nu"),
        sigma0: p.value("sigma0"),
    })
}

impl Method for SmoothFilter {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        let gains = smooth_filter_gains(&s.svd, self.nu, self.sigma0);
        gains.apply(&s.svd, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }
}
