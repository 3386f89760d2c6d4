//! Building blocks the families' [`ClosedForm`](super::ClosedForm)
//! implementations share: the checked inputs of a continuity check, the
//! nearest-solution follower along a segment of poses and its end test, and
//! the orders of seeds and of within-limits solutions. Re-exported by the
//! parent module.

use std::cmp::Ordering;

use super::{check_resolution, check_start_within, Continuity, Resolution, SeedSet, MAX_SEEDS};
use crate::analytic::raw::RawSet;
use crate::analytic::solution::{check_goal, max_change};
use crate::analytic::subproblems::Few;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};

/// The checked inputs of a family's [`ClosedForm::continuity`]: the end
/// pose (world frame) when the follow should run; `None` (no statement) for
/// a goal that is not a pose or a `start` outside `model`'s limits; an error
/// for a non-rigid pose, a `start` of the wrong length or non-finite, or a
/// resolution out of range.
pub(crate) fn continuity_end<'g>(
    model: &Model,
    start: &[f64],
    goal: &'g Goal,
    resolution: Resolution,
) -> Result<Option<&'g Transform>> {
    let Goal::Pose(end) = goal else {
        return Ok(None);
    };
    check_goal(end)?;
    model.check_q(start)?;
    check_resolution(resolution)?;
    if !model.respects_limits(start) {
        return Ok(None);
    }
    Ok(Some(end))
}

/// The pose of a pose goal with finite entries (world frame), `None` for
/// any other goal.
pub(crate) fn finite_pose(goal: &Goal) -> Option<&Transform> {
    match goal {
        Goal::Pose(p) if check_goal(p).is_ok() => Some(p),
        _ => None,
    }
}

/// Appends to `out` the joint values of the solutions in `raw` that are
/// within limits (`within[k]` for the `k`-th): the candidates of
/// [`follow_nearest`] from a family's fitted raw solutions.
pub(crate) fn push_within<const N: usize, const K: usize>(
    raw: &RawSet<N>,
    within: &[bool],
    out: &mut Few<[f64; N], K>,
) where
    [f64; N]: Default,
{
    for (r, &w) in raw.items.as_slice().iter().zip(within) {
        if w {
            out.push(r.q);
        }
    }
}

/// The continuity check of a family that follows one solution along a
/// segment (the 6R and 7R families): from `start` (`dof` values), at each of
/// `sub_poses` poses from `start`'s pose to `end` (translation linear,
/// rotation by slerp, world frame), the configuration nearest the previous
/// one (largest joint change, at most `step` rad) among the within-limits
/// solutions `within(pose, previous, t)` gives for it (`t` the fraction of
/// the segment; each entry `dof` values). [`Continuity::Vanishes`] at the
/// first pose with none: a statement about this follower only.
pub(crate) fn follow_nearest<Q: AsRef<[f64]> + Copy + Default, const K: usize>(
    model: &Model,
    start: &[f64],
    end: &Transform,
    sub_poses: usize,
    step: f64,
    mut within: impl FnMut(&Transform, &[f64], f64) -> Few<Q, K>,
) -> Continuity {
    let from = crate::kinematics::fk::tool_pose(model, start);
    let mut path = vec![start.to_vec()];
    for i in 1..=sub_poses {
        let t = i as f64 / sub_poses as f64;
        let prev = &path[i - 1];
        let next = within(&from.lerp_slerp(end, t), prev, t)
            .as_slice()
            .iter()
            .map(|q| (max_change(q.as_ref(), prev), *q))
            .filter(|(d, _)| *d <= step)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match next {
            Some((_, q)) => path.push(q.as_ref().to_vec()),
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

/// [`ClosedForm::continuous_between`] of a family whose continuity is a
/// follower (`follow`: the end pose to the answer of
/// [`follow_nearest`]): the inputs checked, `false` for `end` outside the
/// limits, else whether the path ends at `end` (within `1e-6` rad).
pub(crate) fn follows_to(
    model: &Model,
    start: &[f64],
    end: &[f64],
    resolution: Resolution,
    follow: impl FnOnce(&Transform) -> Continuity,
) -> Result<bool> {
    model.check_q(start)?;
    model.check_q(end)?;
    check_resolution(resolution)?;
    check_start_within(model, start)?;
    if !model.respects_limits(end) {
        return Ok(false);
    }
    Ok(
        match follow(&crate::kinematics::fk::tool_pose(model, end)) {
            Continuity::Path(p) => p.last().is_some_and(|q| max_change(q, end) <= 1e-6),
            Continuity::Vanishes { .. } => false,
        },
    )
}

/// Fills `out` with the `(q, within)` items of `solutions` that are within
/// limits, nearest `q0` first (squared joint distance): the answer of
/// [`ClosedForm::within_limits_at`] for a family's raw solutions.
pub(crate) fn within_nearest_first<const N: usize>(
    items: impl Iterator<Item = ([f64; N], bool)>,
    q0: &[f64],
    out: &mut SeedSet,
) {
    out.clear();
    let mut keyed = Few::<(f64, [f64; MAX_DOF]), MAX_SEEDS>::default();
    for (q, within) in items {
        if within {
            let d: f64 = q.iter().zip(q0).map(|(a, b)| (a - b) * (a - b)).sum();
            let mut s = [0.0; MAX_DOF];
            s[..N].copy_from_slice(&q);
            keyed.push((d, s));
        }
    }
    keyed
        .as_mut_slice()
        .sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (_, q) in keyed.as_slice() {
        out.push(*q);
    }
}

/// The order of [`ClosedForm::seeds`] on `(within limits, largest joint
/// change from q0)` keys: within limits first, then nearest first.
pub(crate) fn within_then_nearest(a: (bool, f64), b: (bool, f64)) -> Ordering {
    b.0.cmp(&a.0).then(a.1.total_cmp(&b.1))
}
