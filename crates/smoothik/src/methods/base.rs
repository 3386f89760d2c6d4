//! The pieces every method shares: what a step receives ([`StepInput`]), what
//! it returns ([`Step`]), its scratch space ([`Scratch`]), the continuous
//! joint-limit activation of eq. (28), the joint-limit task of section 5.3.6
//! and the selective-damping clamp of section 5.3.4.

use crate::kinematics::{TaskSpace, TaskWeights};
use crate::linalg::{
    mat::norm_inf, pseudoinverse_gains, ContinuousInverse, InverseMatrix, PseudoInverse, Svd,
    TaskMatrix, MAX_DOF, MAX_TASK,
};
use crate::model::Model;

use super::params::{ParamSpec, Params};

/// Everything a method may use to compute one step, at the current `q`.
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    /// The robot (limits, and the Jacobian derivative for manipulability).
    pub model: &'a Model,
    /// Task space of the goal.
    pub task: TaskSpace,
    /// Weights the error and Jacobian rows carry.
    pub weights: TaskWeights,
    /// Current configuration (`n` = dof entries) [rad or m].
    pub q: &'a [f64],
    /// Weighted task error `e` (`m` entries, eqs. (2)-(3)).
    pub error: &'a [f64],
    /// Weighted task Jacobian `J` (`m x n`).
    pub jacobian: &'a TaskMatrix,
    /// Whether the caller records a trace: methods then also compute
    /// diagnostics that cost extra (e.g. the condition number of a
    /// continuous inverse, which needs one more SVD).
    pub diagnostics: bool,
}

impl StepInput<'_> {
    /// Number of variables `n`.
    pub fn dof(&self) -> usize {
        self.q.len()
    }
}

/// One step: the joint change and what the trace records about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Joint change `Δθ` (first `n` entries) [rad or m].
    pub dq: [f64; MAX_DOF],
    /// The step: `[α]` for step-size methods, the `γ_s` (one per task
    /// direction) for selectively damped ones.
    pub gains: [f64; MAX_TASK],
    /// Number of valid entries in `gains`.
    pub n_gains: usize,
    /// Smallest singular value of the task Jacobian `J`.
    pub sigma_min: f64,
    /// Condition number of the inverse operator applied to the error.
    pub condition: f64,
    /// Joint-limit activation `h_i` of eq. (28) (0 mid-range, 1 at a limit),
    /// for methods that handle limits; zeros otherwise.
    pub activation: [f64; MAX_DOF],
}

impl Default for Step {
    fn default() -> Self {
        Step {
            dq: [0.0; MAX_DOF],
            gains: [0.0; MAX_TASK],
            n_gains: 0,
            sigma_min: f64::NAN,
            condition: f64::NAN,
            activation: [0.0; MAX_DOF],
        }
    }
}

impl Step {
    /// Records a single step size `α`.
    pub fn set_alpha(&mut self, alpha: f64) {
        self.gains[0] = alpha;
        self.n_gains = 1;
    }

    /// Multiplies the first `n` entries of `dq` by `alpha` and records it.
    pub fn scale(&mut self, n: usize, alpha: f64) {
        self.dq[..n].iter_mut().for_each(|x| *x *= alpha);
        self.set_alpha(alpha);
    }
}

/// Preallocated scratch shared by the methods (a few kB, no heap).
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// SVD of the task Jacobian.
    pub svd: Svd,
    /// SVD of a second matrix (an operator, a masked Jacobian).
    pub svd2: Svd,
    /// Pseudoinverse by Cholesky with SVD fallback.
    pub pinv: PseudoInverse,
    /// Continuous-inverse scratch.
    pub continuous: ContinuousInverse,
    /// A task-space matrix (e.g. the filtered Jacobian `Ĵ`).
    pub task: TaskMatrix,
    /// A second task-space matrix (e.g. a transposed operator).
    pub task2: TaskMatrix,
    /// An inverse operator (`n x m`).
    pub inverse: InverseMatrix,
    /// Per-solve memory of stateful methods (e.g. last gradient of `weighting`).
    pub memory: [f64; MAX_DOF],
    /// Whether `memory` holds a value from a previous iteration of this solve.
    pub has_memory: bool,
}

impl Scratch {
    /// Fresh scratch.
    pub fn new() -> Scratch {
        Scratch::default()
    }

    /// Forgets per-solve memory; called at the start of every solve.
    pub fn reset(&mut self) {
        self.has_memory = false;
    }
}

/// The step size `α` of the step-size methods (thesis tables: `α = 1`).
pub const ALPHA: ParamSpec = ParamSpec::real(
    "alpha",
    1.0,
    0.0,
    true,
    f64::MAX,
    "step size α > 0 multiplying the joint change (thesis tables use α = 1)",
);

/// Weight `λ_jl` of the joint-limit task `e_1 = -λ_jl (θ - θ_mid)`.
pub const LAMBDA_JL: ParamSpec = ParamSpec::real(
    "lambda_jl",
    0.5,
    0.0,
    true,
    f64::MAX,
    "gain λ_jl of the push toward mid-range e1 = -λ_jl (θ - θ_mid) (thesis: 0.1 to 0.5)",
);

/// Which joint-limit task error `e_1` a method uses (sections 5.3.6 and
/// 5.3.9, eq. (34)): `centred` (default) `e_1 = -λ_jl (θ - θ_mid)`, each joint
/// pushed toward the middle of its own range; `printed` `e_1 = -λ_jl θ`, as
/// the thesis writes it (thesis lines 1002, 1274 and eq. (35)), toward `θ = 0`,
/// which is the middle only of ranges centred on zero (not the WAM's joints 4
/// and 5).
pub const JOINT_LIMIT_ERROR: ParamSpec = ParamSpec::choice(
    "joint_limit_error",
    0,
    &["centred", "printed"],
    "joint-limit task error: centred (e1 = -λ_jl (θ - θ_mid); default) or printed (e1 = -λ_jl θ, as the thesis writes it)",
);

/// Whether `p` selects the printed `e_1 = -λ_jl θ` ([`JOINT_LIMIT_ERROR`]).
pub fn printed_limit_error(p: &Params) -> bool {
    p.choice("joint_limit_error") == Some("printed")
}

/// Width `β` of the activation band of eq. (28), as a fraction of the range.
pub const BETA: ParamSpec = ParamSpec::real(
    "beta",
    0.1,
    0.0,
    true,
    0.5,
    "activation band width β_i = β (θmax - θmin) of eq. (28), a fraction of each range",
);

/// Shape factor `ν` of the smooth filter (section 5.4.1).
pub const NU: ParamSpec = ParamSpec::real(
    "nu",
    10.0,
    0.0,
    false,
    f64::MAX,
    "shape factor ν of the smooth filter h (thesis: 10)",
);

/// Floor `σ0` of the smooth filter (section 5.4.1).
pub const SIGMA0: ParamSpec = ParamSpec::real(
    "sigma0",
    0.005,
    0.0,
    true,
    f64::MAX,
    "smallest filtered singular value σ0 = h(0) (thesis: 0.005)",
);

/// Maximum joint change `γ_max` of selective damping (Buss and Kim).
pub const GAMMA_MAX: ParamSpec = ParamSpec::real(
    "gamma_max",
    std::f64::consts::FRAC_PI_4,
    0.0,
    true,
    f64::MAX,
    "largest joint change per step γ_max [rad] (Buss and Kim: π/4)",
);

/// `f_β(x)` of eq. (28), rising smoothly from 0 at `x = 0` to 1 at `x = β`.
///
/// The thesis prints `½ (1 - tanh(1/(1 - x/β) - β/x))`, which is 1 at `x = 0`
/// (a distance `β` from the limit) and 0 at the limit, the opposite of what
/// eq. (28) and its text need (0 at a distance `β`, 1 on the limit, 1 beyond)
/// and discontinuous at both ends of the band. The sign is fixed here:
/// `½ (1 + tanh(1/(1 - x/β) - β/x))`, the function of Mansard et al. (thesis reference 12).
pub fn band_function(x: f64, beta: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x >= beta {
        1.0
    } else {
        0.5 * (1.0 + (1.0 / (1.0 - x / beta) - beta / x).tanh())
    }
}

/// Activation `h` of the joint-limit task for a value `q` in `[lower, upper]`,
/// eq. (28): 0 in the middle, rising smoothly over the last `β (upper - lower)`
/// before each limit to 1 on the limit, and 1 beyond it. 0 for an unbounded variable.
pub fn activation(q: f64, lower: f64, upper: f64, beta: f64) -> f64 {
    if !(lower.is_finite() && upper.is_finite()) {
        return 0.0;
    }
    let band = beta * (upper - lower);
    if q <= lower || q >= upper {
        1.0
    } else if q < lower + band {
        band_function(band + lower - q, band)
    } else if q > upper - band {
        band_function(band - upper + q, band)
    } else {
        0.0
    }
}

/// Fills `h` with the activation of every variable of `model` at `q`.
pub fn activations(model: &Model, q: &[f64], beta: f64, h: &mut [f64]) {
    for ((hi, v), &x) in h.iter_mut().zip(model.variables()).zip(q) {
        *hi = activation(x, v.lower, v.upper, beta);
    }
}

/// The joint-limit task error (section 5.3.6, used by eqs. (34)-(35)) into
/// `e1` (`n` entries, rad or m per variable): `e_1 = -λ_jl (θ - θ_mid)`, each
/// joint pushed toward the middle of its own range, or with `printed`
/// `e_1 = -λ_jl θ` as the thesis writes it (the same for ranges centred on
/// zero). 0 for unbounded variables either way.
pub fn joint_limit_error(model: &Model, q: &[f64], lambda_jl: f64, printed: bool, e1: &mut [f64]) {
    for ((e, v), &x) in e1.iter_mut().zip(model.variables()).zip(q) {
        let target = if printed { 0.0 } else { v.middle() };
        *e = if v.is_bounded() {
            -lambda_jl * (x - target)
        } else {
            0.0
        };
    }
}

/// Scales `w` so that its largest entry is at most `gamma` in magnitude
/// (the clamp of section 5.3.4: `γ w / |w|_∞` when `|w|_∞ > γ`).
pub fn clamp_max_abs(w: &mut [f64], gamma: f64) {
    let size = norm_inf(w);
    if size > gamma {
        let s = gamma / size;
        w.iter_mut().for_each(|x| *x *= s);
    }
}

/// Buss and Kim's bound on the task-space motion per unit error along a
/// singular direction, eq. (19): `M = g Σ_j |v_j| |J_j|`, with `g` the gain
/// (`1/σ`) and `v` the joint-space singular vector.
pub fn motion_bound(gain: f64, v: &[f64], column_norms: &[f64]) -> f64 {
    gain * v
        .iter()
        .zip(column_norms)
        .map(|(a, b)| a.abs() * b)
        .sum::<f64>()
}

/// Norms of the columns of `J` (`n` entries written to `out`).
pub fn column_norms(j: &TaskMatrix, out: &mut [f64]) {
    for (c, o) in out[..j.cols()].iter_mut().enumerate() {
        *o = j.column_norm(c);
    }
}

/// Smallest singular value of the task Jacobian, computed into
/// `scratch.svd` only when `input.diagnostics` (NaN otherwise); for methods
/// whose step does not decompose `J` itself.
pub fn jacobian_sigma_min(input: &StepInput<'_>, scratch: &mut Scratch) -> f64 {
    if input.diagnostics {
        scratch.svd.compute(input.jacobian);
        scratch.svd.smallest()
    } else {
        f64::NAN
    }
}

/// Condition number `σ_1 / σ_r` of a decomposed operator, over its singular
/// values above the rank tolerance (1 for the zero operator).
pub fn operator_condition(svd: &Svd) -> f64 {
    let tol = svd.rank_tolerance();
    let s = svd.singular_values();
    match s.iter().rposition(|&x| x > tol) {
        Some(r) => s[0] / s[r],
        None => 1.0,
    }
}

/// Decomposes the `n x m` operator `k` into `svd` as the SVD of `k^T`
/// (`m x n`, through `transposed`): `k = Σ κ_i v_i u_i^T` with `u_i = svd.u(i)`
/// in task space, `v_i = svd.v(i)` in joint space.
pub fn decompose_operator(k: &InverseMatrix, transposed: &mut TaskMatrix, svd: &mut Svd) {
    k.transpose_into(transposed);
    svd.compute(transposed);
}

/// Condition number of `a^†` (`σ_1 / σ_r` of `a`), decomposing `a` into
/// `svd`, only when `diagnostics` (NaN otherwise).
pub fn pseudoinverse_condition(a: &TaskMatrix, svd: &mut Svd, diagnostics: bool) -> f64 {
    if diagnostics {
        svd.compute(a);
        pseudoinverse_gains(svd).condition(svd)
    } else {
        f64::NAN
    }
}
