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
//! edges are bisected in turn. Resolution, honestly: the margin argument
//! assumes the motion over a span is about linear in the free value (true
//! once the spans are short, not near a singularity of the branch), and
//! halving stops after [`HOLE_DEPTH`] levels, so a hole narrower than
//! `spacing / 2^HOLE_DEPTH` next to a singularity can still be missed; the
//! property test samples every band at 2e-3 rad.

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
    /// bisection steps, and the spans between samples and edges halved
    /// where a hole narrower than the spacing could hide (see the module);
    /// a window narrower than the sample spacing with a solution can be
    /// missed (a band is never claimed where there is none, to the
    /// module's resolution). SRS bands that cross `pi` are joined (their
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
            if periodic && intervals.len() > 1 && grid[0][b].is_some() && grid[n][b].is_some() {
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
