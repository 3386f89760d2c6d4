//! What an analytic family knows, told to generic code: the [`ClosedForm`]
//! trait. `solve` (the seeds and the unreachability proof of `auto`, the
//! switch decisions of trajectories), path mode (candidate sets and
//! verified edges) and the controller reach a closed form only through this
//! trait, obtained once per model by [`closed_form_for`](super::closed_form_for); they never name a
//! robot. To add a family, implement the trait in the family's own file and
//! add its recogniser to `analytic/families.rs` (see ARCHITECTURE.md).
//!
//! Conventions (as everywhere in the crate): configurations are the model's
//! variables `q` (`dof` values, rad or m); goals are [`Goal`]s in the world
//! frame (the frame the base transform is given in), lengths in metres,
//! angles in radians. A family answers only the goals it
//! [`solves`](ClosedForm::solves) (the WAM: full 6-D poses, [`Goal::Pose`])
//! and is neutral on the others (no seeds, no candidates, no proof, no
//! check), so callers need not test the goal's kind themselves.
//!
//! ```
//! use smoothik::analytic::{closed_form_for, Continuity, Resolution, CANDIDATE_SAMPLES};
//! use smoothik::kinematics::{fk::tool_pose, Goal};
//! use smoothik::model::robots;
//!
//! let wam = robots::wam();
//! let family = closed_form_for(&wam).expect("the WAM has a closed form");
//! assert_eq!(family.family(), "wam");
//! let q = [0.1, 0.5, 0.2, 1.8, 0.1, 0.4, 0.0];
//! let goal = Goal::Pose(tool_pose(&wam, &q));
//!
//! // Path mode: the candidate set of a pose, every entry within limits.
//! let mut set = Vec::new();
//! family.candidates(&goal, &q, CANDIDATE_SAMPLES, &mut set).unwrap();
//! assert!(!set.is_empty() && set.iter().all(|s| s.within_limits));
//!
//! // A verified edge: is there a continuous path within limits from `q` to
//! // the (nearby) pose of the goal? Coarse resolution for the example.
//! let mut next = tool_pose(&wam, &q);
//! next.translation.vector.z += 0.01;
//! let coarse = Resolution { sub_poses: 4, samples: 72 };
//! let check = family.continuity(&q, &Goal::Pose(next), coarse).unwrap();
//! assert!(matches!(check, Some(Continuity::Path(_))));
//!
//! // The Panda's family is recognised from its axes; a planar arm has none
//! // here (generic code falls back to numerics).
//! assert_eq!(closed_form_for(&robots::panda()).unwrap().family(), "panda");
//! assert!(closed_form_for(&robots::planar3r()).is_none());
//! ```

use std::fmt::Debug;

use super::solution::Solution;
use super::subproblems::Few;
use crate::error::{Error, Result};
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};

mod blocks;
pub(crate) use blocks::{
    continuity_end, finite_pose, follow_nearest, follows_to, push_within, within_nearest_first,
    within_then_nearest,
};

/// Most seeds a family gives for one goal (a general 6R arm has 16 solutions).
pub const MAX_SEEDS: usize = 16;

/// Seeds of one goal, allocation-free: each entry holds the `dof` values of
/// one configuration (rad or m) followed by zeros up to [`MAX_DOF`].
pub type SeedSet = Few<[f64; MAX_DOF], MAX_SEEDS>;

/// A resolution of path mode's candidate sets that suits most uses: 72
/// samples per turn of each redundant parameter (5 degrees of the WAM's
/// swivel angle).
pub const CANDIDATE_SAMPLES: usize = 72;

/// The resolution of a continuity check along a segment of poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// Steps the segment is cut into (`[1, 10000]`).
    pub sub_poses: usize,
    /// Samples per turn of each redundant parameter at every sub-pose (the
    /// WAM: swivel angles, `[4, 100000]`).
    pub samples: usize,
}

/// [`Error::ParameterOutOfRange`] for `sub_poses` outside `[1, 10000]`.
pub(crate) fn check_resolution(r: Resolution) -> Result<()> {
    if (1..=10_000).contains(&r.sub_poses) {
        return Ok(());
    }
    Err(Error::ParameterOutOfRange {
        name: "sub_poses".into(),
        value: r.sub_poses as f64,
        reason: "must be in [1, 10000]".into(),
    })
}

/// [`Error::ParameterOutOfRange`] unless `samples` (of a free parameter,
/// per turn or over its domain) lies in `[4, 100000]`: the range of every
/// family's sampled answers (candidates, self-motions, bands).
pub(crate) fn check_samples(samples: usize) -> Result<()> {
    if (4..=100_000).contains(&samples) {
        return Ok(());
    }
    Err(Error::ParameterOutOfRange {
        name: "samples".into(),
        value: samples as f64,
        reason: "use between 4 and 100000 samples of the free parameter".into(),
    })
}

/// [`Error::ParameterOutOfRange`] when `start` lies outside `model`'s
/// limits ([`LIMIT_TOLERANCE`](crate::model::LIMIT_TOLERANCE)): the
/// precondition of [`ClosedForm::continuous_between`].
pub(crate) fn check_start_within(model: &Model, start: &[f64]) -> Result<()> {
    if model.respects_limits(start) {
        return Ok(());
    }
    Err(Error::ParameterOutOfRange {
        name: "start".into(),
        value: f64::NAN,
        reason: "start must lie within the joint limits".into(),
    })
}

/// The answer of a continuity check ([`ClosedForm::continuity`]) along the
/// segment of poses from the pose of a start configuration to a goal pose
/// (translation interpolated linearly, rotation by slerp, world frame, cut
/// into [`Resolution::sub_poses`] steps).
#[derive(Debug, Clone, PartialEq)]
pub enum Continuity {
    /// A continuous path within limits: `q[i]` (`dof` values, rad or m)
    /// reaches sub-pose `i` exactly, `q[0]` the start pose and the last the
    /// end pose; the last is the configuration with the smallest largest
    /// joint change from the start among those of the end pose that the
    /// family's search reached first (the WAM: those joined along the
    /// swivel to the first one reached). Between consecutive entries the
    /// path may also move along the self-motion of a sub-pose.
    Path(Vec<Vec<f64>>),
    /// The within-limits solutions joined to the start do not reach sub-pose
    /// `vanished` (`1..=sub_poses`), at the fraction `fraction` of the
    /// segment: no continuous path at this resolution.
    Vanishes {
        /// The first sub-pose that no joined node reaches.
        vanished: usize,
        /// `vanished / sub_poses`.
        fraction: f64,
    },
}

impl Continuity {
    /// Whether a continuous path was found.
    pub fn is_path(&self) -> bool {
        matches!(self, Continuity::Path(_))
    }
}

/// A stop hook: asked now and then during a long check (the WAM's
/// continuity graph); once it answers true the check ends with
/// [`crate::Error::Cancelled`]. Callers wire it to their cancellation and
/// budgets.
pub type Stop<'a> = &'a dyn Fn() -> bool;

/// The hook that never stops.
pub const NEVER: Stop<'static> = &|| false;

/// What an analytic (closed-form) family knows about a model it recognised,
/// for generic code. Object-safe, `Send + Sync`: one `Arc<dyn ClosedForm>`
/// per model ([`closed_form_for`](super::closed_form_for)) is shared by every thread. Every method
/// is deterministic: the same inputs give bit-identical answers.
///
/// The family holds its own copy of the model ([`ClosedForm::model`]);
/// configurations passed in and returned are that model's variables.
pub trait ClosedForm: Send + Sync + Debug {
    /// The family's name, e.g. `"wam"` (for messages and tests only:
    /// generic code must not branch on it).
    fn family(&self) -> &'static str;

    /// The model recognised (a clone: same [`Model::identity`]).
    fn model(&self) -> &Model;

    /// Whether the closed form solves goals of this kind (the WAM: full-pose
    /// goals). On other goals every method below is neutral: no seeds, no
    /// candidates, no proof (`false`), no check (`None`).
    fn solves(&self, goal: &Goal) -> bool;

    /// Seeds for `auto`'s restarts: exact solutions of `goal` near `q0`
    /// (`dof` values), best first, into `out` (cleared first). A family
    /// with finitely many solutions gives all of them; a redundant one
    /// (the WAM) the solutions of one slice through `q0` (the WAM: `theta1`
    /// fixed at `q0[0]`, up to eight, ranked within limits first, then by
    /// the weighted distance to `q0`). Entries may lie outside the limits.
    /// Allocation-free.
    fn seeds(&self, goal: &Goal, q0: &[f64], out: &mut SeedSet);

    /// The exact answer nearest `q0` (`dof` values), into `out` (`dof`
    /// values), for a family whose solutions of a pose are finitely many and
    /// all known (the 6R families): of every FK-confirmed solution, revolute
    /// values moved by whole turns into the limits nearest `q0`, the one
    /// within limits with the smallest squared joint distance
    /// `sum (q_i - q0_i)^2` to `q0`. `false` (and `out` unspecified) when
    /// the family cannot say: a goal it does not
    /// [`solve`](ClosedForm::solves), a singular pose (a continuum of
    /// solutions: a nearer one may exist), no solution within limits, or a
    /// family with a free parameter (the default). Allocation-free. `auto`
    /// answers with it before any numeric step.
    fn nearest_exact(&self, _goal: &Goal, _q0: &[f64], _out: &mut [f64]) -> bool {
        false
    }

    /// Whether [`nearest_over_free`](ClosedForm::nearest_over_free) answers:
    /// a family with one free parameter solved in closed form at each of its
    /// values (the 7R S-R-S and Panda families). `false` by default.
    fn answers_over_free(&self) -> bool {
        false
    }

    /// For a family with one free parameter (the swivel angle, the Panda's
    /// `q7`): the solutions of `pose` at `q0`'s own free value plus each of
    /// `offsets` \[rad\] in turn (a periodic parameter wrapped, a joint held
    /// in its limits), revolute values turned into the limits nearest `q0`
    /// (`dof` values), until one value has a solution within limits. Written
    /// into `out` (`dof` values): the one within limits nearest `q0` (squared
    /// joint distance) at that value, else the nearest of the first value
    /// with any solution. `Some(within limits)`, or `None` when no value
    /// has a solution or the family has no free parameter (the default).
    /// Allocation-free; `auto` answers far starts with it.
    fn nearest_over_free(
        &self,
        _pose: &Transform,
        _q0: &[f64],
        _offsets: &[f64],
        _out: &mut [f64],
    ) -> Option<bool> {
        None
    }

    /// For a family with a free parameter solved in closed form at each of
    /// its values (the WAM: the swivel angle): the analytic projection of
    /// `seed` (`dof` values, near the self-motion of `goal`) onto that
    /// self-motion, an exact solution of `goal` near `seed`: from `seed`'s
    /// own free value and branch, the free value moved a few steps towards
    /// the least joint distance to `seed` (what a minimal-norm local solve
    /// from `seed` reaches) until within `enough` (largest joint change
    /// \[rad or m\]; 0: as near as the steps get), revolute values turned
    /// into the limits nearest `seed`, into `out` (`dof` values). `true` when it lies within limits;
    /// `false` (and `out` unspecified) when the family cannot say (the
    /// default, a goal it does not [`solve`](ClosedForm::solves), no
    /// solution) or it lies outside. Not confirmed by FK: callers judge it
    /// as they judge a local solve (path mode's verifier and trajectory
    /// tracking ask it before a numeric local solve, issue 25 item 5).
    /// Allocation-free.
    fn project_exact(&self, _goal: &Goal, _seed: &[f64], _enough: f64, _out: &mut [f64]) -> bool {
        false
    }

    /// For a family with one free parameter: the span `(below, above)`
    /// \[rad\] of the offsets from `q0`'s own free value (`dof` values)
    /// that reach every distinct free value (as
    /// [`within_limits_at`](ClosedForm::within_limits_at) applies them):
    /// the domain's ends less `q0`'s value for a bounded parameter (the
    /// Panda's `q7`), `(-pi, pi)` for a periodic one (the swivel). `None`
    /// for a family without one (the default). `auto`'s collision sweep
    /// covers it.
    fn free_offset_span(&self, _q0: &[f64]) -> Option<(f64, f64)> {
        None
    }

    /// The within-limits solutions of `pose` (world frame) for a caller
    /// that filters them (`auto` with collision checks): each FK-confirmed,
    /// revolute values turned by whole turns into the limits nearest `q0`
    /// (`dof` values), nearest `q0` first (squared joint distance), into
    /// `out` (cleared first; `dof` values each, zeros after). A family
    /// whose solutions are finitely many and all known (the 6R families)
    /// gives every one (`offset` is ignored); a family with one free
    /// parameter (the 7R families, the WAM through its `q7` form) those at
    /// `q0`'s own free value plus `offset` \[rad\] (the swivel wrapped, `q7`
    /// held in its domain, as [`nearest_over_free`](ClosedForm::nearest_over_free)).
    ///
    /// `Some(complete)`: `complete` when `out` holds every within-limits
    /// solution of the pose (a non-singular 6R pose), so that no other
    /// configuration reaches it; `None` when the family cannot list them
    /// (the default) or the goal is not one it solves. Allocation-free.
    fn within_limits_at(
        &self,
        _pose: &Transform,
        _q0: &[f64],
        _offset: f64,
        _out: &mut SeedSet,
    ) -> Option<bool> {
        None
    }

    /// A cheap proof that `goal` is out of reach whatever the configuration
    /// (the WAM, the 7R families: the wrist point lies beyond the reach of
    /// the elbow; the 6R families: the closed form, which finds every
    /// solution of a non-singular pose, finds none); `false` when it does
    /// not prove it. A proof, not a search: `true` only when no
    /// configuration reaches the goal, so that `auto` may say
    /// `unreachable` and stop.
    fn out_of_reach(&self, goal: &Goal) -> bool;

    /// The full proof that `goal` is out of reach within the joint limits;
    /// `false` when it does not prove it. Sound as
    /// [`ClosedForm::out_of_reach`] is: the 6R families add "every solution
    /// of a non-singular pose lies outside the limits"; a family whose
    /// solutions form a continuum (the WAM, the 7R families) proves no more
    /// than [`ClosedForm::out_of_reach`] (a sampled search over the free
    /// parameter can step over a narrow band of solutions). Ask once a
    /// numeric search has failed.
    fn proves_unreachable(&self, goal: &Goal, q0: &[f64]) -> bool;

    /// The candidate set of `goal` for path mode, into `out` (cleared
    /// first): within-limits exact solutions that cover the solution set at
    /// `samples` samples per turn of each redundant parameter (the WAM: the
    /// self-motion at swivel angles `2 pi k / samples`, `k = 0..samples`,
    /// every branch; each [`Solution`] carries its `swivel` and `branch`,
    /// in order of `k`, then elbow, shoulder, wrist). Revolute joints with a
    /// range over a full turn are fitted nearest `q_hint` (`dof` values),
    /// and `cost` is the weighted distance to it. Empty when unreachable or
    /// not [`solved`](ClosedForm::solves).
    ///
    /// Errors: [`crate::Error::WrongLength`] / [`crate::Error::NonFinite`]
    /// for `q_hint` or the goal, [`crate::Error::ParameterOutOfRange`] for
    /// `samples` outside the family's range (the WAM: `[4, 100000]`).
    fn candidates(
        &self,
        goal: &Goal,
        q_hint: &[f64],
        samples: usize,
        out: &mut Vec<Solution>,
    ) -> Result<()>;

    /// The resolution of the family's continuity checks used by generic code
    /// (the WAM: 100 sub-poses, 1440 swivel samples per turn).
    fn default_resolution(&self) -> Resolution;

    /// Whether the segment of poses from the pose of `start` (`dof` values)
    /// to `goal` can be followed continuously within the joint limits: the
    /// path, or where the solutions joined to `start` vanish (both
    /// statements about the sampled solution sets at `resolution`). `None`
    /// when the check does not apply: a goal not
    /// [`solved`](ClosedForm::solves), or `start` outside the limits.
    ///
    /// Errors: [`crate::Error::WrongLength`] / [`crate::Error::NonFinite`]
    /// for `start` or the goal, [`crate::Error::ParameterOutOfRange`] for a
    /// resolution out of range.
    fn continuity(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Continuity>>;

    /// Whether configuration `end` is joined to `start` (both `dof` values,
    /// `start` within limits) by a continuous path within limits as the pose
    /// moves from that of `start` to that of `end`, on the sampled graph of
    /// [`ClosedForm::continuity`] at `resolution`; `false` also when `end`
    /// is outside the limits. Path mode's edge check.
    ///
    /// Errors: as [`ClosedForm::continuity`], and
    /// [`crate::Error::ParameterOutOfRange`] for `start` outside the limits.
    fn continuous_between(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
    ) -> Result<bool>;

    /// [`ClosedForm::continuity`], asking `stop` during a long check (see
    /// [`Stop`]). The default asks nothing: a family whose check is short
    /// (a follow of one solution) runs [`ClosedForm::continuity`].
    ///
    /// Errors: as [`ClosedForm::continuity`], and [`crate::Error::Cancelled`].
    fn continuity_until(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
        _stop: Stop<'_>,
    ) -> Result<Option<Continuity>> {
        self.continuity(start, goal, resolution)
    }

    /// [`ClosedForm::continuous_between`], asking `stop` as
    /// [`ClosedForm::continuity_until`] does.
    fn continuous_between_until(
        &self,
        start: &[f64],
        end: &[f64],
        resolution: Resolution,
        _stop: Stop<'_>,
    ) -> Result<bool> {
        self.continuous_between(start, end, resolution)
    }

    /// [`ClosedForm::reached_pieces`], asking `stop` as
    /// [`ClosedForm::continuity_until`] does.
    fn reached_pieces_until(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
        _stop: Stop<'_>,
    ) -> Result<Option<Vec<Vec<f64>>>> {
        self.reached_pieces(start, goal, resolution)
    }

    /// As [`ClosedForm::continuity`], but every piece of `goal`'s
    /// within-limits solution set that the solutions joined to `start`
    /// reach: one configuration (`dof` values) per connected piece of the
    /// sampled solution set of the end pose (empty when they vanish), so
    /// that a band that splits along the segment is followed on every
    /// side. `None` as for [`ClosedForm::continuity`]. The default gives
    /// the end of [`ClosedForm::continuity`]'s path alone (a family whose
    /// check does not tell pieces apart).
    ///
    /// Errors: as [`ClosedForm::continuity`].
    fn reached_pieces(
        &self,
        start: &[f64],
        goal: &Goal,
        resolution: Resolution,
    ) -> Result<Option<Vec<Vec<f64>>>> {
        Ok(self.continuity(start, goal, resolution)?.map(|c| match c {
            Continuity::Path(mut p) => p.pop().into_iter().collect(),
            Continuity::Vanishes { .. } => Vec::new(),
        }))
    }

    /// One within-limits solution of `goal` per connected piece of its
    /// sampled solution set at `samples` samples per turn of each redundant
    /// parameter (the WAM: pieces of the self-motion joined along the
    /// swivel angle, as in [`ClosedForm::continuity`]'s graph), fitted near
    /// `q_hint`. The default gives every [`ClosedForm::candidates`] entry.
    ///
    /// Errors: as [`ClosedForm::candidates`].
    fn solution_pieces(
        &self,
        goal: &Goal,
        q_hint: &[f64],
        samples: usize,
    ) -> Result<Vec<Vec<f64>>> {
        let mut out = Vec::new();
        self.candidates(goal, q_hint, samples, &mut out)?;
        Ok(out.into_iter().map(|s| s.q).collect())
    }
}
