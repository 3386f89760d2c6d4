//! Candidate solutions of a waypoint: where they come from
//! ([`CandidateSource`]) and how they are kept apart.
//!
//! The numeric source ([`NumericSource`]) runs `auto` (mode `speed`) from
//! random starts spread over the joint box and keeps the distinct solutions
//! within limits: diverse samples of the solution set, not a cover of it.
//! An analytic family plugs in through the same trait
//! ([`super::analytic_source`]).

use crate::error::Result;
use crate::kinematics::Goal;
use crate::methods::ParamValue;
use crate::model::Model;
use crate::solve::{Options, Solver, SolverWorkspace, LIMIT_TOLERANCE};

/// Rounds of [`CandidateSource::candidates_where`]'s default: the source
/// is asked again while fewer than the wanted candidates pass the filter.
pub const FILTER_ROUNDS: usize = 3;

/// Where a waypoint's candidates come from.
pub trait CandidateSource {
    /// Up to `count` solutions of `goal` within limits, spread over its
    /// solution set [rad or m, `dof` values each].
    fn candidates(&mut self, goal: &Goal, count: usize) -> Result<Vec<Vec<f64>>>;

    /// Up to `count` solutions that `keep` accepts (path mode's collision
    /// filter, `super::free_source`). The default filters
    /// [`Self::candidates`], asking again (fresh random starts) up to
    /// [`FILTER_ROUNDS`] times while fewer than `count` pass; a source that
    /// enumerates its solutions filters them before it thins them.
    fn candidates_where(
        &mut self,
        goal: &Goal,
        count: usize,
        keep: &mut dyn FnMut(&[f64]) -> bool,
    ) -> Result<Vec<Vec<f64>>> {
        let mut out = Vec::with_capacity(count);
        for _ in 0..FILTER_ROUNDS {
            for q in self.candidates(goal, count)? {
                if out.len() < count && keep(&q) {
                    out.push(q);
                }
            }
            if out.len() >= count {
                break;
            }
        }
        Ok(out)
    }

    /// Whether the solutions within limits joined continuously to `from`
    /// provably vanish along the Cartesian segment from its pose to `goal`:
    /// `Some(true)` proven, `Some(false)` a continuous path exists,
    /// `None` when the source cannot tell (the default).
    fn proves_break(&mut self, _from: &[f64], _goal: &Goal) -> Result<Option<bool>> {
        Ok(None)
    }
}

/// Diverse numeric solutions: `auto` from random starts within the limits.
pub struct NumericSource<'a> {
    model: &'a Model,
    solver: Solver,
    options: &'a Options,
    ws: SolverWorkspace,
    rng: u64,
    min_separation: f64,
}

impl<'a> NumericSource<'a> {
    /// A source for `model` with the caller's `auto` parameters (from
    /// `options.params`), a few restarts per start, and random starts
    /// drawn from `seed`; solutions closer than `min_separation` (largest
    /// joint change) to one kept are dropped.
    pub fn new(
        model: &'a Model,
        options: &'a Options,
        seed: u64,
        min_separation: f64,
    ) -> Result<Self> {
        let mut params = options.params.clone();
        params.push(("max_restarts".into(), ParamValue::Number(3.0)));
        params.push(("mode".into(), ParamValue::from("speed")));
        Ok(NumericSource {
            model,
            solver: Solver::with_params("auto", &params)?,
            options,
            ws: SolverWorkspace::new(model),
            rng: seed ^ 0x9e37_79b9_7f4a_7c15,
            min_separation,
        })
    }

    fn next_unit(&mut self) -> f64 {
        // splitmix64
        self.rng = self.rng.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_start(&mut self) -> Vec<f64> {
        let bounds: Vec<(f64, f64)> = self.model.lower().zip(self.model.upper()).collect();
        bounds
            .into_iter()
            .map(|(lo, hi)| {
                let (lo, hi) = if lo.is_finite() && hi.is_finite() {
                    (lo, hi)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                lo + (hi - lo) * self.next_unit()
            })
            .collect()
    }
}

impl CandidateSource for NumericSource<'_> {
    fn candidates(&mut self, goal: &Goal, count: usize) -> Result<Vec<Vec<f64>>> {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(count);
        // Two starts per wanted solution at most: duplicates are common.
        for _ in 0..2 * count {
            if out.len() >= count {
                break;
            }
            let start = self.random_start();
            let r = self
                .solver
                .solve_with(self.model, goal, &start, self.options, &mut self.ws)?;
            if r.converged && self.model.within_limits(&r.q, LIMIT_TOLERANCE) {
                push_distinct(&mut out, r.q, self.min_separation);
            }
        }
        Ok(out)
    }
}

/// Index of the first entry of `set` within `distance` of `q` (largest joint change).
pub fn find_close(set: &[Vec<f64>], q: &[f64], distance: f64) -> Option<usize> {
    set.iter()
        .position(|p| super::edges::largest_change(p, q) <= distance)
}

/// Appends `q` unless an entry lies within `distance`; whether it was added.
pub fn push_distinct(set: &mut Vec<Vec<f64>>, q: Vec<f64>, distance: f64) -> bool {
    if find_close(set, &q, distance).is_some() {
        return false;
    }
    set.push(q);
    true
}
