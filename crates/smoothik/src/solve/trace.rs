//! The per-iteration trace of a solve (room for [`PREALLOCATED_STEPS`]
//! reserved before the loop; it grows with what is recorded beyond that).

use crate::methods::Step;

/// Steps a trace reserves room for before the loop.
pub const PREALLOCATED_STEPS: usize = 1024;

/// What happened at every iteration. State arrays have `len()` =
/// `iterations + 1` rows (the start, then the state after each step); step
/// arrays have `iterations` rows (row `k`: the step taken from state `k`).
/// Matrices are row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Variables per row of `q` and `activation`.
    pub dof: usize,
    /// Values per row of `step`: 1 (the step `α`) or the task dimension (the
    /// `γ_s` of selectively damped methods).
    pub step_width: usize,
    /// States: `(iterations + 1) x dof` [rad or m].
    pub q: Vec<f64>,
    /// Norm of the weighted task error at each state.
    pub error: Vec<f64>,
    /// Steps: `iterations x step_width`: `α`, or the `γ_s` \[rad\].
    pub step: Vec<f64>,
    /// Smallest singular value of the task Jacobian at each step.
    pub sigma_min: Vec<f64>,
    /// Condition number of the inverse operator applied at each step.
    pub condition: Vec<f64>,
    /// Joint-limit activations `h_i` at each step: `iterations x dof`.
    pub activation: Vec<f64>,
}

impl Trace {
    /// An empty trace with room for `min(max_iter, PREALLOCATED_STEPS)` steps
    /// (no allocation while recording that many; a longer solve grows it by
    /// doubling, so memory follows the steps taken, never `max_iter`).
    pub fn with_capacity(dof: usize, step_width: usize, max_iter: usize) -> Trace {
        let steps = max_iter.min(PREALLOCATED_STEPS);
        let states = steps + 1;
        Trace {
            dof,
            step_width,
            q: Vec::with_capacity(states.saturating_mul(dof)),
            error: Vec::with_capacity(states),
            step: Vec::with_capacity(steps.saturating_mul(step_width)),
            sigma_min: Vec::with_capacity(steps),
            condition: Vec::with_capacity(steps),
            activation: Vec::with_capacity(steps.saturating_mul(dof)),
        }
    }

    /// Number of recorded states (`iterations + 1`).
    pub fn len(&self) -> usize {
        self.error.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.error.is_empty()
    }

    /// Number of recorded steps.
    pub fn steps(&self) -> usize {
        self.sigma_min.len()
    }

    /// State `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.dof..(k + 1) * self.dof]
    }

    /// Step values of step `k` (`α`, or the `γ_s`).
    pub fn step_at(&self, k: usize) -> &[f64] {
        &self.step[k * self.step_width..(k + 1) * self.step_width]
    }

    /// Activations at step `k`.
    pub fn activation_at(&self, k: usize) -> &[f64] {
        &self.activation[k * self.dof..(k + 1) * self.dof]
    }

    pub(crate) fn push_state(&mut self, q: &[f64], error: f64) {
        self.q.extend_from_slice(q);
        self.error.push(error);
    }

    pub(crate) fn push_step(&mut self, step: &Step) {
        for k in 0..self.step_width {
            let v = if k < step.n_gains {
                step.gains[k]
            } else {
                f64::NAN
            };
            self.step.push(v);
        }
        self.sigma_min.push(step.sigma_min);
        self.condition.push(step.condition);
        self.activation
            .extend_from_slice(&step.activation[..self.dof]);
    }
}
