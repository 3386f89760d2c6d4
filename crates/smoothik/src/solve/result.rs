//! The result of a solve: configuration, status, errors by independent FK,
//! the method and parameters used, and the optional trace.

use super::trace::Trace;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::methods::Params;
use crate::model::Model;

pub use crate::model::LIMIT_TOLERANCE;

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Status {
    /// The goal was reached within the tolerances.
    Converged,
    /// `max_iter` steps were taken without converging.
    IterationLimit,
    /// The method stopped making progress (zero step, or no improvement of
    /// the error over the stall window).
    Stalled,
    /// A step or the state became NaN or infinite; `q` is the last finite state.
    NonFinite,
    /// The goal is proven out of reach within the limits by the closed form
    /// of the model's family
    /// ([`ClosedForm::proves_unreachable`](crate::analytic::ClosedForm::proves_unreachable):
    /// a statement about every configuration, never the end of a search);
    /// `q` is the start (direct solvers) or the best configuration found.
    Unreachable,
    /// A solve with a time or restart budget used it up without converging
    /// (a direct solver: its search over a free parameter found nothing at
    /// its step), and no proof says the goal is out of reach; `q` is the
    /// best configuration found.
    Budget,
    /// The goal was met only in collision: every candidate found that
    /// meets it within limits collides (by the proxies, with the margin;
    /// [`super::collision`]); `q` is the best of them (the largest
    /// [`IkResult::distance`]).
    Collision,
}

impl Status {
    /// The name used by the bindings: `converged`, `iteration_limit`,
    /// `stalled`, `non_finite`, `unreachable`, `budget`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::IterationLimit => "iteration_limit",
            Status::Stalled => "stalled",
            Status::NonFinite => "non_finite",
            Status::Unreachable => "unreachable",
            Status::Budget => "budget",
            Status::Collision => "collision",
        }
    }
}

/// How a solve ended: its status and the number of steps taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stop {
    /// Why it stopped.
    pub status: Status,
    /// Steps taken.
    pub iterations: usize,
}

/// The outcome of one solve.
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// Final configuration (dof entries) [rad or m].
    pub q: Vec<f64>,
    /// Why the solve stopped.
    pub status: Status,
    /// `status == Converged`.
    pub converged: bool,
    /// Whether `q` is within every joint limit ([`Model::respects_limits`]:
    /// slack [`LIMIT_TOLERANCE`], the rule of every flag and of the
    /// bindings' `Robot.within_limits`).
    pub within_limits: bool,
    /// Whether the start `q0` was within the limits (a start outside is
    /// allowed, and flagged here).
    pub q0_within_limits: bool,
    /// Steps taken.
    pub iterations: usize,
    /// Final position error by independent FK \[m\]
    /// ([`crate::kinematics::task::goal_distance`]).
    pub position_error: f64,
    /// Final orientation error by independent FK \[rad\] (0 for position tasks).
    pub orientation_error: f64,
    /// Method id.
    pub method: &'static str,
    /// The parameters used (defaults plus overrides).
    pub params: Params,
    /// Per-iteration trace, when asked for.
    pub trace: Option<Trace>,
    /// With collision checks ([`super::Options::collision`]): the least
    /// signed distance at `q` over every checked pair less the margin \[m\]
    /// (`>= 0` collision-free, `< 0` in collision, `inf` when no pair is
    /// checked; [`super::collision`]); `None` without checks.
    pub distance: Option<f64>,
    /// The same at the start `q0` (`< 0`: the start is in collision, which
    /// is allowed; the solver still searches); `None` without checks.
    pub start_distance: Option<f64>,
}

impl IkResult {
    /// A result for `q`, with the errors measured by independent FK and the
    /// limit flags computed from `model`; used by the loop and by direct
    /// (e.g. analytic) solvers. Continuous joints are moved by whole turns
    /// to the value nearest to `q0` ([`super::wrap`]).
    pub fn new(
        model: &Model,
        goal: &Goal,
        q: Vec<f64>,
        q0: &[f64],
        stop: Stop,
        params: Params,
        trace: Option<Trace>,
    ) -> IkResult {
        let Stop { status, iterations } = stop;
        let q = super::wrap::continuous_nearest(model, q, q0);
        let (position_error, orientation_error) = goal_distance(goal, &tool_pose(model, &q));
        IkResult {
            within_limits: model.respects_limits(&q),
            q0_within_limits: model.respects_limits(q0),
            q,
            status,
            converged: status == Status::Converged,
            iterations,
            position_error,
            orientation_error,
            method: params.method().id,
            params,
            trace,
            distance: None,
            start_distance: None,
        }
    }
}
