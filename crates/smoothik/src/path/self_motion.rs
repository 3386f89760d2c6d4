//! Self-motion edges: a redundant arm (more joints than the task's
//! dimension) may hold a waypoint's pose while its joints move along the
//! self-motion, from the piece of the solution set the path arrives on to
//! another that goes on continuously. The issue counts a reconfiguration
//! only where every continuous path within limits breaks, so such a motion
//! is not one.
//!
//! An edge between two candidates `qa`, `qb` of the same waypoint is
//! verified by [`Tracker::verify`] with the segment from the waypoint's
//! goal to itself: the joint interpolation between them is projected back
//! onto the held goal by the same local solves, midpoints inserted where it
//! strays, with the standard of [`super::edges`] (the pose within the
//! precision along every sub-step, every point within limits, each
//! sub-step on one branch). The target of every sub-step is the held pose
//! itself, so the tool's ideal motion has no Cartesian deviation.
//!
//! Lazily: only at the breaks of the chosen path, so a path without breaks
//! costs nothing more. At a jump into waypoint `k`, edges are tried at
//! waypoint `k - 1` from the chosen candidate to each other candidate
//! with a verified edge to waypoint `k`, and at waypoint `k` from each
//! candidate with a verified edge from the chosen one at `k - 1` to the
//! candidate jumped to; the programme is run again with those verified,
//! and so on until no untried pair is left at the remaining breaks.
//! "Other candidate" is not tested for being on another connected piece
//! of the self-motion (path mode has no piece labels for a generic arm):
//! an edge between two candidates of one piece is merely a costlier
//! alternative the programme does not take.

use std::collections::HashSet;

use super::dp::{self, Choice};
use super::edges::{largest_change, Tracker};
use super::ladder::{Ladder, Link};
use super::PathOptions;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;

/// Whether self-motion edges are searched for `model` and these goals:
/// [`PathOptions::self_motion`] and more joints than the task's dimension.
pub fn applies(model: &Model, goals: &[Goal], opts: &PathOptions) -> bool {
    opts.self_motion && goals.first().is_some_and(|g| model.dof() > g.task().dim())
}

/// Adds verified self-motion edges at the breaks of `choice` (see the
/// module) and returns the programme's choice over the ladder with them.
pub fn resolve(
    ladder: &mut Ladder,
    mut choice: Choice,
    tracker: &mut Tracker<'_>,
    goals: &[Goal],
    q0: Option<&[f64]>,
    opts: &PathOptions,
) -> Result<Choice> {
    let mut tried: HashSet<(usize, usize, usize)> = HashSet::new();
    while choice.breaks > 0 {
        let mut added = false;
        for (k, pairs) in candidate_pairs(ladder, &choice) {
            for (a, b) in pairs {
                if !tried.insert((k, a, b)) {
                    continue;
                }
                let (qa, qb) = (&ladder.layers[k][a].q, &ladder.layers[k][b].q);
                if let Ok(edge) = tracker.verify(qa, qb, &goals[k], &goals[k], opts.max_depth)? {
                    ladder.selfs[k].push(Link {
                        from: a,
                        to: b,
                        edge,
                    });
                    added = true;
                }
            }
        }
        if !added {
            break;
        }
        choice = dp::choose(ladder, q0, opts);
    }
    Ok(choice)
}

/// Per layer, the pairs `(from, to)` to try at the breaks of `choice`,
/// nearest first.
fn candidate_pairs(ladder: &Ladder, choice: &Choice) -> Vec<(usize, Vec<(usize, usize)>)> {
    let mut out = Vec::new();
    for k in 0..ladder.layers.len() {
        if choice.links[k].is_some() {
            continue;
        }
        let to = choice.arrival(ladder, k);
        if !ladder.layers[k][to].reached {
            continue;
        }
        if k > 0 {
            let a = choice.nodes[k - 1];
            if !ladder.layers[k - 1][a].reached {
                continue;
            }
            let mut bs: Vec<usize> = (0..ladder.layers[k - 1].len())
                .filter(|&b| b != a && ladder.layers[k - 1][b].reached)
                .filter(|&b| ladder.links[k].iter().any(|l| l.from == b))
                .collect();
            sort_near(&ladder.layers[k - 1], a, &mut bs);
            out.push((k - 1, bs.into_iter().map(|b| (a, b)).collect()));
        }
        // At layer k: arrive continuously from the chosen node before
        // (the start for k = 0), then move to the candidate jumped to.
        let p = if k == 0 { 0 } else { choice.nodes[k - 1] };
        let mut cs: Vec<usize> = ladder.links[k]
            .iter()
            .filter(|l| l.from == p && l.to != to && ladder.layers[k][l.to].reached)
            .map(|l| l.to)
            .collect();
        cs.sort_unstable();
        cs.dedup();
        sort_near(&ladder.layers[k], to, &mut cs);
        out.push((k, cs.into_iter().map(|c| (c, to)).collect()));
    }
    out
}

fn sort_near(layer: &[super::ladder::Node], a: usize, bs: &mut [usize]) {
    bs.sort_by(|&x, &y| {
        largest_change(&layer[a].q, &layer[x].q).total_cmp(&largest_change(&layer[a].q, &layer[y].q))
    });
}
