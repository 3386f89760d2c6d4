//! The 6R families' solver ([`SixR`]: every solution of a pose, ranked,
//! fitted into the limits) and the nearest within-limits solution that
//! `auto` asks of it (`SixR::nearest_within`); its
//! [`ClosedForm`](crate::analytic::ClosedForm) is in `closed_form.rs`.

use std::cmp::Ordering;

use super::family::{recognise, Axes};
use super::fast::{Angle, Fast6, Found};
use super::proof::{check_closed_form, same_configuration, Attempt};
use super::solve::RawSet;
use crate::analytic::family::not_applicable;
use crate::analytic::raw::RankedRaw;
use crate::analytic::solution::{check_goal, rank_order, same_solution, AngleRange, Solution};
use crate::analytic::subproblems::Few;
use crate::error::Result;
use crate::kinematics::fk::tool_pose;
use crate::model::{Model, Transform};

/// Every solution of one pose: ranked best first (within limits, then by
/// the squared distance to the hint), and whether a singular (free) angle
/// was met (then the solutions represent a continuum; the free angle is the
/// hint's).
#[derive(Debug, Clone, PartialEq)]
pub struct SixRSolutions {
    /// The FK-confirmed solutions (`q` in the model's variables, rad,
    /// revolute values moved by whole turns into the limits nearest the
    /// hint where they fit), up to 8.
    pub solutions: Vec<Solution>,
    /// Whether the pose is singular for the family (UR: `q5` with axis 6
    /// along axes 2-4; spherical wrist: axes 4 and 6 aligned, or the wrist
    /// centre on axis 1).
    pub singular: bool,
    /// Why there is no solution (`None` when there are some): "out of
    /// reach: ..." for a non-singular pose (the closed form finds every
    /// solution of one, so none is a proof), else that the free angle taken
    /// from the hint gave none.
    pub reason: Option<String>,
}

/// A 6R arm recognised in a family of [`six_r`](mod@super::family).
#[derive(Debug, Clone)]
pub struct SixR {
    model: Model,
    axes: Axes,
    fast: Fast6,
    limits: Limits6,
}

/// The six joints' limits (rad), read once from the model so that
/// fitting a solution into them does not walk the model's variables
/// (names and all) on every call, with the questions of
/// [`fit_angle`](crate::analytic::solution::fit_angle) about each range
/// answered once ([`AngleRange`]).
#[derive(Debug, Clone, Copy)]
struct Limits6([AngleRange; 6]);

impl Limits6 {
    fn of(model: &Model) -> Limits6 {
        let v = model.variables();
        Limits6(std::array::from_fn(|i| {
            AngleRange::new(v[i].lower, v[i].upper)
        }))
    }

    /// `solution::fit_into_limits` on
    /// these limits, the same arithmetic: every value moved by whole turns
    /// into its range nearest `near`
    /// ([`fit_angle`](crate::analytic::solution::fit_angle)), then whether
    /// all are within it ([`Model::respects_limits`]: slack
    /// [`LIMIT_TOLERANCE`](crate::model::LIMIT_TOLERANCE)).
    #[inline]
    fn fit(&self, q: &mut [f64; 6], near: &[f64]) -> bool {
        for ((x, range), &n) in q.iter_mut().zip(&self.0).zip(near) {
            *x = range.fit(*x, n);
        }
        q.iter().zip(&self.0).all(|(&x, range)| range.holds(x))
    }
}

impl SixR {
    /// The solver of `model`; [`crate::Error::AnalyticNotApplicable`] with
    /// the reason when it is in no 6R family: the axis pattern and the
    /// structural conditions of [`recognise`], then the rank and
    /// reproduction checks of [`proof`](super::proof).
    pub fn new(model: &Model) -> Result<SixR> {
        let axes = recognise(model).map_err(|r| not_applicable("analytic", r))?;
        let solver = SixR {
            model: model.clone(),
            fast: Fast6::new(&axes),
            axes,
            limits: Limits6::of(model),
        };
        let a = &solver.axes;
        check_closed_form(&a.h, &a.o, a.scale, None, |q| {
            // The closed form's roots before their FK confirmation: the
            // question is whether its equations give `q`.
            let mut singular = false;
            let found = solver
                .fast
                .candidates(&tool_pose(model, q), q, &mut singular);
            Attempt {
                singular,
                reproduced: found
                    .as_slice()
                    .iter()
                    .any(|(angles, _)| same_configuration(&angles.map(|x| x.q), q)),
            }
        })
        .map_err(|r| not_applicable("analytic", r))?;
        Ok(solver)
    }

    /// The family's name: `"ur"` or `"spherical_wrist"`.
    pub fn family_name(&self) -> &'static str {
        self.axes.family.as_str()
    }

    /// The recognised axes (world frame at `q = 0`).
    pub fn axes(&self) -> &Axes {
        &self.axes
    }

    /// The model solved (a clone of the one recognised).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Every FK-confirmed solution of the world pose `goal` (joint values
    /// wrapped into `(-pi, pi]`, not yet fitted into the limits), free
    /// angles from `hint` (6 values, rad): the allocation-free core of
    /// [`SixR::solve`] ([`Fast6::solve`]).
    pub fn solve_raw(&self, goal: &Transform, hint: &[f64]) -> RawSet<6> {
        self.fast.solve(&self.model, &self.axes, goal, hint)
    }

    /// Every solution of the world pose `goal` of the tool, free angles and
    /// whole-turn fitting from `hint` (6 values, rad; the middle of the
    /// limits when `None`). An unreachable pose gives no solutions.
    ///
    /// Errors: [`crate::Error::WrongLength`] / [`crate::Error::NonFinite`]
    /// for `hint` or a non-finite goal.
    pub fn solve(&self, goal: &Transform, hint: Option<&[f64]>) -> Result<SixRSolutions> {
        let (ranked, singular) = self.solve_ranked(goal, hint)?;
        let solutions: Vec<Solution> = ranked
            .as_slice()
            .iter()
            .map(RankedRaw::to_solution)
            .collect();
        let reason = solutions.is_empty().then(|| {
            if singular {
                "no solution at the free angle taken from the hint (a singular pose: other \
                 values of it may reach the pose)"
            } else {
                "out of reach: no solution of the closed form (it finds every solution of a \
                 non-singular pose)"
            }
            .to_string()
        });
        Ok(SixRSolutions {
            solutions,
            singular,
            reason,
        })
    }

    /// [`SixR::solve`]'s solutions, ranked the same, without allocating,
    /// and the singular flag.
    ///
    /// Errors: as [`SixR::solve`].
    pub fn solve_ranked(
        &self,
        goal: &Transform,
        hint: Option<&[f64]>,
    ) -> Result<(Few<RankedRaw<6>, 8>, bool)> {
        check_goal(goal)?;
        let v = self.model.variables();
        let middle: [f64; 6] = std::array::from_fn(|i| v.get(i).map_or(0.0, |v| v.middle()));
        let hint = hint.unwrap_or(&middle);
        self.model.check_q(hint)?;
        let raw = self.solve_raw(goal, hint);
        Ok((self.rank(&raw, hint), raw.singular))
    }

    /// `raw.ranked` for this arm: every solution fitted into the limits
    /// nearest `hint` ([`Limits6::fit`], the same arithmetic), costed by its
    /// squared distance to `hint` (the unit-weight
    /// [`Cost::Weighted`](crate::analytic::Cost::Weighted); NaN
    /// as infinite), ranked and deduplicated as `solution::rank` does
    /// (within limits first, then by cost, stable; the first of solutions
    /// within `1e-9` in every joint kept).
    fn rank(&self, raw: &RawSet<6>, hint: &[f64]) -> Few<RankedRaw<6>, 8> {
        let mut items = [RankedRaw::<6>::default(); 8];
        let n = raw.items.len();
        for (item, r) in items.iter_mut().zip(raw.items.as_slice()) {
            let mut q = r.q;
            let within_limits = self.limits.fit(&mut q, hint);
            let cost = distance2(&q, hint);
            *item = RankedRaw {
                q,
                within_limits,
                cost: if cost.is_nan() { f64::INFINITY } else { cost },
                branch: r.branch,
            };
        }
        // `rank_in_place`'s order and deduplication, on indices (the rows
        // are 72 bytes).
        // A stable insertion sort on the keys (at most 8).
        let keys: [(bool, f64); 8] =
            std::array::from_fn(|k| (items[k].within_limits, items[k].cost));
        let mut order = [0usize; 8];
        for k in 0..n {
            let mut at = k;
            while at > 0 && rank_order(keys[order[at - 1]], keys[k]) == Ordering::Greater {
                order[at] = order[at - 1];
                at -= 1;
            }
            order[at] = k;
        }
        let mut out = Few::<RankedRaw<6>, 8>::default();
        for &k in &order[..n] {
            let duplicate = out
                .as_slice()
                .iter()
                .any(|o| same_solution(&o.q, &items[k].q));
            if !duplicate {
                out.push(items[k]);
            }
        }
        out
    }

    /// The FK-confirmed within-limits solution nearest `q0` (squared joint
    /// distance; 6 values, rad, fitted into the limits nearest `q0`) of the
    /// world pose `goal`, `None` for a singular pose or when none is within
    /// limits: the nearest of [`SixR::fitted`]'s within-limits solutions,
    /// with only the candidates tried in order of distance FK-confirmed (the
    /// one returned, and any nearer that fail). Allocation-free.
    ///
    /// A candidate's last angles (the `atan2` of two of them, the fit into
    /// the limits) are taken only while it can still be the nearest: by the
    /// lower bound of its distance from the angles already taken
    /// ([`lower_bound`]), candidates are taken nearest bound first, and the
    /// nearest taken one is confirmed once no bound left is below its
    /// distance. The answer is that of ranking every candidate.
    pub(crate) fn nearest_within(&self, goal: &Transform, q0: &[f64]) -> Option<[f64; 6]> {
        let mut singular = false;
        let mut found = Found::default();
        self.fast
            .candidates_later_into(goal, q0, &mut singular, &mut found);
        if singular {
            return None;
        }
        let found = found.as_mut_slice();
        let n = found.len();
        // (cos, sin) of q0 at the angles left for later (the same for
        // every candidate of a family), for their part of the bounds.
        let mut unit0 = [(1.0, 0.0); 6];
        if let Some((first, _)) = found.first() {
            for ((u, a), &x) in unit0.iter_mut().zip(first).zip(q0) {
                if a.is_later() {
                    let (s, c) = x.sin_cos();
                    *u = (c, s);
                }
            }
        }
        // (lower bound, index), least first.
        let mut bounds = [(0.0_f64, 0usize); 8];
        for (i, (angles, _)) in found.iter().enumerate() {
            bounds[i] = (lower_bound(angles, q0, &unit0), i);
        }
        bounds[..n].sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        // The candidates taken and within limits: (distance, index, fitted).
        let mut taken = [(0.0_f64, 0usize, [0.0; 6]); 8];
        let (mut n_taken, mut next) = (0, 0);
        loop {
            let nearest = (0..n_taken).min_by(|&a, &b| taken[a].0.total_cmp(&taken[b].0));
            match nearest {
                Some(k) if next == n || taken[k].0 <= bounds[next].0 => {
                    let (_, i, fitted) = taken[k];
                    n_taken -= 1;
                    taken[k] = taken[n_taken];
                    if let Some(q) = self.confirm_fitted(goal, q0, &found[i].0, fitted) {
                        return Some(q);
                    }
                }
                _ if next == n => return None,
                _ => {
                    let i = bounds[next].1;
                    next += 1;
                    let mut fitted = [0.0; 6];
                    for (a, x) in found[i].0.iter_mut().zip(&mut fitted) {
                        *a = a.resolved();
                        *x = a.q;
                    }
                    if self.limits.fit(&mut fitted, q0) {
                        taken[n_taken] = (distance2(&fitted, q0), i, fitted);
                        n_taken += 1;
                    }
                }
            }
        }
    }

    /// The FK confirmation of the candidate `angles` of `goal`, fitted into
    /// the limits nearest `q0` as `fitted`: `fitted` when it confirms as
    /// computed, the polished values fitted again when the polish confirms
    /// them within limits, else `None`.
    fn confirm_fitted(
        &self,
        goal: &Transform,
        q0: &[f64],
        angles: &[Angle; 6],
        fitted: [f64; 6],
    ) -> Option<[f64; 6]> {
        let mut q = self
            .fast
            .confirm_one(&self.model, &self.axes, goal, angles)?;
        if q.iter().zip(angles).all(|(x, a)| *x == a.q) {
            // Confirmed as computed (not polished).
            return Some(fitted);
        }
        self.limits.fit(&mut q, q0).then_some(q)
    }

    /// The raw solutions fitted into the limits nearest `near`, without allocating.
    pub(super) fn fitted(&self, goal: &Transform, near: &[f64]) -> (RawSet<6>, [bool; 8]) {
        let mut raw = self.solve_raw(goal, near);
        let mut within = [false; 8];
        for (k, r) in raw.items.as_mut_slice().iter_mut().enumerate() {
            within[k] = self.limits.fit(&mut r.q, near);
        }
        (raw, within)
    }
}

/// The squared joint distance between `q` and `q0`.
fn distance2(q: &[f64; 6], q0: &[f64]) -> f64 {
    q.iter().zip(q0).map(|(a, b)| (a - b) * (a - b)).sum()
}

/// A lower bound of [`distance2`] from `q0` of the candidate `angles`
/// fitted into the limits, whatever whole turns the fit adds: per angle
/// already taken, the square of its difference to the nearest whole turn;
/// per angle left for later, the squared chord `|(cos, sin) - unit0|^2`
/// (`unit0`: `q0`'s cosine and sine there), no longer than the arc; less a
/// slack of `1e-12` for their rounding.
fn lower_bound(angles: &[Angle; 6], q0: &[f64], unit0: &[(f64, f64); 6]) -> f64 {
    const TURN: f64 = 2.0 * std::f64::consts::PI;
    let mut sum = 0.0;
    for ((a, &n), &(c0, s0)) in angles.iter().zip(q0).zip(unit0) {
        sum += if a.is_later() {
            (a.c - c0) * (a.c - c0) + (a.s - s0) * (a.s - s0)
        } else {
            let d = (a.q - n).abs();
            // `as` truncates: the nearest whole number of turns, d >= 0.
            let turns = (d / TURN + 0.5) as i64 as f64;
            let r = (d - turns * TURN).abs();
            r * r
        };
    }
    (sum - 1e-12).max(0.0)
}
