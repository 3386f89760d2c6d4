//! Solver options: tolerances, iteration limit, stop rules, trace, weights
//! and per-call method parameters.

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
    /// Largest number of steps (default 1000, as the thesis's experiments).
    pub max_iter: usize,
    /// Record a [`super::Trace`] of every iteration (default off).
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
        }
    }
}

impl Options {
    /// Checks every number: tolerances finite and `> 0`, `min_step` finite and
    /// `>= 0`, weights finite and `> 0` ([`Error::ParameterOutOfRange`]).
    pub fn check(&self) -> Result<()> {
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
