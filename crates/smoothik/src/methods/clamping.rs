//! `clamping`: joint clamping with the continuous activation, section 5.3.8,
//! eqs. (27)-(28): `Δθ = α H (J H)^† e`, `H = diag(1 - h_i)`, with `h_i` the
//! joint-limit activation of eq. (28) (0 mid-range, 1 at or beyond a limit;
//! see [`super::base::activation`]), so a joint slows down smoothly over
//! the band before its limit and stops there.
//!
//! As the thesis shows (Figure 31), a joint that reaches its limit stays
//! blocked: nothing pushes it back, and `H (J H)^†` is discontinuous at
//! `1 - h_i = 0`.

use super::base::{
    activations, jacobian_sigma_min, pseudoinverse_condition, Scratch, Step, StepInput, ALPHA, BETA,
};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;

/// Registry entry of `clamping`.
pub const INFO: MethodInfo = MethodInfo {
    id: "clamping",
    description: "joint clamping H (J H)^+ with the continuous activation of eq. (28)",
    handles_limits: true,
    iterative: true,
    section: "5.3.8, eqs. (27)-(28)",
    params: &[ALPHA, BETA],
};

/// Continuous joint clamping.
#[derive(Debug, Clone, Copy)]
pub struct Clamping {
    /// Step size `α`.
    pub alpha: f64,
    /// Activation band `β`.
    pub beta: f64,
}

/// Builds `clamping` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Clamping {
        alpha: p.value("alpha"),
        beta: p.value("beta"),
    })
}

impl Method for Clamping {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let n = input.dof();
        out.sigma_min = jacobian_sigma_min(input, s);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        s.task.copy_from(input.jacobian);
        for (c, &h) in out.activation[..n].iter().enumerate() {
            s.task.scale_column(c, 1.0 - h);
        }
        s.pinv.apply(&s.task, input.error, &mut out.dq);
        for (d, &h) in out.dq[..n].iter_mut().zip(&out.activation[..n]) {
            *d *= 1.0 - h;
        }
        out.scale(n, self.alpha);
        out.condition = pseudoinverse_condition(&s.task, &mut s.svd2, input.diagnostics);
    }
}
