//! The sampled graph of [`super`]: nodes (configurations within limits at
//! swivel samples of each sub-pose), their links, and how two nodes are
//! joined. The order in which the graph is explored is in `search`.
//!
//! A layer (one sub-pose) stores only the swivel samples the search
//! touches: per touched sample its eight nodes (a cache that can be
//! dropped and recomputed, the closed form being exact and deterministic)
//! and their links (kept, packed in 32 bits each), so that a search that
//! follows one band through the segment costs a few samples per sub-pose,
//! not the whole turn.

use std::f64::consts::PI;

use super::interpolate;
use super::newton::newton;
use crate::analytic::closed_form::Stop;
use crate::analytic::solution::Cost;
use crate::analytic::subproblems::Few;
use crate::analytic::wam::geometry::{SwivelFrame, WamGoal};
use crate::analytic::wam::solver::Wam;
use crate::error::{Error, Result};
use crate::model::Transform;

/// Largest joint change \[rad\] between two joined nodes.
pub(super) const STEP: f64 = 0.1;
/// Halvings of a swivel interval between two nodes of one branch.
pub(super) const REFINE_DEPTH: usize = 16;
/// Configurations per swivel sample (two elbows, two shoulders, two wrists).
pub(super) const PER_SAMPLE: usize = 8;

/// How a node was reached: from the start, from a node of the same
/// sub-pose, or from a node of the previous one (index `k * 8 + j`, or
/// `samples * 8 + e` for the carried node `e`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Link {
    Unreached,
    Start,
    Same(usize),
    Below(usize),
}

impl Link {
    /// 0, 1, then the index with the kind in the lowest bit.
    fn pack(self) -> u32 {
        let index = |i: usize| u32::try_from(i).expect("node indices fit in 31 bits");
        match self {
            Link::Unreached => 0,
            Link::Start => 1,
            Link::Same(i) => 2 + 2 * index(i),
            Link::Below(i) => 3 + 2 * index(i),
        }
    }

    fn unpack(v: u32) -> Link {
        match v {
            0 => Link::Unreached,
            1 => Link::Start,
            v if v % 2 == 0 => Link::Same(((v - 2) / 2) as usize),
            v => Link::Below(((v - 3) / 2) as usize),
        }
    }
}

/// A node carried over from the previous sub-pose, off the grid.
#[derive(Debug, Clone, Copy)]
pub(super) struct Extra {
    pub(super) q: [f64; 7],
    /// Joined to no grid node: carried on to the next sub-pose itself.
    pub(super) alone: bool,
    pub(super) link: Link,
}

/// The nodes of one swivel sample.
type Cell = [Option<[f64; 7]>; PER_SAMPLE];

/// One sub-pose: its prepared goal, the touched samples and the carried nodes.
pub(super) struct Layer {
    pub(super) goal: WamGoal,
    pub(super) frame: Option<SwivelFrame>,
    samples: usize,
    /// Per swivel sample, its index among the touched ones (`u32::MAX`:
    /// untouched; empty until the first touch).
    slot: Vec<u32>,
    /// Per touched sample: its sample index and its nodes' packed links.
    links: Vec<(u32, [u32; PER_SAMPLE])>,
    /// Per touched sample, its nodes, while `cached`.
    nodes: Vec<Cell>,
    cached: bool,
    /// Every node counts as joined to the start ([`Wam::solution_pieces`]).
    pub(super) all_start: bool,
    pub(super) extra: Vec<Extra>,
}

impl Layer {
    /// Nodes on the grid: `samples * 8`; carried ones follow.
    pub(super) fn grid(&self) -> usize {
        self.samples * PER_SAMPLE
    }

    pub(super) fn link(&self, idx: usize) -> Link {
        if idx >= self.grid() {
            return self.extra[idx - self.grid()].link;
        }
        if self.all_start {
            return Link::Start;
        }
        match self.slot.get(idx / PER_SAMPLE) {
            Some(&s) if s != u32::MAX => Link::unpack(self.links[s as usize].1[idx % PER_SAMPLE]),
            _ => Link::Unreached,
        }
    }

    pub(super) fn reached(&self, idx: usize) -> bool {
        self.link(idx) != Link::Unreached
    }

    /// Sets the link of node `idx`, which must have been computed ([`Search::node`]).
    pub(super) fn set_link(&mut self, idx: usize, link: Link) {
        if idx >= self.grid() {
            let e = idx - self.grid();
            self.extra[e].link = link;
            return;
        }
        let s = self.slot[idx / PER_SAMPLE] as usize;
        self.links[s].1[idx % PER_SAMPLE] = link.pack();
    }

    /// Every reached node, grid nodes by swivel sample then branch, carried ones last.
    pub(super) fn reached_nodes(&self) -> Vec<usize> {
        let mut touched: Vec<&(u32, [u32; PER_SAMPLE])> = self.links.iter().collect();
        touched.sort_by_key(|c| c.0);
        let mut out = Vec::new();
        for (k, links) in touched {
            for (j, &l) in links.iter().enumerate() {
                if l != 0 || self.all_start {
                    out.push(*k as usize * PER_SAMPLE + j);
                }
            }
        }
        out.extend(
            (0..self.extra.len())
                .filter_map(|e| (self.extra[e].link != Link::Unreached).then_some(self.grid() + e)),
        );
        out
    }

    /// Samples whose nodes are cached.
    pub(super) fn cached_samples(&self) -> usize {
        self.nodes.len()
    }

    /// Frees the node cache (nodes are recomputed where asked again).
    pub(super) fn drop_nodes(&mut self) {
        self.nodes = Vec::new();
        self.cached = false;
    }
}

/// The graph of one segment: how its nodes are computed and joined.
pub(super) struct Search<'a, 'm> {
    pub(super) wam: &'a Wam<'m>,
    pub(super) from: Transform,
    pub(super) to: Transform,
    pub(super) sub_poses: usize,
    pub(super) samples: usize,
    pub(super) hint: Vec<f64>,
    pub(super) th: [f64; 7],
    /// Asked during long work: true ends it with [`Error::Cancelled`].
    pub(super) stop: Stop<'a>,
}

impl Search<'_, '_> {
    /// [`Error::Cancelled`] once the stop hook asks for it.
    pub(super) fn check_stop(&self) -> Result<()> {
        if (self.stop)() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }

    pub(super) fn layer(&self, pose: &Transform) -> Result<Layer> {
        let goal = self.wam.prepare(pose)?;
        Ok(Layer {
            frame: goal.frame,
            goal,
            samples: self.samples,
            slot: Vec::new(),
            links: Vec::new(),
            nodes: Vec::new(),
            cached: true,
            all_start: false,
            extra: Vec::new(),
        })
    }

    pub(super) fn phi(&self, k: usize) -> f64 {
        2.0 * PI * k as f64 / self.samples as f64
    }

    /// The within-limits configurations at swivel `phi` (by branch index).
    pub(super) fn solutions(&self, layer: &Layer, phi: f64) -> Cell {
        self.configurations(layer, phi, true)
    }

    /// The configurations at swivel `phi` (by branch index), only those
    /// within limits when `within_only`.
    pub(super) fn configurations(&self, layer: &Layer, phi: f64, within_only: bool) -> Cell {
        let mut out = [None; PER_SAMPLE];
        let Some(frame) = &layer.frame else {
            return out;
        };
        let raws = self
            .wam
            .raw_at_swivel(&layer.goal, frame, phi, None, &self.th);
        for (j, r) in raws.as_slice().iter().enumerate() {
            // The graph uses only the configuration and whether it is
            // within limits: no cost is computed.
            let c = self.wam.evaluate(r, &self.hint, &Cost::Custom(&|_| 0.0));
            if c.within || !within_only {
                out[j] = Some(c.q);
            }
        }
        out
    }

    /// Node `index` of `layer`, computed (and its sample touched) on first use.
    pub(super) fn node(&self, layer: &mut Layer, index: usize) -> Option<[f64; 7]> {
        let grid = layer.grid();
        if index >= grid {
            return layer.extra.get(index - grid).map(|e| e.q);
        }
        let k = index / PER_SAMPLE;
        if layer.slot.is_empty() {
            layer.slot = vec![u32::MAX; self.samples];
        }
        let j = index % PER_SAMPLE;
        if layer.slot[k] == u32::MAX {
            layer.slot[k] = layer.links.len() as u32;
            layer.links.push((k as u32, [0; PER_SAMPLE]));
            if layer.cached {
                let c = self.solutions(layer, self.phi(k));
                layer.nodes.push(c);
                return c[j];
            }
        }
        match layer.nodes.get(layer.slot[k] as usize) {
            Some(c) => c[j],
            None => self.solutions(layer, self.phi(k))[j],
        }
    }

    /// The within-limits configuration of branch `j` at swivel `phi` (the
    /// branch's elbow alone is solved).
    fn branch_solution(&self, layer: &Layer, phi: f64, j: usize) -> Option<[f64; 7]> {
        let frame = layer.frame.as_ref()?;
        let elbow = j / 4;
        if elbow >= layer.goal.elbows.as_slice().len() {
            return None;
        }
        let raws = self
            .wam
            .raw_at_swivel(&layer.goal, frame, phi, Some(elbow), &self.th);
        let r = raws.as_slice().get(j % 4)?;
        let c = self.wam.evaluate(r, &self.hint, &Cost::Custom(&|_| 0.0));
        c.within.then_some(c.q)
    }

    /// Whether `(phi_a, a)` and `(phi_b, b)` of branch `j` on one sub-pose
    /// are joined, halving the swivel interval while they are far apart.
    pub(super) fn joined(
        &self,
        layer: &Layer,
        a: (f64, &[f64; 7]),
        b: (f64, &[f64; 7]),
        j: usize,
    ) -> bool {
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
            let Some(qm) = self.branch_solution(layer, pm, j) else {
                return false;
            };
            stack.push((pa, qa, pm, qm, depth - 1));
            stack.push((pm, qm, pb, qb, depth - 1));
        }
        true
    }

    /// The nodes at the two swivel samples next to grid node `idx` that are
    /// joined to it: within a step, or of its branch and joined by
    /// [`Search::joined`] (the fast motion near the wrist singularity).
    /// `skip(layer, i2)` leaves a node out before it is compared.
    pub(super) fn neighbours(
        &self,
        layer: &mut Layer,
        idx: usize,
        skip: impl Fn(&Layer, usize) -> bool,
    ) -> Few<usize, 16> {
        let mut out = Few::default();
        let n = self.samples;
        let h = 2.0 * PI / n as f64;
        let (k, j) = (idx / PER_SAMPLE, idx % PER_SAMPLE);
        let Some(q) = self.node(layer, idx) else {
            return out;
        };
        for dk in [n - 1, 1] {
            let k2 = (k + dk) % n;
            let phi2 = self.phi(k) + if dk == 1 { h } else { -h };
            for j2 in 0..PER_SAMPLE {
                let i2 = k2 * PER_SAMPLE + j2;
                if skip(layer, i2) {
                    continue;
                }
                let Some(q2) = self.node(layer, i2) else {
                    continue;
                };
                if distance(&q, &q2) <= STEP
                    || (j2 == j && self.joined(layer, (self.phi(k), &q), (phi2, &q2), j))
                {
                    out.push(i2);
                }
            }
        }
        out
    }

    /// The nodes of `layer` at the two swivel samples around `phi0` joined
    /// to the off-grid configuration `q0` (branch `j0`; any branch within a
    /// step).
    pub(super) fn around(
        &self,
        layer: &mut Layer,
        q0: &[f64; 7],
        phi0: f64,
        j0: usize,
    ) -> Vec<usize> {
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

    /// Links the nodes of `next` (sub-pose `i`) joined to the reached node
    /// `idx` of `prev`: a node of `next` at the same or a neighbouring
    /// swivel sample within a step, else the node carried over by
    /// [`Search::carry`] and the grid nodes joined to it. Pushes every node
    /// of `next` reached first here (and a carried node joined to no grid
    /// node, which goes on itself) onto `queue`.
    pub(super) fn link_next(
        &self,
        prev: &mut Layer,
        next: &mut Layer,
        idx: usize,
        i: usize,
        queue: &mut Vec<usize>,
    ) -> Result<()> {
        let grid = prev.grid();
        if !prev.reached(idx) || (idx >= grid && !prev.extra[idx - grid].alone) {
            return Ok(());
        }
        let Some(q) = self.node(prev, idx) else {
            return Ok(());
        };
        let n = self.samples;
        let mut linked = false;
        if idx < grid {
            let k = idx / PER_SAMPLE;
            for k2 in [(k + n - 1) % n, k, (k + 1) % n] {
                for j2 in 0..PER_SAMPLE {
                    let i2 = k2 * PER_SAMPLE + j2;
                    if self
                        .node(next, i2)
                        .is_some_and(|q2| distance(&q, &q2) <= STEP)
                    {
                        linked = true;
                        if !next.reached(i2) {
                            next.set_link(i2, Link::Below(idx));
                            queue.push(i2);
                        }
                    }
                }
            }
        }
        if !linked {
            let s = i as f64 / self.sub_poses as f64;
            let h = 1.0 / self.sub_poses as f64;
            if let Some((phi, q2, j)) = self.carry(&q, s - h, s, REFINE_DEPTH)? {
                self.add_extra(next, q2, phi, j, idx, queue);
            }
        }
        Ok(())
    }

    /// Adds the carried configuration `q` (swivel `phi`, branch `j`) to
    /// `next`, linked to `from` below, and links the grid nodes joined to it;
    /// one within 1e-9 rad of an earlier carried node is not added again.
    fn add_extra(
        &self,
        next: &mut Layer,
        q: [f64; 7],
        phi: f64,
        j: usize,
        from: usize,
        queue: &mut Vec<usize>,
    ) {
        if next.extra.iter().any(|e| distance(&e.q, &q) <= 1e-9) {
            return;
        }
        let index = next.grid() + next.extra.len();
        let joined = self.around(next, &q, phi, j);
        let alone = joined.is_empty();
        next.extra.push(Extra {
            q,
            alone,
            link: Link::Below(from),
        });
        if alone {
            queue.push(index);
        }
        for i2 in joined {
            if !next.reached(i2) {
                next.set_link(i2, Link::Same(index));
                queue.push(i2);
            }
        }
    }

    /// The solution of `layer` at swivel `phi` nearest `q` (limits ignored,
    /// so that a configuration on a limit finds its branch): its largest
    /// joint difference from `q` and its branch index.
    pub(super) fn nearest(&self, layer: &Layer, q: &[f64; 7], phi: f64) -> Option<(f64, usize)> {
        self.configurations(layer, phi, false)
            .iter()
            .enumerate()
            .filter_map(|(j, c)| c.map(|c| (distance(q, &c), j)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The pose at the fraction `s` of the segment.
    pub(super) fn pose_at(&self, s: f64) -> Transform {
        interpolate(&self.from, &self.to, s)
    }

    /// `q` (on the pose at fraction `s_a`) carried to the pose at `s_b`: the
    /// within-limits solution there at the swivel angle of `q` nearest `q`,
    /// when within a step; else through the pose halfway, up to `depth`
    /// halvings. Returns its swivel angle, configuration and branch index.
    pub(super) fn carry(
        &self,
        q: &[f64; 7],
        s_a: f64,
        s_b: f64,
        depth: usize,
    ) -> Result<Option<(f64, [f64; 7], usize)>> {
        self.check_stop()?;
        let layer = self.layer(&self.pose_at(s_b))?;
        let Some(frame) = layer.frame else {
            return Ok(None);
        };
        if layer.goal.elbows.as_slice().is_empty() {
            // The wrist centre is out of reach there: no solution to carry to.
            return Ok(None);
        }
        let phi = self.wam.swivel_in(q, &frame);
        let nearest = self
            .solutions(&layer, phi)
            .iter()
            .enumerate()
            .filter_map(|(j, c)| c.map(|c| (distance(q, &c), c, j)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((d, c, j)) = nearest {
            if d <= STEP {
                return Ok(Some((phi, c, j)));
            }
        }
        // Degenerate swivel parametrisation (a singularity): Newton steps.
        let pose = self.pose_at(s_b);
        if let Some(c) = newton(self.wam.model, q, &pose) {
            let phi = self.wam.swivel_in(&c, &frame);
            if distance(q, &c) <= STEP && self.wam.model.within_limits(&c, 0.0) {
                let j = self.nearest(&layer, &c, phi).map_or(0, |(_, j)| j);
                return Ok(Some((phi, c, j)));
            }
        }
        if depth == 0 {
            return Ok(None);
        }
        let s_m = 0.5 * (s_a + s_b);
        match self.carry(q, s_a, s_m, depth - 1)? {
            Some((_, m, _)) => self.carry(&m, s_m, s_b, depth - 1),
            None => Ok(None),
        }
    }
}

/// Largest joint difference \[rad\].
pub(super) fn distance(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `x` wrapped into `(-pi, pi]`.
fn wrap(x: f64) -> f64 {
    crate::kinematics::task::wrap_angle(x)
}
