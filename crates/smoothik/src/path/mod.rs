//! Path mode: a whole path of goals solved globally, so that the joint path
//! breaks continuity only where no continuous path within limits is found
//! among the sampled candidates (thesis section 7: no jump "from one
//! assembly mode to another, causing dangerous moves"; the bad decision of
//! Figure 45, section 6.2).
//!
//! Four stages, run lazily: first over the reference paths alone (the
//! greedy trajectory ([`greedy`]) and a seeded loop of `auto`, their steps
//! verified in parallel across waypoints, [`ladder::chains_only`]); only when their
//! best path breaks somewhere is the full ladder of candidates built:
//!
//! 1. Candidates per waypoint ([`candidates`], [`analytic_source`]): the
//!    greedy path of [`crate::solve::trajectory::solve_trajectory`] (method
//!    `auto`), diverse solutions of the source, and every candidate tracked
//!    forward and, for fresh ones, backward ([`ladder`]).
//! 2. Verified edges ([`edges`]): a step is continuous when its joint
//!    interpolation follows the straight Cartesian segment (translation
//!    linear, rotation by slerp: [`interpolate`]) within the precision,
//!    midpoints inserted adaptively where it does not.
//! 3. A dynamic programme over this ladder ([`dp`]): fewest
//!    reconfigurations, then the joint cost ([`CostKind`]).
//!    Where its path still breaks, for a redundant robot, verified
//!    self-motion edges holding a waypoint's pose are searched at the
//!    breaks and the programme run again ([`self_motion`],
//!    [`PathOptions::self_motion`]).
//! 4. The result ([`result::PathResult`]): rows with the inserted points
//!    mapped to the input, per waypoint reached by independent FK, per step
//!    continuity, largest joint step and deviation.
//!
//! In a scene ([`solve_path_avoiding`], [`collision`]) every node is
//! collision-free and every verified sub-step certified collision-free.
//!
//! Because the greedy path and a seeded loop of `auto` are in the ladder with
//! their verified steps, the chosen path never has more breaks than either
//! has steps the verifier does not confirm.
//!
//! ```
//! use smoothik::kinematics::{fk::tool_pose, Goal};
//! use smoothik::model::robots;
//! use smoothik::path::{solve_path, PathOptions};
//! use smoothik::solve::Options;
//!
//! let arm = robots::panda();
//! let mid = arm.middle();
//! let goals: Vec<Goal> = (0..20)
//!     .map(|i| {
//!         let mut q = mid.clone();
//!         q[0] += 0.01 * i as f64;
//!         Goal::Pose(tool_pose(&arm, &q))
//!     })
//!     .collect();
//! let r = solve_path(&arm, &goals, Some(&mid), &Options::default(), &PathOptions::default()).unwrap();
//! assert!(r.reconfigurations.is_empty() && r.reached.iter().all(|&x| x));
//! assert!(r.steps.iter().all(|s| s.continuous));
//! ```

pub mod analytic_source;
pub mod budget;
pub mod candidates;
pub mod chord;
pub mod collision;
pub mod dp;
pub mod edges;
pub mod free_source;
pub mod greedy;
pub mod hold;
pub mod interpolate;
pub mod ladder;
pub mod minimum;
pub mod result;
pub mod self_motion;
pub mod tracking;

pub use candidates::{CandidateSource, NumericSource};
pub use collision::PathCollision;
pub use result::{BreakReason, Clearances, Established, PathResult, Reconfiguration, Step};

use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::check_goal;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::{Options, Solver, SolverWorkspace};
use budget::Budget;
use ladder::Chain;

/// Samples per turn of each redundant parameter where
/// [`PathOptions::prove_minimum`] starts a continuous piece (one
/// configuration per connected piece of the waypoint's sampled solution
/// set, [`crate::analytic::ClosedForm::solution_pieces`]).
pub const MINIMUM_SAMPLES: usize = 360;

/// Iterations of one local solve when tracking: the seeds are close, and a
/// solve that has not converged by then has lost the branch.
pub const TRACK_ITERATIONS: f64 = 12.0;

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
    /// in every stage ([`budget`]: the greedy trajectory, the seeded loop,
    /// the minimum, the verification, the self-motion search, the full
    /// ladder, the break proofs). When it runs out, the work in progress
    /// stops within a solve or a few dozen nodes of a continuity graph, and
    /// the best path over what was found so far is returned, flagged
    /// incomplete ([`PathResult::complete`] false); waypoints not solved by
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
    /// ([`minimum`]; seconds on the WAM; a path counted there may hold a
    /// pose while moving along the self-motion): its pieces join the
    /// reference paths, and reconfigurations no more than that minimum are
    /// [`Established::Analytic`] (default false).
    pub prove_minimum: bool,
    /// Let the path hold a waypoint's pose while the joints move along its
    /// self-motion, where that removes a reconfiguration ([`self_motion`]:
    /// verified self-motion edges searched only at the breaks of the chosen
    /// path; such rows are flagged [`Step::self_motion`]). Default true;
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

/// Solves the path `goals` globally (see the module), from `q0` when given
/// (the first step must then be continuous from it; else the first
/// waypoint is free). `options` are those of every solve (tolerances;
/// `params` are `auto`'s).
///
/// Errors: [`Error::InvalidPath`] for fewer than two goals or goals of
/// different tasks; [`Error::NonFinite`] naming the waypoint
/// (`goals[k]...`); [`Error::TaskMismatch`] for a goal the robot cannot
/// take; [`Error::PathTooLarge`] when the ladder would need more than
/// [`PathOptions::memory_limit`]; those of the options and of `q0`.
pub fn solve_path(
    model: &Model,
    goals: &[Goal],
    q0: Option<&[f64]>,
    options: &Options,
    path: &PathOptions,
) -> Result<PathResult> {
    solve_path_avoiding(model, goals, q0, options, path, None)
}

/// [`solve_path`] in a scene: with `collision`, every node is
/// collision-free and every continuous step certified collision-free
/// ([`collision`]); the result's [`PathResult::collision`] holds the
/// certificate of every step. `None`: [`solve_path`].
///
/// Errors: those of [`solve_path`]; a `collision` compiled for another model
/// ([`Error::CollisionModelMismatch`]).
pub fn solve_path_avoiding(
    model: &Model,
    goals: &[Goal],
    q0: Option<&[f64]>,
    options: &Options,
    path: &PathOptions,
    collision: Option<&PathCollision>,
) -> Result<PathResult> {
    check_inputs(model, goals, q0, options, path)?;
    if let Some(c) = collision {
        c.certifier().checker().collision().check_fits(model)?;
    }
    let budget = Budget::new(path.time_budget, options.cancel.clone());
    let options = &budget.options(options);
    let start = q0.map_or_else(|| model.middle(), <[f64]>::to_vec);
    let greedy = greedy::greedy_chain(model, goals, &start, options, path, &budget)?;
    let task = goals[0].task();
    let start_goal = q0.map(|q| (q, Goal::of_pose(task, &tool_pose(model, q))));
    let mut chains = vec![greedy, seeded_loop(model, goals, &start, options, &budget)?];
    let minimum = match (path.prove_minimum, crate::analytic::closed_form_for(model)) {
        (true, Some(family)) if !budget.spent() => {
            let stop = || options.cancel.requested();
            let resolution = minimum_resolution(family.default_resolution());
            let found = minimum::fewest_reconfigurations(
                family.as_ref(),
                goals,
                q0,
                MINIMUM_SAMPLES,
                resolution,
                &stop,
            );
            budget.settle(found)?.flatten()
        }
        _ => None,
    };
    if let Some(m) = &minimum {
        let reached = m.path.iter().map(|q| !q.is_empty()).collect();
        let qs = m
            .path
            .iter()
            .zip(&chains[0].q)
            .map(|(q, g)| if q.is_empty() { g.clone() } else { q.clone() })
            .collect();
        chains.push(Chain::new(qs, reached));
    }
    if let Some(c) = collision {
        for chain in &mut chains {
            c.filter_nodes(&chain.q, &mut chain.reached);
        }
    }
    let inputs = ladder::Inputs {
        goals,
        start: start_goal,
        chains: &chains,
    };
    let pool = crate::solve::batch::pool(path.threads)?;
    let make_tracker =
        || edges::Tracker::for_path(model, options, path).map(|t| t.with_collision(collision));
    let self_motion = self_motion::applies(model, goals, path);
    let mut ladder = ladder::chains_only(&inputs, make_tracker, path, &pool, &budget)?;
    let mut choice = dp::choose(&ladder, q0, path);
    let floor = minimum.as_ref().map_or(0, |m| m.breaks);
    if self_motion && choice.breaks > floor && !budget.spent() {
        let mut tracker = make_tracker()?;
        choice = resolve_within(&budget, &mut ladder, choice, &mut tracker, goals, q0, path)?;
    }
    let mut source: Option<Box<dyn CandidateSource>> = None;
    // In a scene the reference paths may collide where free solutions exist.
    let dropped = collision.is_some() && ladder.layers.iter().any(|l| l.iter().all(|n| !n.reached));
    if (choice.breaks > floor || dropped) && !budget.spent() {
        let mut tracker = make_tracker()?;
        let mut src = candidate_source(model, options, path)?;
        if let Some(c) = collision {
            src = Box::new(free_source::FreeSource::new(src, c));
        }
        let src = source.insert(src);
        let built = ladder::build(&inputs, &mut tracker, src.as_mut(), path);
        // Cut by the budget: the reference chains' ladder stays.
        if let Some(full) = budget.settle(built)? {
            let full_choice = dp::choose(&full, q0, path);
            (ladder, choice) = (full, full_choice);
            if self_motion && choice.breaks > 0 && !budget.spent() {
                choice =
                    resolve_within(&budget, &mut ladder, choice, &mut tracker, goals, q0, path)?;
            }
        }
    }
    let assembly = dp::Assembly {
        model,
        goals,
        start: start_goal,
        options,
        self_motion,
    };
    let mut out = dp::assemble(&assembly, &ladder, &choice);
    out.minimum_reconfigurations = minimum.as_ref().map(|m| m.breaks);
    let breaks_at: Vec<usize> = out.reconfigurations.iter().map(|r| r.waypoint).collect();
    if minimum.as_ref().is_some_and(|m| m.proves(&breaks_at)) {
        for r in &mut out.reconfigurations {
            r.established = Established::Analytic;
        }
    } else if let Some(src) = source.as_mut() {
        for r in &mut out.reconfigurations {
            let from = if r.row == 0 {
                q0
            } else {
                Some(out.q[r.row - 1].as_slice())
            };
            let Some(from) = from else {
                continue;
            };
            if budget.spent() {
                break;
            }
            let proof = budget.settle(src.proves_break(from, &goals[r.waypoint]))?;
            if proof == Some(Some(true)) {
                r.established = Established::Analytic;
            }
        }
    }
    if let Some(c) = collision {
        c.annotate(&mut out, q0, &budget)?;
    }
    out.complete &= !budget.ran_out();
    Ok(out)
}

/// [`self_motion::resolve`] within the budget: where it runs out, the
/// programme's choice over the ladder with the self-motion edges verified
/// so far.
fn resolve_within(
    budget: &Budget,
    ladder: &mut ladder::Ladder,
    choice: dp::Choice,
    tracker: &mut edges::Tracker<'_>,
    goals: &[Goal],
    q0: Option<&[f64]>,
    path: &PathOptions,
) -> Result<dp::Choice> {
    let resolved = self_motion::resolve(ladder, choice, tracker, goals, q0, path);
    Ok(match budget.settle(resolved)? {
        Some(c) => c,
        None => dp::choose(ladder, q0, path),
    })
}

/// The continuity resolution of [`PathOptions::prove_minimum`]: the
/// family's default, coarsened to at most 20 sub-poses a step and 360
/// samples a turn (the WAM's default, 100 and 1440, takes minutes over the
/// thesis's trajectory).
fn minimum_resolution(default: crate::analytic::Resolution) -> crate::analytic::Resolution {
    crate::analytic::Resolution {
        sub_poses: default.sub_poses.min(20),
        samples: default.samples.min(360),
    }
}

/// The analytic source of the model's family, else the numeric one.
fn candidate_source<'a>(
    model: &'a Model,
    options: &'a Options,
    path: &PathOptions,
) -> Result<Box<dyn CandidateSource + 'a>> {
    Ok(
        match analytic_source::analytic_source(model, options, path.seed, path.min_separation)? {
            Some(s) => s,
            None => Box::new(NumericSource::new(
                model,
                options,
                path.seed,
                path.min_separation,
            )?),
        },
    )
}

/// Each goal solved by `auto` seeded by the previous answer (`start` for
/// the first): the plain loop a user would write, and whether each answer
/// is valid; padded as [`greedy::greedy_chain`] where the budget runs out.
fn seeded_loop(
    model: &Model,
    goals: &[Goal],
    start: &[f64],
    options: &Options,
    budget: &Budget,
) -> Result<Chain> {
    let solver = Solver::with_params("auto", &options.params)?;
    let mut ws = SolverWorkspace::new(model);
    let mut prev = start.to_vec();
    let mut out = (
        Vec::with_capacity(goals.len()),
        Vec::with_capacity(goals.len()),
    );
    for g in goals {
        let Some(r) = budget.settle(solver.solve_with(model, g, &prev, options, &mut ws))? else {
            break;
        };
        out.1.push(r.converged && r.within_limits);
        prev.clone_from(&r.q);
        out.0.push(r.q);
    }
    Ok(Chain::new(out.0, out.1).padded(goals.len(), start))
}

/// The checks made before any work.
fn check_inputs(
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
