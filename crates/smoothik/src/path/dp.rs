//! The dynamic programme over the ladder: fewest reconfigurations first,
//! then the joint cost; and the result assembled from the chosen nodes.

use super::interpolate::goal_between;
use super::ladder::{Ladder, Link};
use super::result::{Established, PathResult, Reconfiguration, Step};
use super::PathOptions;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::{Options, LIMIT_TOLERANCE};

/// The best way into one node: reconfigurations, cost, and where from
/// (previous node, and the link index when continuous).
#[derive(Debug, Clone, Copy)]
struct Score {
    breaks: usize,
    cost: f64,
    from: usize,
    link: Option<usize>,
    /// The self-motion edge (index into `ladder.selfs[k]`) into this node,
    /// `None` when the path arrives here from the previous layer.
    selfm: Option<usize>,
}

impl Score {
    fn better(&self, other: &Score) -> bool {
        (self.breaks, self.cost) < (other.breaks, other.cost)
    }
}

/// The chosen node per layer and, per layer, the link used into it (None: a jump).
pub struct Choice {
    /// Node index per layer.
    pub nodes: Vec<usize>,
    /// Link index into each layer, `None` for a jump (or no start).
    pub links: Vec<Option<usize>>,
    /// Per layer, the self-motion edges taken there (indices into
    /// `ladder.selfs[k]`, in order), from the node the path arrives at to
    /// `nodes[k]`.
    pub self_moves: Vec<Vec<usize>>,
    /// The reconfigurations of the chosen path.
    pub breaks: usize,
}

impl Choice {
    /// The node the path arrives at in layer `k` (before its self-motion).
    pub fn arrival(&self, ladder: &Ladder, k: usize) -> usize {
        self.self_moves[k]
            .first()
            .map_or(self.nodes[k], |&si| ladder.selfs[k][si].from)
    }
}

/// Runs the programme; `start` is whether a `q0` is given.
pub fn choose(ladder: &Ladder, start: Option<&[f64]>, opts: &PathOptions) -> Choice {
    let n = ladder.layers.len();
    let mut scores: Vec<Vec<Score>> = Vec::with_capacity(n);
    for k in 0..n {
        let layer = &ladder.layers[k];
        let mut row: Vec<Score> = Vec::with_capacity(layer.len());
        for (to, node) in layer.iter().enumerate() {
            let mut best = Score {
                breaks: usize::MAX,
                cost: f64::INFINITY,
                from: 0,
                link: None,
                selfm: None,
            };
            let prev: Vec<(&[f64], bool, Score)> = if k == 0 {
                match start {
                    Some(q0) => vec![(q0, true, zero())],
                    None => {
                        row.push(zero());
                        continue;
                    }
                }
            } else {
                ladder.layers[k - 1]
                    .iter()
                    .zip(&scores[k - 1])
                    .map(|(p, s)| (p.q.as_slice(), p.reached, *s))
                    .collect()
            };
            for (from, (qa, reached, s)) in prev.iter().enumerate() {
                let gap = !(*reached && node.reached);
                let jump = Score {
                    breaks: s.breaks + usize::from(!gap),
                    cost: opts.combine(s.cost, opts.step_cost(qa, &node.q)),
                    from,
                    link: None,
                    selfm: None,
                };
                if jump.better(&best) {
                    best = jump;
                }
            }
            for (li, link) in ladder.links[k]
                .iter()
                .enumerate()
                .filter(|(_, l)| l.to == to)
            {
                let s = prev[link.from].2;
                let via = Score {
                    breaks: s.breaks,
                    cost: opts.combine(s.cost, link.edge.cost),
                    from: link.from,
                    link: Some(li),
                    selfm: None,
                };
                if via.better(&best) {
                    best = via;
                }
            }
            row.push(best);
        }
        settle(&mut row, &ladder.selfs[k], opts);
        scores.push(row);
    }
    let last = &scores[n - 1];
    let mut at = (0..last.len()).fold(0, |b, i| if last[i].better(&last[b]) { i } else { b });
    let breaks = last[at].breaks;
    let mut nodes = vec![0; n];
    let mut links = vec![None; n];
    let mut self_moves = vec![Vec::new(); n];
    for k in (0..n).rev() {
        nodes[k] = at;
        while let Some(si) = scores[k][at].selfm {
            self_moves[k].push(si);
            at = ladder.selfs[k][si].from;
        }
        self_moves[k].reverse();
        links[k] = scores[k][at].link;
        at = scores[k][at].from;
    }
    Choice {
        nodes,
        links,
        self_moves,
        breaks,
    }
}

/// Relaxes the self-motion edges of one layer (Bellman-Ford: the layer is
/// small, costs are non-negative and improvements strict, so it ends): a
/// node reached by moving along the self-motion from another keeps that
/// one's reconfigurations and adds the edge's joint cost.
fn settle(row: &mut [Score], selfs: &[super::ladder::Link], opts: &PathOptions) {
    for _ in 0..row.len() {
        let mut changed = false;
        for (si, l) in selfs.iter().enumerate() {
            let s = row[l.from];
            if s.breaks == usize::MAX {
                continue;
            }
            let via = Score {
                breaks: s.breaks,
                cost: opts.combine(s.cost, l.edge.cost),
                from: s.from,
                link: s.link,
                selfm: Some(si),
            };
            if via.better(&row[l.to]) {
                row[l.to] = via;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

fn zero() -> Score {
    Score {
        breaks: 0,
        cost: 0.0,
        from: 0,
        link: None,
        selfm: None,
    }
}

/// What the result is assembled from.
pub struct Assembly<'a> {
    /// The robot.
    pub model: &'a Model,
    /// The goals.
    pub goals: &'a [Goal],
    /// The start and its goal.
    pub start: Option<(&'a [f64], Goal)>,
    /// Tolerances for `reached`.
    pub options: &'a Options,
    /// Whether self-motion edges were searched at the breaks (recorded in
    /// each [`Reconfiguration`]).
    pub self_motion: bool,
}

/// The result of the chosen nodes; reconfigurations established as
/// [`Established::Exhaustive`] (the caller upgrades those an analytic check proves).
pub fn assemble(a: &Assembly<'_>, ladder: &Ladder, choice: &Choice) -> PathResult {
    let n = a.goals.len();
    let mut out = PathResult {
        q: Vec::with_capacity(n),
        source: Vec::with_capacity(n),
        rows: Vec::with_capacity(n),
        reached: Vec::with_capacity(n),
        position_errors: Vec::with_capacity(n),
        orientation_errors: Vec::with_capacity(n),
        steps: Vec::with_capacity(n),
        reconfigurations: Vec::new(),
        unreachable: Vec::new(),
        path_length: 0.0,
        complete: !ladder.incomplete,
        candidates: ladder.layers.iter().map(Vec::len).collect(),
        minimum_reconfigurations: None,
        collision: None,
    };
    let mut prev: Option<(Vec<f64>, Goal, bool)> = a.start.map(|(q, g)| (q.to_vec(), g, true));
    for k in 0..n {
        let node = &ladder.layers[k][choice.arrival(ladder, k)];
        let goal = a.goals[k];
        let link: Option<&Link> = choice.links[k].map(|i| &ladder.links[k][i]);
        if let (Some(link), Some((_, ga, _))) = (link, prev.clone()) {
            for (t, q) in &link.edge.inserted {
                let g = goal_between(&ga, &goal, *t);
                push_row(
                    a,
                    &mut out,
                    &mut prev,
                    q,
                    g,
                    k as f64 - 1.0 + t,
                    true,
                    false,
                );
            }
        }
        let continuous = link.is_some() || prev.is_none();
        if !continuous && node.reached && prev.as_ref().is_some_and(|p| p.2) {
            let reason = ladder_reason(ladder, k, choice);
            out.reconfigurations.push(Reconfiguration {
                row: out.q.len(),
                waypoint: k,
                reason,
                established: Established::Exhaustive,
                self_motion: a.self_motion,
            });
        }
        out.rows.push(out.q.len());
        push_row(
            a, &mut out, &mut prev, &node.q, goal, k as f64, continuous, false,
        );
        if let Some(p) = prev.as_mut() {
            p.2 = node.reached;
        }
        for &si in &choice.self_moves[k] {
            let l = &ladder.selfs[k][si];
            for (_, q) in &l.edge.inserted {
                push_row(a, &mut out, &mut prev, q, goal, k as f64, true, true);
            }
            let q = &ladder.layers[k][l.to].q;
            push_row(a, &mut out, &mut prev, q, goal, k as f64, true, true);
        }
        let (dp, dr) = goal_distance(&goal, &tool_pose(a.model, &node.q));
        let reached = dp <= a.options.tol_position
            && dr <= a.options.tol_orientation
            && a.model.within_limits(&node.q, LIMIT_TOLERANCE);
        out.reached.push(reached);
        out.position_errors.push(dp);
        out.orientation_errors.push(dr);
        if !reached {
            out.unreachable.push(k);
        }
    }
    out
}

fn ladder_reason(ladder: &Ladder, k: usize, choice: &Choice) -> super::result::BreakReason {
    if k == 0 {
        return super::result::BreakReason::TrackingLost;
    }
    ladder.layers[k - 1][choice.nodes[k - 1]]
        .fail
        .unwrap_or(super::result::BreakReason::Deviation)
}

#[allow(clippy::too_many_arguments)]
fn push_row(
    a: &Assembly<'_>,
    out: &mut PathResult,
    prev: &mut Option<(Vec<f64>, Goal, bool)>,
    q: &[f64],
    goal: Goal,
    source: f64,
    continuous: bool,
    self_motion: bool,
) {
    let step = match prev.as_ref() {
        None => Step {
            continuous: true,
            largest_step: 0.0,
            position_deviation: 0.0,
            orientation_deviation: 0.0,
            self_motion: false,
        },
        Some((qp, gp, _)) => {
            let mid: Vec<f64> = qp.iter().zip(q).map(|(x, y)| 0.5 * (x + y)).collect();
            let (dp, dr) = goal_distance(&goal_between(gp, &goal, 0.5), &tool_pose(a.model, &mid));
            out.path_length += qp
                .iter()
                .zip(q)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt();
            Step {
                continuous,
                largest_step: super::edges::largest_change(qp, q),
                position_deviation: dp,
                orientation_deviation: dr,
                self_motion,
            }
        }
    };
    out.q.push(q.to_vec());
    out.source.push(source);
    out.steps.push(step);
    let reached = prev.as_ref().map_or(true, |p| p.2);
    *prev = Some((q.to_vec(), goal, reached));
}
