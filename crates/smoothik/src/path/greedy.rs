//! The greedy trajectory as a reference chain of path mode's ladder
//! ([`greedy_chain`]): its steps are verified by path mode, those the WAM's
//! analytic continuation made through the continuation's own
//! configurations ([`through_points`], [`super::edges::Tracker::verify_through`]),
//! so that a large step is not searched for again (issue 25 item 5).

use super::budget::Budget;
use super::edges;
use super::ladder::Chain;
use super::PathOptions;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::trajectory::solve_trajectory_with;
use crate::solve::Options;

/// The greedy trajectory from `start` as a chain (its steps are verified by
/// path mode, so its own check of jumps that look continuous is left out;
/// a step of the WAM's analytic continuation is verified through the
/// continuation's configurations, [`through_points`]); where the budget
/// runs out, the waypoints not solved hold the last configuration,
/// unreached.
pub fn greedy_chain(
    model: &Model,
    goals: &[Goal],
    start: &[f64],
    options: &Options,
    path: &PathOptions,
    budget: &Budget,
) -> Result<Chain> {
    let run = solve_trajectory_with(model, goals, start, "auto", options, None, false)?;
    budget.settle(run.ended)?;
    let mut chain = Chain::new(run.result.q, run.result.converged);
    for (through, c) in chain.through.iter_mut().zip(&run.continuations) {
        *through = through_points(c, path.max_step);
    }
    Ok(chain.padded(goals.len(), start))
}

/// The points of a continuation (`(t, q)` in order of `t`, `(0, start)`
/// first and `(1, the waypoint's answer)` last, [`crate::solve::trajectory::GreedyRun::continuations`];
/// empty: none) that a chain's step is verified through: each the first at
/// least [`THROUGH_SPACING`] of `max_step` (largest joint change) from the
/// one kept before it, the ends left out. Dense enough that the verifier's
/// sub-steps between them mostly hold at once (a sub-step that does not is
/// halved, one more midpoint check and two more sub-steps each time).
pub fn through_points(continuation: &[(f64, Vec<f64>)], max_step: f64) -> edges::Inserted {
    let Some(((_, first), inner)) = continuation.split_first() else {
        return Vec::new();
    };
    let inner = &inner[..inner.len().saturating_sub(1)];
    let mut out: edges::Inserted = Vec::new();
    let mut kept = first;
    for (t, q) in inner {
        if edges::largest_change(q, kept) >= THROUGH_SPACING * max_step {
            out.push((*t, q.clone()));
            kept = q;
        }
    }
    out
}

/// The least spacing of [`through_points`], as a fraction of `max_step`.
pub const THROUGH_SPACING: f64 = 0.25;
