//! Solver options: tolerances, iteration limit, stop rules, trace, weights,
//! per-call method parameters, a cancellation hook and collision checks.

use std::fmt;
use std::sync::Arc;

use super::collision::CollisionCheck;
use crate::error::{Error, Result};
use crate::kinematics::TaskWeights;
use crate::methods::ParamValue;

/// The default position tolerance of every solve \[m\]: the one of
/// `auto`, the recommended method, also used by the Python API's `ik`,
/// `ik_batch` and `ik_trajectory`.
pub const DEFAULT_TOL_POSITION: f64 = 1e-5;
/// The default orientation tolerance of every solve \[rad\] (see
/// [`DEFAULT_TOL_POSITION`]).
pub const DEFAULT_TOL_ORIENTATION: f64 = 1e-4;

/// Options of one solve. Build with `Options::default()` and struct update syntax.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Converged when the position error by FK is at most this \[m\]
    /// ([`DEFAULT_TOL_POSITION`], 1e-5). Every method, `auto` included, uses
    /// exactly this value: a looser one stops earlier, a tighter one later.
    /// The thesis's experiments use 1e-4 (the benchmark passes it).
    pub tol_position: f64,
    /// ... and the orientation error at most this \[rad\]
    /// ([`DEFAULT_TOL_ORIENTATION`], 1e-4; ignored by position-only tasks;
    /// the thesis's experiments use 1e-3).
    pub tol_orientation: f64,
    /// Largest number of steps (default 1000, as the thesis's experiments):
    /// any value in `[0, usize::MAX]`; a long solve stops early through
    /// [`Options::cancel`]. With `trace`, at most [`MAX_TRACE_STEPS`].
    pub max_iter: usize,
    /// Record a [`super::Trace`] of every iteration (default off). Only the
    /// iterative methods record one; the direct ones (`auto`, the analytic
    /// methods) return no trace.
    pub trace: bool,
    /// Weights on the position and orientation rows of the error and Jacobian.
    pub weights: TaskWeights,
    /// Stalled when the error norm has not improved on its best value by a
    /// relative `1e-9` for this many iterations (default 200; 0 disables).
    pub stall_window: usize,
    /// Stalled when a step's largest joint change is at most this [rad or m]
    /// (default 1e-12): the method makes no progress (e.g. the error lies in
    /// the kernel of its inverse operator).
    pub min_step: f64,
    /// Method parameter overrides by name, applied by [`super::solve`]. A
    /// prebuilt [`super::Solver`] carries its own parameters and ignores these.
    pub params: Vec<(String, ParamValue)>,
    /// Asked every [`CANCEL_INTERVAL`] iterations, every restart and every
    /// goal of a batch: once it answers true the solve ends with
    /// [`Error::Cancelled`] (default: never). The Python bindings use it for
    /// Ctrl-C.
    pub cancel: Cancel,
    /// Collision checks (default `None`: none): with a check, converged also
    /// means collision-free by the proxies with its margin (a pair they call
    /// colliding decided on the exact meshes where the collision model keeps
    /// them, `collision/checker/exact.rs`), and the result
    /// carries the distances ([`super::collision`]). `auto` avoids
    /// collisions while it searches; the other methods are judged when
    /// they stop.
    pub collision: Option<CollisionCheck>,
}

/// The most steps a traced solve may take (`max_iter` with `trace`): the
/// trace grows with what is recorded, at most about 33 MB for 16 variables.
pub const MAX_TRACE_STEPS: usize = 100_000;

/// Iterations between two questions to [`Options::cancel`].
pub const CANCEL_INTERVAL: usize = 32;

/// A cancellation hook: `None`, or a function asked whether to stop (it must
/// be cheap: it is called from the solver threads while they work).
#[derive(Clone, Default)]
pub struct Cancel(Option<Arc<dyn Fn() -> bool + Send + Sync>>);

impl Cancel {
    /// A hook that cancels once `f` returns true.
    pub fn new(f: impl Fn() -> bool + Send + Sync + 'static) -> Cancel {
        Cancel(Some(Arc::new(f)))
    }

    /// Whether the hook asks to stop (false without a hook).
    pub fn requested(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f())
    }

    /// [`Error::Cancelled`] if the hook asks to stop.
    pub fn check(&self) -> Result<()> {
        if self.requested() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}

impl fmt::Debug for Cancel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() {
            "Cancel(hook)"
        } else {
            "Cancel(none)"
        })
    }
}

/// Two hooks are equal when both are absent or both are the same function.
impl PartialEq for Cancel {
    fn eq(&self, other: &Cancel) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol_position: DEFAULT_TOL_POSITION,
            tol_orientation: DEFAULT_TOL_ORIENTATION,
            max_iter: 1000,
            trace: false,
            weights: TaskWeights::default(),
            stall_window: 200,
            min_step: 1e-12,
            params: Vec::new(),
            cancel: Cancel::default(),
            collision: None,
        }
    }
}

impl Options {
    /// Checks every number: tolerances finite and `> 0`, `min_step` finite and
    /// `>= 0`, weights finite and `> 0`, `max_iter` at most
    /// [`MAX_TRACE_STEPS`] with `trace` ([`Error::ParameterOutOfRange`]).
    pub fn check(&self) -> Result<()> {
        if self.trace && self.max_iter > MAX_TRACE_STEPS {
            return Err(out_of_range(
                "max_iter",
                self.max_iter as f64,
                &format!(
                    "with trace, must be in [0, {MAX_TRACE_STEPS}] (the trace keeps every step)"
                ),
            ));
        }
        for (name, value) in [
            ("tol_position", self.tol_position),
            ("tol_orientation", self.tol_orientation),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(out_of_range(name, value, "must be finite and > 0"));
            }
        }
        if !(self.min_step.is_finite() && self.min_step >= 0.0) {
            return Err(out_of_range(
                "min_step",
                self.min_step,
                "must be finite and >= 0",
            ));
        }
        self.weights.check()
    }
}

fn out_of_range(name: &str, value: f64, reason: &str) -> Error {
    Error::ParameterOutOfRange {
        name: name.to_string(),
        value,
        reason: reason.to_string(),
    }
}
