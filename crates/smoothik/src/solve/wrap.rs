//! Continuous joints in the answers: a revolute variable without limits
//! (URDF `continuous`) has the same pose at `q` and `q + 2πk`, so every
//! solver's result is moved by whole turns to the value nearest to the start
//! `q0`, in `(q0 - π, q0 + π]` \[rad\]. With the default start (the middle of
//! the ranges, 0 for an unbounded joint) that is `(-π, π]`; along a
//! trajectory, where each waypoint starts from the previous answer, it is
//! the value nearest to the previous waypoint.
//!
//! Applied in [`super::IkResult::new`], so that every path (single solves,
//! batches, trajectories, iterative and direct methods) returns the same.
//! Bounded joints are never moved (their limits decide), nor is a variable
//! that also drives a prismatic joint or a mimic joint with a non-integer
//! multiplier (a turn of it would change the pose).

use std::f64::consts::{PI, TAU};

use crate::model::{JointKind, Model};

/// Whether variable `v` of `model` can be moved by whole turns without
/// changing any joint's pose: revolute, unbounded, and every joint it drives
/// revolute with an integer multiplier.
pub fn is_continuous(model: &Model, v: usize) -> bool {
    let var = &model.variables()[v];
    var.kind == JointKind::Revolute
        && var.lower == f64::NEG_INFINITY
        && var.upper == f64::INFINITY
        && model
            .joints()
            .iter()
            .filter(|j| j.variable == v)
            .all(|j| j.kind == JointKind::Revolute && j.multiplier.fract() == 0.0)
}

/// The angle `x + 2πk` nearest to `reference`, in `(reference - π, reference + π]`
/// \[rad\]; `x` itself when either is not finite.
pub fn nearest_turn(x: f64, reference: f64) -> f64 {
    if !(x.is_finite() && reference.is_finite()) {
        return x;
    }
    let d = x - reference;
    let mut wrapped = d - TAU * (d / TAU).round();
    if wrapped <= -PI {
        wrapped += TAU;
    } else if wrapped > PI {
        wrapped -= TAU;
    }
    if wrapped == d {
        return x; // already nearest: keep the bits
    }
    reference + wrapped
}

/// Moves every continuous variable of `q` ([`is_continuous`]) to its value
/// nearest to `q0` ([`nearest_turn`]); `q` and `q0` have `model.dof()` entries.
pub fn continuous_nearest(model: &Model, mut q: Vec<f64>, q0: &[f64]) -> Vec<f64> {
    for (v, (x, r)) in q.iter_mut().zip(q0).enumerate() {
        if is_continuous(model, v) {
            *x = nearest_turn(*x, *r);
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::nearest_turn;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn nearest_turn_lands_within_half_a_turn_of_the_reference() {
        for &r in &[0.0, 1.0, -3.0, 6.0, 100.0] {
            for k in -5..=5 {
                for &x in &[0.0, 0.3, -2.9, PI, -PI, 3.5] {
                    let y = nearest_turn(x + TAU * f64::from(k), r);
                    assert!(
                        y - r > -PI - 1e-12 && y - r <= PI + 1e-12,
                        "{x} {k} {r}: {y}"
                    );
                    let turns = (y - x) / TAU;
                    assert!((turns - turns.round()).abs() < 1e-9, "{x} {k} {r}: {y}");
                }
            }
        }
        assert_eq!(nearest_turn(0.25, 0.0), 0.25);
        assert_eq!(nearest_turn(PI, 0.0), PI);
        assert!(nearest_turn(f64::NAN, 0.0).is_nan());
    }
}
