//! The feasible bands of a WAM pose: for each joint, the values it takes
//! over the whole self-motion while every joint stays within its limits
//! (the "blue stripes" of the thesis's Figures 48-54, section 6.2).
//!
//! Each of the eight branches of [`Wam::raw_at_swivel`] is a closed curve in
//! joint space, continuous except where the shoulder or wrist passes through
//! its singularity. Along a branch the swivel angle is sampled; between two
//! samples within limits the joint values are taken as continuous when no
//! joint moves more than [`JUMP`] (the segment is halved until it does, or
//! declared a true jump); limit crossings are found by bisection; interior
//! extrema of each joint by golden-section search. Each band's edges come
//! with a configuration within limits that attains them.

use std::f64::consts::PI;

use super::optimise::golden;
use super::wam::{Wam, WamGoal};
use super::wam_swivel::{check_samples, SwivelFrame};
use crate::error::Result;
use crate::model::Transform;

/// Default number of swivel samples over a turn for the bands.
pub const WAM_BAND_SAMPLES: usize = 360;

/// Largest joint motion [rad] between two samples still taken as continuous.
const JUMP: f64 = 0.2;
/// Halvings of a segment before a large motion counts as a discontinuity.
const MAX_DEPTH: usize = 40;
/// Bisection steps to a limit crossing.
const BISECTIONS: usize = 50;

/// One band of one joint: the interval `[lo, hi]` [rad] and configurations
/// within limits, on the self-motion of the pose, attaining its two edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Lower edge [rad].
    pub lo: f64,
    /// Upper edge [rad].
    pub hi: f64,
    /// A configuration within limits reaching the pose with `q[j] = lo`.
    pub q_lo: Vec<f64>,
    /// A configuration within limits reaching the pose with `q[j] = hi`.
    pub q_hi: Vec<f64>,
}

/// A point of a branch: swivel angle, variables, limit flag.
#[derive(Debug, Clone, Copy)]
struct Pt {
    phi: f64,
    q: [f64; 7],
    within: bool,
}

/// Per joint: lowest and highest value seen with their configurations.
type Extent = [(f64, [f64; 7], f64, [f64; 7]); 7];

/// Accumulates continuous runs of one branch and the finished extents.
#[derive(Default)]
struct Collector {
    run: Option<Extent>,
    done: Vec<Extent>,
}

impl Collector {
    fn extend(&mut self, p: &Pt) {
        let run = self.run.get_or_insert_with(|| [(p.q[0], p.q, p.q[0], p.q); 7]);
        for (j, e) in run.iter_mut().enumerate() {
            if p.q[j] < e.0 {
                (e.0, e.1) = (p.q[j], p.q);
            }
            if p.q[j] > e.2 {
                (e.2, e.3) = (p.q[j], p.q);
            }
        }
    }

    fn flush(&mut self) {
        if let Some(run) = self.run.take() {
            self.done.push(run);
        }
    }
}

/// One branch being traced.
struct Tracer<'a, 'm> {
    wam: &'a Wam<'m>,
    g: &'a WamGoal,
    frame: &'a SwivelFrame,
    branch: usize,
    th: [f64; 7],
    hint: Vec<f64>,
}

impl Tracer<'_, '_> {
    fn eval(&self, phi: f64) -> Option<Pt> {
        let c = self.wam.branch_candidate(
            self.g,
            self.frame,
            phi,
            self.branch,
            &self.th,
            &self.hint,
            &super::solution::Cost::JointCentring,
        )?;
        Some(Pt {
            phi,
            q: c.q,
            within: c.within,
        })
    }

    /// The last point within limits between `inside` and `outside`.
    fn boundary(&self, inside: Pt, outside: Pt) -> Pt {
        let (mut a, mut b) = (inside, outside);
        for _ in 0..BISECTIONS {
            match self.eval(0.5 * (a.phi + b.phi)) {
                Some(m) if m.within => a = m,
                Some(m) => b = m,
                None => break,
            }
        }
        a
    }

    /// A segment between two samples of the branch.
    fn segment(&self, a: Pt, b: Pt, acc: &mut Collector) {
        match (a.within, b.within) {
            (true, true) => self.span(a, b, 0, acc),
            (true, false) => {
                let c = self.boundary(a, b);
                self.span(a, c, 0, acc);
                acc.flush();
            }
            (false, true) => {
                acc.flush();
                let c = self.boundary(b, a);
                self.span(c, b, 0, acc);
            }
            (false, false) => acc.flush(),
        }
    }

    /// Two points within limits: continuous, halved, or a jump.
    fn span(&self, a: Pt, b: Pt, depth: usize, acc: &mut Collector) {
        if distance(&a, &b) <= JUMP {
            acc.extend(&a);
            acc.extend(&b);
            return;
        }
        if depth >= MAX_DEPTH {
            acc.extend(&a);
            acc.flush();
            acc.extend(&b);
            return;
        }
        let Some(m) = self.eval(0.5 * (a.phi + b.phi)) else {
            return;
        };
        if m.within {
            self.span(a, m, depth + 1, acc);
            self.span(m, b, depth + 1, acc);
        } else {
            let c1 = self.boundary(a, m);
            self.span(a, c1, depth + 1, acc);
            acc.flush();
            let c2 = self.boundary(b, m);
            self.span(c2, b, depth + 1, acc);
        }
    }

    /// Refines the extrema of every joint at sample `k` between its neighbours.
    fn extrema(&self, prev: &Pt, cur: &Pt, next: &Pt, acc: &mut Collector) {
        if !(prev.within && cur.within && next.within)
            || distance(prev, cur) > JUMP
            || distance(cur, next) > JUMP
        {
            return;
        }
        for j in 0..7 {
            let (d0, d1) = (cur.q[j] - prev.q[j], next.q[j] - cur.q[j]);
            if d0 * d1 > 0.0 || d0.abs() + d1.abs() < 1e-15 {
                continue;
            }
            let sign = if d0 > 0.0 || d1 < 0.0 { -1.0 } else { 1.0 };
            let mut f = |phi: f64| match self.eval(phi) {
                Some(p) if p.within && distance(&p, cur) <= JUMP => sign * p.q[j],
                _ => f64::INFINITY,
            };
            let (phi, _) = golden(&mut f, prev.phi, next.phi, (cur.phi, sign * cur.q[j]), 1e-8);
            if let Some(p) = self.eval(phi).filter(|p| p.within) {
                acc.extend(&p);
            }
        }
    }
}

/// Largest joint difference of two points [rad].
fn distance(a: &Pt, b: &Pt) -> f64 {
    a.q.iter()
        .zip(&b.q)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

impl Wam<'_> {
    /// The feasible bands of the pose `goal`: for each of the 7 joints, the
    /// sorted, disjoint intervals of values it takes on configurations
    /// within limits that reach the pose, found along every branch of the
    /// self-motion with `samples` swivel angles per turn (see the module).
    /// A joint's list is empty when no configuration within limits reaches
    /// the pose. Errors: [`crate::Error::ParameterOutOfRange`] for `samples`
    /// outside `[4, 100000]`, [`crate::Error::NonFinite`] for the goal.
    pub fn feasible_bands(&self, goal: &Transform, samples: usize) -> Result<Vec<Vec<Band>>> {
        check_samples(samples)?;
        let g = self.prepare(goal)?;
        let Some(frame) = SwivelFrame::new(&g.pw) else {
            return Ok(vec![Vec::new(); 7]);
        };
        let hint = self.model.middle();
        let th = self.theta_hint(&hint);
        let grid = self.band_grid(&g, &frame, samples, &th, &hint);
        let mut acc = Collector::default();
        for (branch, pts) in grid.iter().enumerate() {
            let tracer = Tracer {
                wam: self,
                g: &g,
                frame: &frame,
                branch,
                th,
                hint: hint.clone(),
            };
            for k in 0..samples {
                let mut prev = pts[if k == 0 { samples - 1 } else { k - 1 }];
                if k == 0 {
                    prev.phi -= 2.0 * PI;
                }
                tracer.extrema(&prev, &pts[k], &pts[k + 1], &mut acc);
                tracer.segment(pts[k], pts[k + 1], &mut acc);
            }
            acc.flush();
        }
        Ok(merge_extents(&acc.done))
    }

    /// Every branch sampled at `phi = 2 pi k / samples`, `k = 0..=samples`.
    fn band_grid(
        &self,
        g: &WamGoal,
        frame: &SwivelFrame,
        samples: usize,
        th: &[f64; 7],
        hint: &[f64],
    ) -> Vec<Vec<Pt>> {
        let n_branches = 4 * g.elbows.len();
        let mut grid = vec![Vec::with_capacity(samples + 1); n_branches];
        let cost = super::solution::Cost::JointCentring;
        for k in 0..=samples {
            let phi = 2.0 * PI * k as f64 / samples as f64;
            let raws = self.raw_at_swivel(g, frame, phi, None, th);
            for (b, r) in raws.as_slice().iter().enumerate() {
                let c = self.evaluate(r, hint, &cost);
                grid[b].push(Pt {
                    phi,
                    q: c.q,
                    within: c.within,
                });
            }
        }
        grid
    }
}

/// Per joint, the union of the runs' extents as sorted disjoint bands.
fn merge_extents(extents: &[Extent]) -> Vec<Vec<Band>> {
    (0..7)
        .map(|j| {
            let mut spans: Vec<_> = extents.iter().map(|e| e[j]).collect();
            spans.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut bands: Vec<Band> = Vec::new();
            for (lo, q_lo, hi, q_hi) in spans {
                match bands.last_mut() {
                    Some(last) if lo <= last.hi + 1e-12 => {
                        if hi > last.hi {
                            last.hi = hi;
                            last.q_hi = q_hi.to_vec();
                        }
                    }
                    _ => bands.push(Band {
                        lo,
                        hi,
                        q_lo: q_lo.to_vec(),
                        q_hi: q_hi.to_vec(),
                    }),
                }
            }
            bands
        })
        .collect()
}
