//! `clamping`: joint clamping with the continuous activation, section 5.3.8,
//! eqs. (27)-(28): `Δθ = α H (J H)^† e`, `H = diag(w_i)`.
//!
//! Inside its limits a joint has `w_i = 1 - h_i`, with `h_i` the joint-limit
//! activation of eq. (28) (0 mid-range, 1 on a limit; see
//! [`super::base::activation`]): 1 mid-range, falling smoothly over the band
//! before each limit to 0 on the limit, which is eq. (28)'s printed band
//! function `f_β` read as the weight `H_ii` of eq. (27). Beyond a limit the
//! parameter `beyond` decides:
//!
//! - `free` (default): `w_i = 1`, eq. (28) as printed ("`H_ii = 1` if
//!   `q_i > q_max` or `q_i < q_min`", thesis line 1108; only its "0
//!   otherwise" is read as 1, since a weight of 0 mid-range would block every
//!   joint from `q = 0`). A joint that jumps over its limit is not blocked.
//! - `blocked`: `w_i = 0`, the discrete rule of the thesis's reference \[17\]
//!   quoted in 5.3.8 (`H_ii = 0` beyond a limit): the joint never moves again.
//!
//! Why `free` is the default: from `q = 0` with `α = 1`, the second step of a
//! solve (the first one off the singular start) usually leaps several joints
//! over their limits; under `blocked` the rest then leap too (the thesis's
//! Theorem 4.2 argument: a weight `0 < w_i < 1` does not slow a joint) and all
//! four 4R joints end frozen, so 1000 goals of Table 1 give 31.7 % solved
//! (`free`: 92 %; the thesis: 95.0 % solved, 69.5 % within limits). The
//! thesis's 25.5 % of answers solved but outside the limits (Table 1) and
//! 28.9 % (Table 3) also need joints that are not frozen beyond a limit.
//!
//! Either way nothing pushes a joint back into its range, and a joint that
//! stops on a limit (`w_i = 0`) stays there (Figure 31); `H (J H)^†` is
//! discontinuous where some `w_i` reaches 0. The trace's activation column
//! holds the activation `h_i` (1 beyond a limit, whatever `beyond` says).

use super::base::{
    activations, jacobian_sigma_min, pseudoinverse_condition, Scratch, Step, StepInput, ALPHA, BETA,
};
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::MAX_DOF;

/// What the weight of a joint beyond its limit is.
pub const BEYOND: ParamSpec = ParamSpec::choice(
    "beyond",
    0,
    &["free", "blocked"],
    "weight of a joint beyond a limit: free (1, eq. (28) as printed; default) or blocked (0, as reference [17])",
);

/// Registry entry of `clamping`.
pub const INFO: MethodInfo = MethodInfo {
    id: "clamping",
    description: "joint clamping H (J H)^+ with the continuous weights of eq. (28)",
    handles_limits: true,
    iterative: true,
    section: "5.3.8, eqs. (27)-(28)",
    params: &[ALPHA, BETA, BEYOND],
};

/// Continuous joint clamping.
#[derive(Debug, Clone, Copy)]
pub struct Clamping {
    /// Step size `α`.
    pub alpha: f64,
    /// Activation band `β`.
    pub beta: f64,
    /// Whether a joint beyond a limit is blocked (`w = 0`) rather than free (`w = 1`).
    pub block_beyond: bool,
}

/// Builds `clamping` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Clamping {
        alpha: p.value("alpha"),
        beta: p.value("beta"),
        block_beyond: p.choice("beyond") == Some("blocked"),
    })
}

impl Clamping {
    /// The clamping weight `w_i` (a diagonal entry of `H`) of a joint with
    /// activation `h` at `q` in `[lower, upper]`.
    pub fn weight(&self, h: f64, q: f64, lower: f64, upper: f64) -> f64 {
        let beyond = q < lower || q > upper;
        if beyond && !self.block_beyond {
            1.0
        } else {
            1.0 - h
        }
    }
}

impl Method for Clamping {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let n = input.dof();
        out.sigma_min = jacobian_sigma_min(input, s);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let mut w = [0.0; MAX_DOF];
        let vars = input.model.variables();
        for (((wi, &h), &x), v) in w[..n]
            .iter_mut()
            .zip(&out.activation)
            .zip(input.q)
            .zip(vars)
        {
            *wi = self.weight(h, x, v.lower, v.upper);
        }
        s.task.copy_from(input.jacobian);
        for (c, &wi) in w[..n].iter().enumerate() {
            s.task.scale_column(c, wi);
        }
        s.pinv.apply(&s.task, input.error, &mut out.dq);
        for (d, &wi) in out.dq[..n].iter_mut().zip(&w[..n]) {
            *d *= wi;
        }
        out.scale(n, self.alpha);
        out.condition = pseudoinverse_condition(&s.task, &mut s.svd2, input.diagnostics);
    }
}
