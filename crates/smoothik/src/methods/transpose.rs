//! `transpose`: the Jacobian transpose method, section 5.3.2, with the step
//! of eq. (17): `Δθ = α J^T e`, `α = <J J^T e, e> / <J J^T e, J J^T e>`
//! (the step that makes the linearised task motion `α J J^T e` the
//! projection of `e` on `J J^T e`). `α = 0` when `J J^T e = 0`.

use super::base::{Scratch, Step, StepInput};
use super::{Method, MethodInfo, Params};
use crate::kinematics::Workspace;
use crate::linalg::mat::{dot, MAX_DOF, MAX_TASK};
use crate::linalg::pseudoinverse_gains;

/// Registry entry of `transpose`.
pub const INFO: MethodInfo = MethodInfo {
    id: "transpose",
    description: "Jacobian transpose with the adaptive step of eq. (17)",
    handles_limits: false,
    iterative: true,
    section: "5.3.2, eq. (17)",
    params: &[],
};

/// The Jacobian transpose method (no parameters: the step is eq. (17)).
#[derive(Debug, Clone, Copy)]
pub struct Transpose;

/// Builds `transpose`.
pub fn build(_: &Params) -> Box<dyn Method> {
    Box::new(Transpose)
}

impl Method for Transpose {
    fn step(&self, input: &StepInput<'_>, _kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let (j, e, n) = (input.jacobian, input.error, input.dof());
        let m = j.rows();
        let mut jte = [0.0; MAX_DOF];
        j.tr_mul_vec(e, &mut jte);
        let mut jjte = [0.0; MAX_TASK];
        j.mul_vec(&jte[..n], &mut jjte);
        let denom = dot(&jjte[..m], &jjte[..m]);
        let alpha = if denom > 0.0 {
            dot(&jjte[..m], &e[..m]) / denom
        } else {
            0.0
        };
        out.dq[..n].copy_from_slice(&jte[..n]);
        out.scale(n, alpha);
        if input.diagnostics {
            s.svd.compute(j);
            // J^T has the singular values of J: its condition number is σ_1 / σ_r.
            let g = pseudoinverse_gains(&s.svd);
            out.sigma_min = s.svd.smallest();
            out.condition = g.condition(&s.svd);
        }
    }
}
