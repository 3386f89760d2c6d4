//! Self-motion edges: a redundant arm (more joints than the task's
//! dimension) may hold a waypoint's pose while its joints move along the
//! self-motion, from the piece of the solution set the path arrives on to
//! another that goes on continuously. The issue counts a reconfiguration
//! only where every continuous path within limits breaks, so such a motion
//! is not one.
//!
//! Every self-motion edge is verified sub-step by sub-step with the
//! standard of [`super::edges`], the segment of each sub-step the held
//! goal to itself ([`Tracker::hold`], [`Tracker::hold_step`]): the pose
//! within the precision along the whole sub-step, every point within
//! limits, the projected midpoint on the same branch, midpoints inserted
//! where needed. The target is the held pose itself, so the tool's ideal
//! motion has no Cartesian deviation.
//!
//! Lazily: only at the breaks of the chosen path, so a path without breaks
//! costs nothing more. At a jump into waypoint `k`:
//!
//! 1. pairs of existing candidates: at waypoint `k - 1` from the chosen
//!    candidate to each other one with a verified edge to waypoint `k`,
//!    and at waypoint `k` from each candidate with a verified edge from the
//!    chosen one at `k - 1` to the candidate jumped to ([`Tracker::hold`],
//!    a march of projected steps towards the target);
//! 2. where no pair verifies: walks along the self-motion of the chosen
//!    candidate at `k - 1`, then `k - 2`, ... (up to
//!    [`PathOptions::backtrack`] back), both ways, turning where a walk
//!    stalls (a limit, a branch point); each point of a walk is tracked to
//!    the next waypoint and on, and where that succeeds it joins the
//!    ladder with the walk as its self-motion edge.
//!
//! The programme is run again after each round, until the path has no
//! break or nothing new is found. "Other candidate" is not tested for
//! being on another connected piece of the self-motion (path mode has no
//! piece labels for a generic arm): an edge between two candidates of one
//! piece is merely a costlier alternative. A walk follows one curve of the
//! self-motion from its start (turning at most [`MAX_TURNS`] times), so a
//! break still reported is one this search did not remove, not one proven
//! needed.

use std::collections::HashSet;

use super::candidates::find_close;
use super::dp::{self, Choice};
use super::edges::{largest_change, Edge, Inserted, Tracker, PAIR_DEPTH};
use super::hold::MAX_HOLD_STEPS;
use super::ladder::Node;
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
    let mut explored: HashSet<(usize, usize)> = HashSet::new();
    while choice.breaks > 0 {
        let mut added = false;
        for (k, pairs) in candidate_pairs(ladder, &choice) {
            for (a, b) in pairs {
                if !tried.insert((k, a, b)) {
                    continue;
                }
                let (qa, qb) = (&ladder.layers[k][a].q, &ladder.layers[k][b].q);
                if let Ok(edge) = tracker.hold(qa, qb, &goals[k])? {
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
            'breaks: for k in 1..ladder.layers.len() {
                if !is_break(ladder, &choice, k) {
                    continue;
                }
                let lo = (k - 1).saturating_sub(opts.backtrack);
                for j in (lo..k).rev() {
                    let a = choice.nodes[j];
                    if ladder.layers[j][a].reached && explored.insert((j, a)) {
                        added |= explore(ladder, tracker, goals, j, a, opts)?;
                        if added {
                            break 'breaks;
                        }
                    }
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
        largest_change(&layer[a].q, &layer[x].q)
            .total_cmp(&largest_change(&layer[a].q, &layer[y].q))
    });
}

/// Whether the chosen path jumps into layer `k` between two reached nodes.
fn is_break(ladder: &Ladder, choice: &Choice, k: usize) -> bool {
    k > 0
        && choice.links[k].is_none()
        && ladder.layers[k][choice.arrival(ladder, k)].reached
        && ladder.layers[k - 1][choice.nodes[k - 1]].reached
}

/// Most configurations of one explored self-motion joined to the next
/// waypoint (the walks of the module).
pub const MAX_BRANCHES: usize = 8;

/// Most turns of one walk along a self-motion (see the module).
pub const MAX_TURNS: usize = 3;

/// The direction (largest joint change `step`) in which `q` moves along
/// the self-motion of `goal` the most when one joint at a time is moved by
/// `step` either way and projected back (`None`: none moves it); with
/// `not_back`, directions going back along it are skipped.
fn probe(
    tracker: &mut Tracker<'_>,
    q: &[f64],
    goal: &Goal,
    not_back: Option<&[f64]>,
    step: f64,
) -> Result<Option<Vec<f64>>> {
    let mut best: Option<(f64, Vec<f64>)> = None;
    for j in 0..q.len() {
        for sign in [1.0, -1.0] {
            let mut seed = q.to_vec();
            seed[j] += sign * step;
            if let Ok((p, _)) = tracker.hold_step(q, &seed, goal)? {
                let moved = largest_change(&p, q);
                let d = scaled(q, &p, step);
                let back = not_back.is_some_and(|b| {
                    let dot: f64 = b.iter().zip(&d).map(|(x, y)| x * y).sum();
                    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
                    let nd: f64 = d.iter().map(|x| x * x).sum::<f64>().sqrt();
                    dot < -0.5 * nb * nd
                });
                if !back && moved > 0.02 * step && best.as_ref().map_or(true, |b| moved > b.0) {
                    best = Some((moved, d));
                }
            }
        }
    }
    Ok(best.map(|b| b.1))
}

/// Walks the self-motion of layer `k`'s goal from its node `a`, both ways
/// (a step of `max_step` along the secant, projected onto the goal and
/// verified, [`Tracker::hold_step`]; the first direction found by moving
/// one joint at a time), until the walk stalls (a limit, a singularity) or
/// closes; at each point it tracks the configuration to waypoint `k + 1`,
/// and where that succeeds onto a configuration not met yet, adds the point
/// to layer `k` with the self-motion edge from `a`, and the tracked one to
/// layer `k + 1` (merged with a close candidate when their step verifies),
/// tracked forward until it meets a candidate or fails. Whether anything
/// was added.
fn explore(
    ladder: &mut Ladder,
    tracker: &mut Tracker<'_>,
    goals: &[Goal],
    k: usize,
    a: usize,
    opts: &PathOptions,
) -> Result<bool> {
    let (g, gn) = (goals[k], goals[k + 1]);
    let qa = ladder.layers[k][a].q.clone();
    let step = opts.max_step;
    let first = probe(tracker, &qa, &g, None, step)?;
    let Some(d) = first else {
        return Ok(false);
    };
    let back: Vec<f64> = d.iter().map(|x| -x).collect();
    let mut met: Vec<Vec<f64>> = Vec::new();
    for d in [d, back] {
        let (mut cur, mut dir) = (qa.clone(), d);
        let (mut pts, mut cost): (Inserted, f64) = (Vec::new(), 0.0);
        let mut turns = 0;
        for i in 0..MAX_HOLD_STEPS {
            let seed: Vec<f64> = cur.iter().zip(&dir).map(|(c, d)| c + d).collect();
            let stuck = match tracker.hold_step(&cur, &seed, &g)? {
                Ok((next, _)) => largest_change(&next, &cur) < 0.2 * step,
                Err(_) => true,
            };
            if stuck && turns < MAX_TURNS {
                // A limit or a branch point (a singular configuration
                // where two self-motion curves cross): turn onto another
                // direction, not back.
                turns += 1;
                if let Some(d) = probe(tracker, &cur, &g, Some(&dir), step)? {
                    dir = d;
                }
            }
            let seed: Vec<f64> = cur.iter().zip(&dir).map(|(c, d)| c + d).collect();
            let Ok((next, edge)) = tracker.hold_step(&cur, &seed, &g)? else {
                break;
            };
            if largest_change(&next, &cur) < 0.2 * step {
                break;
            }
            pts.extend(edge.inserted);
            cost = opts.combine(cost, edge.cost);
            dir = scaled(&cur, &next, step);
            cur = next;
            if i > 2 && largest_change(&cur, &qa) < step {
                break;
            }
            if let Ok((qn, onward)) = tracker.track(&cur, &g, &gn)? {
                if find_close(&met, &qn, opts.min_separation).is_none() {
                    met.push(qn.clone());
                    let held = Edge {
                        inserted: pts.clone(),
                        cost,
                    };
                    attach(ladder, tracker, goals, k, a, &cur, held, qn, onward, opts)?;
                    if met.len() >= MAX_BRANCHES {
                        return Ok(true);
                    }
                }
            }
            pts.push((0.0, cur.clone()));
        }
    }
    Ok(!met.is_empty())
}

/// The step from `a` to `b` scaled to a largest joint change of `step`.
fn scaled(a: &[f64], b: &[f64], step: f64) -> Vec<f64> {
    let f = step / largest_change(a, b).max(1e-12);
    a.iter().zip(b).map(|(x, y)| f * (y - x)).collect()
}

/// Adds `q` to layer `k` with the self-motion `held` from node `a`, `qn`
/// to layer `k + 1` with the verified step `onward`, and tracks on (see
/// [`explore`]).
#[allow(clippy::too_many_arguments)]
fn attach(
    ladder: &mut Ladder,
    tracker: &mut Tracker<'_>,
    goals: &[Goal],
    k: usize,
    a: usize,
    q: &[f64],
    held: Edge,
    qn: Vec<f64>,
    onward: Edge,
    opts: &PathOptions,
) -> Result<()> {
    let from = push_node(ladder, k, q.to_vec());
    ladder.selfs[k].push(Link {
        from: a,
        to: from,
        edge: held,
    });
    let (mut j, mut from, mut q, mut edge) = (k + 1, from, qn, onward);
    loop {
        let qs: Vec<Vec<f64>> = ladder.layers[j].iter().map(|n| n.q.clone()).collect();
        if let Some(i) = find_close(&qs, &q, opts.min_separation) {
            let qp = ladder.layers[j - 1][from].q.clone();
            let (gp, gj) = (goals[j - 1], goals[j]);
            if let Ok(e) = tracker.verify(&qp, &qs[i], &gp, &gj, PAIR_DEPTH)? {
                ladder.links[j].push(Link {
                    from,
                    to: i,
                    edge: e,
                });
                return Ok(());
            }
        }
        let to = push_node(ladder, j, q.clone());
        ladder.links[j].push(Link { from, to, edge });
        if j + 1 >= goals.len() {
            return Ok(());
        }
        match tracker.track(&q, &goals[j], &goals[j + 1])? {
            Ok((qn, e)) => (j, from, q, edge) = (j + 1, to, qn, e),
            Err(reason) => {
                ladder.layers[j][to].fail = Some(reason);
                return Ok(());
            }
        }
    }
}

fn push_node(ladder: &mut Ladder, k: usize, q: Vec<f64>) -> usize {
    ladder.layers[k].push(Node {
        q,
        reached: true,
        fail: None,
    });
    ladder.layers[k].len() - 1
}
