//! Many goals at once, in parallel with rayon: the same results as solving
//! them one at a time, whatever the number of threads (every solve starts
//! from its own seed and the random restarts of `auto` restart their
//! generator per solve).

use rayon::prelude::*;

use super::options::Options;
use super::result::IkResult;
use super::solver::Solver;
use super::workspace::SolverWorkspace;
use crate::error::{Error, Result};
use crate::kinematics::Goal;
use crate::model::Model;

/// The start configurations of a batch.
#[derive(Debug, Clone, Copy)]
pub enum Seeds<'a> {
    /// One start for every goal (`dof` entries).
    One(&'a [f64]),
    /// One start per goal, row-major: `goals.len() * dof` entries, row `i`
    /// the start of goal `i` (a NumPy `(N, dof)` array's buffer).
    Each(&'a [f64]),
}

/// Solves every goal with `method` (`"auto"` recommended, as the Python
/// API's default; parameters from `options.params`; tolerances as in
/// [`super::solve`]), in
/// parallel on `threads` threads (`None`: rayon's global pool, one thread per
/// core), one [`SolverWorkspace`] per thread; `result[i]` is the answer for
/// `goals[i]`, equal to `solve(model, &goals[i], method, seed_i, options)`.
///
/// Errors: those of [`super::solve`] (the first failing goal's, in goal
/// order), [`Error::WrongLength`] for seeds of the wrong size,
/// [`Error::ParameterOutOfRange`] for `threads = Some(0)`.
pub fn solve_batch(
    model: &Model,
    goals: &[Goal],
    q0s: Seeds<'_>,
    method: &str,
    options: &Options,
    threads: Option<usize>,
) -> Result<Vec<IkResult>> {
    let n = model.dof();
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
    let run = || {
        goals
            .par_iter()
            .enumerate()
            .map_init(
                || SolverWorkspace::new(model),
                |ws, (i, goal)| solver.solve_with(model, goal, seed(i), options, ws),
            )
            .collect::<Result<Vec<IkResult>>>()
    };
    match threads {
        None => run(),
        Some(0) => Err(Error::ParameterOutOfRange {
            name: "threads".into(),
            value: 0.0,
            reason: "must be at least 1 (or None for one per core)".into(),
        }),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Error::ParameterOutOfRange {
                name: "threads".into(),
                value: t as f64,
                reason: format!("no thread pool: {e}"),
            })?
            .install(run),
    }
}
