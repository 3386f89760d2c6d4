//! `smooth`: the thesis's proposal, section 5.4.2, eqs. (35)-(38):
//! continuous clamping (eq. (34)) on the smoothly filtered Jacobian `Ĵ`
//! (section 5.4.1), with the error-dependent part selectively damped as in
//! section 5.3.4.
//!
//! With `K = Ĵ^{(I-H)⊕}` (eq. (31)), eq. (35) splits the step into
//! `Δθ*1 = (I - K Ĵ) H e_1` (joint limits, independent of the goal error) and
//! `Δθ*2 = K e`. Decomposing `K = Σ_s κ_s v̂_s û_s^T` (`κ_s = σ̂_s^{-1}`):
//! `M_s = κ_s Σ_j |v̂_{j,s}| |J_j|`, `γ_s = min(1, 1/M_s) γ_max`,
//! `w_s = κ_s v̂_s (û_s^T e)`, and
//!
//! - eq. (37): `Δq_s = w_s` if `|w_s| < γ_s`, else `γ_s w_s / |w_s|`;
//! - eq. (38): `Δθ = Δθ̂` if `|Δθ̂| < γ_max`, else `γ_max Δθ̂ / |Δθ̂|`,
//!   with `Δθ̂ = Δθ*1 + Σ_s Δq_s`.
//!
//! Eqs. (37) and (38) print `1` for the undamped case; the intended values
//! are `w_s` and `Δθ̂` (as in section 5.3.4, which the text says to follow
//! "exactly"). Following section 5.3.4 the norms are max-norms (`γ` bounds
//! the change of every joint). `J_j` are the columns of the unfiltered task
//! Jacobian, the joint motions actually caused; `Ĵ` is the matrix inverted
//! and projected, so that `I - K Ĵ` is the projector of eq. (35).
//! The trace records the `γ_s`.
//!
//! `secondary` (section 7's future work, "other optimization tasks ... such a
//! manipulability optimization", in the task-priority structure): the
//! goal-independent motion of eq. (35) becomes `z = H e_1 + μ (I - H) ∇`,
//! with `∇` the manipulability gradient `∇M` of section 3.3.1
//! (`manipulability`) or `θ_mid - θ` (`joint_centring`), so that
//! `Δθ*1 = (I - K Ĵ) z` moves it in the kernel of the filtered Jacobian,
//! below the goal and the joint limits. `none` (default) is the thesis's method.
//!
//! `e_1` in eq. (35): printed `-λ_jl θ`; the default here is the centred
//! `-λ_jl (θ - θ_mid)`, and `joint_limit_error = "printed"` takes the printed
//! one ([`super::base::JOINT_LIMIT_ERROR`], as in `cont_tp_clamping`).
//!
//! On the WAM from q = 0 (Table 3: thesis 62.1 %) this solves about half the
//! goals, fewer than `cont_tp_clamping` (~78 %). On 500 goals (seed 12345,
//! 1e-4 m / 1e-3 rad, 1000 iterations, no stall rule) 50.2 % are solved; of
//! the misses, which end a median 0.12 m short with a joint inside its
//! activation band, 13 % of all goals stop at a fixed point (the step is
//! exactly balanced: the goal part along the weakest direction of `K`,
//! clamped to `γ_s = γ_max / M_s` ≈ 0.015 rad, against the undamped
//! joint-limit part `Δθ*1`), 26 % alternate between two configurations (the
//! limit part, up to `λ_jl h (θ - θ_mid)` ≈ 0.4 rad, throws a joint out of
//! its band and the goal part pulls it back; eq. (38)'s clamp cuts both to
//! `γ_max`) and 10 % wander. The thesis damps only the goal part, so none of
//! its settings removes this (200 to 300 goals): `γ_max` 0.1 / 0.2 / π/4 /
//! 1.5 / 3 gives 50 / 51 / 55 / 68 / 74 % (π/4: 54.8 % of the 500), `λ_jl`
//! 0.05 to 1 moves it by ±3 %, and `ν`, `σ0`, 2-norms in eqs. (37)-(38),
//! `Ĵ`'s columns in `M_s`, `e_1 = -λ_jl θ` (as printed) or the smooth filter
//! in every `(J H_Q)^†` of eq. (31) by under 2 %; only a narrower band helps
//! (`β` 0.05: 60.8 %, 0.02: 68 %), and it helps `cont_tp_clamping` too
//! (80 -> 87 %).
//! The thesis's ordering rests on its `cont_tp_clamping` solving 29.5 %;
//! ours solves 60 to 87 % for `β` from 0.2 to 0.02.

use super::base::{
    activations, clamp_max_abs, column_norms, decompose_operator, operator_condition,
    printed_limit_error, Scratch, Step, StepInput, BETA, JOINT_LIMIT_ERROR, LAMBDA_JL, NU, SIGMA0,
};
use super::cont_tp_clamping::limit_motion;
use super::gradient_projection::MU;
use super::sdls::selectively_damped_sum;
use super::{Method, MethodInfo, ParamSpec, Params};
use crate::kinematics::criteria::manipulability_gradient_svd;
use crate::kinematics::Workspace;
use crate::linalg::mat::{MAX_DOF, MAX_TASK};
use crate::linalg::smooth_filtered_matrix;

/// Largest joint change `γ_max` of `smooth`. The thesis gives no value for
/// its method; Buss and Kim's π/4 (the `sdls` default) makes steps wider than
/// the activation band, so joints overshoot their limits by up to 0.7 rad
/// under joint-limit forcing and the Figure 45 case converges instead of
/// stopping at a limit. 0.2 rad reproduces the behaviour the thesis reports
/// (limits respected in its Figure 43 case, stuck at a limit in Figure 45,
/// 98.8 % of Table 1's goals solved within limits against the thesis's 99.1 %);
/// see `tests/thesis_scenarios.rs`.
pub const GAMMA_MAX: ParamSpec = ParamSpec::real(
    "gamma_max",
    0.2,
    0.0,
    true,
    f64::MAX,
    "largest joint change per step γ_max (rad) (0.2: reproduces the thesis's Figures 43 and 45; π/4 is faster but overshoots limits)",
);

/// The secondary task of `smooth` in the kernel of the goal (see the module docs).
pub const SECONDARY: ParamSpec = ParamSpec::choice(
    "secondary",
    0,
    &["none", "manipulability", "joint_centring"],
    "secondary task in the kernel, below the goal and the limits: none (the thesis's method; default), manipulability (ascent of M) or joint_centring (toward θ_mid), with gain mu",
);

/// Registry entry of `smooth`.
pub const INFO: MethodInfo = MethodInfo {
    id: "smooth",
    description:
        "the thesis's proposal: continuous clamping with smooth filtering and selective damping",
    handles_limits: true,
    iterative: true,
    section: "5.4.2, eqs. (35)-(38)",
    params: &[
        GAMMA_MAX,
        LAMBDA_JL,
        BETA,
        NU,
        SIGMA0,
        JOINT_LIMIT_ERROR,
        SECONDARY,
        MU,
    ],
};

/// Continuous clamping with smooth filtering and selective damping.
#[derive(Debug, Clone, Copy)]
pub struct Smooth {
    /// Largest joint change `γ_max` (rad).
    pub gamma_max: f64,
    /// Joint-limit task gain `λ_jl`.
    pub lambda_jl: f64,
    /// Activation band `β`.
    pub beta: f64,
    /// Filter shape factor `ν`.
    pub nu: f64,
    /// Filter floor `σ0`.
    pub sigma0: f64,
    /// `e_1 = -λ_jl θ` as printed rather than `-λ_jl (θ - θ_mid)`
    /// (`joint_limit_error`).
    pub printed_limit_error: bool,
    /// The secondary task (`secondary`): `None` for the thesis's method.
    pub secondary: Option<super::gradient_projection::Secondary>,
    /// Gain `μ` of the secondary task.
    pub mu: f64,
}

/// Builds `smooth` from its parameters.
pub fn build(p: &Params) -> Box<dyn Method> {
    Box::new(Smooth {
        gamma_max: p.value("gamma_max"),
        lambda_jl: p.value("lambda_jl"),
        beta: p.value("beta"),
        nu: p.value("nu"),
        sigma0: p.value("sigma0"),
        printed_limit_error: printed_limit_error(p),
        secondary: match p.choice("secondary") {
            Some("manipulability") => Some(super::gradient_projection::Secondary::Manipulability),
            Some("joint_centring") => Some(super::gradient_projection::Secondary::JointCentring),
            _ => None,
        },
        mu: p.value("mu"),
    })
}

impl Method for Smooth {
    fn step(&self, input: &StepInput<'_>, kin: &mut Workspace, s: &mut Scratch, out: &mut Step) {
        let (n, m) = (input.dof(), input.jacobian.rows());
        s.svd.compute(input.jacobian);
        out.sigma_min = s.svd.smallest();
        smooth_filtered_matrix(&s.svd, self.nu, self.sigma0, &mut s.task);
        activations(input.model, input.q, self.beta, &mut out.activation[..n]);
        let mut free = [0.0; MAX_DOF];
        for (f, &h) in free[..n].iter_mut().zip(&out.activation[..n]) {
            *f = 1.0 - h;
        }
        s.continuous.compute(&s.task, &free[..n], &mut s.inverse);
        // Δθ*1 = H e_1 - K (Ĵ H e_1)
        let mut limit = [0.0; MAX_DOF];
        limit_motion(
            input,
            &out.activation[..n],
            self.lambda_jl,
            self.printed_limit_error,
            &mut limit[..n],
        );
        self.add_secondary(input, kin, s, &out.activation[..n], &mut limit[..n]);
        let mut jhe1 = [0.0; MAX_TASK];
        s.task.mul_vec(&limit[..n], &mut jhe1);
        let mut back = [0.0; MAX_DOF];
        s.inverse.mul_vec(&jhe1[..m], &mut back);
        for (l, &b) in limit[..n].iter_mut().zip(&back[..n]) {
            *l -= b;
        }
        // Σ_s Δq_s over the singular triplets of K.
        decompose_operator(&s.inverse, &mut s.task2, &mut s.svd2);
        let tol = s.svd2.rank_tolerance();
        let mut kappa = [0.0; MAX_TASK];
        for (k, &x) in kappa.iter_mut().zip(s.svd2.singular_values()) {
            *k = if x > tol { x } else { 0.0 };
        }
        let mut rho = [0.0; MAX_DOF];
        column_norms(input.jacobian, &mut rho);
        selectively_damped_sum(
            &s.svd2,
            &kappa[..m],
            &rho[..n],
            input.error,
            self.gamma_max,
            out,
        );
        for (d, &l) in out.dq[..n].iter_mut().zip(&limit[..n]) {
            *d += l;
        }
        clamp_max_abs(&mut out.dq[..n], self.gamma_max);
        out.condition = operator_condition(&s.svd2);
    }

    fn step_width(&self, task_dim: usize) -> usize {
        task_dim
    }
}

impl Smooth {
    /// `z += μ (I - H) ∇` for the secondary task, from the SVD of `J` in `s.svd`.
    fn add_secondary(
        &self,
        input: &StepInput<'_>,
        kin: &mut Workspace,
        s: &Scratch,
        h: &[f64],
        z: &mut [f64],
    ) {
        use super::gradient_projection::Secondary;
        let n = z.len();
        let mut g = [0.0; MAX_DOF];
        match self.secondary {
            None => return,
            Some(Secondary::Manipulability) => manipulability_gradient_svd(
                input.model,
                kin,
                input.task,
                &input.weights,
                &s.svd,
                &mut g[..n],
            ),
            Some(Secondary::JointCentring) => {
                for ((gi, v), &x) in g.iter_mut().zip(input.model.variables()).zip(input.q) {
                    *gi = if v.is_bounded() { v.middle() - x } else { 0.0 };
                }
            }
        }
        for ((zi, &gi), &hi) in z.iter_mut().zip(&g[..n]).zip(h) {
            *zi += self.mu * (1.0 - hi) * gi;
        }
    }
}
