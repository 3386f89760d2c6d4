//! The 6R families' [`ClosedForm`] for generic code, over their solver
//! ([`SixR`], `solver.rs`): `auto`'s seeds (every solution, nearest `q0`
//! first), the unreachability proof (no solution within limits, for a
//! non-singular pose), path mode's candidates (the within-limits solutions)
//! and a continuity check that follows the nearest solution along a
//! segment.

use std::sync::Arc;

use super::family::FamilyName;
pub use super::solver::{SixR, SixRSolutions};
use crate::analytic::closed_form::{
    continuity_end, finite_pose, follow_nearest, follows_to, push_within, within_nearest_first,
    within_then_nearest, ClosedForm, Continuity, Resolution, SeedSet,
};
use crate::analytic::solution::{check_goal, max_change, Solution};
use crate::analytic::subproblems::Few;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};

/// Largest joint change between consecutive sub-poses \[rad\] accepted by
/// [`ClosedForm::continuity`] as the same branch.
pub const SIX_R_STEP: f64 = 0.25;

/// `SixR` as a [`ClosedForm`] (one per recognised model).
#[derive(Debug, Clone)]
pub(crate) struct SixRClosedForm(SixR);

impl SixRClosedForm {
    /// The closed form of `model`, `None` when it is in no 6R family.
    pub(crate) fn recognise(model: &Model) -> Option<Arc<dyn ClosedForm>> {
        SixR::new(model)
            .ok()
            .map(|s| Arc::new(SixRClosedForm(s)) as _)
    }
}

impl ClosedForm for SixRClosedForm {
    fn family(&self) -> &'static str {
        self.0.family_name()
    }

    fn model(&self) -> &Model {
        self.0.model()
    }

    fn solves(&self, goal: &Goal) -> bool {
        matches!(goal, Goal::Pose(_))
    }

    fn seeds(&self, goal: &Goal, q0: &[f64], out: &mut SeedSet) {
        out.clear();
        let Some(pose) = finite_pose(goal) else {
            return;
        };
        let (mut raw, within) = self.0.fitted(pose, q0);
        let n = raw.items.len();
        let mut order = [0usize, 1, 2, 3, 4, 5, 6, 7];
        let key = |k: usize| (within[k], max_change(&raw.items.as_slice()[k].q, q0));
        order[..n].sort_by(|&a, &b| within_then_nearest(key(a), key(b)));
        let items = raw.items.as_mut_slice();
        for &k in &order[..n] {
            let mut q = [0.0; MAX_DOF];
            q[..6].copy_from_slice(&items[k].q);
            out.push(q);
        }
    }

    fn nearest_exact(&self, goal: &Goal, q0: &[f64], out: &mut [f64]) -> bool {
        let Some(pose) = finite_pose(goal) else {
            return false;
        };
        if q0.len() != 6 || out.len() != 6 {
            return false;
        }
        match self.0.nearest_within(pose, q0) {
            Some(q) => {
                out.copy_from_slice(&q);
                true
            }
            None => false,
        }
    }

    fn within_limits_at(
        &self,
        pose: &Transform,
        q0: &[f64],
        _offset: f64,
        out: &mut SeedSet,
    ) -> Option<bool> {
        if q0.len() != 6 || check_goal(pose).is_err() {
            return None;
        }
        let (raw, within) = self.0.fitted(pose, q0);
        let items = raw
            .items
            .as_slice()
            .iter()
            .zip(within)
            .map(|(r, w)| (r.q, w));
        within_nearest_first(items, q0, out);
        Some(!raw.singular)
    }

    fn out_of_reach(&self, goal: &Goal) -> bool {
        let Some(pose) = finite_pose(goal) else {
            return false;
        };
        // A singular pose's free angle is taken from the hint: solutions
        // at other values of it may exist, so no solution proves nothing.
        let raw = self.0.solve_raw(pose, &[0.0; 6]);
        raw.items.is_empty() && !raw.singular
    }

    fn proves_unreachable(&self, goal: &Goal, q0: &[f64]) -> bool {
        let Some(pose) = finite_pose(goal) else {
            return false;
        };
        if q0.len() != 6 {
            return false;
        }
        let (raw, within) = self.0.fitted(pose, q0);
        !raw.singular && !within.iter().any(|w| *w)
    }

    fn candidates(
        &self,
        goal: &Goal,
        q_hint: &[f64],
        _samples: usize,
        out: &mut Vec<Solution>,
    ) -> Result<()> {
        out.clear();
        let Goal::Pose(pose) = goal else {
            return Ok(());
        };
        let all = self.0.solve(pose, Some(q_hint))?;
        out.extend(all.solutions.into_iter().filter(|s| s.within_limits));
        Ok(())
    }

    fn default_resolution(&self) -> Resolution {
        Resolution {
            sub_poses: 100,
            samples: 4,
        }
    }

    fn continuity(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Continuity>> {
        let Some(end) = continuity_end(self.0.model(), start, goal, resolution)? else {
            return Ok(None);
        };
        Ok(Some(self.follow(start, end, resolution.sub_poses)))
    }

    fn continuous_between(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
    ) -> Result<bool> {
        follows_to(self.0.model(), start, end, resolution, |goal| {
            self.follow(start, goal, resolution.sub_poses)
        })
    }
}

impl SixRClosedForm {
    /// Follows the within-limits solution nearest the previous one along the
    /// segment ([`follow_nearest`]), each step changing no joint by more
    /// than [`SIX_R_STEP`].
    fn follow(&self, start: &[f64], end: &Transform, sub_poses: usize) -> Continuity {
        follow_nearest(
            self.0.model(),
            start,
            end,
            sub_poses,
            SIX_R_STEP,
            |pose, prev, _| {
                let (raw, within) = self.0.fitted(pose, prev);
                let mut out = Few::<[f64; 6], 8>::default();
                push_within(&raw, &within, &mut out);
                out
            },
        )
    }
}

/// The 6R families' [`ClosedForm`] for `model` (`None` when it is in no
/// family); the same one [`crate::analytic::closed_form_for`] returns for such a model.
pub fn six_r_closed_form(model: &Model) -> Option<Arc<dyn ClosedForm>> {
    SixRClosedForm::recognise(model)
}

/// The analytic 6R family of `model` ([`SixR::new`] recognises it), `None`
/// when it is in none.
pub fn family_of(model: &Model) -> Option<FamilyName> {
    SixR::new(model).ok().map(|s| s.axes().family)
}
