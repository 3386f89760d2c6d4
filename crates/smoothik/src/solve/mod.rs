//! The one solver loop of every iterative method, its options, stop rules,
//! result and trace; the registry of every solver id ([`registry`]), the
//! direct solvers ([`direct`]), `auto` ([`auto`]), batches and trajectories.
//!
//! ```
//! use smoothik::kinematics::Goal;
//! use smoothik::model::robots;
//! use smoothik::solve::{solve, Options};
//! use nalgebra::Vector2;
//!
//! let arm = robots::planar4r();
//! let goal = Goal::PlanarPosition(Vector2::new(0.5, 0.4));
//! let res = solve(&arm, &goal, "smooth", &[0.1, 0.2, 0.3, 0.1], &Options::default()).unwrap();
//! assert!(res.converged && res.within_limits);
//! assert!(res.position_error < 1e-4);
//! ```
//!
//! Stop rules, checked at every state in this order: `converged` (position
//! and orientation errors by FK within the tolerances), `stalled` (the last
//! step was at most `min_step`, or no improvement of the error over
//! `stall_window` iterations), `iteration_limit` (`max_iter` steps taken);
//! `non_finite` as soon as an error, a step or the next state is not finite
//! (that step is not applied).

pub mod auto;
pub mod batch;
pub mod collision;
pub mod direct;
pub mod iterate;
pub mod options;
pub mod registry;
pub mod result;
pub mod solver;
pub mod stop;
pub mod trace;
mod track;
pub mod trajectory;
mod trajectory_result;
pub mod validate;
pub mod workspace;
pub mod wrap;

pub use collision::{CollisionCheck, CollisionScratch};
pub use options::{Options, DEFAULT_TOL_ORIENTATION, DEFAULT_TOL_POSITION};
pub use result::{IkResult, Status, Stop, LIMIT_TOLERANCE};
pub use solver::Solver;
pub use trace::Trace;
pub use workspace::SolverWorkspace;

use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;

/// Solves `goal` for `model` from `q0` with the method `method` (an id of
/// [`registry::ids`]; `"auto"` is the recommended default, the thesis's
/// methods are there by name) and the parameter overrides in `options.params`.
/// Converged means FK confirms `options.tol_position` \[m\] and
/// `options.tol_orientation` \[rad\] (defaults [`DEFAULT_TOL_POSITION`],
/// [`DEFAULT_TOL_ORIENTATION`]), the same for every method.
///
/// Errors: [`crate::Error::UnknownMethod`] (lists the ids),
/// [`crate::Error::UnknownParameter`], [`crate::Error::ParameterOutOfRange`],
/// [`crate::Error::TaskMismatch`], [`crate::Error::WrongLength`],
/// [`crate::Error::NonFinite`].
pub fn solve(
    model: &Model,
    goal: &Goal,
    method: &str,
    q0: &[f64],
    options: &Options,
) -> Result<IkResult> {
    Solver::with_params(method, &options.params)?.solve(model, goal, q0, options)
}
