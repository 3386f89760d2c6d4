//! The feasible bands of a 7R arm's free parameter ([`SevenR::feasible_bands`]):
//! per branch, the free values with a within-limits solution of that
//! branch (the analogue of the WAM's bands, thesis section 6.2).
//!
//! The domain is sampled; each run of feasible samples becomes a band whose
//! outer edges are found by bisection. Inside a run, a hole (an infeasible
//! window narrower than the spacing, issue 26 E15) can hide between two
//! feasible samples, or between an edge and the sample next to it (the
//! bisection finds *a* crossing). Where it could, the span is halved until
//! it cannot: the limit margin of a branch's solution (its distance to the
//! nearest limit) falls by at most about the joints' motion over the span,
//! so a span whose ends' margins add up to more than twice that motion has
//! no hole (`could_dip`); a midpoint with no solution is a hole, whose
//! edges are bisected in turn. The margin argument assumes the motion over
//! a span is about linear in the free value, which fails next to a fold
//! of the free parameter where two roots meet (issue 26 E15's Panda case:
//! a hole of 4e-3 rad passed it), so every band is then scanned at
//! [`HOLE_RESOLUTION`] and cut wherever a scanned value has no solution of
//! its branch (the cut's edges bisected); runs of scanned values with a
//! solution that no band holds (windows the samples missed) become bands
//! too. Resolution, honestly: a window
//! without a solution inside a reported band is narrower than
//! [`HOLE_RESOLUTION`] (a wider one holds a scanned value), and so is a
//! window with one outside every band; the property
//! test samples every band at 2e-3 rad and finds no two neighbouring
//! samples without one.

use std::f64::consts::PI;

use super::family::Family7;
use super::solver::{branch_index, FreeBand, SevenR};
use crate::analytic::closed_form::check_samples;
use crate::analytic::solution::{max_change, Branch};
use crate::error::Result;
use crate::model::Transform;

/// Bisection steps to a band edge (`spacing / 2^30`).
const EDGE_BISECTIONS: usize = 30;

/// Most halvings of a span looking for a hole inside it.
pub const HOLE_DEPTH: usize = 12;

/// The resolution of the bands \[rad\]: after refinement, every band is
/// scanned at free values at most this far apart and cut wherever one has
/// no solution of its branch, so that a window of free values without
/// one inside a reported band is narrower than this (issue 26 E15).
pub const HOLE_RESOLUTION: f64 = 1e-3;

/// A branch's within-limits solution at a free value: its limit margin
/// (the largest among the solutions of that branch) \[rad\], the
/// configuration, its distance to the nearest other solution of the pose
/// there (any branch, within limits or not; infinite when alone) \[rad,
/// largest joint change\], and that nearest solution (`None` when alone).
#[derive(Debug, Clone, Copy)]
struct Feasible {
    margin: f64,
    q: [f64; 7],
    gap: f64,
    partner: Option<[f64; 7]>,
}

/// One branch of one pose: evaluates it at free values.
struct Branchwise<'a> {
    solver: &'a SevenR,
    goal: &'a Transform,
    near: &'a [f64],
    b: usize,
}

impl Branchwise<'_> {
    fn at(&self, free: f64) -> Option<Feasible> {
        solutions_at(self.solver, self.goal, free, self.near)[self.b]
    }

    /// Bisection between `inside` (feasible) and `out` (not): the last
    /// feasible value found next to the crossing, and its solution.
    fn edge(&self, inside: (f64, Feasible), mut out: f64) -> (f64, Feasible) {
        let mut inside = inside;
        for _ in 0..EDGE_BISECTIONS {
            let mid = 0.5 * (inside.0 + out);
            match self.at(mid) {
                Some(p) => inside = (mid, p),
                None => out = mid,
            }
        }
        inside
    }

    /// The feasible intervals of `[a, b]` (both ends feasible, `a <= b`),
    /// pushed onto `out` in order: the span halved while a hole could hide
    /// in it, a hole's edges bisected.
    fn span(
        &self,
        a: (f64, Feasible),
        b: (f64, Feasible),
        depth: usize,
        out: &mut Vec<(f64, f64)>,
    ) {
        if depth >= HOLE_DEPTH || !could_dip(&a.1, &b.1) {
            push_interval(out, a.0, b.0);
            return;
        }
        let m = 0.5 * (a.0 + b.0);
        match self.at(m) {
            Some(p) => {
                self.span(a, (m, p), depth + 1, out);
                self.span((m, p), b, depth + 1, out);
            }
            None => {
                let left = self.edge(a, m);
                let right = self.edge(b, m);
                self.span(a, left, depth + 1, out);
                self.span(right, b, depth + 1, out);
            }
        }
    }
}

/// The free values of the scan of [`HOLE_RESOLUTION`] over a domain, and
/// per value, per branch index, its best within-limits solution.
struct Scan {
    lo: f64,
    step: f64,
    points: Vec<[Option<Feasible>; 8]>,
}

impl Scan {
    fn new(solver: &SevenR, goal: &Transform, near: &[f64], (lo, hi): (f64, f64)) -> Scan {
        let n = ((hi - lo) / HOLE_RESOLUTION).ceil().max(1.0) as usize;
        let step = (hi - lo) / n as f64;
        let points = (0..=n)
            .map(|i| solutions_at(solver, goal, lo + step * i as f64, near))
            .collect();
        Scan { lo, step, points }
    }

    fn x(&self, i: usize) -> f64 {
        self.lo + self.step * i as f64
    }

    /// The scanned values strictly inside `(a, b)` and their entries of branch `b`.
    fn inside(
        &self,
        a: f64,
        b: f64,
        branch: usize,
    ) -> impl Iterator<Item = (f64, Option<Feasible>)> + '_ {
        let first = (((a - self.lo) / self.step).floor().max(0.0) as usize).min(self.points.len());
        self.points[first..]
            .iter()
            .enumerate()
            .map(move |(i, p)| (self.x(first + i), p[branch]))
            .skip_while(move |(x, _)| *x <= a)
            .take_while(move |(x, _)| *x < b)
    }
}

impl Branchwise<'_> {
    /// `intervals` joined by the runs of scanned values with a solution of
    /// the branch that no interval holds (windows narrower than the
    /// samples' spacing that the samples missed), each run's edges bisected
    /// towards the scanned values around it without one (to the domain's
    /// ends, or to a neighbour that an interval holds): a window with a
    /// solution wider than the scan's spacing is not missed. Sorted, the
    /// intervals that meet joined.
    fn add_missed(&self, scan: &Scan, mut intervals: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        let held = |v: &[(f64, f64)], x: f64| v.iter().any(|&(a, b)| a <= x && x <= b);
        let last = scan.points.len() - 1;
        let free =
            |i: usize, v: &[(f64, f64)]| scan.points[i][self.b].filter(|_| !held(v, scan.x(i)));
        let mut found = Vec::new();
        let mut i = 0;
        while i <= last {
            let Some(first) = free(i, &intervals) else {
                i += 1;
                continue;
            };
            let mut j = i;
            while j < last && free(j + 1, &intervals).is_some() {
                j += 1;
            }
            let end = scan.points[j][self.b].expect("a run with solutions");
            let outward = |k: usize, at: (f64, Feasible)| {
                if scan.points[k][self.b].is_some() {
                    scan.x(k)
                } else {
                    self.edge(at, scan.x(k)).0
                }
            };
            let lo = if i == 0 {
                scan.x(0)
            } else {
                outward(i - 1, (scan.x(i), first))
            };
            let hi = if j == last {
                scan.x(last)
            } else {
                outward(j + 1, (scan.x(j), end))
            };
            found.push((lo, hi));
            i = j + 1;
        }
        if found.is_empty() {
            return intervals;
        }
        intervals.extend(found);
        intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = Vec::new();
        for (a, b) in intervals {
            push_interval(&mut out, a, b);
        }
        out
    }

    /// `intervals` cut at every scanned value without a solution of the
    /// branch, each cut's edges bisected: what is left holds no window
    /// without one wider than the scan's spacing (such a window holds a
    /// scanned value).
    fn cut_holes(&self, scan: &Scan, intervals: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for (lo, hi) in intervals {
            let (mut run_lo, mut last, mut hole) = (lo, None, None);
            for (x, p) in scan.inside(lo, hi, self.b) {
                match (p, hole) {
                    (Some(p), None) => last = Some((x, p)),
                    (Some(p), Some(bad)) => {
                        run_lo = self.edge((x, p), bad).0;
                        (last, hole) = (Some((x, p)), None);
                    }
                    (None, None) => {
                        let inside = last.or_else(|| self.at(lo).map(|f| (lo, f)));
                        if let Some(inside) = inside {
                            push_interval(&mut out, run_lo, self.edge(inside, x).0);
                        }
                        (last, hole) = (None, Some(x));
                    }
                    (None, Some(_)) => hole = Some(x),
                }
            }
            match hole {
                None => push_interval(&mut out, run_lo, hi),
                Some(bad) => {
                    if let Some(p) = self.at(hi) {
                        push_interval(&mut out, self.edge((hi, p), bad).0, hi);
                    }
                }
            }
        }
        out
    }
}

/// Whether a hole could hide between two feasible points of a branch
/// (see the module): with `m` the largest joint motion of the branch's
/// solution between them and `p` that of its nearest other solution (at
/// least `m`), their limit margins add up to less than `2 m` (a limit can
/// be crossed in between), or their gaps to the nearest other solution add
/// up to less than `2 (m + p)` (the two roots can meet in between: a fold
/// of the free parameter, where the branch's solutions vanish, or a change
/// of branch label; near a fold the partner root moves much faster than
/// the branch's own, issue 26 E15's Panda case).
fn could_dip(a: &Feasible, b: &Feasible) -> bool {
    let m = max_change(&a.q, &b.q);
    let p = match (&a.partner, &b.partner) {
        (Some(x), Some(y)) => max_change(x, y).max(m),
        _ => m,
    };
    a.margin + b.margin < 2.0 * m || a.gap + b.gap < 2.0 * (m + p)
}

/// Per branch index, its best within-limits solution of `goal` at `free`
/// ([`best_of`]), fitted near `near`.
fn solutions_at(
    solver: &SevenR,
    goal: &Transform,
    free: f64,
    near: &[f64],
) -> [Option<Feasible>; 8] {
    let (raw, within) = solver.fitted(goal, free, near);
    let found: Vec<(Branch, [f64; 7])> = raw
        .items
        .as_slice()
        .iter()
        .map(|r| (r.branch, r.q))
        .collect();
    std::array::from_fn(|b| best_of(solver, &found, &within, b))
}

/// Appends `[lo, hi]` to `out`, joined to the last interval when they touch.
fn push_interval(out: &mut Vec<(f64, f64)>, lo: f64, hi: f64) {
    match out.last_mut() {
        Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
        _ => out.push((lo, hi)),
    }
}

/// The within-limits solution of branch index `b` with the largest margin
/// among `solutions` (branch and configuration, `within` flags alongside).
fn best_of(
    solver: &SevenR,
    solutions: &[(Branch, [f64; 7])],
    within: &[bool],
    b: usize,
) -> Option<Feasible> {
    let v = solver.model.variables();
    solutions
        .iter()
        .enumerate()
        .zip(within)
        .filter(|((_, (branch, _)), w)| **w && branch_index(branch) == b)
        .map(|((i, (_, q)), _)| Feasible {
            margin: (0..7)
                .map(|j| (q[j] - v[j].lower).min(v[j].upper - q[j]))
                .fold(f64::INFINITY, f64::min),
            ..nearest_other(solutions, i, q)
        })
        .max_by(|x, y| x.margin.total_cmp(&y.margin))
}

impl SevenR {
    /// The feasible bands of the free parameter for `goal`: per branch, the
    /// intervals of free values with a within-limits solution of that
    /// branch, sorted by branch index then `lo`. `samples` samples over the
    /// domain ([`SevenR::free_domain`]), each band edge refined by 30
    /// bisection steps, the spans between samples and edges halved
    /// where a hole narrower than the spacing could hide, and every band
    /// cut where a scan at [`HOLE_RESOLUTION`] finds no solution (see the
    /// module): a window without a solution inside a band is narrower than
    /// [`HOLE_RESOLUTION`], and a window with one is found where it is wider
    /// than that (the scan's runs that no band holds become bands). Cost: one solve per [`HOLE_RESOLUTION`] of
    /// the domain (about 6,300 on `[-pi, pi]`) besides the samples. SRS bands that cross `pi` are joined (their
    /// `hi` is then past `pi`).
    ///
    /// Errors: [`Error::ParameterOutOfRange`](crate::Error::ParameterOutOfRange) for `samples` outside
    /// `[4, 100000]`, [`Error::NonFinite`](crate::Error::NonFinite) for the goal.
    pub fn feasible_bands(&self, goal: &Transform, samples: usize) -> Result<Vec<FreeBand>> {
        crate::analytic::solution::check_goal(goal)?;
        check_samples(samples)?;
        let near = self.model.middle();
        let (lo, hi) = self.free_domain();
        let periodic = self.axes.family == Family7::Srs;
        let n = if periodic { samples } else { samples - 1 };
        let at = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
        // Per sample, per branch index: its best within-limits solution.
        let grid: Vec<[Option<Feasible>; 8]> = (0..=n)
            .map(|k| solutions_at(self, goal, at(k), &near))
            .collect();
        let scan = Scan::new(self, goal, &near, (lo, hi));
        let mut bands = Vec::new();
        // `b` is the branch index, `s` a sample: grid[s][b] the best solution.
        #[allow(clippy::needless_range_loop)]
        for b in 0..8 {
            let branch = label_of(b);
            let walker = Branchwise {
                solver: self,
                goal,
                near: &near,
                b,
            };
            let mut intervals: Vec<(f64, f64)> = Vec::new();
            let mut k = 0;
            while k <= n {
                let Some(first) = grid[k][b] else {
                    k += 1;
                    continue;
                };
                let start = k;
                while k < n && grid[k + 1][b].is_some() {
                    k += 1;
                }
                let mut prev = if start == 0 {
                    (lo, first)
                } else {
                    walker.edge((at(start), first), at(start - 1))
                };
                for s in start..=k {
                    let here = (at(s), grid[s][b].expect("a run of feasible samples"));
                    walker.span(prev, here, 0, &mut intervals);
                    prev = here;
                }
                if k < n {
                    let high = walker.edge(prev, at(k + 1));
                    walker.span(prev, high, 0, &mut intervals);
                }
                k += 1;
            }
            let mut intervals = walker.add_missed(&scan, walker.cut_holes(&scan, intervals));
            let ends = |v: &[(f64, f64)]| v[0].0 <= lo && v[v.len() - 1].1 >= hi;
            if periodic && intervals.len() > 1 && ends(&intervals) {
                // The first interval starts at `lo` and the last ends at
                // `hi`, the same free value a turn on: one band across `pi`.
                let last = intervals.pop().expect("two intervals");
                intervals[0] = (last.0, intervals[0].1 + 2.0 * PI);
            }
            bands.extend(
                intervals
                    .into_iter()
                    .map(|(lo, hi)| FreeBand { branch, lo, hi }),
            );
        }
        Ok(bands)
    }
}

/// A [`Feasible`] holding only the gap of `q` (entry `i` of `solutions`)
/// to its nearest other solution, and that solution.
fn nearest_other(solutions: &[(Branch, [f64; 7])], i: usize, q: &[f64; 7]) -> Feasible {
    let nearest = solutions
        .iter()
        .enumerate()
        .filter(|(o, _)| *o != i)
        .map(|(_, (_, p))| (max_change(q, p), *p))
        .min_by(|x, y| x.0.total_cmp(&y.0));
    Feasible {
        margin: f64::INFINITY,
        q: *q,
        gap: nearest.map_or(f64::INFINITY, |n| n.0),
        partner: nearest.map(|n| n.1),
    }
}

/// The branch of index `b` (inverse of `branch_index`).
fn label_of(b: usize) -> Branch {
    let sign = |bit: usize| if bit == 1 { -1 } else { 1 };
    Branch {
        elbow: sign((b >> 2) & 1),
        shoulder: sign((b >> 1) & 1),
        wrist: sign(b & 1),
    }
}
