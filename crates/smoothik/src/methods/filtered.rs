//! `filtered`: numerical filtering, section 5.3.3, eq. (18): damping only
//! along the smallest singular direction, only inside the singular region
//! `σ_n < ε`: `Δθ = α (Σ_{i<n} σ_i^{-1} v_i u_i^T + σ_n / (σ_n² + λ²) v_n u_n^T) e`,
//! `λ² = (1 - (σ_n/ε)²) λ_max` (see [`crate::linalg::filtered`]).

use super::base::{Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::Workspace;
use crate::linalg::filtered_gains;

/// Width `ε` of the singular region.
pub const EPSILON: ParamSpec = ParamSpec::real(
    "epsilon",
    0.1,
    0.0,
    true,
    f64::MAX,
    "width ε of the singular region σ_n < ε where damping acts (not given by the thesis; our choice)",
);

/// Largest damping `λ_max` (bounds `λ²`, as eq. (18) is printed).
pub const LAMBDA_MAX: ParamSpec = ParamSpec::real(
    "lambda_max",
    1e-3,
    0.0,
    false,
    f64::MAX,
    "largest damping λ_max of eq. (18), the value of λ² at σ_n = 0 (thesis 5.4.1: 5 λ = 1e-3)",
);

/// Registry entry of `filtered`.
pub const INFO: MethodInfo = MethodInfo {
    id: "filtered",
    description: "numerical filtering: variable damping along the smallest singular direction",
    handles_limits: false,
    iterative: true,
    section: "5.3.3, eq. (18)",
    params: &[ALPHA, EPSILON, LAMBDA_MAX],
};

/// The filtered pseudoinverse method.
#[derive(Debug, Clone, Copy)]
pub struct Filtered {
    /// Step size `α`.
    pub alpha: f64,
    /// Singular region width `ε`.
    pub epsilon: f64,
    /// Largest damping `λ_max`.
    pub lambda_max: f64,
}

/// Builds `filtered` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Filtered {
        alpha: p.value("alpha"),
        epsilon: p.value("epsilon"),
        lambda_max: p.value("lambda_max"),
    })
}

impl Method for Filtered {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        let gains = filtered_gains(&s.svd, self.epsilon, self.lambda_max);
        gains.apply(&s.svd, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }
}
