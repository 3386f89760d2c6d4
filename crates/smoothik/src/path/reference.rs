//! The lazy first stage of [`super::solve_path`]: the ladder of the
//! reference chains alone ([`chains_only`]), its steps verified only as far
//! as the dynamic programme needs them.
//!
//! Per waypoint the layer holds the chains' configurations that reach it
//! (identical ones merged); the candidate edges are each chain's own step
//! and every step between two chains' nodes closer than `pair_radius`. The
//! greedy trajectory's steps (chain 0) are verified first, in parallel
//! across waypoints. Every other candidate edge enters the programme as a
//! *tentative* link: continuous, at a lower bound of its joint cost (the
//! straight joint distance for [`CostKind::PathLength`], since a verified
//! edge's sub-steps are a polygon between its ends; 0 for
//! [`CostKind::LargestStep`]). Where the programme's best path takes
//! tentative links, exactly those are verified (a success replaces the
//! tentative link by the verified edge, a failure removes it), and the
//! programme runs again, until its best path takes verified links only.
//! Each tentative link scores no worse than the truth (a verified edge
//! costs at least its bound; a refuted one leaves a jump, one more
//! reconfiguration), so that path is the best one over the fully verified
//! ladder: the same reconfigurations and joint cost as verifying
//! everything, and every link of the returned ladder verified. Where the
//! best path still breaks, every remaining edge is verified before
//! returning, so that the later stages (self-motion at the breaks, the full
//! ladder) see the ladder they saw when it was built eagerly.
//!
//! The ladder is the same on any number of threads (the edges verified in
//! each round do not depend on them). An edge whose verification the budget
//! cuts is left unlinked, and the ladder flagged incomplete.

use super::budget::Budget;
use super::edges::{largest_change, Edge, Tracker, PAIR_DEPTH};
use super::ladder::{Inputs, Ladder, Link, Node};
use super::result::BreakReason;
use super::{dp, CostKind, PathOptions};
use crate::error::Result;

/// Which check a candidate edge gets.
#[derive(Debug, Clone, Copy)]
enum Kind {
    /// Chain `c`'s own step, through its known points when it has any.
    Chain(usize),
    /// A step between two chains' close nodes.
    Pair,
}

/// A candidate edge into layer `k`.
#[derive(Debug, Clone, Copy)]
struct Job {
    k: usize,
    from: usize,
    to: usize,
    kind: Kind,
}

/// What one verification found: the edge, a refutation, or `None` where the
/// budget cut it.
type Verdict = Option<std::result::Result<Edge, BreakReason>>;

/// The ladder of the reference chains alone (see the module); `tracker`
/// verifies on one thread, `make` makes one per worker of `pool` otherwise.
pub fn chains_only<'t, F>(
    inputs: &Inputs<'_>,
    tracker: &mut Tracker<'t>,
    make: F,
    opts: &PathOptions,
    pool: &rayon::ThreadPool,
    budget: &Budget,
) -> Result<Ladder>
where
    F: Fn() -> Result<Tracker<'t>> + Sync,
{
    let n = inputs.goals.len();
    let (layers, chain_nodes) = chain_layers(inputs);
    let mut ladder = Ladder {
        layers,
        links: vec![Vec::new(); n],
        selfs: vec![Vec::new(); n],
        incomplete: false,
    };
    let jobs = candidate_edges(inputs, &ladder.layers, &chain_nodes, opts);
    let (eager, mut pending): (Vec<Job>, Vec<Job>) = jobs
        .into_iter()
        .partition(|j| matches!(j.kind, Kind::Chain(0)));
    let check = Checker {
        inputs,
        layers: &ladder.layers,
        opts,
        budget,
    };
    let verdicts = check.all(&eager, tracker, &make, pool)?;
    let mut cut = add_verified(&mut ladder.links, &eager, verdicts);
    let start = inputs.start.as_ref().map(|(q, _)| *q);
    while !cut && !pending.is_empty() {
        let wanted = taken_tentatively(&mut ladder, &pending, start, opts);
        let wanted: Vec<Job> = match wanted {
            Some(w) => w.into_iter().map(|i| pending[i]).collect(),
            None => break,
        };
        pending.retain(|p| !wanted.iter().any(|w| same(w, p)));
        let check = Checker {
            inputs,
            layers: &ladder.layers,
            opts,
            budget,
        };
        let verdicts = check.all(&wanted, tracker, &make, pool)?;
        cut = add_verified(&mut ladder.links, &wanted, verdicts);
    }
    ladder.incomplete = cut;
    Ok(ladder)
}

/// Per waypoint the chains' configurations that reach it (identical ones
/// merged; a placeholder of chain 0 where none does), and per chain, per
/// layer, its node index when reached.
#[allow(clippy::type_complexity)]
fn chain_layers(inputs: &Inputs<'_>) -> (Vec<Vec<Node>>, Vec<Vec<Option<usize>>>) {
    let n = inputs.goals.len();
    let mut layers: Vec<Vec<Node>> = vec![Vec::new(); n];
    let mut chain_nodes = vec![vec![None; n]; inputs.chains.len()];
    for k in 0..n {
        for (c, chain) in inputs.chains.iter().enumerate() {
            if !chain.reached[k] {
                continue;
            }
            let layer = &mut layers[k];
            let i = layer
                .iter()
                .position(|x| x.q == chain.q[k])
                .unwrap_or_else(|| {
                    layer.push(Node {
                        q: chain.q[k].clone(),
                        reached: true,
                        fail: None,
                    });
                    layer.len() - 1
                });
            chain_nodes[c][k] = Some(i);
        }
        if layers[k].is_empty() {
            layers[k].push(Node {
                q: inputs.chains[0].q[k].clone(),
                reached: false,
                fail: None,
            });
        }
    }
    (layers, chain_nodes)
}

/// Every candidate edge, in order of layer, then `from`, then `to`: a
/// chain's own step (the first chain whose nodes it joins), else a pair of
/// reached nodes closer than `pair_radius`.
fn candidate_edges(
    inputs: &Inputs<'_>,
    layers: &[Vec<Node>],
    chain_nodes: &[Vec<Option<usize>>],
    opts: &PathOptions,
) -> Vec<Job> {
    let mut jobs = Vec::new();
    for k in 0..layers.len() {
        let prev: Vec<(usize, &[f64])> = if k == 0 {
            match &inputs.start {
                Some((q0, _)) => vec![(0, *q0)],
                None => continue,
            }
        } else {
            layers[k - 1]
                .iter()
                .enumerate()
                .filter(|(_, x)| x.reached)
                .map(|(i, x)| (i, x.q.as_slice()))
                .collect()
        };
        for (from, qa) in prev {
            for (to, node) in layers[k].iter().enumerate().filter(|(_, x)| x.reached) {
                let chain = chain_nodes.iter().position(|nodes| {
                    nodes[k] == Some(to) && (k == 0 || nodes[k - 1] == Some(from))
                });
                let kind = match chain {
                    Some(c) => Kind::Chain(c),
                    None if largest_change(qa, &node.q) <= opts.pair_radius => Kind::Pair,
                    None => continue,
                };
                jobs.push(Job { k, from, to, kind });
            }
        }
    }
    jobs
}

fn same(a: &Job, b: &Job) -> bool {
    (a.k, a.from, a.to) == (b.k, b.from, b.to)
}

/// Adds the verified edges of `jobs` to `links`; whether the budget cut one.
fn add_verified(links: &mut [Vec<Link>], jobs: &[Job], verdicts: Vec<Verdict>) -> bool {
    let mut cut = false;
    for (job, verdict) in jobs.iter().zip(verdicts) {
        match verdict {
            Some(Ok(edge)) => links[job.k].push(Link {
                from: job.from,
                to: job.to,
                edge,
            }),
            Some(Err(_)) => {}
            None => cut = true,
        }
    }
    cut
}

/// Runs the programme over the verified links and `pending` as tentative
/// ones (see the module); the indices into `pending` of the tentative
/// links its best path takes, every one where it takes none but still
/// breaks, `None` where it takes none and does not break. `ladder.links`
/// holds the verified links alone again on return.
fn taken_tentatively(
    ladder: &mut Ladder,
    pending: &[Job],
    start: Option<&[f64]>,
    opts: &PathOptions,
) -> Option<Vec<usize>> {
    let verified: Vec<usize> = ladder.links.iter().map(Vec::len).collect();
    let mut owner: Vec<Vec<usize>> = vec![Vec::new(); ladder.links.len()];
    for (i, job) in pending.iter().enumerate() {
        let from = if job.k == 0 {
            start.expect("a first-layer edge has a start")
        } else {
            &ladder.layers[job.k - 1][job.from].q
        };
        let cost = match opts.cost {
            CostKind::PathLength => opts.step_cost(from, &ladder.layers[job.k][job.to].q),
            CostKind::LargestStep => 0.0,
        };
        let link = Link {
            from: job.from,
            to: job.to,
            edge: Edge {
                inserted: Vec::new(),
                cost,
            },
        };
        ladder.links[job.k].push(link);
        owner[job.k].push(i);
    }
    let choice = dp::choose(ladder, start, opts);
    for (links, &v) in ladder.links.iter_mut().zip(&verified) {
        links.truncate(v);
    }
    let taken: Vec<usize> = (0..ladder.layers.len())
        .filter_map(|k| {
            let li = choice.links[k]?;
            li.checked_sub(verified[k]).map(|i| owner[k][i])
        })
        .collect();
    if !taken.is_empty() {
        Some(taken)
    } else if choice.breaks > 0 {
        Some((0..pending.len()).collect())
    } else {
        None
    }
}

/// What a verification needs.
struct Checker<'c, 'i> {
    inputs: &'c Inputs<'i>,
    layers: &'c [Vec<Node>],
    opts: &'c PathOptions,
    budget: &'c Budget,
}

impl Checker<'_, '_> {
    /// Verifies `jobs`, in parallel across them on `pool` (one tracker per
    /// worker, made by `make`), on the calling thread with `tracker` when
    /// the pool has one thread; the verdicts in the order of `jobs`.
    fn all<'t, F>(
        &self,
        jobs: &[Job],
        tracker: &mut Tracker<'t>,
        make: &F,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<Verdict>>
    where
        F: Fn() -> Result<Tracker<'t>> + Sync,
    {
        use rayon::prelude::*;
        if pool.current_num_threads() == 1 || jobs.len() <= 1 {
            // On the calling thread, sparing the hand-over.
            return jobs.iter().map(|j| self.one(tracker, j)).collect();
        }
        pool.install(|| {
            jobs.par_iter()
                .map_init(make, |t, j| match t {
                    Ok(t) => self.one(t, j),
                    Err(e) => Err(e.clone()),
                })
                .collect()
        })
    }

    /// Verifies one candidate edge within the budget.
    fn one(&self, t: &mut Tracker<'_>, job: &Job) -> Result<Verdict> {
        let (inputs, opts) = (self.inputs, self.opts);
        let Job { k, from, to, kind } = *job;
        let (qa, ga) = if k == 0 {
            let (q0, g) = inputs
                .start
                .as_ref()
                .expect("a first-layer edge has a start");
            (*q0, g)
        } else {
            (self.layers[k - 1][from].q.as_slice(), &inputs.goals[k - 1])
        };
        let (qb, gb) = (&self.layers[k][to].q, &inputs.goals[k]);
        let verified = match kind {
            Kind::Chain(c) if !inputs.chains[c].through[k].is_empty() => {
                let through = &inputs.chains[c].through[k];
                t.verify_through(qa, through, qb, ga, gb, opts.max_depth)
            }
            Kind::Chain(_) => t.verify(qa, qb, ga, gb, opts.max_depth),
            Kind::Pair => t.verify(qa, qb, ga, gb, PAIR_DEPTH),
        };
        self.budget.settle(verified)
    }
}
