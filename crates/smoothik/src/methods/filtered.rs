//! `filtered`: numerical filtering, section 5.3.3, eq. (18): damping only
//! along the smallest singular direction, only inside the singular region
//! `σ_n < ε`: `Δθ = α (Σ_{i<n} σ_i^{-1} v_i u_i^T + σ_n / (σ_n² + λ²) v_n u_n^T) e`,
//! `λ² = (1 - (σ_n/ε)²) λ_max` (see [`crate::linalg::filtered`]).
//!
//! Only `σ_n` is damped. A numerically zero `σ_i`, `i < n`, gets gain 0 by
//! default (`small_sigma = "cut"`, as the pseudoinverse); the printed sum
//! `Σ_{i<n} σ_i^{-1}` inverts it (`small_sigma = "inverse"`). This is what
//! separates the thesis's WAM result (Table 3: 4.7 % solved, 0 % within limits)
//! from ours (99.9 %): the WAM at q = 0 has two zero singular values (`σ_5 =
//! σ_6 = 0` for the pose task), eq. (18) damps only the smallest, and the
//! other's gain `1/σ_5` is infinite, or about `10^16` when rounding leaves
//! `σ_5 ≈ 10^-16 σ_1` as a floating-point SVD does. On 300 WAM goals from
//! q = 0 (seed 12345, 1e-4 m / 1e-3 rad, 1000 iterations), with `σ_5` floored
//! at `10^-16 σ_1` / `10^-15 σ_1`: 1.0 % / 7.3 % solved, 0 % within limits
//! (the first step throws the joints to ~10^15 rad, where steps below the
//! rounding of `θ` are lost); `"inverse"` with our exact zeros: 0 % (non-finite
//! step). The 4R at q = 0 has a single zero singular value, which eq. (18)
//! damps: 100 % solved either way, as the thesis's Table 1. Changing `ε`
//! (0.01 to 1) or `λ_max` (1e-6 to 1) instead leaves the WAM rate at 64 % to
//! 100 %.

use super::base::{Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::Workspace;
use crate::linalg::{filtered_gains, filtered_gains_as_printed};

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

/// Gain of a numerically zero singular value other than the smallest.
pub const SMALL_SIGMA: ParamSpec = ParamSpec::choice(
    "small_sigma",
    0,
    &["cut", "inverse"],
    "gain of a numerically zero σ_i other than the smallest: cut (0, as the pseudoinverse; default) or inverse (1/σ_i, eq. (18)'s step as printed: infinite at the WAM's q = 0)",
);

/// Registry entry of `filtered`.
pub const INFO: MethodInfo = MethodInfo {
    id: "filtered",
    description: "numerical filtering: variable damping along the smallest singular direction",
    handles_limits: false,
    iterative: true,
    section: "5.3.3, eq. (18)",
    params: &[ALPHA, EPSILON, LAMBDA_MAX, SMALL_SIGMA],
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
    /// Invert numerically zero singular values other than the smallest
    /// (`small_sigma = "inverse"`).
    pub invert_small: bool,
}

/// Builds `filtered` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Filtered {
        alpha: p.value("alpha"),
        epsilon: p.value("epsilon"),
        lambda_max: p.value("lambda_max"),
        invert_small: p.choice("small_sigma") == Some("inverse"),
    })
}

impl Method for Filtered {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        s.svd.compute(input.jacobian);
        let gains = if self.invert_small {
            filtered_gains_as_printed(&s.svd, self.epsilon, self.lambda_max)
        } else {
            filtered_gains(&s.svd, self.epsilon, self.lambda_max)
        };
        gains.apply(&s.svd, input.error, &mut out.dq);
        out.scale(input.dof(), self.alpha);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }
}
