//! The ladder: candidates per waypoint and the verified edges between
//! consecutive waypoints' candidates.
//!
//! Built forward, waypoint by waypoint: the reference paths'
//! configurations (the greedy trajectory of [`crate::solve::trajectory`]
//! and a seeded loop of `auto`, kept whole with their verified steps) and the candidates of the source at the
//! first waypoint; every candidate tracked to the next waypoint (its end
//! merged with a candidate there within `min_separation`, else added); the
//! reference paths' steps and every pair of candidates closer than `pair_radius`
//! verified; fresh candidates from the source every `reseed_every`
//! waypoints and wherever a candidate's tracking failed, each tracked
//! backward until it meets a candidate, so that a branch found late is
//! joined to the earlier waypoints.

use super::candidates::{find_close, CandidateSource};
use super::edges::{largest_change, Edge, Inserted, Tracker, PAIR_DEPTH};
use super::result::BreakReason;
use super::PathOptions;
use crate::error::Result;
use crate::kinematics::Goal;

/// A candidate configuration of one waypoint.
#[derive(Debug, Clone)]
pub struct Node {
    /// Joint values [rad or m].
    pub q: Vec<f64>,
    /// Within tolerance and limits (false only for the placeholder of an
    /// unreachable waypoint).
    pub reached: bool,
    /// Why tracking from it to the next waypoint failed, if it did.
    pub fail: Option<BreakReason>,
}

/// A verified edge from node `from` of the previous layer (or the start) to node `to`.
#[derive(Debug, Clone)]
pub struct Link {
    /// Node index in the previous layer (0 for the start).
    pub from: usize,
    /// Node index in this layer.
    pub to: usize,
    /// The verified motion.
    pub edge: Edge,
}

/// Candidates per waypoint and the links into each layer.
pub struct Ladder {
    /// `layers[k]`: the candidates of waypoint `k`.
    pub layers: Vec<Vec<Node>>,
    /// `links[k]`: verified edges from layer `k - 1` (from the start for `k = 0`) into layer `k`.
    pub links: Vec<Vec<Link>>,
    /// `selfs[k]`: verified self-motion edges between two candidates of
    /// layer `k` holding waypoint `k`'s goal (both indices in layer `k`;
    /// added lazily at breaks, [`super::self_motion`]).
    pub selfs: Vec<Vec<Link>>,
    /// A budget ran out before the ladder was complete.
    pub incomplete: bool,
}

/// A reference path kept whole in the ladder (the greedy trajectory, a
/// seeded loop of `auto`, the minimum's path).
#[derive(Debug, Clone, Default)]
pub struct Chain {
    /// Per waypoint, its configuration [rad or m].
    pub q: Vec<Vec<f64>>,
    /// Per waypoint, whether it reaches the waypoint within limits.
    pub reached: Vec<bool>,
    /// Per waypoint, points `(t, q)` of a continuous motion into it from
    /// the chain's previous configuration that are already known (the
    /// WAM's analytic continuation: exact solutions at the fractions `t` of
    /// the segment), in order; empty where none is known. Its step is
    /// verified through them ([`Tracker::verify_through`]).
    pub through: Vec<Inserted>,
}

impl Chain {
    /// A chain of `q` and `reached` with no known points.
    pub fn new(q: Vec<Vec<f64>>, reached: Vec<bool>) -> Chain {
        let through = vec![Vec::new(); q.len()];
        Chain {
            q,
            reached,
            through,
        }
    }

    /// Extended to `n` waypoints by its last configuration (`start` when
    /// empty), unreached.
    pub fn padded(mut self, n: usize, start: &[f64]) -> Chain {
        let last = self.q.last().map_or_else(|| start.to_vec(), Clone::clone);
        self.q.resize(n, last);
        self.reached.resize(n, false);
        self.through.resize(n, Vec::new());
        self
    }
}

/// What the ladder is built from.
pub struct Inputs<'i> {
    /// The goals.
    pub goals: &'i [Goal],
    /// The start and its goal, when given.
    pub start: Option<(&'i [f64], Goal)>,
    /// The reference paths.
    pub chains: &'i [Chain],
}

struct Builder<'b, 't> {
    tracker: &'b mut Tracker<'t>,
    source: &'b mut dyn CandidateSource,
    opts: &'b PathOptions,
    ladder: Ladder,
    total: usize,
    /// Per chain, per layer: its node index when reached.
    chain_nodes: Vec<Vec<Option<usize>>>,
}

/// Builds the ladder (see the module).
pub fn build(
    inputs: &Inputs<'_>,
    tracker: &mut Tracker<'_>,
    source: &mut dyn CandidateSource,
    opts: &PathOptions,
) -> Result<Ladder> {
    let n = inputs.goals.len();
    let mut b = Builder {
        tracker,
        source,
        opts,
        ladder: Ladder {
            layers: vec![Vec::new(); n],
            links: vec![Vec::new(); n],
            selfs: vec![Vec::new(); n],
            incomplete: false,
        },
        total: 0,
        chain_nodes: vec![vec![None; n]; inputs.chains.len()],
    };
    for k in 0..n {
        b.layer(inputs, k)?;
    }
    Ok(b.ladder)
}

impl Builder<'_, '_> {
    /// Whether the candidate budget is spent (the time budget stops the
    /// solves themselves: [`super::budget`]).
    fn out_of_budget(&mut self) -> bool {
        if self.total >= self.opts.candidate_budget {
            self.ladder.incomplete = true;
        }
        self.ladder.incomplete
    }

    /// Adds `q` to layer `k` unless one lies within `min_separation` or the
    /// layer is full; its index (the close one's when merged).
    fn add(&mut self, k: usize, q: Vec<f64>) -> Option<usize> {
        let qs: Vec<Vec<f64>> = self.ladder.layers[k].iter().map(|n| n.q.clone()).collect();
        if let Some(i) = find_close(&qs, &q, self.opts.min_separation) {
            return Some(i);
        }
        if qs.len() >= self.opts.max_candidates + self.chain_nodes.len() {
            return None;
        }
        self.total += 1;
        self.ladder.layers[k].push(Node {
            q,
            reached: true,
            fail: None,
        });
        Some(qs.len())
    }

    fn linked(&self, k: usize, from: usize, to: usize) -> bool {
        self.ladder.links[k]
            .iter()
            .any(|l| l.from == from && l.to == to)
    }

    fn previous(&self, inputs: &Inputs<'_>, k: usize) -> Option<(Vec<Vec<f64>>, Goal)> {
        if k == 0 {
            let (q0, g) = inputs.start?;
            return Some((vec![q0.to_vec()], g));
        }
        let qs = self.ladder.layers[k - 1]
            .iter()
            .map(|n| if n.reached { n.q.clone() } else { Vec::new() })
            .collect();
        Some((qs, inputs.goals[k - 1]))
    }

    /// Verifies `from` (previous layer) to `to` (layer `k`) unless linked.
    fn try_link(
        &mut self,
        inputs: &Inputs<'_>,
        k: usize,
        from: usize,
        to: usize,
        depth: usize,
    ) -> Result<()> {
        if self.linked(k, from, to) {
            return Ok(());
        }
        let Some((prev, ga)) = self.previous(inputs, k) else {
            return Ok(());
        };
        if prev[from].is_empty() {
            return Ok(());
        }
        let qb = self.ladder.layers[k][to].q.clone();
        if let Ok(edge) = self
            .tracker
            .verify(&prev[from], &qb, &ga, &inputs.goals[k], depth)?
        {
            self.ladder.links[k].push(Link { from, to, edge });
        }
        Ok(())
    }

    /// Verifies a chain's step `from` to `to` into layer `k` (through its
    /// known points) unless linked.
    fn try_chain_link(
        &mut self,
        inputs: &Inputs<'_>,
        k: usize,
        from: usize,
        to: usize,
        through: &Inserted,
    ) -> Result<()> {
        if through.is_empty() || self.linked(k, from, to) {
            return self.try_link(inputs, k, from, to, self.opts.max_depth);
        }
        let Some((prev, ga)) = self.previous(inputs, k) else {
            return Ok(());
        };
        if prev[from].is_empty() {
            return Ok(());
        }
        let qb = self.ladder.layers[k][to].q.clone();
        let (gb, depth) = (&inputs.goals[k], self.opts.max_depth);
        if let Ok(edge) = self
            .tracker
            .verify_through(&prev[from], through, &qb, &ga, gb, depth)?
        {
            self.ladder.links[k].push(Link { from, to, edge });
        }
        Ok(())
    }

    fn layer(&mut self, inputs: &Inputs<'_>, k: usize) -> Result<()> {
        let goal = inputs.goals[k];
        for (c, chain) in inputs.chains.iter().enumerate() {
            if chain.reached[k] {
                self.chain_nodes[c][k] = self.add_exact(k, chain.q[k].clone());
            }
        }
        let exhausted = self.out_of_budget();
        let chain_from: Vec<usize> = (0..inputs.chains.len())
            .filter_map(|c| self.chain_index(c, k))
            .collect();
        let mut tracked = false;
        if let Some((prev, ga)) = self.previous(inputs, k) {
            for (from, qa) in prev.iter().enumerate() {
                if qa.is_empty() || (exhausted && !chain_from.contains(&from)) {
                    continue;
                }
                match self.tracker.track(qa, &ga, &goal)? {
                    Ok((q, edge)) => {
                        tracked = true;
                        if let Some(to) = self.add(k, q.clone()) {
                            if largest_change(&self.ladder.layers[k][to].q, &q) == 0.0 {
                                self.ladder.links[k].push(Link { from, to, edge });
                            } else {
                                self.try_link(inputs, k, from, to, PAIR_DEPTH)?;
                            }
                        }
                    }
                    Err(reason) => {
                        if k > 0 {
                            self.ladder.layers[k - 1][from].fail = Some(reason);
                        }
                    }
                }
            }
        }
        let fresh = k == 0 || !tracked || k % self.opts.reseed_every.max(1) == 0;
        if fresh && !self.out_of_budget() {
            let count = if k == 0 {
                self.opts.seeds
            } else {
                self.opts.reseeds
            };
            for q in self.source.candidates(&goal, count)? {
                let before = self.ladder.layers[k].len();
                if let Some(i) = self.add(k, q) {
                    if i == before {
                        self.backward(inputs, k, i)?;
                    }
                }
            }
        }
        self.pairs(inputs, k)?;
        if self.ladder.layers[k].is_empty() {
            let q = inputs.chains[0].q[k].clone();
            self.ladder.layers[k].push(Node {
                q,
                reached: false,
                fail: None,
            });
        }
        Ok(())
    }

    /// Chain `c`'s node in the layer before `k` (the start for `k = 0`).
    fn chain_index(&self, c: usize, k: usize) -> Option<usize> {
        if k == 0 {
            return Some(0);
        }
        self.chain_nodes[c][k - 1]
    }

    /// Adds `q` to layer `k`, merged only with an identical node (chains are kept whole).
    fn add_exact(&mut self, k: usize, q: Vec<f64>) -> Option<usize> {
        if let Some(i) = self.ladder.layers[k].iter().position(|n| n.q == q) {
            return Some(i);
        }
        self.total += 1;
        self.ladder.layers[k].push(Node {
            q,
            reached: true,
            fail: None,
        });
        Some(self.ladder.layers[k].len() - 1)
    }

    /// Verifies each chain's step and every close pair into layer `k`.
    fn pairs(&mut self, inputs: &Inputs<'_>, k: usize) -> Result<()> {
        let Some((prev, _)) = self.previous(inputs, k) else {
            return Ok(());
        };
        for (c, chain) in inputs.chains.iter().enumerate() {
            if let (Some(to), Some(from)) = (self.chain_nodes[c][k], self.chain_index(c, k)) {
                self.try_chain_link(inputs, k, from, to, &chain.through[k])?;
            }
        }
        for (from, qa) in prev.iter().enumerate() {
            for to in 0..self.ladder.layers[k].len() {
                if !qa.is_empty()
                    && largest_change(qa, &self.ladder.layers[k][to].q) <= self.opts.pair_radius
                {
                    self.try_link(inputs, k, from, to, PAIR_DEPTH)?;
                }
            }
        }
        Ok(())
    }

    /// Tracks the new node `i` of layer `k` backward until it meets a candidate.
    fn backward(&mut self, inputs: &Inputs<'_>, mut k: usize, mut i: usize) -> Result<()> {
        let stop = k.saturating_sub(self.opts.backtrack);
        while k > stop {
            let q = self.ladder.layers[k][i].q.clone();
            let (gk, gp) = (inputs.goals[k], inputs.goals[k - 1]);
            let Ok((qp, edge)) = self.tracker.track(&q, &gk, &gp)? else {
                return Ok(());
            };
            let before = self.ladder.layers[k - 1].len();
            let Some(j) = self.add(k - 1, qp.clone()) else {
                return Ok(());
            };
            if j < before {
                return self.try_link(inputs, k, j, i, PAIR_DEPTH);
            }
            self.ladder.links[k].push(Link {
                from: j,
                to: i,
                edge: edge.reversed(),
            });
            (k, i) = (k - 1, j);
        }
        if k == 0 && inputs.start.is_some() {
            self.try_link(inputs, 0, 0, i, PAIR_DEPTH)?;
        }
        Ok(())
    }
}
