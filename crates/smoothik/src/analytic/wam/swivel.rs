//! The WAM's self-motion: the swivel (elbow) rotation by `phi` about the
//! shoulder-wrist axis (thesis section 4.4.3, after its references \[18\],
//! \[21\]) and the optimisation of a cost over `phi`.
//!
//! Definition of `phi` used here. Let `u = P_w / |P_w|` (base frame) and
//! `r1` the unit component of the base z axis perpendicular to `u` (of the
//! base x axis when `u` is vertical), `r2 = u × r1`. In the shoulder frame,
//! `v(t4)` lies in the x-z plane; `w = (-v_z, 0, v_x) / |v|` is the unit
//! vector of that plane perpendicular to `v`, pointing towards the upper arm
//! `e_z` when `v_x > 0`. Then `phi` is the angle of `R_S w` about `u`,
//! measured from `r1`: the angle of the elbow point (the thesis's `CL`) about
//! the shoulder-wrist axis, 0 when it is on the upper side of the vertical
//! plane through that axis. For a given `phi` and `theta4`,
//! `R_S(phi) = u v̂^T + p w^T + (u × p) n^T` with `p = cos phi r1 + sin phi r2`,
//! `n = v̂ × w`: the thesis's rotation `R_phi` of the arm about `u`. Each
//! `(phi, theta4)` gives four solutions, the four-fold symmetry of the
//! thesis (shoulder `(t1 ± pi, -t2, t3 ± pi)` times wrist
//! `(t5 ± pi, -t6, t7 ± pi)`), eight with both elbows.

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::geometry::{shoulder_rotation, Candidate, SwivelFrame, WamGoal, WamRaw};
use super::solver::Wam;
/// The samples check shared by every family (re-exported for the WAM's files).
pub(crate) use crate::analytic::closed_form::check_samples;
use crate::analytic::optimise::polish;
use crate::analytic::solution::{max_change, rank, Cost, Solution};
use crate::analytic::subproblems::{zyz_angles, Few};
use crate::error::{check_finite, Result};
use crate::kinematics::task::wrap_angle;
use crate::model::Transform;

/// Default number of samples of `phi` over a turn for the optimisation.
pub const WAM_SWIVEL_SAMPLES: usize = 72;

/// Most Gauss-Newton steps of [`Wam::nearest_to_seed`] over the swivel angle.
const PROJECTION_STEPS: usize = 2;

/// The forward-difference step of [`Wam::nearest_to_seed`]'s derivative
/// `dq/dphi` \[rad\].
const PROJECTION_PROBE: f64 = 1e-5;

/// The distance to the seed (largest joint change \[rad\]), and the joint
/// motion of a step, below which [`Wam::nearest_to_seed`] stops stepping.
const NEAR_ENOUGH: f64 = 1e-3;

/// Gauss-Newton over the parameter `x` of a one-dimensional solution set
/// (`at(x, near)`: its solution at `x`, on the piece through `near`), from
/// `best` at `x0`, for the least squared distance `|q(x) - seed|^2`
/// (`dq/dx` by a forward difference): at most [`PROJECTION_STEPS`] steps
/// of at most 0.5 rad, each kept only where it brings `q` nearer `seed`,
/// stopping once within `enough` (largest joint change) of `seed` or once
/// a step moves the joints by less than [`NEAR_ENOUGH`].
fn descend(
    mut best: Candidate,
    x0: f64,
    seed: &[f64; 7],
    enough: f64,
    at: impl Fn(f64, &[f64; 7]) -> Option<Candidate>,
) -> Candidate {
    let mut x = x0;
    for _ in 0..PROJECTION_STEPS {
        if max_change(&best.q, seed) <= enough {
            break;
        }
        let Some(probe) = at(x + PROJECTION_PROBE, &best.q) else {
            break;
        };
        let (mut along, mut norm) = (0.0, 0.0);
        for ((b, p), s) in best.q.iter().zip(&probe.q).zip(seed) {
            let d = (p - b) / PROJECTION_PROBE;
            along += (b - s) * d;
            norm += d * d;
        }
        if norm <= 1e-12 {
            break;
        }
        let step = (-along / norm).clamp(-0.5, 0.5);
        // A step that moves the joints by less than that changes no
        // caller's verdict.
        if step.abs() * norm.sqrt() <= NEAR_ENOUGH {
            break;
        }
        match at(x + step, &best.q) {
            Some(c) if squared(&c, seed) < squared(&best, seed) => (best, x) = (c, x + step),
            _ => break,
        }
    }
    best
}

/// The squared joint distance of `c` from `seed`.
fn squared(c: &Candidate, seed: &[f64; 7]) -> f64 {
    c.q.iter().zip(seed).map(|(a, b)| (a - b).powi(2)).sum()
}

/// `|sin theta2|` of a seed below which [`Wam::nearest_to_seed`] also
/// descends over `theta1` (near the shoulder singularity, about 0.15 rad).
const SHOULDER_NEAR: f64 = 0.15;

/// Resolution of the optimal swivel angle \[rad\]. Every solution is exact
/// whatever its `phi`; only the cost is optimal to within `O(tol²)`.
const SWIVEL_TOLERANCE: f64 = 1e-4;

impl Wam<'_> {
    /// The swivel angle `phi` \[rad\] of a configuration `q` (the module's
    /// definition, with the wrist centre of `q` itself).
    pub fn swivel_angle(&self, q: &[f64]) -> Result<f64> {
        self.model.check_q(q)?;
        let mut a = [0.0; 7];
        a.copy_from_slice(q);
        Ok(self.swivel_of_q(&a))
    }

    pub(crate) fn swivel_of_q(&self, q: &[f64; 7]) -> f64 {
        let o = &self.chain.offsets;
        let t = [q[0] + o[0], q[1] + o[1], q[2] + o[2], q[3] + o[3]];
        let rs = shoulder_rotation(t[0], t[1], t[2]);
        let (vx, vz) = self.dims.v(t[3]);
        let pw = rs * Vector3::new(vx, 0.0, vz);
        SwivelFrame::new(&pw).map_or(0.0, |f| f.angle_of(&rs, vx, vz))
    }

    /// WamRaw solutions at swivel `phi` for the elbows selected by `elbow_index`
    /// (`None`: all), in the order elbow, shoulder `epsilon = +1, -1`, wrist
    /// `epsilon = +1, -1`.
    pub(crate) fn raw_at_swivel(
        &self,
        g: &WamGoal,
        frame: &SwivelFrame,
        phi: f64,
        elbow_index: Option<usize>,
        hint: &[f64; 7],
    ) -> Few<WamRaw, 8> {
        let mut out = Few::default();
        for (k, e) in g.elbows.as_slice().iter().enumerate() {
            if elbow_index.is_some_and(|i| i != k) {
                continue;
            }
            let rs = frame.shoulder(e.vx, e.vz, phi);
            let shoulders = zyz_angles(&rs, hint[0]);
            self.finish(g, &rs, &shoulders, e, hint[4], phi, &mut out);
        }
        out
    }

    /// The eight (four on a boundary of the elbow) solutions at swivel angle
    /// `phi` \[rad\], ranked by `cost`; empty when the pose is unreachable.
    pub fn at_swivel(&self, goal: &Transform, phi: f64, cost: &Cost) -> Result<Vec<Solution>> {
        check_finite("phi", &[phi])?;
        let Some(SwivelStart { hint, th, g, frame }) = self.swivel_start(goal, cost)? else {
            return Ok(Vec::new());
        };
        let raws = self.raw_at_swivel(&g, &frame, phi, None, &th);
        Ok(rank(
            raws.as_slice()
                .iter()
                .map(|r| self.to_solution(&self.evaluate(r, &hint, cost)))
                .collect(),
        ))
    }

    /// The analytic projection of `seed` (variables, near the self-motion
    /// of `goal`) onto the self-motion: from `seed`'s own swivel angle (the
    /// angle of its elbow about the goal's shoulder-wrist axis, the module's
    /// definition in the goal's frame), on the elbow root nearest `seed`'s
    /// `theta4` and the branch nearest `seed` there, the swivel angle moved
    /// by up to [`PROJECTION_STEPS`] Gauss-Newton steps towards the least
    /// squared joint distance to `seed` (the point a minimal-norm local solve
    /// reaches, where the swivel-to-joint map is far from an isometry: near
    /// the shoulder and wrist singularities), stopping once within `enough`
    /// (largest joint change) of `seed`. Near the shoulder singularity
    /// (`|sin theta2|` of `seed` below 0.15), where the swivel angle is
    /// degenerate, first the solution at `seed`'s own `theta1` (eqs.
    /// (13)-(15), the same elbow, the `theta2` root nearest `seed`'s),
    /// moved the same way over `theta1`: taken when within `enough`, else
    /// the nearer of the two descents. The nearest candidate evaluated,
    /// revolute values turned into the limits nearest `seed`; `None` when
    /// the pose is unreachable or its wrist centre is at the shoulder.
    /// Allocation-free (path mode's verifier, trajectory tracking).
    pub(crate) fn nearest_to_seed(
        &self,
        goal: &Transform,
        seed: &[f64; 7],
        enough: f64,
    ) -> Option<Candidate> {
        let g = self.prepare(goal).ok()?;
        let frame = g.frame?;
        let th = self.theta_hint(seed);
        let elbow = (0..g.elbows.len()).min_by(|&a, &b| {
            let off = |k: usize| wrap_angle(g.elbows.as_slice()[k].t4 - th[3]).abs();
            off(a).total_cmp(&off(b))
        })?;
        let cost = Cost::Weighted {
            reference: seed,
            weights: &crate::analytic::solution::WAM_WEIGHTS,
        };
        let enough = enough.max(NEAR_ENOUGH);
        // Near the shoulder singularity (`theta2 = 0`, joints 1 and 3
        // aligned) the swivel angle moves `theta1` and `theta3` fast and in
        // opposite senses: its steps overshoot, and a solution within
        // `enough` there can lie far from the nearest (the tracked path
        // zigzags along the self-motion). The self-motion parametrised by
        // `theta1` (eqs. (13)-(15), the thesis's choice) is not degenerate
        // there: from `seed`'s own `theta1`, descended over it.
        let mut over_theta1 = None;
        if th[1].sin().abs() < SHOULDER_NEAR {
            let mut one = g;
            one.elbows = Few::default();
            one.elbows.push(g.elbows.as_slice()[elbow]);
            let at = |v: f64, near: &[f64; 7]| self.theta1_nearest(&one, v, &th, seed, &cost, near);
            if let Some(start) = at(th[0], seed) {
                let c = descend(start, th[0], seed, enough, at);
                if max_change(&c.q, seed) <= enough {
                    return Some(c);
                }
                over_theta1 = Some(c);
            }
        }
        let (vx, vz) = self.dims.v(th[3]);
        let phi = frame.angle_of(&shoulder_rotation(th[0], th[1], th[2]), vx, vz);
        let raws = self.raw_at_swivel(&g, &frame, phi, Some(elbow), &th);
        let (branch, mut best) = raws
            .as_slice()
            .iter()
            .map(|r| self.evaluate(r, seed, &cost))
            .enumerate()
            .min_by(|a, b| max_change(&a.1.q, seed).total_cmp(&max_change(&b.1.q, seed)))?;
        let at = |phi: f64, _: &[f64; 7]| -> Option<Candidate> {
            let raws = self.raw_at_swivel(&g, &frame, phi, Some(elbow), &th);
            Some(self.evaluate(raws.as_slice().get(branch)?, seed, &cost))
        };
        best = descend(best, best.swivel, seed, enough, at);
        if let Some(c) = over_theta1.filter(|c| squared(c, seed) < squared(&best, seed)) {
            best = c;
        }
        Some(best)
    }

    /// The solution of the prepared goal `g` (its first elbow) with the DH
    /// angle `theta1` at `value` \[rad\] nearest `near` (variables: its
    /// root `theta2` nearest, then the wrist nearest by largest joint
    /// change), evaluated around `seed` (variables; `th` the same in DH
    /// angles).
    fn theta1_nearest(
        &self,
        g: &WamGoal,
        value: f64,
        th: &[f64; 7],
        seed: &[f64; 7],
        cost: &Cost,
        near: &[f64; 7],
    ) -> Option<Candidate> {
        let near_t2 = near[1] + self.chain.offsets[1];
        self.solve_theta1_near(g, value, th, near_t2)
            .as_slice()
            .iter()
            .map(|r| self.evaluate(r, seed, cost))
            .min_by(|a, b| max_change(&a.q, near).total_cmp(&max_change(&b.q, near)))
    }

    /// The self-motion sampled at `samples` swivel angles `2 pi k / samples`:
    /// all solutions at each, in order of `phi`, each flagged and costed.
    pub fn self_motion(
        &self,
        goal: &Transform,
        samples: usize,
        cost: &Cost,
    ) -> Result<Vec<Solution>> {
        check_samples(samples)?;
        let Some(SwivelStart { hint, th, g, frame }) = self.swivel_start(goal, cost)? else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        for k in 0..samples {
            let phi = 2.0 * PI * k as f64 / samples as f64;
            for r in self.raw_at_swivel(&g, &frame, phi, None, &th).as_slice() {
                out.push(self.to_solution(&self.evaluate(r, &hint, cost)));
            }
        }
        Ok(out)
    }

    /// Optimises `cost` over the swivel angle (thesis section 4.4.3): for
    /// each of the eight branches (elbow, shoulder, wrist), `samples` values
    /// of `phi` over a turn, then a compass search from the best (which,
    /// unlike golden section, also converges inside the narrow windows
    /// within limits near singularities), inside the limits; a branch with
    /// no sample within limits gives its best sample, flagged. Returns the optimum of every branch,
    /// distinct, ranked best first (within limits first, then by cost);
    /// empty when the pose is unreachable.
    pub fn optimise(&self, goal: &Transform, cost: &Cost, samples: usize) -> Result<Vec<Solution>> {
        check_samples(samples)?;
        let Some(SwivelStart { hint, th, g, frame }) = self.swivel_start(goal, cost)? else {
            return Ok(Vec::new());
        };
        let n_branches = 4 * g.elbows.len();
        // Per branch: best (phi, cost) within limits and overall.
        let mut within = [(0.0, f64::INFINITY); 8];
        let mut overall = [(0.0, f64::INFINITY); 8];
        for k in 0..samples {
            let phi = 2.0 * PI * k as f64 / samples as f64;
            let raws = self.raw_at_swivel(&g, &frame, phi, None, &th);
            for (b, r) in raws.as_slice().iter().enumerate() {
                let c = self.evaluate(r, &hint, cost);
                if c.within && c.cost < within[b].1 {
                    within[b] = (phi, c.cost);
                }
                if c.cost < overall[b].1 {
                    overall[b] = (phi, c.cost);
                }
            }
        }
        let h = 2.0 * PI / samples as f64;
        let mut found = Vec::with_capacity(n_branches);
        for b in 0..n_branches {
            // A branch with no sample within limits is only a flagged
            // fallback: its best sample, not refined.
            let limited = within[b].1.is_finite();
            let (phi0, f0) = if limited { within[b] } else { overall[b] };
            let mut f = |phi: f64| match self.branch_candidate(&g, &frame, phi, b, &th, &hint, cost)
            {
                Some(c) if c.within => c.cost,
                _ => f64::INFINITY,
            };
            let (phi, _) = if limited {
                polish(&mut f, (phi0, f0), 0.5 * h, SWIVEL_TOLERANCE)
            } else {
                (phi0, f0)
            };
            if let Some(c) = self.branch_candidate(&g, &frame, phi, b, &th, &hint, cost) {
                found.push(self.to_solution(&c));
            }
        }
        Ok(rank(found))
    }

    /// The candidate of branch `b` (elbow `b / 4`, shoulder `b / 2 % 2`,
    /// wrist `b % 2`) at `phi`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn branch_candidate(
        &self,
        g: &WamGoal,
        frame: &SwivelFrame,
        phi: f64,
        b: usize,
        th: &[f64; 7],
        hint: &[f64],
        cost: &Cost,
    ) -> Option<Candidate> {
        let raws = self.raw_at_swivel(g, frame, phi, Some(b / 4), th);
        raws.as_slice()
            .get(b % 4)
            .map(|r| self.evaluate(r, hint, cost))
    }
}

/// What the solvers over the swivel angle start from.
pub(crate) struct SwivelStart {
    /// The hint of the cost ([`Cost::hint`]), in variables.
    pub hint: [f64; 7],
    /// The same in DH angles.
    pub th: [f64; 7],
    /// The prepared goal.
    pub g: WamGoal,
    /// Its swivel frame.
    pub frame: SwivelFrame,
}

impl Wam<'_> {
    /// Checks `cost` and prepares `goal`; `None` when the wrist centre is at
    /// the shoulder (no swivel angle, no solution).
    pub(crate) fn swivel_start(
        &self,
        goal: &Transform,
        cost: &Cost,
    ) -> Result<Option<SwivelStart>> {
        cost.check(7)?;
        let hint = self.hint(cost);
        let g = self.prepare(goal)?;
        let Some(frame) = g.frame else {
            return Ok(None);
        };
        let th = self.theta_hint(&hint);
        Ok(Some(SwivelStart { hint, th, g, frame }))
    }
}
