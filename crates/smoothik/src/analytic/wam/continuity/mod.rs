//! Whether the WAM can follow a segment of poses continuously within its
//! joint limits from a given configuration (issue 7: is an assembly-mode
//! switch along a trajectory avoidable?).
//!
//! The segment from the pose of the start configuration to the end pose is
//! cut into `sub_poses` steps (translation interpolated linearly, rotation
//! by slerp, in the world frame). The within-limits solution set of each
//! sub-pose is the union of swivel intervals of its eight branches (see
//! [`super::swivel`] and [`super::bands`]); it is sampled at
//! `samples` swivel angles per turn, every sample giving up to eight
//! configurations (nodes). Two nodes are joined when
//!
//! - they are at neighbouring swivel samples of the same sub-pose and no
//!   joint differs by more than a step of 0.1 rad; for two nodes of the
//!   same branch that differ by more, the swivel interval between them is
//!   halved (up to 16 times) and joined when every piece is: this follows
//!   the fast motion of joints 5 and 7 close to the wrist singularity;
//! - or they are at the same or a neighbouring swivel sample of two
//!   consecutive sub-poses and no joint differs by more than the step;
//!   a reached node with no such partner is carried over instead: the
//!   solution of the next sub-pose at its own swivel angle nearest it when
//!   within a step, else the configuration that damped Newton steps move it
//!   to (needed through a shoulder or wrist singularity, where the swivel
//!   parametrisation is degenerate), else through the sub-pose halfway (up
//!   to 16 halvings); the carried node is kept (off the grid) and joined to
//!   the swivel samples around it.
//!
//! A continuous path exists (at this resolution) when the nodes joined to
//! the start reach the end pose; otherwise the band holding the start
//! vanishes, and the sub-pose where it vanished is reported. A start joined
//! to no node of its own sub-pose is carried itself. Every connected piece
//! of the end pose's solutions that is reached is given by
//! [`Wam::reached_pieces`], and the whole node sequence of a path to one by
//! [`Wam::graph_path`] (for independent checks of every link).
//!
//! Resolution, honestly: both answers are statements about the sampled
//! graph. Nodes are exact solutions within limits, but a path between two
//! joined nodes is only known at the samples, so it may leave the limits by
//! a little between them. A "vanishes" answer is a proof by sampling: a
//! within-limits window of the swivel angle narrower than the sample
//! spacing `2 pi / samples`, or joint motion faster than a step per sample
//! that the halving does not resolve (another branch very close to a
//! singularity), can hide a continuous path. Joints with a range of a full
//! turn or more are compared by their values as fitted near the start.
//!
//! The graph itself (nodes, links, how two nodes are joined) is in
//! `graph`, the order in which it is explored (deepest sub-pose first, so
//! that a band that goes on costs a few samples per sub-pose) in `search`,
//! the Newton continuation in `newton`. Every check has a variant that asks
//! a stop hook during the search (`*_until`, [`Stop`]) and ends with
//! [`Error::Cancelled`] once it answers true.

mod graph;
mod newton;
mod search;

use graph::{Layer, Search};
use search::{explore, flood_all, Outcome, Until};

use crate::analytic::closed_form::{Stop, NEVER};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::model::{Transform, LIMIT_TOLERANCE};

use super::geometry::{shoulder_rotation, SwivelFrame};
use super::solver::Wam;
use super::swivel::check_samples;

/// Default number of steps the segment is cut into.
pub const WAM_CONTINUITY_SUB_POSES: usize = 100;

/// Default number of swivel samples per turn for each sub-pose.
pub const WAM_CONTINUITY_SAMPLES: usize = 1440;

/// Nodes of the continuity graph in order along a path ([`Wam::graph_path`]):
/// `(sub-pose, configuration)`, rad.
pub type GraphPath = Vec<(usize, [f64; 7])>;

/// The answer of [`Wam::continuity`] (defined with the generic
/// [`ClosedForm`](crate::analytic::ClosedForm) trait, re-exported here).
pub use crate::analytic::closed_form::Continuity;

/// The poses of the segment from `from` to `to` in `steps` equal steps
/// (`steps + 1` poses, both ends included): translation linear, rotation by
/// slerp, world frame.
pub fn segment_poses(from: &Transform, to: &Transform, steps: usize) -> Vec<Transform> {
    (0..=steps)
        .map(|i| interpolate(from, to, i as f64 / steps.max(1) as f64))
        .collect()
}

/// The pose at the fraction `t` from `from` to `to` (see [`segment_poses`]).
pub(crate) fn interpolate(from: &Transform, to: &Transform, t: f64) -> Transform {
    let p = from.translation.vector.lerp(&to.translation.vector, t);
    let r = from.rotation.slerp(&to.rotation, t);
    Transform::from_parts(p.into(), r)
}

impl<'m> Wam<'m> {
    /// Whether the segment from the pose of `start` (within limits, 7
    /// values, rad) to the world pose `end` can be followed continuously
    /// within the joint limits (see the module for the sampled graph and its
    /// resolution): the path, or the sub-pose where the solutions joined to
    /// the start vanish. The path ends where a descent along the swivel
    /// from the first configuration of the end pose the search reaches
    /// (deepest sub-pose first) towards `start` stops: the nearest of its
    /// piece locally. Defaults: [`WAM_CONTINUITY_SUB_POSES`],
    /// [`WAM_CONTINUITY_SAMPLES`].
    ///
    /// Errors: [`Error::WrongLength`] / [`Error::NonFinite`] for `start`,
    /// [`Error::ParameterOutOfRange`] for a start outside the limits,
    /// `sub_poses` outside `[1, 10000]` or `samples` outside `[4, 100000]`,
    /// [`Error::NonFinite`] for `end`.
    pub fn continuity(
        &self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
    ) -> Result<Continuity> {
        self.continuity_until(start, end, sub_poses, samples, NEVER)
    }

    /// [`Wam::continuity`], asking `stop` during the search: once it
    /// answers true, [`Error::Cancelled`].
    pub fn continuity_until(
        &self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
        stop: Stop<'_>,
    ) -> Result<Continuity> {
        let (search, q0) = self.search_for(start, end, sub_poses, samples, stop)?;
        match explore(&search, &q0, Until::Arrival)? {
            Outcome::Reached(mut layers, end) => {
                let end = end.expect("an arrival ends on a node");
                Ok(Continuity::Path(search.walk_back(&mut layers, end)))
            }
            Outcome::Vanished(vanished) => Ok(Continuity::Vanishes {
                vanished,
                fraction: vanished as f64 / sub_poses as f64,
            }),
        }
    }

    /// Whether the configuration `end` (7 values, rad) is joined to `start`
    /// by a continuous path within limits as the pose moves from that of
    /// `start` to that of `end`, on the sampled graph of [`Wam::continuity`]
    /// (same resolution): `false` also when `end` is outside the limits.
    /// Errors as [`Wam::continuity`], and for `end`'s length or values.
    pub fn continuous_between(
        &self,
        start: &[f64],
        end: &[f64],
        sub_poses: usize,
        samples: usize,
    ) -> Result<bool> {
        self.continuous_between_until(start, end, sub_poses, samples, NEVER)
    }

    /// [`Wam::continuous_between`], asking `stop` during the search: once it
    /// answers true, [`Error::Cancelled`].
    pub fn continuous_between_until(
        &self,
        start: &[f64],
        end: &[f64],
        sub_poses: usize,
        samples: usize,
        stop: Stop<'_>,
    ) -> Result<bool> {
        self.model.check_q(end)?;
        if !self.model.within_limits(end, LIMIT_TOLERANCE) {
            return Ok(false);
        }
        let pose = tool_pose(self.model, end);
        let (search, q0) = self.search_for(start, &pose, sub_poses, samples, stop)?;
        let mut last = search.layer(&pose)?;
        let Some(frame) = last.frame else {
            return Ok(false);
        };
        let mut q = [0.0; 7];
        q.copy_from_slice(end);
        let phi = self.swivel_in(&q, &frame);
        let Some((_, j)) = search.nearest(&last, &q, phi).filter(|&(d, _)| d <= 1e-6) else {
            return Ok(false);
        };
        let joined = search.around(&mut last, &q, phi, j);
        if joined.is_empty() {
            return Ok(false);
        }
        let target = |i: usize, _: &[f64; 7]| joined.contains(&i);
        Ok(matches!(
            explore(&search, &q0, Until::Target(&target))?,
            Outcome::Reached(_, Some(_))
        ))
    }

    /// Every piece of the end pose's within-limits solutions that the
    /// solutions joined to `start` reach along the segment (the graph of
    /// [`Wam::continuity`], same resolution): one reached configuration per
    /// connected piece of the end pose's sampled solution set, so that a
    /// band that splits along the segment is reported on every side; empty
    /// when they vanish. Errors as [`Wam::continuity`].
    pub fn reached_pieces(
        &self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
    ) -> Result<Vec<[f64; 7]>> {
        self.reached_pieces_until(start, end, sub_poses, samples, NEVER)
    }

    /// [`Wam::reached_pieces`], asking `stop` during the search: once it
    /// answers true, [`Error::Cancelled`].
    pub fn reached_pieces_until(
        &self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
        stop: Stop<'_>,
    ) -> Result<Vec<[f64; 7]>> {
        let (search, q0) = self.search_for(start, end, sub_poses, samples, stop)?;
        Ok(match flood_all(&search, &q0)? {
            Outcome::Reached(mut layers, _) => {
                let last = layers.last_mut().expect("layer 0 is always there");
                search.pieces(last)?
            }
            Outcome::Vanished(_) => Vec::new(),
        })
    }

    /// The graph path of [`Wam::continuity`] (same resolution) from `start`
    /// to the reached configuration of the end pose within 1e-9 rad of
    /// `target` (one that [`Wam::reached_pieces`] gave for the same
    /// inputs): every node in order, `(sub-pose, configuration)`, each
    /// joined to the next by one link of the graph: a move along the
    /// self-motion of one sub-pose (neighbouring swivel samples within a
    /// step, or a refined join) or a step between consecutive sub-poses.
    /// `None` when no reached node is there. An independent check can
    /// re-solve every link densely. Errors as [`Wam::continuity`].
    pub fn graph_path(
        &self,
        start: &[f64],
        end: &Transform,
        target: &[f64; 7],
        sub_poses: usize,
        samples: usize,
    ) -> Result<Option<GraphPath>> {
        let (search, q0) = self.search_for(start, end, sub_poses, samples, NEVER)?;
        let Outcome::Reached(mut layers, _) = flood_all(&search, &q0)? else {
            return Ok(None);
        };
        let last = layers.len() - 1;
        let found = layers[last].reached_nodes().into_iter().find(|&i| {
            search
                .node(&mut layers[last], i)
                .is_some_and(|q| graph::distance(&q, target) <= 1e-9)
        });
        Ok(found.map(|idx| search.walk_to(&mut layers, idx)))
    }

    /// One within-limits solution of the world pose `pose` per connected
    /// piece of its sampled solution set (`samples` swivel angles per turn,
    /// every branch, joined as in [`Wam::continuity`]'s graph), joints with
    /// a range over a full turn fitted near `hint` (7 values). Errors:
    /// [`Error::ParameterOutOfRange`] for `samples` outside `[4, 100000]`,
    /// [`Error::NonFinite`] for the pose.
    pub fn solution_pieces(
        &self,
        pose: &Transform,
        hint: &[f64],
        samples: usize,
    ) -> Result<Vec<[f64; 7]>> {
        check_samples(samples)?;
        let search = Search {
            wam: self,
            from: *pose,
            to: *pose,
            sub_poses: 1,
            samples,
            hint: hint.to_vec(),
            th: self.theta_hint(hint),
            stop: NEVER,
        };
        let mut layer: Layer = search.layer(pose)?;
        layer.all_start = true;
        search.pieces(&mut layer)
    }

    /// The graph of the segment from the pose of `start` to `end` (inputs
    /// checked), and `start` as an array.
    fn search_for<'a>(
        &'a self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
        stop: Stop<'a>,
    ) -> Result<(Search<'a, 'm>, [f64; 7])> {
        self.check_continuity_input(start, sub_poses, samples)?;
        let mut q0 = [0.0; 7];
        q0.copy_from_slice(start);
        let search = Search {
            wam: self,
            from: tool_pose(self.model, start),
            to: *end,
            sub_poses,
            samples,
            hint: start.to_vec(),
            th: self.theta_hint(start),
            stop,
        };
        Ok((search, q0))
    }

    /// The swivel angle of `q` in the swivel frame of another pose.
    fn swivel_in(&self, q: &[f64; 7], frame: &SwivelFrame) -> f64 {
        let o = &self.chain.offsets;
        let rs = shoulder_rotation(q[0] + o[0], q[1] + o[1], q[2] + o[2]);
        let (vx, vz) = self.dims.v(q[3] + o[3]);
        frame.angle_of(&rs, vx, vz)
    }

    fn check_continuity_input(
        &self,
        start: &[f64],
        sub_poses: usize,
        samples: usize,
    ) -> Result<()> {
        self.model.check_q(start)?;
        check_samples(samples)?;
        if !(1..=10_000).contains(&sub_poses) {
            return Err(Error::ParameterOutOfRange {
                name: "sub_poses".into(),
                value: sub_poses as f64,
                reason: "cut the segment into between 1 and 10000 steps".into(),
            });
        }
        if !self.model.within_limits(start, LIMIT_TOLERANCE) {
            return Err(Error::ParameterOutOfRange {
                name: "start".into(),
                value: f64::NAN,
                reason: "the start configuration must be within the joint limits".into(),
            });
        }
        Ok(())
    }
}
