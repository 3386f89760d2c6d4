//! Seeds of `auto`'s restarts: the start, the analytic solutions of the WAM,
//! the middle of the ranges, then uniform random configurations from a
//! deterministic SplitMix64 generator.

use std::f64::consts::PI;

use crate::analytic::wam::WamParts;
use crate::analytic::wam_fixed::Candidates;
use crate::analytic::{Cost, FixedJoint, Wam, WAM_SEARCH_STEP, WAM_WEIGHTS};
use crate::kinematics::Goal;
use crate::model::Model;

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny, fast, deterministic
/// 64-bit generator; the same seed gives the same sequence on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform configuration within `model`'s limits into `out` (`dof`
    /// entries); an unbounded variable is drawn in `[-pi, pi)`.
    pub fn configuration(&mut self, model: &Model, out: &mut [f64]) {
        for (x, v) in out.iter_mut().zip(model.variables()) {
            let (lo, hi) = if v.is_bounded() {
                (v.lower, v.upper)
            } else {
                (-PI, PI)
            };
            *x = lo + (hi - lo) * self.next_f64();
        }
    }
}

/// The seed sequence of one solve: index 0 the start, then the analytic
/// solutions (WAM full-pose goals only, computed on first use), the middle of
/// the ranges, then random configurations. Allocation-free: the analytic
/// solutions are held in a fixed-capacity buffer.
#[derive(Debug)]
pub(crate) struct Seeds {
    rng: SplitMix64,
    /// The WAM's solver until its seeds are computed (on first use).
    wam: Option<WamParts>,
    analytic: Candidates,
    next_analytic: usize,
    middle_done: bool,
}

impl Seeds {
    /// A sequence whose random part starts at `seed`; analytic seeds only
    /// when the model is a WAM (`wam`: its solver's parts).
    pub fn new(seed: u64, wam: Option<WamParts>) -> Seeds {
        Seeds {
            rng: SplitMix64::new(seed),
            wam,
            analytic: Candidates::default(),
            next_analytic: 0,
            middle_done: false,
        }
    }

    /// Writes the next seed after the start into `out`.
    pub fn next(&mut self, model: &Model, goal: &Goal, q0: &[f64], out: &mut [f64]) {
        if let Some(parts) = self.wam.take() {
            analytic_seeds(&parts.with_model(model), goal, q0, &mut self.analytic);
        }
        if let Some(s) = self.analytic.as_slice().get(self.next_analytic) {
            self.next_analytic += 1;
            out.copy_from_slice(&s.q);
            return;
        }
        if !self.middle_done {
            self.middle_done = true;
            for (x, v) in out.iter_mut().zip(model.variables()) {
                *x = v.middle();
            }
            if out != q0 {
                return;
            }
        }
        self.rng.configuration(model, out);
    }
}

/// The WAM's closed-form solutions with `theta1` at `q0`'s value into `out`
/// (each one an exact solution, possibly outside the limits, ranked within
/// limits first and then by the weighted distance to `q0`); empty for goals
/// other than full poses.
fn analytic_seeds(wam: &Wam, goal: &Goal, q0: &[f64], out: &mut Candidates) {
    out.clear();
    let Goal::Pose(pose) = goal else {
        return;
    };
    let cost = Cost::Weighted {
        reference: q0,
        weights: &WAM_WEIGHTS,
    };
    // An error (a non-finite goal, caught earlier) leaves `out` empty.
    let _ = wam.fixed_into(pose, FixedJoint::Theta1, q0[0], &cost, out);
}

/// Whether the WAM's closed form proves the full-pose `goal` out of reach
/// (false for other goals): the outward search of method `wam_analytic`
/// ([`crate::analytic::wam_analytic`]) finds no solution at any `theta1`.
pub(crate) fn wam_proves_unreachable(wam: &Wam, goal: &Goal, q0: &[f64]) -> bool {
    let Goal::Pose(pose) = goal else {
        return false;
    };
    let cost = Cost::Weighted {
        reference: q0,
        weights: &WAM_WEIGHTS,
    };
    wam.search(pose, FixedJoint::Theta1, q0, &cost, WAM_SEARCH_STEP)
        .is_ok_and(|found| found.is_empty())
}

/// Whether the WAM's wrist centre for the full-pose `goal` lies outside the
/// arm's reach (the elbow's distance equation has no root): the cheap part
/// of [`wam_proves_unreachable`], false for other goals.
pub(crate) fn wam_wrist_out_of_reach(wam: &Wam, goal: &Goal) -> bool {
    let Goal::Pose(pose) = goal else {
        return false;
    };
    wam.prepare(pose)
        .is_ok_and(|g| g.elbows.as_slice().is_empty())
}
