//! Verified edges: whether a joint motion between two configurations follows
//! the Cartesian segment between their goals ([`Tracker`]; tracking a
//! configuration along a segment is in [`super::tracking`], holding a pose
//! along its self-motion in [`super::hold`], the chord bound in
//! [`super::chord`]).
//!
//! A sub-step from `qa` (goal at fraction `ta` of the segment) to `qb` (at
//! `tb`), both solutions within limits, is verified when
//!
//! 1. its largest joint change is at most [`super::PathOptions::max_step`];
//! 2. the deviation of its joint interpolation `q(s) = qa + s (qb - qa)`
//!    from the Cartesian segment (translation linear, rotation by slerp) is
//!    within the precision *everywhere* on `[0, 1]`, not only where it is
//!    sampled: the deviation is measured at `s = 1/2` and bounded between
//!    the samples by the second derivative of the forward kinematics along
//!    a joint line (`|d^2 p / ds^2| <= sum_ij |dq_i| |dq_j| L_max(i,j)`,
//!    `L_j` a bound on the distance from axis `j` to the tool point,
//!    [`lever_bounds`]; see [`super::chord`]); the Cartesian
//!    segment itself has none, so the deviation anywhere is at most the
//!    largest sampled one plus `M / 32` (linear interpolation of a C^2
//!    function between samples `1/2` apart); where that margin is too
//!    loose, the deviation is also sampled at the chord's quarters, and the
//!    margin is `M / 128` ([`super::chord::interpolation_margin`],
//!    [`super::chord::CHORD_INTERVALS`]);
//! 3. the same branch: the midpoint goal, solved by a local solve seeded
//!    at the joint midpoint, converges within limits within
//!    [`BRANCH_DEVIATION`] (largest joint change) of it, so that a
//!    solution curve follows the chord in joint space, not only in
//!    Cartesian space (near a singularity a small Cartesian deviation can
//!    hide a large joint one). On a model with a closed form over a free
//!    parameter (the WAM) the family's analytic projection of the joint
//!    midpoint onto the self-motion (the exact solution on the midpoint's
//!    branch nearest it, by a minimisation over the swivel angle,
//!    [`crate::analytic::ClosedForm::project_exact`]) is asked first and
//!    stands for the local solve when independent FK confirms it within
//!    the tolerances and the limits and it lies within [`BRANCH_DEVIATION`]
//!    of the midpoint: the same statement, a solution within limits that
//!    close, for a few microseconds instead of a numeric solve (issue 25
//!    item 5); otherwise the numeric solve decides, as without a closed
//!    form, so no sub-step fails that the numeric check would pass.
//!
//! Otherwise the solved midpoint is inserted (adaptive midpoint insertion,
//! up to [`super::PathOptions::max_depth`] halvings) and both halves are
//! verified in turn; a midpoint farther from either end than the ends are
//! from each other is a branch change and fails the edge. Both ends and
//! every inserted point are solutions within limits, and the joint box is
//! convex, so every sub-step's joint interpolation stays within limits.
//!
//! Resolution, honestly: items 1 and 2 hold for the whole sub-step by the
//! bound; item 3 is checked at the midpoint of each sub-step, where the
//! distance of a smooth solution curve from its chord peaks.
//!
//! In a scene ([`Tracker::with_collision`], [`super::collision`]) a
//! sub-step is verified only when, also, its joint interpolation is
//! certified collision-free; where it is not, the solved midpoint is
//! inserted as for a deviation, unless it collides itself (the edge is
//! refuted: [`BreakReason::Collision`]).

use std::sync::Arc;

pub use super::chord::lever_bounds;
use super::chord::{interpolation_margin, ChordBounds, CHORD_INTERVALS};
use super::collision::PathCollision;
use super::interpolate::goal_between;
use super::result::BreakReason;
use super::PathOptions;
use crate::analytic::{closed_form_for, ClosedForm};
use crate::collision::CertificateWorkspace;
use crate::error::Result;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::methods::ParamValue;
use crate::model::Model;
use crate::solve::trajectory::{exact_projection, TRAJECTORY_CENTRING};
use crate::solve::{Options, Solver, SolverWorkspace, LIMIT_TOLERANCE};

/// Points inserted along an edge: `(t, q)`, `t` the fraction of the segment.
pub type Inserted = Vec<(f64, Vec<f64>)>;

/// Midpoint halvings allowed when verifying a pair of existing candidates.
pub const PAIR_DEPTH: usize = 3;

/// Largest joint change [rad or m] between a sub-step's joint midpoint and
/// the solution its local solve converges to, for the sub-step to count as
/// one branch (item 3 of the module).
pub const BRANCH_DEVIATION: f64 = 0.02;

/// A verified edge: its inserted points and its joint cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// Inserted points, in order along the segment.
    pub inserted: Inserted,
    /// Sum (or, with [`super::CostKind::LargestStep`], maximum) of the
    /// weighted sub-step lengths.
    pub cost: f64,
}

impl Edge {
    /// The same motion run backward.
    pub fn reversed(self) -> Edge {
        Edge {
            inserted: self
                .inserted
                .into_iter()
                .rev()
                .map(|(t, q)| (1.0 - t, q))
                .collect(),
            cost: self.cost,
        }
    }
}

/// Verifies and tracks edges for one model and one set of options.
pub struct Tracker<'a> {
    model: &'a Model,
    local: Solver,
    /// The solver of the midpoint checks: `local` without centring, so that
    /// it moves a seed near the solution set onto it by the shortest way
    /// rather than along the self-motion (`None`: `local`).
    project: Option<Solver>,
    options: &'a Options,
    pub(super) path: &'a PathOptions,
    /// Boxed: the tracker is moved by value while it is built.
    ws: Box<SolverWorkspace>,
    mid: Vec<f64>,
    /// The chord bound's levers and scratch.
    chord: ChordBounds,
    /// A configuration sampled along the current chord (scratch).
    sample: Vec<f64>,
    /// Local solves made, numeric or analytic.
    pub solves: usize,
    /// The model's closed form, whose analytic projection
    /// ([`ClosedForm::project_exact`]) is tried before each local
    /// solve (`None`: numeric solves only).
    family: Option<Arc<dyn ClosedForm>>,
    /// Scratch of the analytic projection.
    exact: Vec<f64>,
    /// The scene's checks, with their workspace (`None`: no collision checking).
    collision: Option<(&'a PathCollision, CertificateWorkspace)>,
}

impl<'a> Tracker<'a> {
    /// The tracker path mode uses: `auto` with the caller's parameters
    /// (`options.params`), one local solve of [`super::TRACK_ITERATIONS`]
    /// iterations, and `centring` [`TRAJECTORY_CENTRING`] unless set; its
    /// midpoint checks with `centring` 0; on a model with a closed form over
    /// a free parameter (the WAM), the analytic projection first
    /// ([`Self::with_family`]).
    pub fn for_path(model: &'a Model, options: &'a Options, path: &'a PathOptions) -> Result<Self> {
        let local = |centring: Option<f64>| {
            let mut params = options.params.clone();
            if let Some(c) = centring {
                params.retain(|(k, _)| k != "centring");
                params.push(("centring".into(), ParamValue::Number(c)));
            } else if !params.iter().any(|(k, _)| k == "centring") {
                params.push(("centring".into(), ParamValue::Number(TRAJECTORY_CENTRING)));
            }
            params.push(("max_restarts".into(), ParamValue::Number(0.0)));
            params.push((
                "local_iter".into(),
                ParamValue::Number(super::TRACK_ITERATIONS),
            ));
            Solver::with_params("auto", &params)
        };
        let mut t = Tracker::new(model, local(None)?, options, path);
        t.project = Some(local(Some(0.0))?);
        Ok(t.with_family(closed_form_for(model)))
    }

    /// A tracker with `local`, a solver that makes one local solve from its seed.
    pub fn new(
        model: &'a Model,
        local: Solver,
        options: &'a Options,
        path: &'a PathOptions,
    ) -> Self {
        Tracker {
            model,
            local,
            project: None,
            options,
            path,
            ws: Box::new(SolverWorkspace::new(model)),
            mid: vec![0.0; model.dof()],
            chord: ChordBounds::new(model),
            sample: vec![0.0; model.dof()],
            solves: 0,
            family: None,
            exact: vec![0.0; model.dof()],
            collision: None,
        }
    }

    /// The same tracker, each local solve first tried as `family`'s
    /// analytic projection of its seed ([`ClosedForm::project_exact`],
    /// a few microseconds on the WAM where a numeric solve takes tens, issue
    /// 25 item 5), taken when FK confirms it within the tolerances and the
    /// limits and it lies near the seed: within [`BRANCH_DEVIATION`] for a
    /// midpoint check (the check's statement: a solution within limits that
    /// close to the joint midpoint), within `max_step` for a tracking step
    /// (verified afterwards as any other); otherwise the numeric solve runs
    /// and decides, as without a closed form (near the shoulder
    /// singularity, `q2 = 0`, the swivel angle is degenerate and the
    /// projection can miss a solution the numeric one finds: the thesis
    /// trajectory's doubly singular start).
    pub fn with_family(mut self, family: Option<Arc<dyn ClosedForm>>) -> Self {
        self.family = family;
        self
    }

    /// Its solver workspace, which path mode's reference chains solve in too.
    pub fn workspace(&mut self) -> &mut crate::solve::SolverWorkspace {
        &mut self.ws
    }

    /// The same tracker, every verified sub-step also certified
    /// collision-free by `collision` (`None`: no collision checking).
    pub fn with_collision(mut self, collision: Option<&'a PathCollision>) -> Self {
        self.collision = collision.map(|c| (c, c.workspace()));
        self
    }

    /// Whether the joint interpolation from `qa` to `qb` is certified
    /// collision-free (true without a scene).
    /// The certificate asks the solves' cancellation hook (path mode's
    /// budget and the caller's Ctrl-C) every few samples.
    fn chord_free(&mut self, qa: &[f64], qb: &[f64]) -> Result<bool> {
        let cancel = &self.options.cancel;
        match &mut self.collision {
            None => Ok(true),
            Some((c, ws)) => Ok(c.chord(ws, qa, qb, &|| cancel.requested())?.certified()),
        }
    }

    /// Whether `q` is collision-free (true without a scene).
    fn node_free(&mut self, q: &[f64]) -> bool {
        match &mut self.collision {
            None => true,
            Some((c, ws)) => c.free(ws, q),
        }
    }

    /// Verifies the motion from `qa` at goal `ga` to `qb` at goal `gb`
    /// (both solutions within limits) with at most `depth_budget` midpoint
    /// halvings (and `max_depth`); the edge or why it fails.
    pub fn verify(
        &mut self,
        qa: &[f64],
        qb: &[f64],
        ga: &Goal,
        gb: &Goal,
        depth_budget: usize,
    ) -> Result<std::result::Result<Edge, BreakReason>> {
        let mut inserted = Vec::new();
        let mut cost = 0.0;
        let seg = Segment { ga, gb };
        let depth = self.path.max_depth.saturating_sub(depth_budget);
        match self.verify_span(&seg, qa, 0.0, qb, 1.0, depth, &mut inserted, &mut cost)? {
            Ok(()) => Ok(Ok(Edge { inserted, cost })),
            Err(reason) => Ok(Err(reason)),
        }
    }

    /// Verifies the motion from `qa` at goal `ga` to `qb` at goal `gb`
    /// through known points `through` (`(t, q)` in order of `t` in
    /// `(0, 1)`, each a solution within limits of the goal at the fraction
    /// `t` of the segment, e.g. the WAM's analytic continuation): each
    /// sub-step between consecutive points verified as [`Self::verify`]
    /// verifies one (midpoints inserted, at most `depth_budget` halvings),
    /// the known points kept among the inserted ones. The edge or why it
    /// fails.
    pub fn verify_through(
        &mut self,
        qa: &[f64],
        through: &[(f64, Vec<f64>)],
        qb: &[f64],
        ga: &Goal,
        gb: &Goal,
        depth_budget: usize,
    ) -> Result<std::result::Result<Edge, BreakReason>> {
        let seg = Segment { ga, gb };
        let depth = self.path.max_depth.saturating_sub(depth_budget);
        let (mut inserted, mut cost) = (Vec::new(), 0.0);
        let (mut from, mut ta) = (qa, 0.0);
        for (tb, q) in through
            .iter()
            .map(|(t, q)| (*t, q.as_slice()))
            .chain([(1.0, qb)])
        {
            if let Err(r) =
                self.verify_span(&seg, from, ta, q, tb, depth, &mut inserted, &mut cost)?
            {
                return Ok(Err(r));
            }
            if tb < 1.0 {
                inserted.push((tb, q.to_vec()));
            }
            (from, ta) = (q, tb);
        }
        Ok(Ok(Edge { inserted, cost }))
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn verify_span(
        &mut self,
        seg: &Segment<'_>,
        qa: &[f64],
        ta: f64,
        qb: &[f64],
        tb: f64,
        depth: usize,
        inserted: &mut Inserted,
        cost: &mut f64,
    ) -> Result<std::result::Result<(), BreakReason>> {
        let span = largest_change(qa, qb);
        let tm = 0.5 * (ta + tb);
        for ((m, a), b) in self.mid.iter_mut().zip(qa).zip(qb) {
            *m = 0.5 * (a + b);
        }
        let goal = seg.at(tm);
        let mid_ok =
            span <= self.path.max_step && self.chord_within_precision(seg, (ta, tb), &goal, qa, qb);
        let seed = self.mid.clone();
        let qm = match self.solve_projection(&goal, &seed)? {
            Ok(q) => q,
            Err(reason) => return Ok(Err(reason)),
        };
        let mut why = BreakReason::Deviation;
        if mid_ok && largest_change(&qm, &seed) <= BRANCH_DEVIATION {
            if self.chord_free(qa, qb)? {
                let len = self.path.step_cost(qa, qb);
                *cost = self.path.combine(*cost, len);
                return Ok(Ok(()));
            }
            why = BreakReason::Collision;
        }
        if depth >= self.path.max_depth {
            return Ok(Err(why));
        }
        if largest_change(&qm, qa).max(largest_change(&qm, qb)) > span + 1e-9 {
            return Ok(Err(BreakReason::Deviation));
        }
        if !self.node_free(&qm) {
            return Ok(Err(BreakReason::Collision));
        }
        if let Err(r) = self.verify_span(seg, qa, ta, &qm, tm, depth + 1, inserted, cost)? {
            return Ok(Err(r));
        }
        inserted.push((tm, qm.clone()));
        self.verify_span(seg, &qm, tm, qb, tb, depth + 1, inserted, cost)
    }

    /// Whether the joint interpolation from `qa` (at fraction `ta` of
    /// `seg`) to `qb` (at `tb`; `goal` the segment's goal halfway) stays within the precision of the Cartesian
    /// segment everywhere (item 2 of the module): the largest deviation
    /// sampled along the chord, plus the ends' tolerances, plus the
    /// second-derivative bound over the sampling interval
    /// ([`interpolation_margin`]). Sampled at the joint midpoint (in
    /// `self.mid`) first; where that bound is too loose, at every
    /// `1 / n` of the chord too, `n` doubled up to [`CHORD_INTERVALS`] (a
    /// few forward kinematics, against the two sub-steps and their local
    /// solves of a halving).
    fn chord_within_precision(
        &mut self,
        seg: &Segment<'_>,
        (ta, tb): (f64, f64),
        goal: &Goal,
        qa: &[f64],
        qb: &[f64],
    ) -> bool {
        let (mut dp, mut dr) = goal_distance(goal, &tool_pose(self.model, &self.mid));
        let (mp, mr) = self.chord.second_derivatives(self.model, qa, qb);
        let (tp, tr) = (self.options.tol_position, self.options.tol_orientation);
        let (pp, pr) = (
            self.path.precision_position,
            self.path.precision_orientation,
        );
        let fits = |dp: f64, dr: f64, n: usize| {
            dp + interpolation_margin(mp, n) + tp <= pp
                && dr + interpolation_margin(mr, n) + tr <= pr
        };
        let mut n = 2;
        while !fits(dp, dr, n) {
            // Finer samples can only raise the sampled deviation: where the
            // finest margin fails with the samples so far, the chord fails.
            if n >= CHORD_INTERVALS || !fits(dp, dr, CHORD_INTERVALS) {
                return false;
            }
            n *= 2;
            for i in (1..n).step_by(2) {
                let s = i as f64 / n as f64;
                for ((x, a), b) in self.sample.iter_mut().zip(qa).zip(qb) {
                    *x = a + s * (b - a);
                }
                let g = seg.at(ta + s * (tb - ta));
                let (p, r) = goal_distance(&g, &tool_pose(self.model, &self.sample));
                (dp, dr) = (dp.max(p), dr.max(r));
            }
        }
        true
    }

    /// One solve of `goal` from `seed` by the projecting solver (see
    /// `project`): the configuration when converged within limits.
    pub(super) fn solve_projection(
        &mut self,
        goal: &Goal,
        seed: &[f64],
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        self.solve(true, goal, seed)
    }

    /// One local solve of `goal` from `seed`: the configuration when
    /// converged within limits.
    pub(super) fn solve_local(
        &mut self,
        goal: &Goal,
        seed: &[f64],
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        self.solve(false, goal, seed)
    }

    fn solve(
        &mut self,
        project: bool,
        goal: &Goal,
        seed: &[f64],
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        self.solves += 1;
        let within = if project {
            (BRANCH_DEVIATION, BRANCH_DEVIATION)
        } else {
            (self.path.max_step, self.path.max_step)
        };
        if let Some(f) = &self.family {
            let (model, options) = (self.model, self.options);
            if exact_projection(
                f.as_ref(),
                model,
                goal,
                seed,
                options,
                within,
                &mut self.exact,
            )? {
                return Ok(Ok(self.exact.clone()));
            }
        }
        let solver = match (&self.project, project) {
            (Some(p), true) => p,
            _ => &self.local,
        };
        let r = solver.solve_with(self.model, goal, seed, self.options, &mut self.ws)?;
        Ok(if !r.converged {
            Err(BreakReason::TrackingLost)
        } else if !self.model.within_limits(&r.q, LIMIT_TOLERANCE) {
            Err(BreakReason::JointLimit)
        } else {
            Ok(r.q)
        })
    }
}

/// The segment between two goals.
pub(super) struct Segment<'g> {
    pub(super) ga: &'g Goal,
    pub(super) gb: &'g Goal,
}

impl Segment<'_> {
    pub(super) fn at(&self, t: f64) -> Goal {
        if t >= 1.0 {
            *self.gb
        } else if t <= 0.0 {
            *self.ga
        } else {
            goal_between(self.ga, self.gb, t)
        }
    }
}

/// The largest absolute joint change between two configurations.
pub fn largest_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
