//! `smooth_filter`: the thesis's smooth eigenvalue filtering, section 5.4.1:
//! `Δθ = α Ĵ^† e`, `Ĵ^† = Σ_i h(σ_i)^{-1} v_i u_i^T`,
//! `h(σ) = (σ³ + ν σ² + 2σ + 2σ0) / (σ² + ν σ + 2)` (see
//! [`crate::linalg::smooth_filter()`]). The filtered Jacobian has singular
//! values at least `σ0`, so the gains stay below `1/σ0` and the method can
//! leave an exactly singular start.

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
