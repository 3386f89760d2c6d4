//! The reference chains of path mode's ladder: the greedy trajectory
//! ([`greedy_chain`]), whose steps are verified by path mode, those the
//! WAM's analytic continuation made through the continuation's own
//! configurations ([`through_points`], [`super::edges::Tracker::verify_through`]),
//! so that a large step is not searched for again (issue 25 item 5); and
//! the seeded loop of `auto` ([`seeded_loop`]).

use super::budget::Budget;
use super::edges;
use super::ladder::Chain;
use super::PathOptions;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::trajectory::solve_trajectory_in;
use crate::solve::{Options, Solver, SolverWorkspace};

/// The greedy trajectory from `start` as a chain (its steps are verified by
/// path mode, so its own check of jumps that look continuous is left out;
/// a step of the WAM's analytic continuation is verified through the
/// continuation's configurations, [`through_points`]); where the budget
/// runs out, the waypoints not solved hold the last configuration,
/// unreached. Also, per waypoint, whether its solve proved it to have no
/// within-limits solution ([`crate::solve::trajectory::GreedyRun::unreachable`];
/// false where the budget cut the run). Solves in `ws`.
pub fn greedy_chain(
    model: &Model,
    goals: &[Goal],
    start: &[f64],
    options: &Options,
    path: &PathOptions,
    budget: &Budget,
    ws: &mut SolverWorkspace,
) -> Result<(Chain, Vec<bool>)> {
    let run = solve_trajectory_in(model, goals, start, "auto", options, (None, false), ws)?;
    budget.settle(run.ended)?;
    let mut chain = Chain::new(run.result.q, run.result.converged);
    for (through, c) in chain.through.iter_mut().zip(&run.continuations) {
        *through = through_points(c, path.max_step);
    }
    let mut unreachable = run.unreachable;
    unreachable.resize(goals.len(), false);
    Ok((chain.padded(goals.len(), start), unreachable))
}

/// Each goal solved by `auto` seeded by the previous answer (`start` for
/// the first): the plain loop a user would write, and whether each answer
/// is valid; padded as [`greedy_chain`] where the budget runs out. A
/// waypoint in `proven_unreachable` (the greedy's solve proved that it has
/// no within-limits solution, whatever the seed) is not solved again: it is
/// unreached, holds the previous answer, and the next waypoint is seeded by
/// that answer (so that an unreachable waypoint costs one failing solve,
/// the greedy's, issue 25 item 5). Solves in `ws`.
pub fn seeded_loop(
    model: &Model,
    goals: &[Goal],
    start: &[f64],
    options: &Options,
    (budget, proven_unreachable): (&Budget, &[bool]),
    ws: &mut SolverWorkspace,
) -> Result<Chain> {
    let solver = Solver::with_params("auto", &options.params)?;
    let mut prev = start.to_vec();
    let mut out = (
        Vec::with_capacity(goals.len()),
        Vec::with_capacity(goals.len()),
    );
    for (k, g) in goals.iter().enumerate() {
        if proven_unreachable.get(k) == Some(&true) {
            out.0.push(prev.clone());
            out.1.push(false);
            continue;
        }
        let Some(r) = budget.settle(solver.solve_with(model, g, &prev, options, ws))? else {
            break;
        };
        out.1.push(r.converged && r.within_limits);
        prev.clone_from(&r.q);
        out.0.push(r.q);
    }
    Ok(Chain::new(out.0, out.1).padded(goals.len(), start))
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
