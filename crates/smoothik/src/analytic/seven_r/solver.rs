//! The 7R families' solver ([`SevenR`]): every solution of a pose at one
//! value of the free parameter (SRS: the swivel angle; Panda: `q7`), the
//! free value of a configuration, the within-limits solution nearest a
//! start; the feasible bands of the free parameter per branch (the
//! analogue of the WAM's [`Wam::feasible_bands`](crate::analytic::Wam::feasible_bands))
//! are in [`super::bands`].

use std::f64::consts::PI;

use super::family::{recognise7, Axes7, Family7};
use super::solve::{solve7, solve7_only, solve7_within, srs_swivel_of, wrist_out_of_reach, RawSet};
use crate::analytic::family::not_applicable;
use crate::analytic::six_r::proof::{check_closed_form, same_configuration, Attempt, REPRODUCED};
use crate::analytic::solution::{check_goal, max_change};
use crate::analytic::solution::{fit_into_limits, make_solution, rank, Branch, Cost, Solution};
use crate::error::{check_finite, Result};
use crate::kinematics::fk::tool_pose;
use crate::model::{Model, Transform};

/// Unit weights: the cost of a solution is its squared distance to the hint.
const UNIT_WEIGHTS: [f64; 7] = [1.0; 7];

/// Default number of samples of the free parameter over its domain for
/// [`SevenR::feasible_bands`].
pub const SEVEN_R_BAND_SAMPLES: usize = 360;

/// Step of the outward search of [`SevenR::nearest`] over the free parameter \[rad\].
pub const SEVEN_R_SEARCH_STEP: f64 = 0.01;

/// Every solution of one pose at one free value.
#[derive(Debug, Clone, PartialEq)]
pub struct SevenRSolutions {
    /// The FK-confirmed solutions, best first (within limits, then by the
    /// squared distance to the hint), `q` in the model's variables (rad),
    /// revolute values moved by whole turns into the limits nearest the
    /// hint where they fit; up to 8. SRS solutions carry their swivel angle.
    pub solutions: Vec<Solution>,
    /// The free value used \[rad\].
    pub free: f64,
    /// Whether a singular configuration was met (shoulder or wrist axes
    /// aligned, elbow straight): the solutions represent a continuum.
    pub singular: bool,
    /// Why there is no solution (`None` when there are some).
    pub reason: Option<String>,
}

/// One feasible band: the interval `[lo, hi]` of the free parameter \[rad\]
/// over which branch `branch` has a solution within the joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeBand {
    /// The branch (elbow, shoulder, wrist labels `±1`).
    pub branch: Branch,
    /// Lower edge \[rad\].
    pub lo: f64,
    /// Upper edge \[rad\] (`>= lo`; an SRS band may end past `pi` when it
    /// wraps around).
    pub hi: f64,
}

/// A 7R arm recognised in a family of [`seven_r`](mod@super::family).
#[derive(Debug, Clone)]
pub struct SevenR {
    pub(crate) model: Model,
    pub(crate) axes: Axes7,
}

/// Index `0..8` of a branch (labels `0` count as `+1`).
pub(crate) fn branch_index(b: &Branch) -> usize {
    let bit = |x: i8| usize::from(x < 0);
    bit(b.elbow) * 4 + bit(b.shoulder) * 2 + bit(b.wrist)
}

impl SevenR {
    /// The solver of `model`; [`Error::AnalyticNotApplicable`](crate::Error::AnalyticNotApplicable) with the
    /// reason when it is in no 7R family.
    ///
    /// Recognition: the axis pattern and the structural conditions of
    /// [`recognise7`], then the rank (the Panda family: of the 6R chain left
    /// with `q7` held) and reproduction checks of
    /// [`proof`](crate::analytic::six_r::proof), each sampled configuration
    /// solved at its own free value.
    pub fn new(model: &Model) -> Result<SevenR> {
        let axes = recognise7(model).map_err(|r| not_applicable("analytic", r))?;
        let solver = SevenR {
            model: model.clone(),
            axes,
        };
        let held = (solver.axes.family == Family7::Panda).then_some(6);
        let a = &solver.axes;
        check_closed_form(&a.h, &a.o, a.scale, held, |q| {
            // Only the roots within REPRODUCED of `q` are completed and
            // FK-confirmed (solve7_within drops the others when found).
            let near = std::array::from_fn(|j| (q[j] - REPRODUCED, q[j] + REPRODUCED));
            let raw = solve7_within(a, &tool_pose(model, q), solver.free_of(q), q, near);
            Attempt {
                singular: raw.singular,
                reproduced: raw
                    .items
                    .as_slice()
                    .iter()
                    .any(|r| same_configuration(&r.q, q)),
            }
        })
        .map_err(|r| not_applicable("analytic", r))?;
        Ok(solver)
    }

    /// The family.
    pub fn family(&self) -> Family7 {
        self.axes.family
    }

    /// The recognised axes (world frame at `q = 0`).
    pub fn axes(&self) -> &Axes7 {
        &self.axes
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The free value of configuration `q` (7 values): its swivel angle
    /// (SRS, [`solve`](super::solve) docs) or `q[6]` (Panda) \[rad\].
    pub fn free_of(&self, q: &[f64]) -> f64 {
        match self.axes.family {
            Family7::Srs => srs_swivel_of(&self.axes, q),
            Family7::Panda => q[6],
        }
    }

    /// The domain of the free parameter: `[-pi, pi]` (SRS, periodic), the
    /// limits of `q7` (Panda; `[-pi, pi]` when unbounded).
    pub fn free_domain(&self) -> (f64, f64) {
        let v = &self.model.variables()[6];
        match self.axes.family {
            Family7::Panda if v.lower.is_finite() && v.upper.is_finite() => (v.lower, v.upper),
            _ => (-PI, PI),
        }
    }

    /// Every solution of the world pose `goal` of the tool at free value
    /// `free` (rad; `None`: the free value of the hint), singular angles and
    /// whole-turn fitting from `hint` (7 values, rad; the middle of the
    /// limits when `None`). No solution gives an empty list and a reason.
    ///
    /// Errors: [`Error::WrongLength`](crate::Error::WrongLength) / [`Error::NonFinite`](crate::Error::NonFinite) for `hint`,
    /// `free` or the goal.
    pub fn solve(
        &self,
        goal: &Transform,
        free: Option<f64>,
        hint: Option<&[f64]>,
    ) -> Result<SevenRSolutions> {
        check_goal(goal)?;
        let middle = self.model.middle();
        let hint = hint.unwrap_or(&middle);
        self.model.check_q(hint)?;
        let free = free.unwrap_or_else(|| self.free_of(hint));
        check_finite("free", &[free])?;
        let raw = solve7(&self.axes, goal, free, hint);
        let cost = Cost::Weighted {
            reference: hint,
            weights: &UNIT_WEIGHTS,
        };
        let srs = self.axes.family == Family7::Srs;
        let all = raw
            .items
            .as_slice()
            .iter()
            .map(|r| {
                let mut s = make_solution(&self.model, r.q.to_vec(), hint, &cost, r.branch);
                s.swivel = srs.then_some(free);
                s
            })
            .collect::<Vec<_>>();
        let reason = all.is_empty().then(|| self.why_none(goal));
        Ok(SevenRSolutions {
            solutions: rank(all),
            free,
            singular: raw.singular,
            reason,
        })
    }

    /// Why a pose has no solution at some free value.
    fn why_none(&self, goal: &Transform) -> String {
        if wrist_out_of_reach(&self.axes, goal) {
            let point = match self.axes.family {
                Family7::Srs => "wrist centre",
                Family7::Panda => "point of axes 5 and 6",
            };
            format!("out of reach: the {point} is unreachable for every free value")
        } else {
            "no solution at this free value (other free values may reach the pose)".into()
        }
    }

    /// The raw solutions at `free` fitted into the limits nearest `near`
    /// (7 values), and which lie within limits. Allocation-free.
    pub(crate) fn fitted(
        &self,
        goal: &Transform,
        free: f64,
        near: &[f64],
    ) -> (RawSet<7>, [bool; 8]) {
        self.fitted_only(goal, free, near, None)
    }

    /// [`SevenR::fitted`] of the solutions that can fit the limits alone
    /// ([`solve7_within`]: the others are dropped before their FK).
    pub(crate) fn fitted_within(
        &self,
        goal: &Transform,
        free: f64,
        near: &[f64],
    ) -> (RawSet<7>, [bool; 8]) {
        let v = self.model.variables();
        let limits = std::array::from_fn(|j| (v[j].lower, v[j].upper));
        let mut raw = solve7_within(&self.axes, goal, free, near, limits);
        let mut within = [false; 8];
        for (k, r) in raw.items.as_mut_slice().iter_mut().enumerate() {
            within[k] = fit_into_limits(&self.model, &mut r.q, near);
        }
        (raw, within)
    }

    /// [`SevenR::fitted`] for the branch `only` alone (`None`: every branch).
    pub(crate) fn fitted_only(
        &self,
        goal: &Transform,
        free: f64,
        near: &[f64],
        only: Option<Branch>,
    ) -> (RawSet<7>, [bool; 8]) {
        let mut raw = solve7_only(&self.axes, goal, free, near, only);
        let mut within = [false; 8];
        for (k, r) in raw.items.as_mut_slice().iter_mut().enumerate() {
            within[k] = fit_into_limits(&self.model, &mut r.q, near);
        }
        (raw, within)
    }

    /// The within-limits solution nearest `q0` (largest joint change) at
    /// free value `free`, with that change.
    fn nearest_at(
        &self,
        goal: &Transform,
        free: f64,
        q0: &[f64],
    ) -> Option<([f64; 7], Branch, f64)> {
        let (raw, within) = self.fitted(goal, free, q0);
        raw.items
            .as_slice()
            .iter()
            .zip(within)
            .filter(|(_, w)| *w)
            .map(|(r, _)| (r.q, r.branch, max_change(&r.q, q0)))
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// The within-limits solution nearest `q0` (7 values): the free value is
    /// searched outward from `q0`'s own in steps of [`SEVEN_R_SEARCH_STEP`]
    /// over the whole domain; at the first free value with a within-limits
    /// solution, the one with the smallest largest joint change. `None` when
    /// no free value has one (at this resolution).
    ///
    /// Errors: [`Error::WrongLength`](crate::Error::WrongLength) / [`Error::NonFinite`](crate::Error::NonFinite).
    pub fn nearest(&self, goal: &Transform, q0: &[f64]) -> Result<Option<Solution>> {
        check_goal(goal)?;
        self.model.check_q(q0)?;
        if wrist_out_of_reach(&self.axes, goal) {
            return Ok(None);
        }
        let f0 = self.free_of(q0);
        let (lo, hi) = self.free_domain();
        let srs = self.axes.family == Family7::Srs;
        let steps = ((hi - lo) / SEVEN_R_SEARCH_STEP).ceil() as usize;
        for k in 0..=steps {
            for sign in [1.0, -1.0] {
                if k == 0 && sign < 0.0 {
                    continue;
                }
                let f = f0 + sign * k as f64 * SEVEN_R_SEARCH_STEP;
                if !srs && !(lo..=hi).contains(&f) {
                    continue;
                }
                if let Some((q, branch, _)) = self.nearest_at(goal, f, q0) {
                    let cost = Cost::Weighted {
                        reference: q0,
                        weights: &UNIT_WEIGHTS,
                    };
                    let mut s = make_solution(&self.model, q.to_vec(), q0, &cost, branch);
                    s.swivel = srs.then_some(f);
                    return Ok(Some(s));
                }
            }
        }
        Ok(None)
    }
}

/// The analytic 7R family of `model` ([`SevenR::new`] recognises it),
/// `None` when it is in none.
pub fn family7_of(model: &Model) -> Option<Family7> {
    SevenR::new(model).ok().map(|s| s.axes.family)
}
