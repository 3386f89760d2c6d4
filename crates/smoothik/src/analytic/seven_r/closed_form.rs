//! The 7R families' [`ClosedForm`] for generic code: `auto`'s seeds (the
//! solutions at `q0`'s own free value and along the nearest branch's
//! refined free value, within limits first, then nearest `q0` by the
//! weighted distance [`SEED_WEIGHTS`]; other free values only when none at
//! `q0`'s is within limits),
//! the out-of-reach proof (the wrist point beyond the elbow's reach for
//! every free value), path mode's candidates (the within-limits solutions
//! over sampled free values) and a continuity check that follows the
//! nearest solution along a segment (a path when found; no statement,
//! `None`, when the follower finds none, since the self-motion may still
//! join the segment).

use std::f64::consts::PI;
use std::sync::Arc;

use super::family::Family7;
use super::solve::wrist_out_of_reach;
use super::solver::SevenR;
use crate::analytic::closed_form::{
    check_samples, continuity_end, finite_pose, follow_nearest, follows_to, push_within,
    within_nearest_first, within_then_nearest, ClosedForm, Continuity, Resolution, SeedSet,
    MAX_SEEDS,
};
use crate::analytic::solution::{check_goal, make_solution, Branch, Cost, Solution};
use crate::analytic::subproblems::Few;
use crate::error::Result;
use crate::kinematics::task::wrap_angle;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};

/// Offsets from `q0`'s free value \[rad\] at which `auto`'s seeds are also
/// taken when no solution at `q0`'s own free value lies within the limits.
pub const SEED_OFFSETS: [f64; 4] = [-0.1, 0.1, -0.3, 0.3];

/// The weights of the seeds' joint distance to `q0`: the seeds are ranked
/// within limits first, then by `sum_i w_i (q_i - q0_i)^2` (revolute values
/// moved by whole turns into the limits nearest `q0` first).
pub const SEED_WEIGHTS: [f64; 7] = [1.0; 7];

/// Largest step of the free value \[rad\] of the seeds' refinement.
const REFINE_STEP: f64 = 0.5;

/// Weighted squared distance to `q0` below which the nearest seed is not
/// refined (`q0` itself solves the goal).
const REFINED: f64 = 1e-16;

/// One seed candidate: within limits, its weighted squared distance to
/// `q0`, the joint values.
#[derive(Debug, Clone, Copy, Default)]
struct Seed7 {
    within: bool,
    cost: f64,
    q: [f64; 7],
    branch: Branch,
}

/// The candidates of the seeds (8 at each of at most 5 free values and up
/// to 10 from the refinement).
#[derive(Debug, Default)]
struct Seeds7 {
    items: Few<Seed7, 64>,
}

impl Seeds7 {
    fn push(&mut self, s: Seed7) {
        self.items.push(s);
    }

    /// The nearest candidate (within limits only when `within`).
    fn best(&self, within: bool) -> Option<Seed7> {
        self.items
            .as_slice()
            .iter()
            .filter(|c| c.within || !within)
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .copied()
    }
}

/// `sum_i w_i (q_i - q0_i)^2` with [`SEED_WEIGHTS`].
fn seed_cost(q: &[f64; 7], q0: &[f64]) -> f64 {
    q.iter()
        .zip(q0)
        .zip(SEED_WEIGHTS)
        .map(|((a, b), w)| w * (a - b) * (a - b))
        .sum()
}

/// `sum (a_i - b_i)^2` (unweighted, unlike the seeds' ranking).
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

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

    fn answers_over_free(&self) -> bool {
        true
    }

    fn nearest_over_free(
        &self,
        pose: &Transform,
        q0: &[f64],
        offsets: &[f64],
        out: &mut [f64],
    ) -> Option<bool> {
        if q0.len() != 7 || out.len() != 7 {
            return None;
        }
        let seven = &self.0;
        let free = |off: f64| self.free_at(q0, off);
        // The nearest within limits at the first free value with one
        // (only solutions that can fit the limits are solved for).
        for off in offsets {
            let (raw, within) = seven.fitted_within(pose, free(*off), q0);
            let here = (raw.items.as_slice().iter().zip(within))
                .filter(|(_, w)| *w)
                .map(|(r, _)| (r.q, squared_distance(&r.q, q0)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((q, _)) = here {
                out.copy_from_slice(&q);
                return Some(true);
            }
        }
        // None: the nearest of any at the first free value.
        let (raw, _) = seven.fitted(pose, free(*offsets.first()?), q0);
        let (q, _) = (raw.items.as_slice().iter())
            .map(|r| (r.q, squared_distance(&r.q, q0)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        out.copy_from_slice(&q);
        Some(false)
    }

    fn free_offset_span(&self, q0: &[f64]) -> Option<(f64, f64)> {
        if q0.len() != 7 || q0.iter().any(|x| !x.is_finite()) {
            return None;
        }
        if self.0.family() == Family7::Srs {
            return Some((-std::f64::consts::PI, std::f64::consts::PI));
        }
        let (lo, hi) = self.0.free_domain();
        let f = self.0.free_of(q0);
        Some((lo - f, hi - f))
    }

    fn within_limits_at(
        &self,
        pose: &Transform,
        q0: &[f64],
        offset: f64,
        out: &mut SeedSet,
    ) -> Option<bool> {
        if q0.len() != 7 || check_goal(pose).is_err() || !offset.is_finite() {
            return None;
        }
        let (raw, within) = self.0.fitted_within(pose, self.free_at(q0, offset), q0);
        let items = raw
            .items
            .as_slice()
            .iter()
            .zip(within)
            .map(|(r, w)| (r.q, w));
        within_nearest_first(items, q0, out);
        Some(false)
    }

    fn seeds(&self, goal: &Goal, q0: &[f64], out: &mut SeedSet) {
        out.clear();
        let Some(pose) = finite_pose(goal) else {
            return;
        };
        if q0.len() != 7 || q0.iter().any(|x| !x.is_finite()) {
            return;
        }
        let mut all = Seeds7::default();
        let f0 = self.0.free_of(q0);
        self.add_at(pose, f0, q0, None, &mut all);
        // Refine the nearest within-limits branch (the nearest of any when
        // none is within limits: it may enter them), unless q0 solves it.
        let within = all.best(true);
        if let Some(start) = within.or_else(|| all.best(false)) {
            if start.cost > REFINED {
                self.refine(pose, q0, f0, start, &mut all);
            }
        }
        if within.is_none() {
            // None within limits at q0's own free value: look around it.
            for off in SEED_OFFSETS {
                self.add_at(pose, f0 + off, q0, None, &mut all);
            }
        }
        let items = all.items.as_mut_slice();
        items.sort_by(|a, b| within_then_nearest((a.within, a.cost), (b.within, b.cost)));
        for c in items.iter().take(MAX_SEEDS) {
            let mut s = [0.0; MAX_DOF];
            s[..7].copy_from_slice(&c.q);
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
        check_samples(samples)?;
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
        follows_to(&self.0.model, start, end, resolution, |goal| {
            self.follow(start, goal, Some(self.0.free_of(end)), resolution.sub_poses)
        })
    }
}

impl SevenRClosedForm {
    /// `q0`'s free value plus `offset` \[rad\]: the swivel wrapped into
    /// `(-pi, pi]`, `q7` held in its domain.
    fn free_at(&self, q0: &[f64], offset: f64) -> f64 {
        let f = self.0.free_of(q0) + offset;
        if self.0.family() == Family7::Srs {
            wrap_angle(f)
        } else {
            let (lo, hi) = self.0.free_domain();
            f.clamp(lo, hi)
        }
    }

    /// Adds the solutions at free value `free` (of branch `only`, or all),
    /// fitted into the limits nearest `q0`, to `all`.
    fn add_at(
        &self,
        pose: &Transform,
        free: f64,
        q0: &[f64],
        only: Option<Branch>,
        all: &mut Seeds7,
    ) {
        let (raw, within) = self.0.fitted_only(pose, free, q0, only);
        for (r, w) in raw.items.as_slice().iter().zip(within) {
            all.push(Seed7 {
                within: w,
                cost: seed_cost(&r.q, q0),
                q: r.q,
                branch: r.branch,
            });
        }
    }

    /// Refines the free value of `start`'s branch towards the solution
    /// nearest `q0` (weighted distance, whatever the limits): two
    /// parabolic steps from `f0` (samples at `-+ 0.05`, then `-+ 0.01`
    /// around the first vertex, a tenth of that where the branch ends
    /// within the step; each vertex at most [`REFINE_STEP`] away), adding
    /// every within-limits solution met to `all`.
    fn refine(&self, pose: &Transform, q0: &[f64], f0: f64, start: Seed7, all: &mut Seeds7) {
        let (lo, hi) = self.0.free_domain();
        let periodic = self.0.family() == Family7::Srs;
        let mut at = |f: f64| -> Option<f64> {
            let f = if periodic { f } else { f.clamp(lo, hi) };
            let (raw, within) = self.0.fitted_only(pose, f, q0, Some(start.branch));
            let items = raw.items.as_slice();
            let k = items.iter().position(|r| r.branch == start.branch)?;
            let cost = seed_cost(&items[k].q, q0);
            if within[k] {
                all.push(Seed7 {
                    within: true,
                    cost,
                    q: items[k].q,
                    branch: start.branch,
                });
            }
            Some(cost)
        };
        let (mut centre, mut d0) = (f0, start.cost);
        for mut h in [0.05, 0.01] {
            // A branch that ends within h of the centre: a shorter step.
            let mut sides = (at(centre - h), at(centre + h));
            if sides.0.is_none() || sides.1.is_none() {
                h *= 0.1;
                sides = (at(centre - h), at(centre + h));
            }
            let (Some(dm), Some(dp)) = sides else {
                return;
            };
            let curve = dm + dp - 2.0 * d0;
            if curve.is_nan() || curve <= 0.0 {
                return;
            }
            centre += (h * (dm - dp) / (2.0 * curve)).clamp(-REFINE_STEP, REFINE_STEP);
            match at(centre) {
                Some(d) => d0 = d,
                None => return,
            }
        }
    }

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
        let f0 = self.0.free_of(start);
        let mut df = free_end.map_or(0.0, |f| f - f0);
        if self.0.family() == Family7::Srs {
            df = wrap_angle(df);
        }
        follow_nearest(
            &self.0.model,
            start,
            end,
            sub_poses,
            SEVEN_R_STEP,
            |pose, prev, t| {
                let mut out = Few::<[f64; 7], 16>::default();
                for f in [f0 + t * df, self.0.free_of(prev)] {
                    let (raw, within) = self.0.fitted(pose, f, prev);
                    push_within(&raw, &within, &mut out);
                }
                out
            },
        )
    }
}

/// The 7R families' [`ClosedForm`] for `model` (`None` when it is in no family).
pub fn seven_r_closed_form(model: &Model) -> Option<Arc<dyn ClosedForm>> {
    SevenRClosedForm::recognise(model)
}
