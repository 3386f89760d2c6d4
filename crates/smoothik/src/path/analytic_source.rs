//! Where an analytic family plugs into path mode: any family the analytic
//! tier recognises ([`crate::analytic::closed_form_for`], the
//! [`ClosedForm`] trait); path mode never names a robot.
//!
//! A family's candidates are its exact within-limits solutions at
//! [`PATH_CANDIDATE_SAMPLES`] samples per turn of each redundant parameter
//! (the WAM: swivel angles, all branches), thinned by farthest-point
//! sampling in joint space; its break proof is the family's continuity
//! check ([`ClosedForm::continuity`]) at its default resolution. Goals the
//! family does not solve are left to the numeric source.

use std::sync::Arc;

use super::candidates::{CandidateSource, NumericSource};
use super::edges::largest_change;
use crate::analytic::{closed_form_for, ClosedForm, Continuity, Solution};
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::options::Cancel;
use crate::solve::Options;

/// Samples per turn of each redundant parameter of a family's candidates.
pub const PATH_CANDIDATE_SAMPLES: usize = crate::analytic::CANDIDATE_SAMPLES;

/// The analytic source of `model` when a family covers it, else `None`.
pub fn analytic_source<'a>(
    model: &'a Model,
    options: &'a Options,
    seed: u64,
    min_separation: f64,
) -> Result<Option<Box<dyn CandidateSource + 'a>>> {
    let Some(family) = closed_form_for(model) else {
        return Ok(None);
    };
    Ok(Some(Box::new(FamilySource {
        family,
        hint: model.middle(),
        solutions: Vec::new(),
        numeric: NumericSource::new(model, options, seed, min_separation)?,
        cancel: options.cancel.clone(),
    })))
}

/// A family's analytic candidates (goals it solves; others numerically).
struct FamilySource<'a> {
    family: Arc<dyn ClosedForm>,
    /// Where joints with a range over a full turn are fitted (the middle of
    /// the ranges).
    hint: Vec<f64>,
    solutions: Vec<Solution>,
    numeric: NumericSource<'a>,
    /// Asked during the break proofs' continuity checks.
    cancel: Cancel,
}

impl CandidateSource for FamilySource<'_> {
    fn candidates(&mut self, goal: &Goal, count: usize) -> Result<Vec<Vec<f64>>> {
        self.candidates_where(goal, count, &mut |_| true)
    }

    /// Every sampled solution that `keep` accepts (every branch, every
    /// swivel sample), then thinned: no free branch is lost to the thinning.
    fn candidates_where(
        &mut self,
        goal: &Goal,
        count: usize,
        keep: &mut dyn FnMut(&[f64]) -> bool,
    ) -> Result<Vec<Vec<f64>>> {
        if !self.family.solves(goal) {
            return self.numeric.candidates_where(goal, count, keep);
        }
        self.family.candidates(
            goal,
            &self.hint,
            PATH_CANDIDATE_SAMPLES,
            &mut self.solutions,
        )?;
        let all: Vec<Vec<f64>> = self
            .solutions
            .drain(..)
            .map(|s| s.q)
            .filter(|q| keep(q))
            .collect();
        Ok(farthest_points(all, count))
    }

    fn proves_break(&mut self, from: &[f64], goal: &Goal) -> Result<Option<bool>> {
        let resolution = self.family.default_resolution();
        let stop = || self.cancel.requested();
        Ok(self
            .family
            .continuity_until(from, goal, resolution, &stop)?
            .map(|c| matches!(c, Continuity::Vanishes { .. })))
    }
}

/// Up to `count` of `all`, each the farthest (largest joint change) from
/// those already taken, starting from the first.
fn farthest_points(mut all: Vec<Vec<f64>>, count: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(count);
    if all.is_empty() {
        return out;
    }
    let mut gap: Vec<f64> = vec![f64::INFINITY; all.len()];
    let mut next = 0;
    while out.len() < count {
        let taken = all[next].clone();
        for (g, q) in gap.iter_mut().zip(&all) {
            *g = g.min(largest_change(q, &taken));
        }
        out.push(taken);
        let (i, g) = gap
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (i, &g)| if g > b.1 { (i, g) } else { b });
        if g <= 0.0 {
            break;
        }
        next = i;
    }
    all.clear();
    out
}
