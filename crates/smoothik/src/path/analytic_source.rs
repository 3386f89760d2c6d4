//! Where an analytic family plugs into path mode: today the WAM, through its
//! public solver ([`crate::analytic::Wam`]); this is the only file of
//! [`super`] that names a robot, to be re-pointed to the analytic tier's
//! generic candidate trait once that exists.
//!
//! The WAM's candidates are its self-motion sampled at
//! [`WAM_PATH_SWIVEL_SAMPLES`] swivel angles (all eight branches), within
//! limits, thinned by farthest-point sampling in joint space; its break
//! proof is the analytic continuity check [`crate::analytic::Wam::continuity`]
//! at its default resolution.

use super::candidates::{CandidateSource, NumericSource};
use super::edges::largest_change;
use crate::analytic::{Continuity, Cost, Wam, WAM_CONTINUITY_SAMPLES, WAM_CONTINUITY_SUB_POSES};
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;
use crate::solve::{Options, LIMIT_TOLERANCE};

/// Swivel samples per turn of the WAM's candidates.
pub const WAM_PATH_SWIVEL_SAMPLES: usize = 72;

/// The analytic source of `model` when a family covers it, else `None`.
pub fn analytic_source<'a>(
    model: &'a Model,
    options: &'a Options,
    seed: u64,
    min_separation: f64,
) -> Result<Option<Box<dyn CandidateSource + 'a>>> {
    let Ok(wam) = Wam::new(model) else {
        return Ok(None);
    };
    Ok(Some(Box::new(WamSource {
        wam,
        model,
        numeric: NumericSource::new(model, options, seed, min_separation)?,
    })))
}

/// The WAM's analytic candidates (pose goals; other goals numerically).
struct WamSource<'a> {
    wam: Wam<'a>,
    model: &'a Model,
    numeric: NumericSource<'a>,
}

impl CandidateSource for WamSource<'_> {
    fn candidates(&mut self, goal: &Goal, count: usize) -> Result<Vec<Vec<f64>>> {
        let Goal::Pose(pose) = goal else {
            return self.numeric.candidates(goal, count);
        };
        let all: Vec<Vec<f64>> = self
            .wam
            .self_motion(pose, WAM_PATH_SWIVEL_SAMPLES, &Cost::JointCentring)?
            .into_iter()
            .filter(|s| s.exact && self.model.within_limits(&s.q, LIMIT_TOLERANCE))
            .map(|s| s.q)
            .collect();
        Ok(farthest_points(all, count))
    }

    fn proves_break(&mut self, from: &[f64], goal: &Goal) -> Result<Option<bool>> {
        let Goal::Pose(pose) = goal else {
            return Ok(None);
        };
        if !self.model.within_limits(from, LIMIT_TOLERANCE) {
            return Ok(None);
        }
        let c =
            self.wam
                .continuity(from, pose, WAM_CONTINUITY_SUB_POSES, WAM_CONTINUITY_SAMPLES)?;
        Ok(Some(matches!(c, Continuity::Vanishes { .. })))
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
