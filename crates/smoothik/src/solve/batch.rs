//! Many goals at once, in parallel with rayon: the same results as solving
//! them one at a time, whatever the number of threads (every solve starts
//! from its own seed and the random restarts of `auto` restart their
//! generator per solve).
//!
//! Threads: the pools are built once per thread count and kept (never one
//! per call), and rebuilt in a child process after `fork` (the parent's
//! worker threads do not exist there). Rayon's global pool is not used.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;
use rayon::ThreadPool;

use super::options::Options;
use super::result::IkResult;
use super::solver::Solver;
use super::workspace::SolverWorkspace;
use crate::error::{Error, Result};
use crate::kinematics::Goal;
use crate::model::{Model, Transform};

/// The start configurations of a batch.
#[derive(Debug, Clone, Copy)]
pub enum Seeds<'a> {
    /// One start for every goal (`dof` entries).
    One(&'a [f64]),
    /// One start per goal, row-major: `goals.len() * dof` entries, row `i`
    /// the start of goal `i` (a NumPy `(N, dof)` array's buffer).
    Each(&'a [f64]),
}

/// The largest `threads` a batch accepts; counts above the number of cores
/// (but at most this) are clamped to the number of cores.
pub const MAX_THREADS: usize = 1024;

/// Solves every goal with `method` (`"auto"` recommended, as the Python
/// API's default; parameters from `options.params`; tolerances as in
/// [`super::solve`]), in
/// parallel on `threads` threads (`None`: one per core; `Some(t)` with `t`
/// in `[1, MAX_THREADS]`, clamped to the number of cores, which changes no
/// answer), one [`SolverWorkspace`] per thread; `result[i]` is the answer for
/// `goals[i]`, equal to `solve(model, &goals[i], method, seed_i, options)`.
/// No goals give no results. `options.cancel` is asked before every goal
/// (and inside every solve).
///
/// Errors: those of [`super::solve`] (the first failing goal's, in goal
/// order), [`Error::WrongLength`] for seeds of the wrong size,
/// [`Error::ParameterOutOfRange`] for `threads` outside `[1, MAX_THREADS]`,
/// [`Error::Cancelled`].
pub fn solve_batch(
    model: &Model,
    goals: &[Goal],
    q0s: Seeds<'_>,
    method: &str,
    options: &Options,
    threads: Option<usize>,
) -> Result<Vec<IkResult>> {
    solve_batch_on(model, goals, q0s, &[], method, options, threads)
}

/// [`solve_batch`] with a world pose of the robot's root per goal:
/// `bases` empty (every goal with the model's base) or one per goal, goal
/// `i` solved for the robot standing at `bases[i]` (world frame; goals and
/// scene in the world frame, `options.collision` checked at that base).
/// A base stands in for the model's own (`model.base()`), so goal `i` is
/// solved as the goal `base * bases[i]^-1 * goal` of the model as it is:
/// the answers are those of a model built with base `bases[i]` (up to the
/// rounding of the moved goal), with no model built per goal. Full-pose
/// and position goals only.
///
/// Errors: those of [`solve_batch`], [`Error::WrongLength`] for `bases` of
/// another length than `goals`, [`Error::TaskMismatch`] for bases with
/// goals of another task, [`Error::NonFinite`] for a base that is not finite.
pub fn solve_batch_on(
    model: &Model,
    goals: &[Goal],
    q0s: Seeds<'_>,
    bases: &[Transform],
    method: &str,
    options: &Options,
    threads: Option<usize>,
) -> Result<Vec<IkResult>> {
    let n = model.dof();
    check_bases(goals, bases)?;
    let expected = match q0s {
        Seeds::One(_) => n,
        Seeds::Each(_) => goals.len() * n,
    };
    let (Seeds::One(flat) | Seeds::Each(flat)) = q0s;
    if flat.len() != expected {
        return Err(Error::WrongLength {
            what: "q0s".into(),
            expected,
            got: flat.len(),
        });
    }
    let seed = |i: usize| match q0s {
        Seeds::One(q) => q,
        Seeds::Each(q) => &q[i * n..(i + 1) * n],
    };
    let solver = Solver::with_params(method, &options.params)?;
    let threads = effective_threads(threads)?;
    if goals.is_empty() {
        return Ok(Vec::new());
    }
    let solve_row = |(ws, row): &mut (SolverWorkspace, Options), (i, goal): (usize, &Goal)| {
        options.cancel.check()?;
        let Some(base) = bases.get(i) else {
            return solver.solve_with(model, goal, seed(i), options, ws);
        };
        row.collision = options.collision.as_ref().map(|c| c.with_base(*base));
        let moved = goal_from_base(model, base, goal);
        solver.solve_with(model, &moved, seed(i), row, ws)
    };
    let scratch = || (SolverWorkspace::new(model), options.clone());
    // One goal, or one thread: on the calling thread (no hand-over to a
    // pool's worker, which waits for a core on a loaded machine).
    if goals.len() == 1 || threads == 1 {
        let mut state = scratch();
        return goals
            .iter()
            .enumerate()
            .map(|row| solve_row(&mut state, row))
            .collect();
    }
    let run = || {
        goals
            .par_iter()
            .enumerate()
            .map_init(scratch, solve_row)
            .collect::<Result<Vec<IkResult>>>()
    };
    pool(Some(threads))?.install(run)
}

/// Checks the per-goal bases of [`solve_batch_on`].
fn check_bases(goals: &[Goal], bases: &[Transform]) -> Result<()> {
    if bases.is_empty() {
        return Ok(());
    }
    if bases.len() != goals.len() {
        return Err(Error::WrongLength {
            what: "bases".into(),
            expected: goals.len(),
            got: bases.len(),
        });
    }
    for (i, b) in bases.iter().enumerate() {
        let m = b.to_homogeneous();
        if let Some(x) = m.iter().find(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("bases[{i}]"),
                value: *x,
            });
        }
    }
    match goals
        .iter()
        .find(|g| !matches!(g, Goal::Pose(_) | Goal::Position(_)))
    {
        Some(g) => Err(Error::TaskMismatch {
            reason: format!(
                "per-goal bases move full-pose and position goals; got a {} goal",
                g.task().name()
            ),
        }),
        None => Ok(()),
    }
}

/// `goal` (world frame) for the robot standing at `base`, as a goal of the
/// model at its own base: `model.base() * base^-1 * goal`.
pub fn goal_from_base(model: &Model, base: &Transform, goal: &Goal) -> Goal {
    let to_model = model.base() * base.inverse();
    match goal {
        Goal::Pose(t) => Goal::Pose(to_model * t),
        Goal::Position(p) => Goal::Position((to_model * nalgebra::Point3::from(*p)).coords),
        other => *other,
    }
}

/// The number of cores (at least 1), read once per process: asking the
/// system reads the cgroup quota files, tens of microseconds, which a small
/// controller batch would pay on every call.
pub fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The thread count a batch runs on for `threads` (see [`solve_batch`]).
///
/// Errors: [`Error::ParameterOutOfRange`] outside `[1, MAX_THREADS]`.
pub fn effective_threads(threads: Option<usize>) -> Result<usize> {
    match threads {
        None => Ok(cores()),
        Some(t) if (1..=MAX_THREADS).contains(&t) => Ok(t.min(cores())),
        Some(t) => Err(Error::ParameterOutOfRange {
            name: "threads".into(),
            value: t as f64,
            reason: format!(
                "must be in [1, {MAX_THREADS}] (None: one per core; above the core count, \
                 the core count)"
            ),
        }),
    }
}

/// The pools built so far, by thread count, and the process they belong to.
struct Pools {
    pid: u32,
    by_threads: HashMap<usize, Arc<ThreadPool>>,
}

/// The kept pool for `threads` (built on first use; rebuilt after a fork:
/// a child process has the parent's pools but none of their threads, so it
/// leaks them and builds its own).
pub(crate) fn pool(threads: Option<usize>) -> Result<Arc<ThreadPool>> {
    let t = effective_threads(threads)?;
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let pid = std::process::id();
    let cell = POOLS.get_or_init(|| {
        Mutex::new(Pools {
            pid,
            by_threads: HashMap::new(),
        })
    });
    let mut pools = cell.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if pools.pid != pid {
        for (_, stale) in pools.by_threads.drain() {
            std::mem::forget(stale);
        }
        pools.pid = pid;
    }
    if let Some(p) = pools.by_threads.get(&t) {
        return Ok(Arc::clone(p));
    }
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .thread_name(|i| format!("smoothik-{i}"))
        .build()
        .map_err(|e| Error::ParameterOutOfRange {
            name: "threads".into(),
            value: t as f64,
            reason: format!("no thread pool: {e}"),
        })?;
    let built = Arc::new(built);
    pools.by_threads.insert(t, Arc::clone(&built));
    Ok(built)
}
