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

/// The points of an analytic continuation (one configuration per sub-pose,
/// the last the waypoint's; empty: none) that a chain's step is verified
/// through: `(i / sub_poses, q_i)`, each the first at least `max_step / 2`
/// (largest joint change) from the one kept before it, the ends left out.
pub fn through_points(continuation: &[Vec<f64>], max_step: f64) -> edges::Inserted {
    let Some(sub) = continuation.len().checked_sub(1).filter(|&s| s > 0) else {
        return Vec::new();
    };
    let mut out: edges::Inserted = Vec::new();
    let mut kept = &continuation[0];
    for (i, q) in continuation.iter().enumerate().take(sub).skip(1) {
        if edges::largest_change(q, kept) >= 0.5 * max_step {
            out.push((i as f64 / sub as f64, q.clone()));
            kept = q;
        }
    }
    out
}
