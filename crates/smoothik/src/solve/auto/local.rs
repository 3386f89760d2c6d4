//! The local step of `auto`: Levenberg-Marquardt damped least squares
//! `Δθ = J^T (J J^T + λ² I)^{-1} e` solved by a Cholesky factorisation of the
//! `m x m` matrix (`m <= 6`, no SVD), with Sugihara's damping
//! `λ² = E + w̄` (`E = ½ |e|²` of the weighted error), joints at a limit that
//! the step pushes outward locked (their column removed, one re-solve), every
//! trial state projected into the limits, and a step accepted only when it
//! decreases the error (else `λ²` grows tenfold, at most four trials).
//!
//! `λ² >= w̄ > 0` keeps `J J^T + λ² I` positive definite, so the
//! factorisation cannot fail on a finite Jacobian, also at singularities:
//! the damping plays the role of the smooth filter there (and an error that
//! the damped step cannot decrease ends the local solve, so that a restart
//! takes over). A non-finite pivot ends the local solve as failed.

use crate::kinematics::task::{goal_distance, task_error};
use crate::kinematics::{compute_jacobian, update_frames, Goal, TaskWeights, Workspace};
use crate::linalg::{TaskMatrix, MAX_DOF, MAX_TASK};
use crate::model::Model;
use crate::solve::iterate::fill_task_jacobian;

/// Sugihara's constant damping term `w̄` [m²]: keeps the step bounded near
/// singularities and the factorisation positive definite.
pub(crate) const DAMPING_FLOOR: f64 = 1e-6;

/// Most trials (damping increases) per iteration before the local solve gives up.
const TRIALS: usize = 4;

/// Tolerances of one solve, position \[m\] and orientation \[rad\].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerance {
    pub position: f64,
    pub orientation: f64,
}

/// How one local solve ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalOutcome {
    /// FK confirms the tolerance (the state is within limits by construction).
    pub converged: bool,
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
    locked_jac: TaskMatrix,
    e: [f64; MAX_TASK],
    e_trial: [f64; MAX_TASK],
    y: [f64; MAX_TASK],
    a: [f64; MAX_TASK * MAX_TASK],
    dq: [f64; MAX_DOF],
    q_trial: [f64; MAX_DOF],
    /// The current state (first `dof` entries).
    pub q: [f64; MAX_DOF],
    lower: [f64; MAX_DOF],
    upper: [f64; MAX_DOF],
    joints: usize,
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
            locked_jac: TaskMatrix::default(),
            e: [0.0; MAX_TASK],
            e_trial: [0.0; MAX_TASK],
            y: [0.0; MAX_TASK],
            a: [0.0; MAX_TASK * MAX_TASK],
            dq: [0.0; MAX_DOF],
            q_trial: [0.0; MAX_DOF],
            q: [0.0; MAX_DOF],
            lower,
            upper,
            joints: model.n_joints(),
            dof: model.dof(),
        }
    }

    /// Refits the scratch when `model` differs (size or limits).
    pub fn fit(&mut self, model: &Model) {
        let same_limits = model
            .variables()
            .iter()
            .enumerate()
            .all(|(i, v)| self.lower[i] == v.lower && self.upper[i] == v.upper);
        if self.joints != model.n_joints() || self.dof != model.dof() || !same_limits {
            *self = Local::new(model);
        }
    }

    /// Loads `seed` projected into the limits as the state.
    pub fn load(&mut self, seed: &[f64]) {
        for (i, &s) in seed.iter().enumerate() {
            self.q[i] = s.clamp(self.lower[i], self.upper[i]);
        }
    }

    /// Runs at most `max_iter` iterations from the loaded state.
    pub fn solve(
        &mut self,
        model: &Model,
        goal: &Goal,
        weights: &TaskWeights,
        tol: Tolerance,
        max_iter: usize,
    ) -> LocalOutcome {
        let (n, m) = (self.dof, goal.task().dim());
        update_frames(model, &mut self.kin, &self.q[..n]);
        task_error(goal, &self.kin.tool, weights, &mut self.e[..m]);
        let mut err = sq(&self.e[..m]);
        let mut k = 0;
        loop {
            let (dp, dr) = goal_distance(goal, &self.kin.tool);
            let converged = dp <= tol.position && dr <= tol.orientation;
            if converged || k >= max_iter || !err.is_finite() {
                return LocalOutcome {
                    converged,
                    iterations: k,
                    error: err,
                };
            }
            k += 1;
            match self.iterate(model, goal, weights, err) {
                Some(next) => err = next,
                None => {
                    return LocalOutcome {
                        converged: false,
                        iterations: k,
                        error: err,
                    }
                }
            }
        }
    }

    /// One accepted step from the state (frames up to date); the new squared
    /// error, or `None` when no trial decreased it.
    fn iterate(&mut self, model: &Model, goal: &Goal, w: &TaskWeights, err: f64) -> Option<f64> {
        let (n, m) = (self.dof, goal.task().dim());
        compute_jacobian(model, &mut self.kin);
        fill_task_jacobian(goal.task(), w, &self.kin.jacobian, &mut self.jac);
        let mut lambda2 = 0.5 * err + DAMPING_FLOOR;
        for _ in 0..TRIALS {
            if !self.damped_step(lambda2) {
                return None;
            }
            for i in 0..n {
                self.q_trial[i] = (self.q[i] + self.dq[i]).clamp(self.lower[i], self.upper[i]);
            }
            update_frames(model, &mut self.kin, &self.q_trial[..n]);
            task_error(goal, &self.kin.tool, w, &mut self.e_trial[..m]);
            let trial = sq(&self.e_trial[..m]);
            if trial < err {
                self.q[..n].copy_from_slice(&self.q_trial[..n]);
                self.e[..m].copy_from_slice(&self.e_trial[..m]);
                return Some(trial);
            }
            lambda2 *= 10.0;
        }
        None
    }

    /// `dq = J^T (J J^T + λ² I)^{-1} e`, then once more with the columns of
    /// joints at a limit that `dq` pushes outward removed. False on a
    /// non-finite factorisation.
    fn damped_step(&mut self, lambda2: f64) -> bool {
        let n = self.dof;
        if !solve_dls(&self.jac, &self.e, lambda2, &mut self.a, &mut self.y, &mut self.dq) {
            return false;
        }
        let mut any = false;
        self.locked_jac.copy_from(&self.jac);
        for i in 0..n {
            let at_lower = self.q[i] <= self.lower[i] && self.dq[i] < 0.0;
            let at_upper = self.q[i] >= self.upper[i] && self.dq[i] > 0.0;
            if at_lower || at_upper {
                self.locked_jac.scale_column(i, 0.0);
                any = true;
            }
        }
        if !any {
            return true;
        }
        solve_dls(
            &self.locked_jac,
            &self.e,
            lambda2,
            &mut self.a,
            &mut self.y,
            &mut self.dq,
        )
    }
}

/// Squared norm.
fn sq(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}

/// `dq = J^T (J J^T + λ² I)^{-1} e` for `J` (`m x n`) by Cholesky; false
/// when a pivot is not finite and positive.
fn solve_dls(
    j: &TaskMatrix,
    e: &[f64; MAX_TASK],
    lambda2: f64,
    a: &mut [f64; MAX_TASK * MAX_TASK],
    y: &mut [f64; MAX_TASK],
    dq: &mut [f64; MAX_DOF],
) -> bool {
    let (m, n) = (j.rows(), j.cols());
    for r in 0..m {
        for c in 0..=r {
            let v: f64 = j.row(r).iter().zip(j.row(c)).map(|(a, b)| a * b).sum();
            a[r * m + c] = v;
        }
        a[r * m + r] += lambda2;
    }
    y[..m].copy_from_slice(&e[..m]);
    if !cholesky_solve(&mut a[..m * m], m, &mut y[..m]) {
        return false;
    }
    j.tr_mul_vec(&y[..m], &mut dq[..n]);
    true
}

/// Solves `A x = b` in place (`b` becomes `x`) for a symmetric positive
/// definite `m x m` matrix given by its lower triangle (row-major);
/// `A` is overwritten by its Cholesky factor. False on a pivot that is not
/// finite and positive.
pub(crate) fn cholesky_solve(a: &mut [f64], m: usize, b: &mut [f64]) -> bool {
    for r in 0..m {
        for c in 0..=r {
            let mut s = a[r * m + c];
            for k in 0..c {
                s -= a[r * m + k] * a[c * m + k];
            }
            if r == c {
                if !(s > 0.0 && s.is_finite()) {
                    return false;
                }
                a[r * m + r] = s.sqrt();
            } else {
                a[r * m + c] = s / a[c * m + c];
            }
        }
    }
    for r in 0..m {
        let mut s = b[r];
        for k in 0..r {
            s -= a[r * m + k] * b[k];
        }
        b[r] = s / a[r * m + r];
    }
    for r in (0..m).rev() {
        let mut s = b[r];
        for k in r + 1..m {
            s -= a[k * m + r] * b[k];
        }
        b[r] = s / a[r * m + r];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve;

    #[test]
    fn cholesky_solves_a_spd_system() {
        // A = [[4, 2], [2, 3]], b = A [1, -2] = [0, -4].
        let mut a = [4.0, 0.0, 2.0, 3.0];
        let mut b = [0.0, -4.0];
        assert!(cholesky_solve(&mut a, 2, &mut b));
        assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] + 2.0).abs() < 1e-14);
        let mut singular = [0.0, 0.0, 0.0, 1.0];
        assert!(!cholesky_solve(&mut singular, 2, &mut [1.0, 1.0]));
    }
}
