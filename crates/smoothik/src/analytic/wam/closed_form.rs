//! The WAM's [`ClosedForm`]: what generic code (`auto`, trajectories, path
//! mode) learns from the WAM's closed form (thesis section 4.4.3), built on
//! `Wam::fixed_into` (seeds), the wrist-centre equation
//! (unreachability), [`Wam::self_motion`] (candidates) and
//! [`Wam::continuity`] / [`Wam::continuous_between`] (continuity).

use std::sync::Arc;

use super::continuity::{WAM_CONTINUITY_SAMPLES, WAM_CONTINUITY_SUB_POSES};
use super::fixed::Candidates;
use super::geometry::FixedJoint;
use super::solver::{Wam, WamParts};
use crate::analytic::closed_form::{ClosedForm, Continuity, Resolution, SeedSet, Stop, NEVER};
use crate::analytic::solution::{Cost, Solution, WAM_WEIGHTS};
use crate::error::Result;
use crate::kinematics::Goal;
use crate::model::Model;

/// A model recognised as a WAM, with its solver's parts (no borrow, so it
/// can be shared as an `Arc<dyn ClosedForm>`).
#[derive(Debug, Clone)]
pub(crate) struct WamClosedForm {
    model: Model,
    parts: WamParts,
    /// Another family's closed form of the same model over one free
    /// parameter (the WAM's axes have the Panda's geometry, so the 7R
    /// family's `q7` form solves it too), which answers
    /// [`ClosedForm::nearest_over_free`] for `auto`'s far starts.
    over_free: Option<Arc<dyn ClosedForm>>,
}

impl WamClosedForm {
    /// The WAM's closed form of `model`, `None` when it is not a WAM;
    /// `over_free` (asked only for a WAM: another family's closed form of
    /// the same model answering over a free parameter, or `None`) answers
    /// `auto`'s far starts.
    pub(crate) fn recognise(
        model: &Model,
        over_free: impl FnOnce(&Model) -> Option<Arc<dyn ClosedForm>>,
    ) -> Option<Arc<dyn ClosedForm>> {
        let parts = Wam::new(model).ok()?.parts();
        Some(Arc::new(WamClosedForm {
            model: model.clone(),
            parts,
            over_free: over_free(model).filter(|f| f.answers_over_free()),
        }))
    }

    /// The solver (rebuilt from its parts without allocating).
    fn wam(&self) -> Wam<'_> {
        self.parts.clone().with_model(&self.model)
    }

    /// The default cost: the weighted norm around `reference`.
    fn cost(reference: &[f64]) -> Cost<'_> {
        Cost::Weighted {
            reference,
            weights: &WAM_WEIGHTS,
        }
    }
}

impl ClosedForm for WamClosedForm {
    fn family(&self) -> &'static str {
        "wam"
    }

    fn model(&self) -> &Model {
        &self.model
    }

    fn answers_over_free(&self) -> bool {
        self.over_free.is_some()
    }

    fn nearest_over_free(
        &self,
        pose: &crate::model::Transform,
        q0: &[f64],
        offsets: &[f64],
        out: &mut [f64],
    ) -> Option<bool> {
        self.over_free
            .as_ref()?
            .nearest_over_free(pose, q0, offsets, out)
    }

    fn project_exact(&self, goal: &Goal, seed: &[f64], enough: f64, out: &mut [f64]) -> bool {
        let (Goal::Pose(pose), Ok(seed)) = (goal, <&[f64; 7]>::try_from(seed)) else {
            return false;
        };
        let Some(c) = self.wam().nearest_to_seed(pose, seed, enough) else {
            return false;
        };
        out[..7].copy_from_slice(&c.q);
        c.within
    }

    fn free_offset_span(&self, q0: &[f64]) -> Option<(f64, f64)> {
        self.over_free.as_ref()?.free_offset_span(q0)
    }

    fn within_limits_at(
        &self,
        pose: &crate::model::Transform,
        q0: &[f64],
        offset: f64,
        out: &mut SeedSet,
    ) -> Option<bool> {
        self.over_free
            .as_ref()?
            .within_limits_at(pose, q0, offset, out)
    }

    fn solves(&self, goal: &Goal) -> bool {
        matches!(goal, Goal::Pose(_))
    }

    fn seeds(&self, goal: &Goal, q0: &[f64], out: &mut SeedSet) {
        out.clear();
        let Goal::Pose(pose) = goal else {
            return;
        };
        let mut found = Candidates::default();
        // An error (a non-finite goal, caught earlier) leaves `out` empty.
        let _ = self
            .wam()
            .fixed_into(pose, FixedJoint::Theta1, q0[0], &Self::cost(q0), &mut found);
        for c in found.as_slice() {
            let mut q = [0.0; crate::linalg::MAX_DOF];
            q[..7].copy_from_slice(&c.q);
            out.push(q);
        }
    }

    fn out_of_reach(&self, goal: &Goal) -> bool {
        let Goal::Pose(pose) = goal else {
            return false;
        };
        self.wam()
            .prepare(pose)
            .is_ok_and(|g| g.elbows.as_slice().is_empty())
    }

    /// The wrist-centre proof of [`ClosedForm::out_of_reach`] alone: the
    /// outward search over `theta1` in steps of `WAM_SEARCH_STEP` may step
    /// over a band of within-limits solutions narrower than its step, so
    /// finding none there proves nothing.
    fn proves_unreachable(&self, goal: &Goal, _q0: &[f64]) -> bool {
        self.out_of_reach(goal)
    }

    fn candidates(
        &self,
        goal: &Goal,
        q_hint: &[f64],
        samples: usize,
        out: &mut Vec<Solution>,
    ) -> Result<()> {
        out.clear();
        let Goal::Pose(pose) = goal else {
            return Ok(());
        };
        self.model.check_q(q_hint)?;
        let all = self.wam().self_motion(pose, samples, &Self::cost(q_hint))?;
        out.extend(all.into_iter().filter(|s| s.within_limits));
        Ok(())
    }

    fn default_resolution(&self) -> Resolution {
        Resolution {
            sub_poses: WAM_CONTINUITY_SUB_POSES,
            samples: WAM_CONTINUITY_SAMPLES,
        }
    }

    fn continuity(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Continuity>> {
        self.continuity_until(start, goal, resolution, NEVER)
    }

    fn continuity_until(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
        stop: Stop<'_>,
    ) -> Result<Option<Continuity>> {
        let Goal::Pose(end) = goal else {
            return Ok(None);
        };
        self.model.check_q(start)?;
        if !self.model.respects_limits(start) {
            return Ok(None);
        }
        let (sub, samples) = (resolution.sub_poses, resolution.samples);
        self.wam()
            .continuity_until(start, end, sub, samples, stop)
            .map(Some)
    }

    fn continuous_between(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
    ) -> Result<bool> {
        self.continuous_between_until(start, end, resolution, NEVER)
    }

    fn continuous_between_until(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
        stop: Stop<'_>,
    ) -> Result<bool> {
        let (sub, samples) = (resolution.sub_poses, resolution.samples);
        self.wam()
            .continuous_between_until(start, end, sub, samples, stop)
    }

    fn reached_pieces(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Vec<Vec<f64>>>> {
        self.reached_pieces_until(start, goal, resolution, NEVER)
    }

    fn reached_pieces_until(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
        stop: Stop<'_>,
    ) -> Result<Option<Vec<Vec<f64>>>> {
        let Goal::Pose(end) = goal else {
            return Ok(None);
        };
        self.model.check_q(start)?;
        if !self.model.respects_limits(start) {
            return Ok(None);
        }
        let (sub, samples) = (resolution.sub_poses, resolution.samples);
        let pieces = self
            .wam()
            .reached_pieces_until(start, end, sub, samples, stop)?;
        Ok(Some(pieces.iter().map(|q| q.to_vec()).collect()))
    }

    fn solution_pieces(
        &self,
        goal: &Goal,
        q_hint: &[f64],
        samples: usize,
    ) -> Result<Vec<Vec<f64>>> {
        let Goal::Pose(pose) = goal else {
            return Ok(Vec::new());
        };
        self.model.check_q(q_hint)?;
        let pieces = self.wam().solution_pieces(pose, q_hint, samples)?;
        Ok(pieces.iter().map(|q| q.to_vec()).collect())
    }
}
