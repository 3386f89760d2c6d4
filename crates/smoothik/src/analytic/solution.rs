//! What the analytic solvers return ([`Solution`], [`Interval`]) and the
//! costs they rank solutions by ([`Cost`]).

use std::cmp::Ordering;
use std::f64::consts::PI;

use crate::error::{check_finite, check_length, Result};
use crate::kinematics::criteria::joint_centring;
use crate::model::{JointKind, Model, Transform, LIMIT_TOLERANCE};

/// Which assembly mode a solution belongs to. Each field is `+1` or `-1`,
/// or `0` where the solver has no such choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Branch {
    /// Elbow: for the planar arms the sign of the elbow angle; for the WAM
    /// `+1` when `theta4` is the larger root of the distance equation (bent
    /// past the stretched arm), `-1` for the smaller one; for the
    /// laparoscopic arm the root of `theta4 + theta5`.
    pub elbow: i8,
    /// Shoulder: for the WAM the sign of `theta2` (the two z-y-z solutions
    /// of the shoulder); for the laparoscopic arm the `theta3` solution.
    pub shoulder: i8,
    /// Wrist: for the WAM the sign of `theta6` (`epsilon` of section 4.2);
    /// for the laparoscopic arm the sign of the passive `theta7`.
    pub wrist: i8,
}

impl Branch {
    /// The branch of labels `elbow`, `shoulder`, `wrist`.
    pub const fn new(elbow: i8, shoulder: i8, wrist: i8) -> Branch {
        Branch {
            elbow,
            shoulder,
            wrist,
        }
    }
}

/// One inverse-kinematics solution of an analytic solver.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Joint values, one per model variable [rad or m], each revolute value
    /// moved by a multiple of `2 pi` into its limits where possible.
    pub q: Vec<f64>,
    /// Whether every entry of `q` lies within the model's limits
    /// ([`Model::respects_limits`]: slack [`LIMIT_TOLERANCE`],
    /// the rule of every result's flag).
    pub within_limits: bool,
    /// The cost the solver ranked by (lower is better; `+inf` when the
    /// caller's cost returned NaN).
    pub cost: f64,
    /// The swivel (elbow) angle `phi` of the WAM \[rad\], `None` for other solvers.
    pub swivel: Option<f64>,
    /// The assembly mode.
    pub branch: Branch,
    /// `true` when the goal is reached exactly; `false` for the closest
    /// answer of a solver that may fall short (the laparoscopic `theta7`
    /// target of eq. (11)).
    pub exact: bool,
}

/// A closed interval `[lo, hi]` of one joint variable [rad or m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end (`>= lo`).
    pub hi: f64,
}

impl Interval {
    /// Whether `x` lies in `[lo - tol, hi + tol]`.
    pub fn contains(&self, x: f64, tol: f64) -> bool {
        x >= self.lo - tol && x <= self.hi + tol
    }

    /// Length `hi - lo`.
    pub fn length(&self) -> f64 {
        self.hi - self.lo
    }
}

/// The weights `W = diag(2.5, 2, 2, 1.5, 1, 1, 1)` of the WAM optimisation
/// (thesis section 4.4.3).
pub const WAM_WEIGHTS: [f64; 7] = [2.5, 2.0, 2.0, 1.5, 1.0, 1.0, 1.0];

/// A cost on configurations, to rank solutions and to optimise the
/// redundant parameter over (thesis section 4.3).
#[derive(Clone, Copy)]
pub enum Cost<'a> {
    /// `(q - reference)^T diag(weights) (q - reference)` (thesis section
    /// 4.4.3); both slices have one entry per variable.
    Weighted {
        /// The reference configuration [rad or m].
        reference: &'a [f64],
        /// The diagonal of `W`.
        weights: &'a [f64],
    },
    /// The joint-centring criterion
    /// [`joint_centring`].
    JointCentring,
    /// Any function of `q` given by the caller; NaN counts as `+inf`.
    Custom(&'a dyn Fn(&[f64]) -> f64),
}

impl std::fmt::Debug for Cost<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cost::Weighted { reference, weights } => f
                .debug_struct("Weighted")
                .field("reference", reference)
                .field("weights", weights)
                .finish(),
            Cost::JointCentring => f.write_str("JointCentring"),
            Cost::Custom(_) => f.write_str("Custom(..)"),
        }
    }
}

impl<'a> Cost<'a> {
    /// Validates the slices of [`Cost::Weighted`] against `dof`:
    /// [`crate::Error::WrongLength`], [`crate::Error::NonFinite`], or
    /// [`crate::Error::ParameterOutOfRange`] for a negative weight.
    pub fn check(&self, dof: usize) -> Result<()> {
        if let Cost::Weighted { reference, weights } = self {
            check_length("reference", reference, dof)?;
            check_length("weights", weights, dof)?;
            check_finite("reference", reference)?;
            check_finite("weights", weights)?;
            if let Some(i) = weights.iter().position(|w| *w < 0.0) {
                return Err(crate::Error::ParameterOutOfRange {
                    name: format!("weights[{i}]"),
                    value: weights[i],
                    reason: "weights must be >= 0 (a negative one inverts the ranking)".into(),
                });
            }
        }
        Ok(())
    }

    /// The cost of `q` (`+inf` for NaN).
    pub fn eval(&self, model: &Model, q: &[f64]) -> f64 {
        let c = match self {
            Cost::Weighted { reference, weights } => q
                .iter()
                .zip(reference.iter())
                .zip(weights.iter())
                .map(|((x, r), w)| w * (x - r) * (x - r))
                .sum(),
            Cost::JointCentring => joint_centring(model, q),
            Cost::Custom(f) => f(q),
        };
        if c.is_nan() {
            f64::INFINITY
        } else {
            c
        }
    }

    /// The configuration singular angles are taken from: the reference of a
    /// weighted cost, otherwise the middle of the limits.
    pub fn hint(&self, model: &Model) -> Vec<f64> {
        let mut hint = vec![0.0; model.dof()];
        self.hint_into(model, &mut hint);
        hint
    }

    /// [`Cost::hint`] written into `out` (one entry per variable), without
    /// allocating.
    pub fn hint_into(&self, model: &Model, out: &mut [f64]) {
        match self {
            Cost::Weighted { reference, .. } if reference.len() == model.dof() => {
                out.copy_from_slice(reference);
            }
            _ => {
                for (x, v) in out.iter_mut().zip(model.variables()) {
                    *x = v.middle();
                }
            }
        }
    }
}

/// Moves a revolute value by multiples of `2 pi` into `[lo, hi]`, choosing
/// the copy nearest `near` when several fit; when none fits, the copy
/// nearest the interval. Unbounded joints take the copy nearest `near`.
#[inline]
pub fn fit_angle(theta: f64, lo: f64, hi: f64, near: f64) -> f64 {
    AngleRange::new(lo, hi).fit(theta, near)
}

/// A joint range `[lo, hi]` with what [`fit_angle`] asks of it precomputed
/// (whether it is narrower than a turn, whether both ends are finite) and
/// its ends with the slack [`LIMIT_TOLERANCE`] of
/// [`Model::respects_limits`], for code that fits many solutions into the
/// same limits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AngleRange {
    lo: f64,
    hi: f64,
    narrow: bool,
    finite: bool,
    lo_slack: f64,
    hi_slack: f64,
}

impl AngleRange {
    /// The range `[lo, hi]` (rad).
    pub(crate) fn new(lo: f64, hi: f64) -> AngleRange {
        AngleRange {
            lo,
            hi,
            narrow: hi - lo < 2.0 * PI,
            finite: lo.is_finite() && hi.is_finite(),
            lo_slack: lo - LIMIT_TOLERANCE,
            hi_slack: hi + LIMIT_TOLERANCE,
        }
    }

    /// [`fit_angle`] of `theta` nearest `near` into this range.
    #[inline]
    pub(crate) fn fit(&self, theta: f64, near: f64) -> f64 {
        let (lo, hi) = (self.lo, self.hi);
        // Fast path: a range narrower than a turn holds at most one copy.
        if self.narrow {
            let two_pi = 2.0 * PI;
            for t in [theta, theta - two_pi, theta + two_pi] {
                if t >= lo && t <= hi {
                    return t;
                }
            }
        }
        if self.finite {
            if let Some(t) = fit_wide(theta, lo, hi, near) {
                return t;
            }
        }
        fit_general(theta, lo, hi, near)
    }

    /// Whether `x` lies within the range with the slack of
    /// [`Model::respects_limits`] (the same comparisons).
    #[inline]
    pub(crate) fn holds(&self, x: f64) -> bool {
        x >= self.lo_slack && x <= self.hi_slack
    }
}

/// [`fit_angle`] past its fast paths (a copy farther out than one turn, an
/// unbounded joint), out of line so that the fast paths inline.
#[inline(never)]
fn fit_general(theta: f64, lo: f64, hi: f64, near: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let (lo_c, hi_c) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (near - PI, near + PI)
    };
    let k_min = ((lo_c - theta) / two_pi).ceil();
    let k_max = ((hi_c - theta) / two_pi).floor();
    if k_min <= k_max {
        let k_near = ((near - theta) / two_pi).round().clamp(k_min, k_max);
        return theta + k_near * two_pi;
    }
    // No copy inside: the copies just below `lo` and just above `hi`.
    let below = theta + k_max * two_pi;
    let above = theta + k_min * two_pi;
    if lo_c - below <= above - hi_c {
        below
    } else {
        above
    }
}

/// Moves each value of `q` (the model's variables, rad) by whole turns
/// into its limits, nearest `near` ([`fit_angle`]), and says whether `q`
/// then lies within the limits ([`Model::respects_limits`]). Allocation-free; shared by
/// the 6R and 7R closed forms.
pub(crate) fn fit_into_limits(model: &Model, q: &mut [f64], near: &[f64]) -> bool {
    for (i, v) in model.variables().iter().enumerate() {
        q[i] = fit_angle(q[i], v.lower, v.upper, near[i]);
    }
    model.respects_limits(q)
}

/// [`fit_angle`] for a finite range of a turn or more, without the
/// library calls of `round`/`ceil`/`floor` (each a call on baseline
/// x86-64): the copy of `theta` nearest `near`, moved by one turn into
/// `[lo, hi]` when it lies just outside (then the copy nearest `near`
/// among those inside, the range holding at least one of every angle);
/// `None` for the general path (a copy farther out, or `near - theta`
/// beyond `2^20` turns). The caller checks that `lo` and `hi` are finite.
#[inline]
fn fit_wide(theta: f64, lo: f64, hi: f64, near: f64) -> Option<f64> {
    const TURNS: f64 = (1u64 << 20) as f64;
    let two_pi = 2.0 * PI;
    let x = (near - theta) * (0.5 * std::f64::consts::FRAC_1_PI);
    // NaN too (from a non-finite theta or near).
    if x.is_nan() || x.abs() >= TURNS {
        return None;
    }
    // round(x), half away from zero, by truncation of |x| + 1/2.
    let k = ((x.abs() + 0.5) as i64 as f64).copysign(x);
    let t = theta + k * two_pi;
    let t = if t < lo {
        theta + (k + 1.0) * two_pi
    } else if t > hi {
        theta + (k - 1.0) * two_pi
    } else {
        t
    };
    (t >= lo && t <= hi).then_some(t)
}

/// Largest absolute joint difference between `a` and `b` (rad or m).
pub(crate) fn max_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// [`crate::Error::NonFinite`] for a pose goal (world frame) with a
/// non-finite entry.
pub(crate) fn check_goal(goal: &Transform) -> Result<()> {
    check_finite("goal translation", goal.translation.vector.as_slice())?;
    check_finite("goal rotation", goal.rotation.matrix().as_slice())
}

/// Turns joint values (after offsets) into a [`Solution`]: fits revolute
/// values into the limits (nearest `hint`), flags the limits and evaluates `cost`.
pub fn make_solution(
    model: &Model,
    mut q: Vec<f64>,
    hint: &[f64],
    cost: &Cost,
    branch: Branch,
) -> Solution {
    for (i, v) in model.variables().iter().enumerate() {
        if v.kind == JointKind::Revolute {
            q[i] = fit_angle(q[i], v.lower, v.upper, hint[i]);
        }
    }
    let within_limits = model.respects_limits(&q);
    let cost = cost.eval(model, &q);
    Solution {
        q,
        within_limits,
        cost,
        swivel: None,
        branch,
        exact: true,
    }
}

/// Orders solutions best first: within limits before outside, then by cost,
/// and drops duplicates (every joint within `1e-9`).
pub fn rank(mut solutions: Vec<Solution>) -> Vec<Solution> {
    let kept = rank_in_place(&mut solutions);
    solutions.truncate(kept);
    solutions
}

/// What [`rank`] orders by (in place, for fixed-size solutions too): within
/// limits, cost and joint values.
pub trait Ranked {
    /// `(within limits, cost, q)`.
    fn rank_key(&self) -> (bool, f64, &[f64]);
}

impl Ranked for Solution {
    fn rank_key(&self) -> (bool, f64, &[f64]) {
        (self.within_limits, self.cost, &self.q)
    }
}

/// [`rank`] in place, without allocating: sorts `items` (stable; within
/// limits first, then by cost), moves the distinct ones (first of each
/// duplicate group kept) to the front, in order, and returns their number.
pub(crate) fn rank_in_place<T: Ranked>(items: &mut [T]) -> usize {
    items.sort_by(|a, b| {
        let (a, b) = (a.rank_key(), b.rank_key());
        rank_order((a.0, a.1), (b.0, b.1))
    });
    let mut kept = 0;
    for i in 0..items.len() {
        let q = items[i].rank_key().2;
        let duplicate = items[..kept]
            .iter()
            .any(|o| same_solution(o.rank_key().2, q));
        if !duplicate {
            items.swap(kept, i);
            kept += 1;
        }
    }
    kept
}

/// The order of [`rank`]: within limits first, then by cost (keys
/// `(within limits, cost)`).
pub(crate) fn rank_order(a: (bool, f64), b: (bool, f64)) -> Ordering {
    b.0.cmp(&a.0).then(a.1.total_cmp(&b.1))
}

/// Whether two solutions are one for [`rank`]: every joint within `1e-9`.
pub(crate) fn same_solution(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9)
}

/// Sorts intervals and merges those that overlap or touch (within `1e-12`).
pub fn merge_intervals(mut intervals: Vec<Interval>) -> Vec<Interval> {
    intervals.sort_by(|a, b| a.lo.total_cmp(&b.lo));
    let mut out: Vec<Interval> = Vec::with_capacity(intervals.len());
    for iv in intervals {
        match out.last_mut() {
            Some(last) if iv.lo <= last.hi + 1e-12 => last.hi = last.hi.max(iv.hi),
            _ => out.push(iv),
        }
    }
    out
}

/// The parts of the periodic arcs `[start, start + length]` \[rad\] (any
/// `start`, `0 <= length <= 2 pi`) that lie in the joint range `[lo, hi]`
/// (`[-pi, pi]` when unbounded), sorted and merged.
pub fn arcs_in_range(arcs: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Interval> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (-PI, PI)
    };
    let two_pi = 2.0 * PI;
    let mut out = Vec::new();
    for &(start, length) in arcs {
        let k0 = ((lo - start - length) / two_pi).ceil() as i64;
        let k1 = ((hi - start) / two_pi).floor() as i64;
        for k in k0..=k1 {
            let s = start + k as f64 * two_pi;
            let (a, b) = (s.max(lo), (s + length).min(hi));
            if a <= b {
                out.push(Interval { lo: a, hi: b });
            }
        }
    }
    merge_intervals(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_angle_moves_into_limits_or_nearest() {
        assert!((fit_angle(2.0, -4.8, 1.3, 0.0) - (2.0 - 2.0 * PI)).abs() < 1e-15);
        assert_eq!(fit_angle(0.5, -2.6, 2.6, 0.0), 0.5);
        // Outside every copy: 2.9 is nearer 2.6 than 2.9 - 2 pi is to -2.6.
        assert_eq!(fit_angle(2.9, -2.6, 2.6, 0.0), 2.9);
        assert!(
            (fit_angle(3.0, f64::NEG_INFINITY, f64::INFINITY, -3.0) + 2.0 * PI - 3.0).abs() < 1e-15
        );
    }

    #[test]
    fn the_wide_range_path_equals_the_general_rule() {
        // The general rule of fit_angle, spelt out with round/ceil/floor.
        let general = |theta: f64, lo: f64, hi: f64, near: f64| {
            let two_pi = 2.0 * PI;
            let k_min = ((lo - theta) / two_pi).ceil();
            let k_max = ((hi - theta) / two_pi).floor();
            let k = ((near - theta) / two_pi).round().clamp(k_min, k_max);
            theta + k * two_pi
        };
        let mut x = 0.123_f64;
        let mut next = || {
            x = (x * 7919.0 + 0.377).fract();
            x
        };
        for _ in 0..20000 {
            let theta = (next() - 0.5) * 2.0 * PI;
            let lo = -2.0 * PI - next() * 3.0;
            let hi = lo + 2.0 * PI + next() * 9.0;
            let near = lo - 1.0 + (hi - lo + 2.0) * next();
            let want = general(theta, lo, hi, near);
            let got = fit_angle(theta, lo, hi, near);
            assert!(got >= lo && got <= hi, "{theta} {lo} {hi} {near}");
            // Equal, or a tie of two copies equally near `near`.
            assert!(
                got == want || ((got - near).abs() - (want - near).abs()).abs() < 1e-9,
                "{theta} {lo} {hi} {near}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn arcs_wrap_into_the_range() {
        let iv = arcs_in_range(&[(3.0, 1.0)], -PI, PI);
        assert_eq!(iv.len(), 2);
        assert!((iv[0].lo + PI).abs() < 1e-15 && (iv[1].hi - PI).abs() < 1e-15);
        let total: f64 = iv.iter().map(Interval::length).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
}
