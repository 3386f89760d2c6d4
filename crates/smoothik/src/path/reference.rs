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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::fk::tool_pose;
    use crate::kinematics::Goal;
    use crate::model::{robots, Model, Transform};
    use crate::path::greedy;
    use crate::solve::Options;

    /// The reconfigurations and joint cost of the programme's choice.
    fn score(ladder: &Ladder, q0: &[f64], opts: &PathOptions) -> (usize, f64) {
        let c = dp::choose(ladder, Some(q0), opts);
        let mut cost = 0.0;
        for k in 0..ladder.layers.len() {
            let from = if k == 0 {
                q0
            } else {
                &ladder.layers[k - 1][c.nodes[k - 1]].q
            };
            cost += match c.links[k] {
                Some(li) => ladder.links[k][li].edge.cost,
                None => opts.step_cost(from, &ladder.layers[k][c.nodes[k]].q),
            };
        }
        (c.breaks, cost)
    }

    /// The lazy ladder's choice scores as the eagerly verified ladder's,
    /// and every link it holds is one of the eager ladder's; the links of
    /// both.
    fn lazy_matches_eager(model: &Model, q0: &[f64], goals: &[Goal]) -> (usize, usize) {
        let options = Options::default();
        let opts = PathOptions {
            threads: Some(1),
            ..PathOptions::default()
        };
        let budget = Budget::new(f64::INFINITY, options.cancel.clone());
        let make = || Tracker::for_path(model, &options, &opts);
        let mut tracker = make().unwrap();
        let ws = tracker.workspace();
        let (g, unreachable) =
            greedy::greedy_chain(model, goals, q0, &options, &opts, &budget, ws).unwrap();
        let s = greedy::seeded_loop(model, goals, q0, &options, (&budget, &unreachable), ws);
        let chains = [g, s.unwrap()];
        let task = goals[0].task();
        let inputs = Inputs {
            goals,
            start: Some((q0, Goal::of_pose(task, &tool_pose(model, q0)))),
            chains: &chains,
        };
        let pool = crate::solve::batch::pool(Some(1)).unwrap();
        let lazy = chains_only(&inputs, &mut tracker, make, &opts, &pool, &budget).unwrap();
        let (layers, chain_nodes) = chain_layers(&inputs);
        let jobs = candidate_edges(&inputs, &layers, &chain_nodes, &opts);
        let check = Checker {
            inputs: &inputs,
            layers: &layers,
            opts: &opts,
            budget: &budget,
        };
        let verdicts = check.all(&jobs, &mut tracker, &make, &pool).unwrap();
        let mut links = vec![Vec::new(); goals.len()];
        assert!(!add_verified(&mut links, &jobs, verdicts));
        let n = goals.len();
        let eager = Ladder {
            layers,
            links,
            selfs: vec![Vec::new(); n],
            incomplete: false,
        };
        let (lb, lc) = score(&lazy, q0, &opts);
        let (eb, ec) = score(&eager, q0, &opts);
        assert_eq!(lb, eb);
        assert!((lc - ec).abs() <= 1e-9 * ec.max(1.0), "{lc} against {ec}");
        for (l, e) in lazy.links.iter().zip(&eager.links) {
            for x in l {
                assert!(e
                    .iter()
                    .any(|y| (y.from, y.to) == (x.from, x.to) && y.edge == x.edge));
            }
        }
        let verified = |x: &Ladder| x.links.iter().map(Vec::len).sum::<usize>();
        (verified(&lazy), verified(&eager))
    }

    fn shifted(p: &Transform, d: [f64; 3]) -> Goal {
        let v = p.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
        Goal::Pose(Transform::from_parts(v.into(), p.rotation))
    }

    /// Issue 25 item 5's WAM cases: the -0.24 m step (the seeded loop's
    /// 2.1 rad step is verified there, as its bound is below the greedy's
    /// cost, and refuted) and a circle partly out of reach (fewer links
    /// verified).
    #[test]
    fn lazy_verification_chooses_as_eager_on_the_wam() {
        let wam = robots::wam();
        let q0 = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];
        let t0 = tool_pose(&wam, &q0);
        let step = [shifted(&t0, [0.0; 3]), shifted(&t0, [0.0, 0.0, -0.24])];
        let (lazy, eager) = lazy_matches_eager(&wam, &q0, &step);
        assert_eq!(
            lazy, eager,
            "the refuted seeded step is not linked either way"
        );
        let circle: Vec<Goal> = (0..12)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 12.0;
                shifted(&t0, [0.0, 0.12 * a.cos() - 0.12, 0.12 * a.sin()])
            })
            .collect();
        let (lazy, eager) = lazy_matches_eager(&wam, &q0, &circle);
        assert!(lazy < eager, "{lazy} links verified of {eager}");
    }

    /// A Panda line from the middle of its ranges, where the two chains
    /// differ.
    #[test]
    fn lazy_verification_chooses_as_eager_on_the_panda() {
        let panda = robots::panda();
        let q0 = panda.middle();
        let t0 = tool_pose(&panda, &q0);
        let line: Vec<Goal> = (0..8)
            .map(|k| shifted(&t0, [0.03 * k as f64, -0.02 * k as f64, 0.01 * k as f64]))
            .collect();
        let (lazy, eager) = lazy_matches_eager(&panda, &q0, &line);
        assert!(lazy < eager, "{lazy} links verified of {eager}");
    }
}
