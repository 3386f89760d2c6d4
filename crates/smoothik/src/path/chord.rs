//! The chord bound of a verified sub-step (items 1 and 2 of
//! [`super::edges`]): how far the tool can leave the Cartesian segment
//! between the samples of a joint interpolation, from bounds on the second
//! derivatives of the forward kinematics along a joint line.

use crate::model::{JointKind, Model};

/// The finest sampling of a chord's deviation: `1 / CHORD_INTERVALS` of
/// the chord between samples (the verifier samples the joint midpoint,
/// then every quarter only where the midpoint's margin is too loose). A
/// power of two; eighths were measured too and cost more than they saved
/// on the WAM's paths (issue 25 item 5, benchmarks/path_results.md).
pub const CHORD_INTERVALS: usize = 4;

/// The most a C^2 function whose second derivative is at most `m` in norm
/// (over `[0, 1]`) deviates from its linear interpolation between samples
/// `1 / intervals` apart: `m h^2 / 8`, `h = 1 / intervals`. Since that
/// interpolation is a convex combination of the samples, the function is
/// nowhere larger than its largest sample plus this margin.
pub fn interpolation_margin(m: f64, intervals: usize) -> f64 {
    let h = 1.0 / intervals as f64;
    m * h * h / 8.0
}

/// Per joint (in chain order), a bound \[m\] on the distance from its axis
/// to the tool point over the whole joint box: the sum of the lengths of
/// every fixed translation after it (origins, flange, tool) and of the
/// largest travel of every prismatic joint after it.
pub fn lever_bounds(model: &Model) -> Vec<f64> {
    let joints = model.joints();
    let mut out = vec![0.0; joints.len()];
    let mut after =
        model.flange().translation.vector.norm() + model.tool().translation.vector.norm();
    for (i, j) in joints.iter().enumerate().rev() {
        out[i] = after;
        after += j.origin.translation.vector.norm();
        if j.kind == JointKind::Prismatic {
            let v = &model.variables()[j.variable];
            let reach = v.lower.abs().max(v.upper.abs());
            after +=
                j.offset.abs() + j.multiplier.abs() * if reach.is_finite() { reach } else { 0.0 };
        }
    }
    out
}

/// The second-derivative bounds along a chord for one model: the levers
/// of [`lever_bounds`] and a per-joint scratch (allocation-free per chord).
#[derive(Debug, Clone)]
pub struct ChordBounds {
    /// [`lever_bounds`] of the model.
    lever: Vec<f64>,
    /// Per joint, its motion along the current chord (scratch).
    travel: Vec<f64>,
}

impl ChordBounds {
    /// The bounds of `model`.
    pub fn new(model: &Model) -> Self {
        ChordBounds {
            lever: lever_bounds(model),
            travel: vec![0.0; model.joints().len()],
        }
    }

    /// Bounds on the second derivatives of the tool's position \[m\] and
    /// orientation \[rad\] along the chord `q(s) = qa + s (qb - qa)`,
    /// `s` in `[0, 1]`. With `a_i` the motion of joint `i` along the chord:
    /// `d^2 p / ds^2 = sum_ij a_i a_j d^2 p / dq_i dq_j`, where for two
    /// revolute joints `i <= j` the term `z_i x (z_j x (p - o_j))` is at most
    /// the lever of joint `j` ([`lever_bounds`]), a term with a prismatic
    /// joint at most 1 (zero when the prismatic one comes first); the
    /// angular velocity `sum_i a_i z_i` changes at most by
    /// `sum_{i<j} a_i a_j`, bounded by `(sum_i a_i)^2` over revolute joints
    /// (a factor 2 of margin for the curvature of the rotation's log map).
    pub fn second_derivatives(&mut self, model: &Model, qa: &[f64], qb: &[f64]) -> (f64, f64) {
        let joints = model.joints();
        for (t, j) in self.travel.iter_mut().zip(joints) {
            *t = (j.multiplier * (qb[j.variable] - qa[j.variable])).abs();
        }
        let (mut mp, mut rev) = (0.0, 0.0);
        for (i, ji) in joints.iter().enumerate() {
            let ai = self.travel[i];
            if ji.kind == JointKind::Revolute {
                rev += ai;
            }
            for (j, jj) in joints.iter().enumerate().skip(i) {
                let both = ji.kind == JointKind::Revolute && jj.kind == JointKind::Revolute;
                let bound = if both { self.lever[j] } else { 1.0 };
                let pair = if i == j { 1.0 } else { 2.0 };
                mp += pair * ai * self.travel[j] * bound;
            }
        }
        (mp, rev * rev)
    }
}
