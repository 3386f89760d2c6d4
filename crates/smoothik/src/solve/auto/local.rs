//! The local step of `auto`: Levenberg-Marquardt damped least squares
//! `Δθ = J^T (J J^T + λ² I)^{-1} e` solved by a Cholesky factorisation of the
//! `m x m` matrix (`m <= 6`, no SVD), with Sugihara's damping
//! `λ² = μ E + w̄` (`E = ½ |e|²` of the weighted error, capped at a
//! distance of twice the arm's length scale so that a far goal, such as
//! one 20 m from a mobile base, is not damped to a crawl; `μ` adapted as in
//! Levenberg-Marquardt), joints at a limit that
//! the step pushes outward locked (their column removed, one re-solve), every
//! trial state projected into the limits (a revolute joint whose range spans
//! a full turn is wrapped by `2π` first), and a step accepted only when it
//! decreases the error (else `λ²` grows at least tenfold, at most four
//! trials).
//!
//! `λ² >= w̄ > 0` keeps `J J^T + λ² I` positive definite, so the
//! factorisation cannot fail on a finite Jacobian, also at singularities:
//! the damping plays the role of the smooth filter there (and an error that
//! the damped step cannot decrease ends the local solve, so that a restart
//! takes over). A non-finite pivot ends the local solve as failed.
//!
//! With collision checks (`Avoid`) every state's pairs within the
//! influence distance become inequality rows of the step (a velocity
//! damper, [`super::damper`]); a state counts as converged only when it
//! also is collision-free, and a step from inside the safety distance is
//! accepted even when it raises the error (it restores the clearance,
//! moving along the self-motion of a redundant arm where it can).

use std::f64::consts::TAU;

use super::cholesky::{cholesky_solve, cholesky_substitute, gram, Sym};
use super::damper::Damper;
use super::task_terms::{error, jacobian};
use crate::collision::CollisionWorkspace;
use crate::kinematics::{update_frames, Goal, TaskWeights, Workspace};
use crate::linalg::{TaskMatrix, MAX_DOF, MAX_TASK};
use crate::model::{JointKind, Model};
use crate::solve::collision::CollisionCheck;

/// Sugihara's constant damping term `w̄` (m²): keeps the factorisation
/// positive definite and the step bounded at singularities. Small, so that a
/// goal at a singularity is still reached to the tolerance (with 1e-6 a UR5
/// goal at the wrist singularity stalled 1.2e-5 m short,
/// `tests/data/auto_hard_goals.json`).
pub(crate) const DAMPING_FLOOR: f64 = 1e-9;

/// Levenberg-Marquardt factor on Sugihara's damping `λ² = μ E + w̄` at the
/// start of a local solve; multiplied by [`MU_DECREASE`] after an accepted
/// step (down to [`MU_MIN`]) and by 10 after a rejected one (tuned on the
/// `auto_benchmark` goals).
const MU_START: f64 = 0.1;
/// See [`MU_START`].
const MU_DECREASE: f64 = 0.3;
/// See [`MU_START`].
const MU_MIN: f64 = 1e-6;

/// A local solve gives up after this many consecutive accepted steps that
/// each reduce the squared error by less than `1 - SLOW_RATIO` (a local
/// minimum, often against a limit), or after one such step while more
/// joints are locked at their limits than the task leaves redundant: a
/// restart is cheaper.
const SLOW_STEPS: usize = 3;
/// See [`SLOW_STEPS`].
const SLOW_RATIO: f64 = 0.9;

/// Factor on the tolerances for the local convergence test (see [`Local::solve`]).
pub(crate) const MARGIN: f64 = 1.0 - 1e-9;

/// Most trials (damping increases) per iteration before the local solve gives up.
const TRIALS: usize = 4;

/// The distance-dependent part `μ E` of the damping stops growing with the
/// error beyond `E = ½ D²`, `D` this many times the arm's length scale
/// (at least 1 m or rad: [`damping_cap`]). A goal 20 m from a mobile base
/// otherwise damps its first step to a twentieth, which the slow-step rule
/// takes for a local minimum; an arm's own goals (within its diameter)
/// are damped as before.
const CAP_SCALES: f64 = 2.0;

/// Tolerances of one solve, position \[m\] and orientation \[rad\].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerance {
    pub position: f64,
    pub orientation: f64,
}

/// The collision checks of a local solve: the check, this thread's
/// workspace for it, and the influence distance beyond the margin (m).
pub(crate) struct Avoid<'a> {
    pub check: &'a CollisionCheck,
    pub ws: &'a mut CollisionWorkspace,
    pub influence: f64,
}

/// How one local solve ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalOutcome {
    /// FK confirms the tolerance (the state is within limits by
    /// construction) and, with collision checks, no checked pair is closer
    /// than the margin.
    pub converged: bool,
    /// FK confirms the tolerance, whatever the collisions.
    pub reached: bool,
    /// Iterations (Jacobian evaluations) taken.
    pub iterations: usize,
    /// Squared norm of the weighted task error at the final state.
    pub error: f64,
}

/// Scratch of the local solver, sized for one model; `q` holds the state.
#[derive(Debug, Clone)]
pub(crate) struct Local {
    kin: Workspace,
    jac: TaskMatrix,
    gram: Sym,
    locked: [bool; MAX_DOF],
    e: [f64; MAX_TASK],
    e_trial: [f64; MAX_TASK],
    y: [f64; MAX_TASK],
    a: Sym,
    dq: [f64; MAX_DOF],
    q_trial: [f64; MAX_DOF],
    /// The current state (first `dof` entries).
    pub q: [f64; MAX_DOF],
    lower: [f64; MAX_DOF],
    upper: [f64; MAX_DOF],
    mu: f64,
    /// Gain of the joint-centring step in the task's kernel (0: none).
    pub centring: f64,
    z: [f64; MAX_DOF],
    dz: [f64; MAX_DOF],
    w: [f64; MAX_TASK],
    wrap: [bool; MAX_DOF],
    /// Per variable: centred by the centring step (a working range).
    centred: [bool; MAX_DOF],
    /// `E` beyond which `μ E` stops growing ([`CAP_SCALES`]).
    cap: f64,
    /// The collision rows of the current state (none without checks).
    damper: Damper,
    dof: usize,
}

impl Local {
    /// Scratch for `model`.
    pub fn new(model: &Model) -> Local {
        let mut lower = [0.0; MAX_DOF];
        let mut upper = [0.0; MAX_DOF];
        for (i, v) in model.variables().iter().enumerate().take(MAX_DOF) {
            lower[i] = v.lower;
            upper[i] = v.upper;
        }
        Local {
            kin: Workspace::new(model),
            jac: TaskMatrix::default(),
            gram: Sym::default(),
            locked: [false; MAX_DOF],
            e: [0.0; MAX_TASK],
            e_trial: [0.0; MAX_TASK],
            y: [0.0; MAX_TASK],
            a: Sym::default(),
            dq: [0.0; MAX_DOF],
            q_trial: [0.0; MAX_DOF],
            q: [0.0; MAX_DOF],
            lower,
            upper,
            mu: 1.0,
            centring: 0.0,
            z: [0.0; MAX_DOF],
            dz: [0.0; MAX_DOF],
            w: [0.0; MAX_TASK],
            wrap: full_turn_joints(model),
            centred: std::array::from_fn(|i| {
                model
                    .variables()
                    .get(i)
                    .is_some_and(|v| v.has_working_range())
            }),
            cap: damping_cap(model),
            damper: Damper::default(),
            dof: model.dof(),
        }
    }

    /// Variable `i`'s value `x` projected into its limits: a revolute joint
    /// whose range spans a full turn is first turned by `∓2π` back into
    /// range when that suffices (the same joint position), others are clamped.
    #[inline]
    fn project(&self, i: usize, x: f64) -> f64 {
        let (lo, hi) = (self.lower[i], self.upper[i]);
        if self.wrap[i] {
            if x > hi && x - TAU >= lo {
                return x - TAU;
            }
            if x < lo && x + TAU <= hi {
                return x + TAU;
            }
        }
        x.clamp(lo, hi)
    }

    /// Loads `seed` projected into the limits as the state.
    pub fn load(&mut self, seed: &[f64]) {
        for (i, &s) in seed.iter().enumerate() {
            self.q[i] = s.clamp(self.lower[i], self.upper[i]);
        }
    }

    /// Runs at most `max_iter` iterations from the loaded state, with the
    /// collision rows of `avoid` (none: the plain step).
    pub fn solve(
        &mut self,
        model: &Model,
        goal: &Goal,
        weights: &TaskWeights,
        tol: Tolerance,
        max_iter: usize,
        mut avoid: Option<Avoid<'_>>,
    ) -> LocalOutcome {
        let (n, m) = (self.dof, goal.task().dim());
        update_frames(model, &mut self.kin, &self.q[..n]);
        let mut dist = error(goal, &self.kin.tool, weights, &mut self.e[..m]);
        let mut err = sq(&self.e[..m]);
        let (mut k, mut slow) = (0, 0);
        self.mu = MU_START;
        self.damper.clear();
        loop {
            if let Some(a) = avoid.as_mut() {
                self.damper.sense(a.check, a.ws, &self.q[..n], a.influence);
            }
            // The margin keeps rounding from calling converged a state that
            // the independent FK check of the result would not.
            let reached = dist.0 <= tol.position * MARGIN && dist.1 <= tol.orientation * MARGIN;
            let converged = reached && self.damper.free();
            let restoring = self.damper.restoring();
            let stuck = slow >= SLOW_STEPS && !restoring;
            if converged || k >= max_iter || !err.is_finite() || stuck {
                return LocalOutcome {
                    converged,
                    reached,
                    iterations: k,
                    error: err,
                };
            }
            k += 1;
            let Some((next, d)) = self.iterate(model, goal, weights, err, restoring) else {
                return LocalOutcome {
                    converged: false,
                    reached,
                    iterations: k,
                    error: err,
                };
            };
            slow = match (restoring, next > SLOW_RATIO * err, self.overconstrained(m)) {
                (true, _, _) | (false, false, _) => 0,
                (false, true, false) => slow + 1,
                (false, true, true) => SLOW_STEPS,
            };
            (err, dist) = (next, d);
        }
    }

    /// Whether more joints are locked at a limit than the task leaves
    /// redundant (`locked > n - m`): a slow step then means a minimum
    /// against the limits, and the local solve ends at once.
    fn overconstrained(&self, m: usize) -> bool {
        let locked = self.locked[..self.dof].iter().filter(|&&l| l).count();
        locked + m > self.dof
    }

    /// One accepted step from the state (frames up to date); the new squared
    /// error and distances (m, rad), or `None` when no trial decreased it
    /// (a `restoring` step, from inside the collision safety distance, is
    /// accepted at its first trial whatever the error).
    fn iterate(
        &mut self,
        model: &Model,
        goal: &Goal,
        w: &TaskWeights,
        err: f64,
        restoring: bool,
    ) -> Option<(f64, (f64, f64))> {
        let (n, m) = (self.dof, goal.task().dim());
        jacobian(model, goal, w, &mut self.kin, &mut self.jac);
        gram(&self.jac, &mut self.gram);
        let mut lambda2 = 0.0;
        for trial in 0..TRIALS {
            // After a rejected trial the damping grows at least tenfold, also
            // when the floor dominates `μ E` (a small error next to a
            // singularity, where the undamped step overshoots).
            lambda2 = (self.mu * (0.5 * err).min(self.cap) + DAMPING_FLOOR).max(10.0 * lambda2);
            if !self.damped_step(m, lambda2) {
                return None;
            }
            if trial == 0 && self.centring > 0.0 {
                self.add_centring(m);
            }
            if self.damper.active() {
                let (jac, a, locked) = (&self.jac, &self.a, &self.locked[..n]);
                self.damper
                    .correct(jac, a, lambda2, locked, &mut self.dq[..n]);
            }
            for i in 0..n {
                self.q_trial[i] = self.project(i, self.q[i] + self.dq[i]);
            }
            update_frames(model, &mut self.kin, &self.q_trial[..n]);
            let dist = error(goal, &self.kin.tool, w, &mut self.e_trial[..m]);
            let first = trial == 0;
            let trial = sq(&self.e_trial[..m]);
            if trial < err || (restoring && first) {
                self.q[..n].copy_from_slice(&self.q_trial[..n]);
                self.e[..m].copy_from_slice(&self.e_trial[..m]);
                self.mu = (self.mu * MU_DECREASE).max(MU_MIN);
                return Some((trial, dist));
            }
            self.mu *= 10.0;
        }
        None
    }

    /// `dq = J^T (J J^T + λ² I)^{-1} e`, then once more with the columns of
    /// joints at a limit that `dq` pushes outward removed (their terms
    /// subtracted from the Gram matrix `J J^T`, computed once per
    /// iteration). False on a non-finite factorisation.
    fn damped_step(&mut self, m: usize, lambda2: f64) -> bool {
        let n = self.dof;
        self.a = self.gram;
        if !self.solve_with_a(m, lambda2) {
            return false;
        }
        let mut any = false;
        for i in 0..n {
            let at_lower = self.q[i] <= self.lower[i] && self.dq[i] < 0.0;
            let at_upper = self.q[i] >= self.upper[i] && self.dq[i] > 0.0;
            self.locked[i] = at_lower || at_upper;
            any |= self.locked[i];
        }
        if !any {
            return true;
        }
        self.a = self.gram;
        for c in (0..n).filter(|&c| self.locked[c]) {
            for r in 0..m {
                for k in 0..=r {
                    self.a[r][k] -= self.jac[(r, c)] * self.jac[(k, c)];
                }
            }
        }
        if !self.solve_with_a(m, lambda2) {
            return false;
        }
        for i in (0..n).filter(|&i| self.locked[i]) {
            self.dq[i] = 0.0;
        }
        true
    }

    /// Adds the joint-centring step projected on the (damped) kernel of the
    /// task, `z - J^T (J J^T + λ² I)^{-1} J z` with `z = c (middle - q)`
    /// (free joints only), using the factor of the last solve. Only on the
    /// first trial of an iteration: a rejected step retries without it, so
    /// the error-decrease check keeps its guarantee.
    fn add_centring(&mut self, m: usize) {
        let n = self.dof;
        for i in 0..n {
            let free = !self.locked[i] && self.centred[i];
            self.z[i] = if free {
                self.centring * (0.5 * (self.lower[i] + self.upper[i]) - self.q[i])
            } else {
                0.0
            };
        }
        self.jac.mul_vec(&self.z[..n], &mut self.w[..m]);
        cholesky_substitute(&self.a, m, &mut self.w);
        self.jac.tr_mul_vec(&self.w[..m], &mut self.dz[..n]);
        for i in 0..n {
            if !self.locked[i] {
                self.dq[i] += self.z[i] - self.dz[i];
            }
        }
    }

    /// `dq = J^T (A + λ² I)^{-1} e` with `A` in `self.a` (lower triangle).
    fn solve_with_a(&mut self, m: usize, lambda2: f64) -> bool {
        for r in 0..m {
            self.a[r][r] += lambda2;
        }
        self.y[..m].copy_from_slice(&self.e[..m]);
        if !cholesky_solve(&mut self.a, m, &mut self.y) {
            return false;
        }
        self.jac.tr_mul_vec(&self.y[..m], &mut self.dq[..self.dof]);
        true
    }
}

/// `½ D²` with `D = CAP_SCALES` times the arm's length scale (the sum of
/// its joint offsets, flange and tool, m), at least 1: the error energy
/// beyond which the damping stops growing ([`CAP_SCALES`]).
fn damping_cap(model: &Model) -> f64 {
    let length: f64 = model
        .joints()
        .iter()
        .map(|j| j.origin.translation.vector.norm())
        .sum::<f64>()
        + (model.flange() * model.tool()).translation.vector.norm();
    let d = (CAP_SCALES * length).max(1.0);
    if d.is_finite() {
        0.5 * d * d
    } else {
        f64::INFINITY
    }
}

/// Per variable: a revolute joint whose finite range spans at least a full turn.
fn full_turn_joints(model: &Model) -> [bool; MAX_DOF] {
    let mut out = [false; MAX_DOF];
    for (o, v) in out.iter_mut().zip(model.variables()) {
        *o = v.kind == JointKind::Revolute && v.is_bounded() && v.upper - v.lower >= TAU;
    }
    out
}

/// Squared norm.
fn sq(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}

#[cfg(test)]
mod tests {
    #[test]
    fn full_turn_joints_wrap_and_others_clamp() {
        use std::f64::consts::{PI, TAU};
        // UR5: every joint in [-2 pi, 2 pi]; Panda: every range shorter than a turn.
        let ur5 = crate::model::robots::load("ur5").expect("built-in");
        let local = super::Local::new(&ur5);
        let x = 2.0 * PI + 0.3;
        assert!((local.project(0, x) - (x - TAU)).abs() < 1e-15);
        assert!((local.project(0, -x) - (TAU - x)).abs() < 1e-15);
        assert_eq!(local.project(0, 1.0), 1.0);
        let panda = crate::model::robots::load("panda").expect("built-in");
        let local = super::Local::new(&panda);
        let upper = panda.variables()[0].upper;
        assert_eq!(local.project(0, upper + 0.3), upper);
    }
}
