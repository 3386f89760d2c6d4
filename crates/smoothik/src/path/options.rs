//! Path mode's settings ([`PathOptions`]) and the checks made before any work.

use crate::error::{Error, Result};
use crate::kinematics::task::check_goal;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::Options;

/// What the joint cost of the dynamic programme is.
#[derive(Debug, Clone, PartialEq)]
pub enum CostKind {
    /// The sum over steps of `sqrt(sum_i w_i dq_i^2)` (default, `w = 1`).
    PathLength,
    /// The largest over steps of `max_i w_i |dq_i|`.
    LargestStep,
}

/// Path mode's settings. Build with `PathOptions::default()` and struct update syntax.
#[derive(Debug, Clone, PartialEq)]
pub struct PathOptions {
    /// Largest position deviation of a verified sub-step's joint midpoint
    /// from the Cartesian segment \[m\] (default 1e-3).
    pub precision_position: f64,
    /// Same for orientation \[rad\] (default 1e-2).
    pub precision_orientation: f64,
    /// Largest joint change of a verified sub-step [rad or m] (default 0.25).
    pub max_step: f64,
    /// Largest number of midpoint halvings of one step (default 6: up to 64 sub-steps).
    pub max_depth: usize,
    /// The joint cost.
    pub cost: CostKind,
    /// Per-joint weights of the cost (default all 1; `dof` entries, finite, `>= 0`).
    pub weights: Option<Vec<f64>>,
    /// Most candidates kept per waypoint (default 6).
    pub max_candidates: usize,
    /// Fresh candidates asked of the source at the first waypoint (default 6).
    pub seeds: usize,
    /// Fresh candidates asked where they are asked later (default 2).
    pub reseeds: usize,
    /// Fresh candidates are asked every this many waypoints (default 20),
    /// and wherever no candidate of the previous waypoint could be tracked.
    pub reseed_every: usize,
    /// A fresh candidate is tracked back at most this many waypoints to
    /// join an earlier candidate (default 40).
    pub backtrack: usize,
    /// Two candidates of a waypoint closer than this (largest joint change)
    /// are one [rad or m] (default 0.1).
    pub min_separation: f64,
    /// Pairs of consecutive candidates closer than this are verified [rad or m] (default 0.25).
    pub pair_radius: f64,
    /// Wall-clock budget of the whole call \[s\] (default: none), honoured
    /// in every stage ([`super::budget`]: the greedy trajectory, the seeded loop,
    /// the minimum, the verification, the self-motion search, the full
    /// ladder, the break proofs). When it runs out, the work in progress
    /// stops within a solve or a few dozen nodes of a continuity graph, and
    /// the best path over what was found so far is returned, flagged
    /// incomplete ([`super::PathResult::complete`] false); waypoints not solved by
    /// then hold the last configuration, unreached.
    pub time_budget: f64,
    /// Total candidates over the path (default: no limit); as `time_budget`.
    pub candidate_budget: usize,
    /// The most memory the ladder may need, checked before any work \[bytes\] (default 1 GiB).
    pub memory_limit: usize,
    /// Seed of the random starts of the numeric source.
    pub seed: u64,
    /// Also establish the fewest reconfigurations any within-limits path
    /// needs from the model's analytic family, when it has one
    /// ([`super::minimum`]; seconds on the WAM; a path counted there may hold a
    /// pose while moving along the self-motion): its pieces join the
    /// reference paths, and reconfigurations no more than that minimum are
    /// [`super::Established::Analytic`] (default false).
    pub prove_minimum: bool,
    /// Let the path hold a waypoint's pose while the joints move along its
    /// self-motion, where that removes a reconfiguration ([`super::self_motion`]:
    /// verified self-motion edges searched only at the breaks of the chosen
    /// path; such rows are flagged [`super::Step::self_motion`]). Default true;
    /// ignored unless the robot has more joints than the task's dimension.
    pub self_motion: bool,
    /// Threads of the parallel stages (`None`: one per core; `Some(t)`, `t`
    /// in `[1, 1024]`, clamped to the cores). The result is the same on any
    /// number.
    pub threads: Option<usize>,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            precision_position: 1e-3,
            precision_orientation: 1e-2,
            max_step: 0.25,
            max_depth: 6,
            cost: CostKind::PathLength,
            weights: None,
            max_candidates: 6,
            seeds: 6,
            reseeds: 2,
            reseed_every: 20,
            backtrack: 40,
            min_separation: 0.1,
            pair_radius: 0.25,
            time_budget: f64::INFINITY,
            candidate_budget: usize::MAX,
            memory_limit: 1 << 30,
            seed: 0,
            threads: None,
            prove_minimum: false,
            self_motion: true,
        }
    }
}

impl PathOptions {
    /// The weighted cost of one step from `a` to `b`.
    pub fn step_cost(&self, a: &[f64], b: &[f64]) -> f64 {
        let w = |i: usize| self.weights.as_ref().map_or(1.0, |w| w[i]);
        let d = a
            .iter()
            .zip(b)
            .enumerate()
            .map(|(i, (x, y))| (w(i), (x - y).abs()));
        match self.cost {
            CostKind::PathLength => d.map(|(w, d)| w * d * d).sum::<f64>().sqrt(),
            CostKind::LargestStep => d.map(|(w, d)| w * d).fold(0.0, f64::max),
        }
    }

    /// Two costs combined along a path: their sum, or their maximum for [`CostKind::LargestStep`].
    pub fn combine(&self, a: f64, b: f64) -> f64 {
        match self.cost {
            CostKind::PathLength => a + b,
            CostKind::LargestStep => a.max(b),
        }
    }

    /// Checks every setting ([`Error::ParameterOutOfRange`], [`Error::WrongLength`]).
    pub fn check(&self, dof: usize) -> Result<()> {
        for (name, v) in [
            ("precision_position", self.precision_position),
            ("precision_orientation", self.precision_orientation),
            ("max_step", self.max_step),
            ("min_separation", self.min_separation),
            ("pair_radius", self.pair_radius),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(out_of_range(name, v, "must be finite and > 0"));
            }
        }
        if self.time_budget.is_nan() || self.time_budget <= 0.0 {
            return Err(out_of_range("time_budget", self.time_budget, "must be > 0"));
        }
        for (name, v) in [
            ("max_depth", self.max_depth),
            ("max_candidates", self.max_candidates),
            ("candidate_budget", self.candidate_budget),
        ] {
            if v == 0 {
                return Err(out_of_range(name, 0.0, "must be >= 1"));
            }
        }
        if self.max_depth > 20 {
            return Err(out_of_range(
                "max_depth",
                self.max_depth as f64,
                "must be <= 20",
            ));
        }
        crate::solve::batch::effective_threads(self.threads)?;
        if let Some(w) = &self.weights {
            crate::error::check_length("weights", w, dof)?;
            if let Some(&bad) = w.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(out_of_range("weights", bad, "must be finite and >= 0"));
            }
        }
        Ok(())
    }

    /// Bytes the ladder may need for `n` waypoints of a `dof`-joint model:
    /// a full ladder of candidates and every pair of them linked.
    pub fn memory_needed(&self, n: usize, dof: usize) -> usize {
        let node = dof * 8 + 64;
        let link = 64;
        let c = self.max_candidates;
        n.saturating_mul(
            c.saturating_mul(node)
                .saturating_add(c.saturating_mul(c).saturating_mul(link)),
        )
    }
}

fn out_of_range(name: &str, value: f64, reason: &str) -> Error {
    Error::ParameterOutOfRange {
        name: name.into(),
        value,
        reason: reason.into(),
    }
}

/// The checks made before any work.
pub(super) fn check_inputs(
    model: &Model,
    goals: &[Goal],
    q0: Option<&[f64]>,
    options: &Options,
    path: &PathOptions,
) -> Result<()> {
    if goals.len() < 2 {
        return Err(Error::InvalidPath {
            reason: format!("a path needs at least 2 goals, got {}", goals.len()),
        });
    }
    options.check()?;
    path.check(model.dof())?;
    let task = goals[0].task();
    for (k, g) in goals.iter().enumerate() {
        if g.task() != task {
            return Err(Error::InvalidPath {
                reason: format!(
                    "goals[{k}] is a {} goal, goals[0] a {} goal",
                    g.task().name(),
                    task.name()
                ),
            });
        }
        check_goal(g).map_err(|e| match e {
            Error::NonFinite { what, value } => Error::NonFinite {
                what: format!("goals[{k}].{what}"),
                value,
            },
            other => other,
        })?;
    }
    if let Some(q) = q0 {
        model.check_q(q)?;
    }
    let needed = path.memory_needed(goals.len(), model.dof());
    if needed > path.memory_limit {
        return Err(Error::PathTooLarge {
            waypoints: goals.len(),
            needed,
            limit: path.memory_limit,
        });
    }
    Ok(())
}
