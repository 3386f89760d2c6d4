//! The order in which the sampled graph of [`super`] is explored: deepest
//! sub-pose first. A node reached at sub-pose `i` is expanded (its
//! neighbours along the swivel at `i`, its partners at `i + 1`) before any
//! node of an earlier sub-pose, so a band that goes on through the segment
//! is followed with a few swivel samples per sub-pose; the band around a
//! node is explored only as far as it takes to find a node that goes on.
//! Once every reachable node has been expanded the reached set of each
//! sub-pose is the one a sub-pose-by-sub-pose flood finds (the links of a
//! node depend on the node and its sub-poses alone), so a vanishing band is
//! reported at the same sub-pose; only the order, and so which path is
//! found first, differs. Where every reachable node is wanted anyway (the
//! pieces reached, a graph path for an independent check), the
//! sub-pose-by-sub-pose flood itself runs ([`flood_all`]): the same work,
//! and breadth-first links.

use super::graph::{distance, Extra, Layer, Link, Search};
use crate::error::Result;

/// Nodes expanded between two questions to the stop hook.
const STOP_EVERY: usize = 64;

/// Swivel samples whose nodes stay cached over all sub-poses (about 32 MB);
/// past it, the caches of the sub-poses below the deepest two are dropped
/// (their nodes recomputed where asked again).
const CACHE_SAMPLES: usize = 1 << 16;

/// When the search ends.
pub(super) enum Until<'t> {
    /// A node of the last sub-pose is reached: then the search descends
    /// along the swivel from it towards the start ([`Search::descend`]).
    Arrival,
    /// A node of the last sub-pose for which the test holds is reached
    /// (its index and configuration).
    Target(&'t dyn Fn(usize, &[f64; 7]) -> bool),
}

/// How a search ended.
pub(super) enum Outcome {
    /// The layers (the last one reached) and the node of the last one the
    /// search ended on (the target, or the end of the descent; `None` when
    /// every node was expanded, or no target was reached).
    Reached(Vec<Layer>, Option<usize>),
    /// No node of this sub-pose is joined to the start.
    Vanished(usize),
}

/// The reached nodes of one sub-pose still to expand: first onward (to
/// the next sub-pose), then along the swivel.
#[derive(Default)]
struct Pending {
    onward: Vec<usize>,
    along: Vec<usize>,
}

/// Explores the graph from `start` (within limits) until `until` holds.
/// Each reached node is first linked to the next sub-pose; its neighbours
/// along the swivel are explored only when no deeper node is left to
/// expand.
pub(super) fn explore(
    search: &Search<'_, '_>,
    start: &[f64; 7],
    until: Until<'_>,
) -> Result<Outcome> {
    let last = search.sub_poses;
    let mut first = search.layer(&search.from)?;
    let seeds = seed_start(search, &mut first, start);
    let mut layers = vec![first];
    let mut pending = vec![Pending {
        onward: seeds,
        along: Vec::new(),
    }];
    let (mut top, mut expanded) = (0, 0);
    let mut fresh = Vec::new();
    loop {
        while top > 0 && pending[top].onward.is_empty() && pending[top].along.is_empty() {
            top -= 1;
        }
        if top == last && matches!(until, Until::Arrival) {
            let arrival = pending[last].onward[0];
            let end = search.descend(&mut layers[last], arrival, start);
            return Ok(Outcome::Reached(layers, Some(end)));
        }
        let i = top;
        let (idx, onward) = match pending[i].onward.pop() {
            Some(idx) => (idx, true),
            None => match pending[i].along.pop() {
                Some(idx) => (idx, false),
                None => break,
            },
        };
        expanded += 1;
        if expanded % STOP_EVERY == 0 {
            search.check_stop()?;
            trim_caches(&mut layers, top);
        }
        fresh.clear();
        let at = if onward && i < last {
            if layers.len() == i + 1 {
                layers.push(search.layer(&search.pose_at((i + 1) as f64 / last as f64))?);
                pending.push(Pending::default());
            }
            let (below, above) = layers.split_at_mut(i + 1);
            search.link_next(&mut below[i], &mut above[0], idx, i + 1, &mut fresh)?;
            pending[i].along.push(idx);
            i + 1
        } else {
            if onward {
                pending[i].along.push(idx);
                continue;
            }
            if idx < layers[i].grid() {
                let skip = |l: &Layer, i2: usize| l.reached(i2);
                fresh.extend_from_slice(search.neighbours(&mut layers[i], idx, skip).as_slice());
                for &i2 in &fresh {
                    layers[i].set_link(i2, Link::Same(idx));
                }
            }
            i
        };
        if let Until::Target(test) = until {
            if at == last {
                let hit = fresh.iter().copied().find(|&n| {
                    search
                        .node(&mut layers[last], n)
                        .is_some_and(|q| test(n, &q))
                });
                if hit.is_some() {
                    return Ok(Outcome::Reached(layers, hit));
                }
            }
        }
        top = top.max(if fresh.is_empty() { i } else { at });
        pending[at].onward.append(&mut fresh);
    }
    let reached_last = layers.len() == last + 1 && !layers[last].reached_nodes().is_empty();
    if !reached_last {
        let deepest = (0..layers.len())
            .rev()
            .find(|&i| !layers[i].reached_nodes().is_empty())
            .unwrap_or(0);
        return Ok(Outcome::Vanished(deepest + 1));
    }
    Ok(Outcome::Reached(layers, None))
}

/// Every node joined to `start` (within limits), sub-pose by sub-pose:
/// each sub-pose flooded along the swivel (breadth first) before its
/// reached nodes are linked to the next, whose nodes are then computed
/// only where touched and the previous sub-pose's node cache dropped. The
/// reached sets are those of [`explore`] run to the end; the tree of links
/// (and so [`Search::walk_to`]'s paths) is the breadth-first one, whose
/// links keep close to the segment.
pub(super) fn flood_all(search: &Search<'_, '_>, start: &[f64; 7]) -> Result<Outcome> {
    let last = search.sub_poses;
    let mut first = search.layer(&search.from)?;
    let seeds = seed_start(search, &mut first, start);
    flood(search, &mut first, seeds)?;
    let mut layers = vec![first];
    for i in 1..=last {
        let mut next = search.layer(&search.pose_at(i as f64 / last as f64))?;
        let prev = layers.last_mut().expect("layer 0 is pushed first");
        let mut queue = Vec::new();
        for idx in prev.reached_nodes() {
            search.link_next(prev, &mut next, idx, i, &mut queue)?;
        }
        if next.reached_nodes().is_empty() {
            return Ok(Outcome::Vanished(i));
        }
        flood(search, &mut next, queue)?;
        prev.drop_nodes();
        layers.push(next);
    }
    Ok(Outcome::Reached(layers, None))
}

/// The nodes of the first sub-pose joined to `start`, linked to it; the
/// start itself, carried, when none is (near a singularity, where the
/// samples around it are farther than a step), rather than a band reported
/// vanishing at the first sub-pose.
fn seed_start(search: &Search<'_, '_>, first: &mut Layer, start: &[f64; 7]) -> Vec<usize> {
    let phi0 = first.frame.map_or(0.0, |f| search.wam.swivel_in(start, &f));
    let j0 = search.nearest(first, start, phi0).map_or(0, |(_, j)| j);
    let mut seeds = search.around(first, start, phi0, j0);
    for &i in &seeds {
        first.set_link(i, Link::Start);
    }
    if seeds.is_empty() {
        seeds.push(first.grid());
        first.extra.push(Extra {
            q: *start,
            alone: true,
            link: Link::Start,
        });
    }
    seeds
}

/// Floods `layer` along the swivel from `queue` (breadth first; carried
/// nodes are not flooded, their grid partners were linked when they were
/// added), each node linked to the one it was reached from.
fn flood(search: &Search<'_, '_>, layer: &mut Layer, queue: Vec<usize>) -> Result<()> {
    let skip = |_: &(), l: &Layer, i2: usize| l.reached(i2);
    let link = |_: &mut (), l: &mut Layer, idx: usize, i2: usize| l.set_link(i2, Link::Same(idx));
    spread(search, layer, queue, &mut (), skip, link)
}

/// Breadth first along the swivel of `layer` from the grid nodes `queue`:
/// each node's joined neighbours ([`Search::neighbours`]) not left out by
/// `skip(state, layer, i2)` are handed to `join(state, layer, from, i2)`
/// and expanded in turn; the stop hook is asked every [`STOP_EVERY`]
/// nodes. The one walk of [`flood`] and [`Search::pieces`].
fn spread<S>(
    search: &Search<'_, '_>,
    layer: &mut Layer,
    queue: Vec<usize>,
    state: &mut S,
    skip: impl Fn(&S, &Layer, usize) -> bool,
    mut join: impl FnMut(&mut S, &mut Layer, usize, usize),
) -> Result<()> {
    let mut queue = std::collections::VecDeque::from(queue);
    let mut expanded = 0;
    while let Some(idx) = queue.pop_front() {
        if idx >= layer.grid() {
            continue;
        }
        expanded += 1;
        if expanded % STOP_EVERY == 0 {
            search.check_stop()?;
        }
        let joined = search.neighbours(layer, idx, |l, i2| skip(state, l, i2));
        for &i2 in joined.as_slice() {
            join(state, layer, idx, i2);
            queue.push_back(i2);
        }
    }
    Ok(())
}

/// Drops the node caches of the sub-poses below `top - 1` once more than
/// [`CACHE_SAMPLES`] samples are cached.
fn trim_caches(layers: &mut [Layer], top: usize) {
    if layers.iter().map(Layer::cached_samples).sum::<usize>() <= CACHE_SAMPLES {
        return;
    }
    for layer in layers.iter_mut().take(top.saturating_sub(1)) {
        layer.drop_nodes();
    }
}

impl Search<'_, '_> {
    /// One reached node per connected piece of `layer`'s reached nodes,
    /// joined as the search joins them ([`spread`]); a carried
    /// node not joined to a grid node is a piece of its own.
    pub(super) fn pieces(&self, layer: &mut Layer) -> Result<Vec<[f64; 7]>> {
        let grid = layer.grid();
        let mut seen = vec![false; grid];
        let mut out = Vec::new();
        let firsts: Vec<usize> = if layer.all_start {
            (0..grid).collect()
        } else {
            layer.reached_nodes()
        };
        for first in firsts {
            if first >= grid {
                if layer.extra[first - grid].alone {
                    out.push(layer.extra[first - grid].q);
                }
                continue;
            }
            if seen[first] {
                continue;
            }
            let Some(q0) = self.node(layer, first) else {
                continue;
            };
            out.push(q0);
            seen[first] = true;
            let skip = |seen: &Vec<bool>, l: &Layer, i2: usize| seen[i2] || !l.reached(i2);
            let mark = |seen: &mut Vec<bool>, _: &mut Layer, _: usize, i2: usize| seen[i2] = true;
            spread(self, layer, vec![first], &mut seen, skip, mark)?;
        }
        Ok(out)
    }

    /// From the reached node `idx` of the last sub-pose (`layer`), steps
    /// along the swivel to a joined node nearer `start` while one of the
    /// neighbours is (a descent to the nearest configuration of the piece
    /// locally, reached from `idx`); the node it ends on.
    pub(super) fn descend(&self, layer: &mut Layer, mut idx: usize, start: &[f64; 7]) -> usize {
        let grid = layer.grid();
        let gap = |s: &Self, l: &mut Layer, i: usize| {
            s.node(l, i).map_or(f64::INFINITY, |q| distance(&q, start))
        };
        let mut here = gap(self, layer, idx);
        while idx < grid {
            let next = self.neighbours(layer, idx, |_, _| false);
            let best = next
                .as_slice()
                .iter()
                .map(|&i| (i, gap(self, layer, i)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((i, d)) if d < here => {
                    if !layer.reached(i) {
                        layer.set_link(i, Link::Same(idx));
                    }
                    (idx, here) = (i, d);
                }
                _ => break,
            }
        }
        idx
    }

    /// The path back from node `idx` of the last sub-pose: per sub-pose,
    /// the node it leaves that sub-pose from.
    pub(super) fn walk_back(&self, layers: &mut [Layer], mut idx: usize) -> Vec<Vec<f64>> {
        let last = layers.len() - 1;
        let mut path = vec![Vec::new(); layers.len()];
        let mut i = last;
        path[i] = self
            .node(&mut layers[i], idx)
            .map_or_else(Vec::new, |q| q.to_vec());
        // Every link points to a node reached earlier, so this ends.
        loop {
            match layers[i].link(idx) {
                Link::Same(p) => idx = p,
                Link::Below(p) => {
                    i -= 1;
                    idx = p;
                    path[i] = self
                        .node(&mut layers[i], idx)
                        .map_or_else(Vec::new, |q| q.to_vec());
                }
                Link::Start | Link::Unreached => break,
            }
        }
        path
    }

    /// Every node of the graph path from the start to node `idx` of the
    /// last layer, in order: `(sub-pose, configuration)`, consecutive
    /// entries joined by one link (the same sub-pose: neighbouring swivel
    /// samples or a refined join; consecutive sub-poses: within a step or
    /// carried).
    pub(super) fn walk_to(&self, layers: &mut [Layer], mut idx: usize) -> Vec<(usize, [f64; 7])> {
        let mut i = layers.len() - 1;
        let mut out = Vec::new();
        // Every link points to a node reached earlier, so this ends.
        loop {
            if let Some(q) = self.node(&mut layers[i], idx) {
                out.push((i, q));
            }
            match layers[i].link(idx) {
                Link::Same(p) => idx = p,
                Link::Below(p) => {
                    i -= 1;
                    idx = p;
                }
                Link::Start | Link::Unreached => break,
            }
        }
        out.reverse();
        out
    }
}
