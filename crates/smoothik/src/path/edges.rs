//! Verified edges: whether a joint motion between two configurations follows
//! the Cartesian segment between their goals, and tracking a configuration
//! along a segment.
//!
//! A step from `qa` (goal at fraction `ta` of the segment) to `qb` (at `tb`)
//! is verified when its largest joint change is at most
//! [`super::PathOptions::max_step`] and the tool at the joint midpoint
//! `(qa + qb) / 2` lies within the precision of the segment's goal at
//! `(ta + tb) / 2`. Otherwise the midpoint goal is solved by a local solve
//! seeded at the joint midpoint and both halves are verified in turn
//! (adaptive midpoint insertion, up to [`super::PathOptions::max_depth`]
//! halvings); a midpoint farther from either end than the ends are from each
//! other is a branch change and fails the edge. Both ends and every inserted
//! point are solutions within limits, and the joint box is convex, so every
//! sub-step's joint interpolation stays within limits.
//!
//! Resolution, honestly: the deviation is checked at the midpoint of each
//! sub-step, not everywhere along it; sub-steps are short (joint change at
//! most `max_step`), where the deviation of a smooth motion is quadratic in
//! the step and peaks near the midpoint.

use super::interpolate::goal_between;
use super::result::BreakReason;
use super::PathOptions;
use crate::error::Result;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::methods::ParamValue;
use crate::model::Model;
use crate::solve::trajectory::TRAJECTORY_CENTRING;
use crate::solve::{Options, Solver, SolverWorkspace, LIMIT_TOLERANCE};

/// Points inserted along an edge: `(t, q)`, `t` the fraction of the segment.
pub type Inserted = Vec<(f64, Vec<f64>)>;

/// Most halvings of the segment when tracking (each half then verified
/// with the remaining depth).
pub const TRACK_DEPTH: usize = 3;

/// Midpoint halvings allowed when verifying a pair of existing candidates.
pub const PAIR_DEPTH: usize = 3;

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
    options: &'a Options,
    path: &'a PathOptions,
    ws: SolverWorkspace,
    mid: Vec<f64>,
    /// Local solves made (for the budgets).
    pub solves: usize,
}

impl<'a> Tracker<'a> {
    /// The tracker path mode uses: `auto` with the caller's parameters
    /// (`options.params`), one local solve of [`super::TRACK_ITERATIONS`]
    /// iterations, and `centring` [`TRAJECTORY_CENTRING`] unless set.
    pub fn for_path(model: &'a Model, options: &'a Options, path: &'a PathOptions) -> Result<Self> {
        let mut params = options.params.clone();
        if !params.iter().any(|(k, _)| k == "centring") {
            params.push(("centring".into(), ParamValue::Number(TRAJECTORY_CENTRING)));
        }
        params.push(("max_restarts".into(), ParamValue::Number(0.0)));
        params.push((
            "local_iter".into(),
            ParamValue::Number(super::TRACK_ITERATIONS),
        ));
        Ok(Tracker::new(
            model,
            Solver::with_params("auto", &params)?,
            options,
            path,
        ))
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
            options,
            path,
            ws: SolverWorkspace::new(model),
            mid: vec![0.0; model.dof()],
            solves: 0,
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

    /// Tracks `qa` (at goal `ga`) to goal `gb`: a local solve of `gb` from
    /// `qa`, verified; where that fails, the segment is halved and each half
    /// tracked in turn (up to `max_depth` halvings). The configuration
    /// reached and the edge, or why tracking failed.
    pub fn track(
        &mut self,
        qa: &[f64],
        ga: &Goal,
        gb: &Goal,
    ) -> Result<std::result::Result<(Vec<f64>, Edge), BreakReason>> {
        let seg = Segment { ga, gb };
        let mut inserted = Vec::new();
        let mut cost = 0.0;
        match self.track_span(&seg, qa, 0.0, 1.0, 0, &mut inserted, &mut cost)? {
            Ok(q) => Ok(Ok((q, Edge { inserted, cost }))),
            Err(reason) => Ok(Err(reason)),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn track_span(
        &mut self,
        seg: &Segment<'_>,
        qa: &[f64],
        ta: f64,
        tb: f64,
        depth: usize,
        inserted: &mut Inserted,
        cost: &mut f64,
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        let goal = seg.at(tb);
        let attempt = self.solve_local(&goal, qa)?;
        let mut why = BreakReason::TrackingLost;
        let near = |qb: &Vec<f64>| largest_change(qa, qb) <= 2.0 * self.path.max_step;
        if attempt.as_ref().is_ok_and(|qb| !near(qb)) {
            why = BreakReason::Deviation;
        } else if let Ok(qb) = &attempt {
            let mark = (inserted.len(), *cost);
            match self.verify_span(seg, qa, ta, qb, tb, depth, inserted, cost)? {
                Ok(()) => return Ok(attempt),
                Err(reason) => {
                    inserted.truncate(mark.0);
                    *cost = mark.1;
                    why = reason;
                }
            }
        } else if let Err(reason) = attempt {
            why = reason;
        }
        if depth >= self.path.max_depth.min(TRACK_DEPTH) {
            return Ok(Err(why));
        }
        let tm = 0.5 * (ta + tb);
        let qm = match self.track_span(seg, qa, ta, tm, depth + 1, inserted, cost)? {
            Ok(q) => q,
            Err(reason) => return Ok(Err(reason)),
        };
        inserted.push((tm, qm.clone()));
        self.track_span(seg, &qm, tm, tb, depth + 1, inserted, cost)
    }

    #[allow(clippy::too_many_arguments)]
    fn verify_span(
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
        if span <= self.path.max_step {
            let (dp, dr) = goal_distance(&seg.at(tm), &tool_pose(self.model, &self.mid));
            if dp <= self.path.precision_position && dr <= self.path.precision_orientation {
                let len = self.path.step_cost(qa, qb);
                *cost = self.path.combine(*cost, len);
                return Ok(Ok(()));
            }
        }
        if depth >= self.path.max_depth {
            return Ok(Err(BreakReason::Deviation));
        }
        let seed = self.mid.clone();
        let qm = match self.solve_local(&seg.at(tm), &seed)? {
            Ok(q) => q,
            Err(reason) => return Ok(Err(reason)),
        };
        if largest_change(&qm, qa).max(largest_change(&qm, qb)) > span + 1e-9 {
            return Ok(Err(BreakReason::Deviation));
        }
        if let Err(r) = self.verify_span(seg, qa, ta, &qm, tm, depth + 1, inserted, cost)? {
            return Ok(Err(r));
        }
        inserted.push((tm, qm.clone()));
        self.verify_span(seg, &qm, tm, qb, tb, depth + 1, inserted, cost)
    }

    /// One local solve of `goal` from `seed`: the configuration when
    /// converged within limits.
    fn solve_local(
        &mut self,
        goal: &Goal,
        seed: &[f64],
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        self.solves += 1;
        let r = self
            .local
            .solve_with(self.model, goal, seed, self.options, &mut self.ws)?;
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
struct Segment<'g> {
    ga: &'g Goal,
    gb: &'g Goal,
}

impl Segment<'_> {
    fn at(&self, t: f64) -> Goal {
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
