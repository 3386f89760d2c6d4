//! `gradient_projection`: the pseudoinverse plus a secondary motion projected
//! on the kernel of `J`, section 5.3.5, eq. (20):
//! `Δθ = α J^† e + μ (I - J^† J) z`.
//!
//! The secondary `z` is either the manipulability gradient `∇M` (section
//! 3.3.1, ascent) or the joint-centring motion `-(θ - θ_mid)`. The thesis
//! writes the latter as the gradient of "`H = -λθ`" scaled by `μ`; `λ` and `μ`
//! multiply, so a single gain `μ` is kept, and each joint is pushed toward the
//! middle of its own range rather than toward 0.

use super::base::{Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::criteria::manipulability_gradient_svd;
use crate::kinematics::Workspace;
use crate::linalg::mat::{axpy, MAX_DOF, MAX_TASK};
use crate::linalg::pseudoinverse_gains;

/// The secondary objective.
pub const SECONDARY: ParamSpec = ParamSpec::choice(
    "secondary",
    0,
    &["manipulability", "joint_centring"],
    "secondary motion projected on the kernel: manipulability gradient (default) or joint centring",
);

/// Gain `μ` of the projected secondary motion.
pub const MU: ParamSpec = ParamSpec::real(
    "mu",
    0.2,
    0.0,
    false,
    f64::MAX,
    "gain μ of the projected secondary motion (thesis: 0.2)",
);

/// Registry entry of `gradient_projection`.
pub const INFO: MethodInfo = MethodInfo {
    id: "gradient_projection",
    description:
        "pseudoinverse plus a secondary gradient (manipulability or joint centring) on the kernel",
    handles_limits: false,
    iterative: true,
    section: "5.3.5, eq. (20)",
    params: &[ALPHA, MU, SECONDARY],
};

/// Which secondary motion is projected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Secondary {
    /// Ascent of the manipulability `M = Π σ_i`.
    Manipulability,
    /// Toward the middle of every joint range.
    JointCentring,
}

/// The gradient projection method.
#[derive(Debug, Clone, Copy)]
pub struct GradientProjection {
    /// Step size `α` of the primary term.
    pub alpha: f64,
    /// Gain `μ` of the secondary term.
    pub mu: f64,
    /// The secondary motion.
    pub secondary: Secondary,
}

/// Builds `gradient_projection` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    let secondary = match p.choice("secondary") {
        Some("joint_centring") => Secondary::JointCentring,
        _ => Secondary::Manipulability,
    };
    Box::new(GradientProjection {
        alpha: p.value("alpha"),
        mu: p.value("mu"),
        secondary,
    })
}

impl Method for GradientProjection {
    fn step(&self, input: &StepInput<'_>, kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let (j, n) = (input.jacobian, input.dof());
        s.svd.compute(j);
        let gains = pseudoinverse_gains(&s.svd);
        gains.apply(&s.svd, input.error, &mut out.dq);
        out.scale(n, self.alpha);
        let mut z = [0.0; MAX_DOF];
        match self.secondary {
            Secondary::Manipulability => manipulability_gradient_svd(
                input.model,
                kin,
                input.task,
                &input.weights,
                &s.svd,
                &mut z[..n],
            ),
            Secondary::JointCentring => {
                for ((zi, v), &x) in z.iter_mut().zip(input.model.variables()).zip(input.q) {
                    *zi = if v.is_bounded() { v.middle() - x } else { 0.0 };
                }
            }
        }
        // (I - J^† J) z = z - J^† (J z)
        let mut jz = [0.0; MAX_TASK];
        j.mul_vec(&z[..n], &mut jz);
        let mut back = [0.0; MAX_DOF];
        gains.apply(&s.svd, &jz[..j.rows()], &mut back);
        axpy(-1.0, &back[..n], &mut z[..n]);
        axpy(self.mu, &z[..n], &mut out.dq[..n]);
        out.sigma_min = s.svd.smallest();
        out.condition = gains.condition(&s.svd);
    }
}
