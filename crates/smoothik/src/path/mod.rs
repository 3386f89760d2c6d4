//! Path mode: a whole path of goals solved globally, so that the joint path
//! breaks continuity only where no continuous path within limits is found
//! among the sampled candidates (thesis section 7: no jump "from one
//! assembly mode to another, causing dangerous moves"; the bad decision of
//! Figure 45, section 6.2).
//!
//! Four stages, run lazily: first over the reference paths alone (the
//! greedy trajectory ([`greedy`]) and a seeded loop of `auto`, their steps
//! verified lazily, in parallel across waypoints, [`reference::chains_only`]); only when their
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
//! has steps the verifier does not confirm. (The seeded loop does not solve
//! again a waypoint the greedy's solve proved to have no within-limits
//! solution, and seeds the next one by its last answer:
//! [`greedy::seeded_loop`]. The reference chains' steps other than the
//! greedy's are verified only where the programme's best path would take
//! them, which gives the same reconfigurations and joint cost as verifying
//! all: [`mod@reference`].)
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
pub mod options;
pub mod reference;
pub mod result;
pub mod self_motion;
pub mod tracking;

pub use candidates::{CandidateSource, NumericSource};
pub use collision::PathCollision;
pub use options::{CostKind, PathOptions};
pub use result::{BreakReason, Clearances, Established, PathResult, Reconfiguration, Step};

use crate::error::Result;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::Options;
use budget::Budget;
use ladder::Chain;
use options::check_inputs;

/// Samples per turn of each redundant parameter where
/// [`PathOptions::prove_minimum`] starts a continuous piece (one
/// configuration per connected piece of the waypoint's sampled solution
/// set, [`crate::analytic::ClosedForm::solution_pieces`]).
pub const MINIMUM_SAMPLES: usize = 360;

/// Iterations of one local solve when tracking: the seeds are close, and a
/// solve that has not converged by then has lost the branch.
pub const TRACK_ITERATIONS: f64 = 12.0;

/// Solves the path `goals` globally (see the module), from `q0` when given
/// (the first step must then be continuous from it; else the first
/// waypoint is free). `options` are those of every solve (tolerances;
/// `params` are `auto`'s).
///
/// Errors: [`crate::error::Error::InvalidPath`] for fewer than two goals or goals of
/// different tasks; [`crate::error::Error::NonFinite`] naming the waypoint
/// (`goals[k]...`); [`crate::error::Error::TaskMismatch`] for a goal the robot cannot
/// take; [`crate::error::Error::PathTooLarge`] when the ladder would need more than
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
/// ([`crate::error::Error::CollisionModelMismatch`]).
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
    // One tracker, whose workspace the reference chains solve in too.
    let make_tracker =
        || edges::Tracker::for_path(model, options, path).map(|t| t.with_collision(collision));
    let mut tracker = make_tracker()?;
    let ws = tracker.workspace();
    let (greedy, unreachable) =
        greedy::greedy_chain(model, goals, &start, options, path, &budget, ws)?;
    let task = goals[0].task();
    let start_goal = q0.map(|q| (q, Goal::of_pose(task, &tool_pose(model, q))));
    let seeded = greedy::seeded_loop(model, goals, &start, options, (&budget, &unreachable), ws)?;
    let mut chains = vec![greedy, seeded];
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
    let self_motion = self_motion::applies(model, goals, path);
    let mut ladder =
        reference::chains_only(&inputs, &mut tracker, make_tracker, path, &pool, &budget)?;
    let mut choice = dp::choose(&ladder, q0, path);
    let floor = minimum.as_ref().map_or(0, |m| m.breaks);
    if self_motion && choice.breaks > floor && !budget.spent() {
        choice = resolve_within(&budget, &mut ladder, choice, &mut tracker, goals, q0, path)?;
    }
    let mut source: Option<Box<dyn CandidateSource>> = None;
    // In a scene the reference paths may collide where free solutions exist.
    let dropped = collision.is_some() && ladder.layers.iter().any(|l| l.iter().all(|n| !n.reached));
    if (choice.breaks > floor || dropped) && !budget.spent() {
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
