//! Whether the WAM can follow a segment of poses continuously within its
//! joint limits from a given configuration (issue 7: is an assembly-mode
//! switch along a trajectory avoidable?).
//!
//! The segment from the pose of the start configuration to the end pose is
//! cut into `sub_poses` steps (translation interpolated linearly, rotation
//! by slerp, in the world frame). The within-limits solution set of each
//! sub-pose is the union of swivel intervals of its eight branches (see
//! [`super::wam_swivel`] and [`super::wam_bands`]); it is sampled at
//! `samples` swivel angles per turn, every sample giving up to eight
//! configurations (nodes). Two nodes are joined when
//!
//! - they are at neighbouring swivel samples of the same sub-pose and no
//!   joint differs by more than a step of 0.1 rad; for two nodes of the
//!   same branch that differ by more, the swivel interval between them is
//!   halved (up to 16 times) and joined when every piece is: this follows
//!   the fast motion of joints 5 and 7 close to the wrist singularity;
//! - or they are at the same or a neighbouring swivel sample of two
//!   consecutive sub-poses and no joint differs by more than the step.
//!
//! A continuous path exists (at this resolution) when the nodes joined to
//! the start reach the end pose; otherwise the band holding the start
//! vanishes, and the sub-pose where it vanished is reported.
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

use std::collections::VecDeque;
use std::f64::consts::PI;

use super::solution::Cost;
use super::wam::{shoulder_rotation, Wam, WamGoal};
use super::wam_swivel::{check_samples, SwivelFrame};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::model::Transform;

/// Default number of steps the segment is cut into.
pub const WAM_CONTINUITY_SUB_POSES: usize = 100;

/// Default number of swivel samples per turn for each sub-pose.
pub const WAM_CONTINUITY_SAMPLES: usize = 1440;

/// Largest joint change \[rad\] between two joined nodes.
const STEP: f64 = 0.1;
/// Halvings of a swivel interval between two nodes of one branch.
const REFINE_DEPTH: usize = 16;
/// Configurations per swivel sample (two elbows, two shoulders, two wrists).
const PER_SAMPLE: usize = 8;

/// The answer of [`Wam::continuity`].
#[derive(Debug, Clone, PartialEq)]
pub enum Continuity {
    /// A continuous path within limits: `q[i]` (7 values, rad) reaches
    /// sub-pose `i` exactly, `q[0]` the start pose and the last the end
    /// pose; of the reachable configurations of the end pose, the last is
    /// the one with the smallest largest joint change from the start.
    /// Between consecutive entries the path may also move along the
    /// self-motion of a sub-pose.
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

/// The poses of the segment from `from` to `to` in `steps` equal steps
/// (`steps + 1` poses, both ends included): translation linear, rotation by
/// slerp, world frame.
pub fn segment_poses(from: &Transform, to: &Transform, steps: usize) -> Vec<Transform> {
    (0..=steps)
        .map(|i| interpolate(from, to, i as f64 / steps.max(1) as f64))
        .collect()
}

/// The pose at the fraction `t` from `from` to `to` (see [`segment_poses`]).
fn interpolate(from: &Transform, to: &Transform, t: f64) -> Transform {
    let p = from.translation.vector.lerp(&to.translation.vector, t);
    let r = from.rotation.slerp(&to.rotation, t);
    Transform::from_parts(p.into(), r)
}

/// How a node was reached: from the start, from a node of the same
/// sub-pose, or from a node of the previous one (index `k * 8 + j`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Link {
    Unreached,
    Start,
    Same(usize),
    Below(usize),
}

/// One sub-pose: its prepared goal, lazily sampled nodes and links.
struct Layer {
    goal: WamGoal,
    frame: Option<SwivelFrame>,
    cells: Vec<Option<[Option<[f64; 7]>; PER_SAMPLE]>>,
    links: Vec<Link>,
}

/// The search over the sampled graph.
struct Search<'a, 'm> {
    wam: &'a Wam<'m>,
    from: Transform,
    to: Transform,
    sub_poses: usize,
    samples: usize,
    hint: Vec<f64>,
    th: [f64; 7],
}

impl Search<'_, '_> {
    fn layer(&self, pose: &Transform) -> Result<Layer> {
        let goal = self.wam.prepare(pose)?;
        Ok(Layer {
            frame: goal.frame,
            goal,
            cells: Vec::new(),
            links: vec![Link::Unreached; self.samples * PER_SAMPLE],
        })
    }

    fn phi(&self, k: usize) -> f64 {
        2.0 * PI * k as f64 / self.samples as f64
    }

    /// The within-limits configurations at swivel `phi` (by branch index).
    fn solutions(&self, layer: &Layer, phi: f64) -> [Option<[f64; 7]>; PER_SAMPLE] {
        self.configurations(layer, phi, true)
    }

    /// The configurations at swivel `phi` (by branch index), only those
    /// within limits when `within_only`.
    fn configurations(
        &self,
        layer: &Layer,
        phi: f64,
        within_only: bool,
    ) -> [Option<[f64; 7]>; PER_SAMPLE] {
        let mut out = [None; PER_SAMPLE];
        let Some(frame) = &layer.frame else {
            return out;
        };
        let raws = self
            .wam
            .raw_at_swivel(&layer.goal, frame, phi, None, &self.th);
        for (j, r) in raws.as_slice().iter().enumerate() {
            let c = self.wam.evaluate(r, &self.hint, &Cost::JointCentring);
            if c.within || !within_only {
                out[j] = Some(c.q);
            }
        }
        out
    }

    fn node(&self, layer: &mut Layer, index: usize) -> Option<[f64; 7]> {
        let k = index / PER_SAMPLE;
        if layer.cells.is_empty() {
            layer.cells = vec![None; self.samples];
        }
        if layer.cells[k].is_none() {
            layer.cells[k] = Some(self.solutions(layer, self.phi(k)));
        }
        layer.cells[k].and_then(|c| c[index % PER_SAMPLE])
    }

    /// Whether `(phi_a, a)` and `(phi_b, b)` of branch `j` on one sub-pose
    /// are joined, halving the swivel interval while they are far apart.
    fn joined(&self, layer: &Layer, a: (f64, &[f64; 7]), b: (f64, &[f64; 7]), j: usize) -> bool {
        let mut stack = vec![(a.0, *a.1, b.0, *b.1, REFINE_DEPTH)];
        let mut budget = 4 * REFINE_DEPTH;
        while let Some((pa, qa, pb, qb, depth)) = stack.pop() {
            if distance(&qa, &qb) <= STEP {
                continue;
            }
            if depth == 0 || budget == 0 {
                return false;
            }
            budget -= 1;
            let pm = 0.5 * (pa + pb);
            let Some(qm) = self.solutions(layer, pm)[j] else {
                return false;
            };
            stack.push((pa, qa, pm, qm, depth - 1));
            stack.push((pm, qm, pb, qb, depth - 1));
        }
        true
    }

    /// Floods `layer` from the nodes already linked in it, along the swivel.
    fn flood(&self, layer: &mut Layer, mut queue: VecDeque<usize>) {
        let n = self.samples;
        let h = 2.0 * PI / n as f64;
        while let Some(idx) = queue.pop_front() {
            let (k, j) = (idx / PER_SAMPLE, idx % PER_SAMPLE);
            let Some(q) = self.node(layer, idx) else {
                continue;
            };
            for dk in [n - 1, 1] {
                let k2 = (k + dk) % n;
                let phi2 = self.phi(k) + if dk == 1 { h } else { -h };
                for j2 in 0..PER_SAMPLE {
                    let i2 = k2 * PER_SAMPLE + j2;
                    if layer.links[i2] != Link::Unreached {
                        continue;
                    }
                    let Some(q2) = self.node(layer, i2) else {
                        continue;
                    };
                    let near = distance(&q, &q2) <= STEP
                        || (j2 == j && self.joined(layer, (self.phi(k), &q), (phi2, &q2), j));
                    if near {
                        layer.links[i2] = Link::Same(idx);
                        queue.push_back(i2);
                    }
                }
            }
        }
    }

    /// The nodes of `layer` at the two swivel samples around `phi0` joined
    /// to the off-grid configuration `q0` (branch `j0`; any branch within a
    /// step).
    fn around(&self, layer: &mut Layer, q0: &[f64; 7], phi0: f64, j0: usize) -> Vec<usize> {
        let n = self.samples;
        let h = 2.0 * PI / n as f64;
        let below = (phi0.rem_euclid(2.0 * PI) / h).floor() as usize % n;
        let mut out = Vec::new();
        for k in [below, (below + 1) % n] {
            let phi_k = phi0 + wrap(self.phi(k) - phi0);
            for j in 0..PER_SAMPLE {
                let idx = k * PER_SAMPLE + j;
                let Some(q) = self.node(layer, idx) else {
                    continue;
                };
                let near = distance(q0, &q) <= STEP
                    || (j == j0 && self.joined(layer, (phi0, q0), (phi_k, &q), j));
                if near {
                    out.push(idx);
                }
            }
        }
        out
    }

    /// Links the nodes of `next` (sub-pose `i`) to the reached nodes of
    /// `prev`: a node of `next` at the same or a neighbouring swivel sample
    /// within a step, else the node carried over by [`Search::carry`] and
    /// joined to the samples around it.
    fn seed_next(&self, prev: &mut Layer, next: &mut Layer, i: usize) -> Result<VecDeque<usize>> {
        let n = self.samples;
        let mut queue = VecDeque::new();
        for idx in 0..prev.links.len() {
            if prev.links[idx] == Link::Unreached {
                continue;
            }
            let Some(q) = self.node(prev, idx) else {
                continue;
            };
            let k = idx / PER_SAMPLE;
            let mut linked = false;
            for k2 in [(k + n - 1) % n, k, (k + 1) % n] {
                for j2 in 0..PER_SAMPLE {
                    let i2 = k2 * PER_SAMPLE + j2;
                    if self
                        .node(next, i2)
                        .is_some_and(|q2| distance(&q, &q2) <= STEP)
                    {
                        linked = true;
                        if next.links[i2] == Link::Unreached {
                            next.links[i2] = Link::Below(idx);
                            queue.push_back(i2);
                        }
                    }
                }
            }
            if !linked {
                let s = i as f64 / self.sub_poses as f64;
                let h = 1.0 / self.sub_poses as f64;
                if let Some((phi, q2, j)) = self.carry(&q, s - h, s, REFINE_DEPTH)? {
                    for i2 in self.around(next, &q2, phi, j) {
                        if next.links[i2] == Link::Unreached {
                            next.links[i2] = Link::Below(idx);
                            queue.push_back(i2);
                        }
                    }
                }
            }
        }
        Ok(queue)
    }

    /// The solution of `layer` at swivel `phi` nearest `q` (limits ignored,
    /// so that a configuration on a limit finds its branch): its largest
    /// joint difference from `q` and its branch index.
    fn nearest(&self, layer: &Layer, q: &[f64; 7], phi: f64) -> Option<(f64, usize)> {
        self.configurations(layer, phi, false)
            .iter()
            .enumerate()
            .filter_map(|(j, c)| c.map(|c| (distance(q, &c), j)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The pose at the fraction `s` of the segment.
    fn pose_at(&self, s: f64) -> Transform {
        interpolate(&self.from, &self.to, s)
    }

    /// `q` (on the pose at fraction `s_a`) carried to the pose at `s_b`: the
    /// within-limits solution there at the swivel angle of `q` nearest `q`,
    /// when within a step; else through the pose halfway, up to `depth`
    /// halvings. Returns its swivel angle, configuration and branch index.
    fn carry(
        &self,
        q: &[f64; 7],
        s_a: f64,
        s_b: f64,
        depth: usize,
    ) -> Result<Option<(f64, [f64; 7], usize)>> {
        let goal = self.wam.prepare(&self.pose_at(s_b))?;
        let Some(frame) = goal.frame else {
            return Ok(None);
        };
        let phi = self.wam.swivel_in(q, &frame);
        let layer = Layer {
            goal,
            frame: Some(frame),
            cells: Vec::new(),
            links: Vec::new(),
        };
        let nearest = self
            .solutions(&layer, phi)
            .iter()
            .enumerate()
            .filter_map(|(j, c)| c.map(|c| (distance(q, &c), c, j)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((d, c, j)) if d <= STEP => Ok(Some((phi, c, j))),
            _ if depth == 0 => Ok(None),
            _ => {
                let s_m = 0.5 * (s_a + s_b);
                match self.carry(q, s_a, s_m, depth - 1)? {
                    Some((_, m, _)) => self.carry(&m, s_m, s_b, depth - 1),
                    None => Ok(None),
                }
            }
        }
    }
}

impl<'m> Wam<'m> {
    /// Whether the segment from the pose of `start` (within limits, 7
    /// values, rad) to the world pose `end` can be followed continuously
    /// within the joint limits (see the module for the sampled graph and its
    /// resolution): the path, or the sub-pose where the solutions joined to
    /// the start vanish. Defaults: [`WAM_CONTINUITY_SUB_POSES`],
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
        let (search, layers) = self.reach(start, end, sub_poses, samples)?;
        match layers {
            Ok(mut layers) => Ok(Continuity::Path(search.walk_back(&mut layers, start))),
            Err(vanished) => Ok(Continuity::Vanishes {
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
        self.model.check_q(end)?;
        if !self.model.within_limits(end, crate::solve::LIMIT_TOLERANCE) {
            return Ok(false);
        }
        let pose = tool_pose(self.model, end);
        let (search, layers) = self.reach(start, &pose, sub_poses, samples)?;
        let Ok(mut layers) = layers else {
            return Ok(false);
        };
        let last = layers.last_mut().expect("layer 0 is always there");
        let Some(frame) = last.frame else {
            return Ok(false);
        };
        let mut q = [0.0; 7];
        q.copy_from_slice(end);
        let phi = self.swivel_in(&q, &frame);
        let Some((_, j)) = search.nearest(last, &q, phi).filter(|&(d, _)| d <= 1e-6) else {
            return Ok(false);
        };
        let joined = search.around(last, &q, phi, j);
        Ok(joined.iter().any(|&i| last.links[i] != Link::Unreached))
    }

    /// The layers of the sampled graph flooded from `start`, or the first
    /// sub-pose that no joined node reaches.
    #[allow(clippy::type_complexity)]
    fn reach<'a>(
        &'a self,
        start: &[f64],
        end: &Transform,
        sub_poses: usize,
        samples: usize,
    ) -> Result<(Search<'a, 'm>, std::result::Result<Vec<Layer>, usize>)> {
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
        };
        let mut first = search.layer(&search.from)?;
        let phi0 = first.frame.map_or(0.0, |f| self.swivel_in(&q0, &f));
        let j0 = search.nearest(&first, &q0, phi0).map_or(0, |(_, j)| j);
        let seeds = search.around(&mut first, &q0, phi0, j0);
        for &i in &seeds {
            first.links[i] = Link::Start;
        }
        search.flood(&mut first, seeds.into());
        let mut layers = vec![first];
        for i in 1..=sub_poses {
            let mut next = search.layer(&search.pose_at(i as f64 / sub_poses as f64))?;
            let prev = layers.last_mut().expect("layer 0 is pushed first");
            let queue = search.seed_next(prev, &mut next, i)?;
            if queue.is_empty() {
                return Ok((search, Err(i)));
            }
            search.flood(&mut next, queue);
            // Only the links of earlier sub-poses are kept (nodes are recomputed).
            prev.cells = Vec::new();
            layers.push(next);
        }
        Ok((search, Ok(layers)))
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
        if !self
            .model
            .within_limits(start, crate::solve::LIMIT_TOLERANCE)
        {
            return Err(Error::ParameterOutOfRange {
                name: "start".into(),
                value: f64::NAN,
                reason: "the start configuration must be within the joint limits".into(),
            });
        }
        Ok(())
    }
}

impl Search<'_, '_> {
    /// The path back from the reached node of the last sub-pose nearest the
    /// start: per sub-pose, the node it leaves that sub-pose from.
    fn walk_back(&self, layers: &mut [Layer], start: &[f64]) -> Vec<Vec<f64>> {
        let mut s0 = [0.0; 7];
        s0.copy_from_slice(start);
        let last = layers.len() - 1;
        let mut best: Option<(usize, f64)> = None;
        for idx in 0..layers[last].links.len() {
            if layers[last].links[idx] == Link::Unreached {
                continue;
            }
            if let Some(q) = self.node(&mut layers[last], idx) {
                let d = distance(&q, &s0);
                if best.map_or(true, |(_, bd)| d < bd) {
                    best = Some((idx, d));
                }
            }
        }
        let mut idx = best.expect("a flooded layer has a reached node").0;
        let mut path = vec![Vec::new(); layers.len()];
        let mut i = last;
        path[i] = self
            .node(&mut layers[i], idx)
            .map_or_else(Vec::new, |q| q.to_vec());
        // Every link points to an earlier node, so this ends.
        loop {
            match layers[i].links[idx] {
                Link::Same(p) => idx = p,
                Link::Below(p) => {
                    i -= 1;
                    idx = p;
                    path[i] = self
                        .node(&mut layers[i], idx)
                        .map_or_else(Vec::new, |q| q.to_vec());
                    layers[i].cells = Vec::new();
                }
                Link::Start | Link::Unreached => break,
            }
        }
        path
    }
}

/// Largest joint difference \[rad\].
fn distance(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `x` wrapped into `(-pi, pi]`.
fn wrap(x: f64) -> f64 {
    crate::kinematics::task::wrap_angle(x)
}
