//! `weighting`: the weighted least-norm method of Chan and Dubey, section
//! 5.3.7, eqs. (24)-(26):
//!
//! `Δθ = α W^{-1/2} (J W^{-1/2})^† e`, `W = diag(ω_i)`,
//!
//! the least-`|Δθ|_W` solution, with the direction-aware weights
//! `ω_i = 1 + |∂H/∂θ_i|` while `|∂H/∂θ_i|` grows (the joint moves toward a
//! limit) and `ω_i = 1` while it shrinks. The first iteration of a solve has
//! no previous gradient and uses `1 + |∂H/∂θ_i|`. `∂H/∂θ_i` is the printed
//! gradient of section 5.3.7,
//! `(θmax - θmin)² (2θ - θmax - θmin) / (2m (θmax - θ)² (θ - θmin)²)`
//! (Chan and Dubey's; eq. (6)'s exact derivative has `θmax - θmin` to the
//! first power). At or beyond a limit it is capped at `1e15`, which freezes
//! the joint there (the method does not push joints back).
//!
//! The trace's activation column holds `1 - 1/ω_i`: 0 for an unweighted
//! joint, near 1 for a frozen one.

use super::base::{jacobian_sigma_min, pseudoinverse_condition, Scratch, Step, StepInput, ALPHA};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::MAX_DOF;
use crate::model::Model;

/// Cap on `|∂H/∂θ_i|` at or beyond a limit.
const GRADIENT_CAP: f64 = 1e15;

/// Registry entry of `weighting`.
pub const INFO: MethodInfo = MethodInfo {
    id: "weighting",
    description: "weighted least norm (Chan and Dubey) with direction-aware joint-limit weights",
    handles_limits: true,
    iterative: true,
    section: "5.3.7, eqs. (24)-(26)",
    params: &[ALPHA],
};

/// The weighted least-norm method.
#[derive(Debug, Clone, Copy)]
pub struct Weighting {
    /// Step size `α`.
    pub alpha: f64,
}

/// Builds `weighting` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Weighting {
        alpha: p.value("alpha"),
    })
}

/// `|∂H/∂θ_i|` of section 5.3.7 for every variable (0 if unbounded).
pub fn limit_gradient_magnitudes(model: &Model, q: &[f64], out: &mut [f64]) {
    let m = model.dof() as f64;
    for ((g, v), &x) in out.iter_mut().zip(model.variables()).zip(q) {
        *g = if !v.is_bounded() {
            0.0
        } else if x <= v.lower || x >= v.upper {
            GRADIENT_CAP
        } else {
            let (l, u) = (v.lower, v.upper);
            let range = u - l;
            let d = (u - x) * (x - l);
            (range * range * (2.0 * x - u - l) / (2.0 * m * d * d))
                .abs()
                .min(GRADIENT_CAP)
        };
    }
}

impl Method for Weighting {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let n = input.dof();
        out.sigma_min = jacobian_sigma_min(input, s);
        let mut grad = [0.0; MAX_DOF];
        limit_gradient_magnitudes(input.model, input.q, &mut grad[..n]);
        let mut inv_sqrt_w = [1.0; MAX_DOF];
        for i in 0..n {
            let growing = !s.has_memory || grad[i] >= s.memory[i];
            let omega = if growing { 1.0 + grad[i] } else { 1.0 };
            inv_sqrt_w[i] = 1.0 / omega.sqrt();
            out.activation[i] = 1.0 - 1.0 / omega;
        }
        s.memory[..n].copy_from_slice(&grad[..n]);
        s.has_memory = true;
        s.task.copy_from(input.jacobian);
        for (c, &w) in inv_sqrt_w[..n].iter().enumerate() {
            s.task.scale_column(c, w);
        }
        s.pinv.apply(&s.task, input.error, &mut out.dq);
        for (d, &w) in out.dq[..n].iter_mut().zip(&inv_sqrt_w[..n]) {
            *d *= w;
        }
        out.scale(n, self.alpha);
        out.condition = pseudoinverse_condition(&s.task, &mut s.svd2, input.diagnostics);
    }
}
