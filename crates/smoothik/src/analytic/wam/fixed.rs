//! The WAM with one joint fixed (thesis section 4.4.3): `theta1` fixed
//! (eqs. (13)-(15), the thesis's preferred choice) or `theta3` fixed (its
//! "Analytical theta3", after its reference \[11\]), up to eight solutions
//! per value, and the outward search over the fixed joint's value. The
//! solutions of one value are held in a fixed-capacity buffer, so
//! `Wam::fixed_into` allocates nothing (method `auto` seeds from it on
//! every solve).

use nalgebra::Matrix3;

pub use super::geometry::FixedJoint;
use super::geometry::{shoulder_rotation, Candidate, Elbow, WamGoal, WamRaw};
use super::solver::Wam;
use crate::analytic::solution::{rank_in_place, Cost, Solution};
use crate::analytic::subproblems::{trig_equation, Few, TrigRoots};
use crate::error::{check_finite, Error, Result};
use crate::kinematics::task::wrap_angle;
use crate::model::Transform;

/// Most solutions with one joint fixed: 2 elbows x 2 shoulders x 2 wrists.
pub(crate) const MAX_FIXED_SOLUTIONS: usize = 8;

/// The solutions with one joint fixed, in a fixed-capacity buffer.
pub(crate) type Candidates = Few<Candidate, MAX_FIXED_SOLUTIONS>;

impl Wam<'_> {
    /// The swivel angle of a shoulder rotation for the goal `g`.
    fn swivel_of(&self, g: &WamGoal, rs: &Matrix3<f64>, e: &Elbow) -> f64 {
        g.frame.map_or(0.0, |f| f.angle_of(rs, e.vx, e.vz))
    }

    /// DH angles with `t1` fixed (eqs. (13)-(15)): for each `theta4`,
    /// eq. (13) `Pz cos t2 + (c1 Px + s1 Py) sin t2 = v_z` gives two `t2`,
    /// then `v_x cos t3 = c2 (c1 Px + s1 Py) - s2 Pz` (eq. (14); the thesis
    /// prints `s1 c2 Px` for `c1 c2 Px`) and `v_x sin t3 = -s1 Px + c1 Py`
    /// (eq. (15)) give `t3`; up to 8 solutions.
    pub(crate) fn solve_theta1(
        &self,
        g: &WamGoal,
        t1: f64,
        hint: &[f64; 7],
    ) -> Few<WamRaw, MAX_FIXED_SOLUTIONS> {
        let mut out = Few::default();
        let (s1, c1) = t1.sin_cos();
        let p = g.pw;
        let u = c1 * p.x + s1 * p.y;
        for e in g.elbows.as_slice() {
            for &t2 in roots_or_hint(trig_equation(p.z, u, e.vz), hint[1]).as_slice() {
                self.theta1_root(g, e, t1, t2, hint, &mut out);
            }
        }
        out
    }

    /// [`Self::solve_theta1`] for the first elbow of `g` and, of the two
    /// roots `theta2` of eq. (13), only the one nearest `near_t2` \[rad,
    /// DH\]: up to 2 solutions (both wrists), half the work (the analytic
    /// projection near the shoulder singularity, [`Wam::nearest_to_seed`]).
    pub(crate) fn solve_theta1_near(
        &self,
        g: &WamGoal,
        t1: f64,
        hint: &[f64; 7],
        near_t2: f64,
    ) -> Few<WamRaw, MAX_FIXED_SOLUTIONS> {
        let mut out = Few::default();
        let Some(e) = g.elbows.as_slice().first() else {
            return out;
        };
        let (s1, c1) = t1.sin_cos();
        let u = c1 * g.pw.x + s1 * g.pw.y;
        let roots = roots_or_hint(trig_equation(g.pw.z, u, e.vz), hint[1]);
        let off = |t: f64| wrap_angle(t - near_t2).abs();
        if let Some(&t2) = roots
            .as_slice()
            .iter()
            .min_by(|a, b| off(**a).total_cmp(&off(**b)))
        {
            self.theta1_root(g, e, t1, t2, hint, &mut out);
        }
        out
    }

    /// The solutions of eqs. (14), (15) for `t1`, the root `t2` of eq. (13)
    /// and elbow `e` (both wrists), into `out`.
    fn theta1_root(
        &self,
        g: &WamGoal,
        e: &Elbow,
        t1: f64,
        t2: f64,
        hint: &[f64; 7],
        out: &mut Few<WamRaw, MAX_FIXED_SOLUTIONS>,
    ) {
        let (s1, c1) = t1.sin_cos();
        let p = g.pw;
        let u = c1 * p.x + s1 * p.y;
        let w = -s1 * p.x + c1 * p.y;
        let vx = e.vx;
        let (s2, c2) = t2.sin_cos();
        let x = c2 * u - s2 * p.z;
        let t3 = if vx.abs() > 1e-12 {
            (w * vx.signum()).atan2(x * vx.signum())
        } else {
            hint[2]
        };
        let rs = shoulder_rotation(t1, t2, t3);
        let phi = self.swivel_of(g, &rs, e);
        self.finish(g, &rs, &[[t1, t2, t3]], e, hint[4], phi, out);
    }

    /// DH angles with `t3` fixed: `v' = Rz(t3) v` and `Rz(t1) Ry(t2) v' = P_w`;
    /// the z row `-v'_x sin t2 + v'_z cos t2 = Pz` gives two `t2`, then
    /// `t1 = atan2(Py, Px) - atan2(v'_y, c2 v'_x + s2 v'_z)`; up to 8 solutions.
    pub(crate) fn solve_theta3(
        &self,
        g: &WamGoal,
        t3: f64,
        hint: &[f64; 7],
    ) -> Few<WamRaw, MAX_FIXED_SOLUTIONS> {
        let mut out = Few::default();
        let (s3, c3) = t3.sin_cos();
        let p = g.pw;
        for e in g.elbows.as_slice() {
            let (vx, vz) = (e.vx, e.vz);
            let (wx, wy) = (c3 * vx, s3 * vx);
            for &t2 in roots_or_hint(trig_equation(vz, -wx, p.z), hint[1]).as_slice() {
                let (s2, c2) = t2.sin_cos();
                let m = c2 * wx + s2 * vz;
                let t1 = if p.x.hypot(p.y) > 1e-12 || m.hypot(wy) > 1e-12 {
                    wrap_angle(p.y.atan2(p.x) - wy.atan2(m))
                } else {
                    hint[0]
                };
                let rs = shoulder_rotation(t1, t2, t3);
                let phi = self.swivel_of(g, &rs, e);
                self.finish(g, &rs, &[[t1, t2, t3]], e, hint[4], phi, &mut out);
            }
        }
        out
    }

    /// Every solution with the variable of `joint` fixed at `value` \[rad\],
    /// ranked by `cost` (within limits first); empty when there is none.
    /// Singular angles (shoulder or wrist aligned, arm stretched) are taken
    /// from [`Cost::hint`].
    pub fn fixed(
        &self,
        goal: &Transform,
        joint: FixedJoint,
        value: f64,
        cost: &Cost,
    ) -> Result<Vec<Solution>> {
        let mut found = Candidates::default();
        self.fixed_into(goal, joint, value, cost, &mut found)?;
        Ok(self.to_solutions(&found))
    }

    /// [`Wam::fixed`] without allocating: the ranked solutions into `out`
    /// (emptied first).
    pub(crate) fn fixed_into(
        &self,
        goal: &Transform,
        joint: FixedJoint,
        value: f64,
        cost: &Cost,
        out: &mut Candidates,
    ) -> Result<()> {
        out.clear();
        check_finite("value", &[value])?;
        cost.check(7)?;
        let hint = self.hint(cost);
        let g = self.prepare(goal)?;
        *out = self.fixed_candidates(&g, joint, value, &hint, cost);
        rank_candidates(out);
        Ok(())
    }

    /// Ranked candidates as public [`Solution`]s.
    fn to_solutions(&self, ranked: &Candidates) -> Vec<Solution> {
        ranked
            .as_slice()
            .iter()
            .map(|c| self.to_solution(c))
            .collect()
    }

    /// Candidates with the variable of `joint` at `value` (unranked).
    fn fixed_candidates(
        &self,
        g: &WamGoal,
        joint: FixedJoint,
        value: f64,
        hint: &[f64],
        cost: &Cost,
    ) -> Candidates {
        let th = self.theta_hint(hint);
        let raws = match joint {
            FixedJoint::Theta1 => self.solve_theta1(g, value + self.chain.offsets[0], &th),
            FixedJoint::Theta3 => self.solve_theta3(g, value + self.chain.offsets[2], &th),
        };
        let mut out = Candidates::default();
        for r in raws.as_slice() {
            out.push(self.evaluate(r, hint, cost));
        }
        out
    }

    /// The outward search of section 4.4.3: fixes `joint` at its value in
    /// `reference`, then at `reference ± k step` (`k = 1, 2, ...`, alternating,
    /// within the joint's limits) until some solution lies within limits;
    /// returns every solution at that value, ranked by `cost`. When no value
    /// gives a solution within limits, the solutions at the value nearest the
    /// reference that has any (flagged); empty when the pose is unreachable.
    /// Errors: [`Error::ParameterOutOfRange`] for `step` outside `[1e-4, pi]`
    /// (at most about 31,000 closed-form solves, a few milliseconds).
    pub fn search(
        &self,
        goal: &Transform,
        joint: FixedJoint,
        reference: &[f64],
        cost: &Cost,
        step: f64,
    ) -> Result<Vec<Solution>> {
        self.model.check_q(reference)?;
        cost.check(7)?;
        if !(1e-4..=std::f64::consts::PI).contains(&step) {
            return Err(Error::ParameterOutOfRange {
                name: "step".into(),
                value: step,
                reason: "the search step must lie in [1e-4, pi] rad".into(),
            });
        }
        let g = self.prepare(goal)?;
        let hint = self.hint(cost);
        let j = joint.index();
        let (lo, hi) = if self.lower[j].is_finite() && self.upper[j].is_finite() {
            (self.lower[j], self.upper[j])
        } else {
            (
                reference[j] - std::f64::consts::PI,
                reference[j] + std::f64::consts::PI,
            )
        };
        let start = reference[j].clamp(lo, hi);
        let mut fallback: Option<Candidates> = None;
        let steps = ((hi - lo) / step).ceil() as usize + 1;
        for k in 0..=steps {
            let offset = k as f64 * step;
            let values = [start + offset, start - offset];
            for &value in &values[..if k == 0 { 1 } else { 2 }] {
                if value < lo || value > hi {
                    continue;
                }
                let mut found = self.fixed_candidates(&g, joint, value, &hint, cost);
                if found.as_slice().iter().any(|c| c.within) {
                    rank_candidates(&mut found);
                    return Ok(self.to_solutions(&found));
                }
                if fallback.is_none() && !found.is_empty() {
                    fallback = Some(found);
                }
            }
        }
        let mut found = fallback.unwrap_or_default();
        rank_candidates(&mut found);
        Ok(self.to_solutions(&found))
    }
}

impl FixedJoint {
    /// Index of the fixed variable (0 for `theta1`, 2 for `theta3`).
    pub fn index(self) -> usize {
        match self {
            FixedJoint::Theta1 => 0,
            FixedJoint::Theta3 => 2,
        }
    }
}

/// Ranks `found` in place ([`rank_in_place`]), dropping duplicates.
fn rank_candidates(found: &mut Candidates) {
    let kept = rank_in_place(found.as_mut_slice());
    found.truncate(kept);
}

/// The isolated roots, or the hint when every angle solves the equation.
fn roots_or_hint(roots: TrigRoots, hint: f64) -> Few<f64, 2> {
    let mut out = Few::default();
    if roots.every_angle() {
        out.push(hint);
    }
    for &r in roots.as_slice() {
        out.push(r);
    }
    out
}
