//! The 7R families' [`ClosedForm`] for generic code: `auto`'s seeds (the
//! solutions at a few free values around `q0`'s own, nearest `q0` first),
//! the out-of-reach proof (the wrist point beyond the elbow's reach for
//! every free value), path mode's candidates (the within-limits solutions
//! over sampled free values) and a continuity check that follows the
//! nearest solution along a segment (a path when found; no statement,
//! `None`, when the follower finds none, since the self-motion may still
//! join the segment).

use std::f64::consts::PI;
use std::sync::Arc;

use super::closed_form::{
    check_resolution, check_start_within, continuity_end, finite_pose, within_then_nearest,
    ClosedForm, Continuity, Resolution, SeedSet, MAX_SEEDS,
};
use super::seven_r::Family7;
use super::seven_r_solve::wrist_out_of_reach;
use super::seven_r_solver::SevenR;
use super::solution::{check_goal, make_solution, max_change, Cost, Solution};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::wrap_angle;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform, LIMIT_TOLERANCE};

/// Offsets from `q0`'s free value \[rad\] at which `auto`'s seeds are taken.
pub const SEED_OFFSETS: [f64; 5] = [0.0, -0.1, 0.1, -0.3, 0.3];

/// Largest joint change between consecutive sub-poses \[rad\] accepted by
/// [`ClosedForm::continuity`] as the same branch.
pub const SEVEN_R_STEP: f64 = 0.25;

/// `SevenR` as a [`ClosedForm`] (one per recognised model).
#[derive(Debug, Clone)]
pub(crate) struct SevenRClosedForm(SevenR);

impl SevenRClosedForm {
    /// The closed form of `model`, `None` when it is in no 7R family.
    pub(crate) fn recognise(model: &Model) -> Option<Arc<dyn ClosedForm>> {
        SevenR::new(model)
            .ok()
            .map(|s| Arc::new(SevenRClosedForm(s)) as _)
    }
}

/// Candidates of one free value: `(within limits, largest change, q)`.
type Ranked7 = (bool, f64, [f64; 7]);

impl ClosedForm for SevenRClosedForm {
    fn family(&self) -> &'static str {
        self.0.family().as_str()
    }

    fn model(&self) -> &Model {
        &self.0.model
    }

    fn solves(&self, goal: &Goal) -> bool {
        matches!(goal, Goal::Pose(_))
    }

    fn seeds(&self, goal: &Goal, q0: &[f64], out: &mut SeedSet) {
        out.clear();
        let Some(pose) = finite_pose(goal) else {
            return;
        };
        if q0.len() != 7 || q0.iter().any(|x| !x.is_finite()) {
            return;
        }
        let f0 = self.0.free_of(q0);
        let mut all = [(false, 0.0, [0.0; 7]); 40];
        let mut n = 0;
        for off in SEED_OFFSETS {
            let (raw, within) = self.0.fitted(pose, f0 + off, q0);
            for (r, w) in raw.items.as_slice().iter().zip(within) {
                all[n] = (w, max_change(&r.q, q0), r.q);
                n += 1;
            }
        }
        let all: &mut [Ranked7] = &mut all[..n];
        all.sort_by(|a, b| within_then_nearest((a.0, a.1), (b.0, b.1)));
        for (_, _, q) in all.iter().take(MAX_SEEDS) {
            let mut s = [0.0; MAX_DOF];
            s[..7].copy_from_slice(q);
            out.push(s);
        }
    }

    fn out_of_reach(&self, goal: &Goal) -> bool {
        finite_pose(goal).is_some_and(|p| wrist_out_of_reach(&self.0.axes, p))
    }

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
        check_goal(pose)?;
        self.0.model.check_q(q_hint)?;
        if !(4..=100_000).contains(&samples) {
            return Err(Error::ParameterOutOfRange {
                name: "samples".into(),
                value: samples as f64,
                reason: "must be in [4, 100000]".into(),
            });
        }
        let (lo, hi) = self.0.free_domain();
        let srs = self.0.family() == Family7::Srs;
        let cost = Cost::Weighted {
            reference: q_hint,
            weights: &[1.0; 7],
        };
        for k in 0..samples {
            let f = if srs {
                2.0 * PI * k as f64 / samples as f64
            } else {
                lo + (hi - lo) * k as f64 / (samples - 1).max(1) as f64
            };
            let (raw, within) = self.0.fitted(pose, f, q_hint);
            for (r, w) in raw.items.as_slice().iter().zip(within) {
                if w {
                    let mut s = make_solution(&self.0.model, r.q.to_vec(), q_hint, &cost, r.branch);
                    s.swivel = srs.then_some(f);
                    out.push(s);
                }
            }
        }
        Ok(())
    }

    fn default_resolution(&self) -> Resolution {
        Resolution {
            sub_poses: 100,
            samples: 72,
        }
    }

    fn continuity(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Continuity>> {
        let Some(end) = continuity_end(&self.0.model, start, goal, resolution)? else {
            return Ok(None);
        };
        // A failed follow is no proof (the self-motion may still join the
        // segment): no statement then.
        Ok(match self.follow(start, end, None, resolution.sub_poses) {
            path @ Continuity::Path(_) => Some(path),
            Continuity::Vanishes { .. } => None,
        })
    }

    fn continuous_between(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
    ) -> Result<bool> {
        self.0.model.check_q(start)?;
        self.0.model.check_q(end)?;
        check_resolution(resolution)?;
        check_start_within(&self.0.model, start)?;
        if !self.0.model.within_limits(end, LIMIT_TOLERANCE) {
            return Ok(false);
        }
        let goal = tool_pose(&self.0.model, end);
        Ok(
            match self.follow(
                start,
                &goal,
                Some(self.0.free_of(end)),
                resolution.sub_poses,
            ) {
                Continuity::Path(p) => p.last().is_some_and(|q| max_change(q, end) <= 1e-6),
                Continuity::Vanishes { .. } => false,
            },
        )
    }
}

impl SevenRClosedForm {
    /// Follows the within-limits solution nearest the previous one, at the
    /// free value moving linearly from `start`'s to `free_end` (the shorter
    /// way round for the swivel; `start`'s own when `None`) or at the
    /// previous configuration's own, each step changing no joint by more
    /// than [`SEVEN_R_STEP`]. `Vanishes` says only that this follower found
    /// no step, not that no continuous path exists.
    fn follow(
        &self,
        start: &[f64],
        end: &Transform,
        free_end: Option<f64>,
        sub_poses: usize,
    ) -> Continuity {
        let from = tool_pose(&self.0.model, start);
        let f0 = self.0.free_of(start);
        let mut df = free_end.map_or(0.0, |f| f - f0);
        if self.0.family() == Family7::Srs {
            df = wrap_angle(df);
        }
        let mut path = vec![start.to_vec()];
        for i in 1..=sub_poses {
            let t = i as f64 / sub_poses as f64;
            let pose = from.lerp_slerp(end, t);
            let prev = path[i - 1].clone();
            let mut next: Option<(f64, [f64; 7])> = None;
            for f in [f0 + t * df, self.0.free_of(&prev)] {
                let (raw, within) = self.0.fitted(&pose, f, &prev);
                for (r, w) in raw.items.as_slice().iter().zip(within) {
                    let d = max_change(&r.q, &prev);
                    if w && d <= SEVEN_R_STEP && !matches!(next, Some((b, _)) if b <= d) {
                        next = Some((d, r.q));
                    }
                }
            }
            match next {
                Some((_, q)) => path.push(q.to_vec()),
                None => {
                    return Continuity::Vanishes {
                        vanished: i,
                        fraction: t,
                    }
                }
            }
        }
        Continuity::Path(path)
    }
}

/// The 7R families' [`ClosedForm`] for `model` (`None` when it is in no family).
pub fn seven_r_closed_form(model: &Model) -> Option<Arc<dyn ClosedForm>> {
    SevenRClosedForm::recognise(model)
}
