//! `auto`'s closed-form first answer on the 7R families (the iiwa's S-R-S
//! arms, the Panda): for a full-pose goal far from the start (the
//! conditions of [`super::pull_far_start`]: no tracking), the solutions at
//! the start's own free value (its swivel angle, or the Panda's `q7`) are
//! computed in closed form ([`SevenR::fitted`]: up to eight, revolute values
//! turned into the limits nearest `q0`), then, while none is within limits,
//! at the free values [`FREE_OFFSETS`] away. The within-limits one nearest
//! `q0` (squared joint distance) at the first such free value is the answer
//! when FK confirms both tolerances (with the local solve's margin), after
//! no iteration (mode `distance`: a candidate the search may still beat).
//! Otherwise (none within limits, a singular pose, a tolerance missed) the
//! numeric search runs, its first local solve starting from the nearest
//! solution at the start's free value (clamped into the limits) when there
//! is one. Only with `analytic = "first"` and no centring. A near start
//! (tracking, a previous solution) goes straight to the local solve: from
//! there it converges in an iteration or two, cheaper than the closed form.
//!
//! On the random goals of `benchmarks/python_calls.py` from the middle of
//! the ranges this answers every iiwa goal and most Panda goals, and cuts
//! `auto`'s median per call by about a third (`examples/auto_profile.rs`,
//! `benchmarks/auto_results.md`).

use super::{local, Best, FAR_ORIENTATION, FAR_POSITION};
use crate::analytic::{Family7, SevenR};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::{goal_distance, wrap_angle};
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};

/// Offsets from the start's free value \[rad\] tried in turn until one has
/// a solution within limits (with two the Panda's median was 20 % slower,
/// most of its random goals having none within limits at `q0`'s `q7`).
const FREE_OFFSETS: [f64; 5] = [0.0, 1.0, -1.0, 2.0, -2.0];

/// What the closed form gives `auto` (see the module documentation).
#[derive(Clone, Copy)]
pub(super) enum First {
    /// A confirmed answer, after no iteration.
    Exact(Best),
    /// No confirmed answer, but a solution outside the limits: the first
    /// local solve starts from it (clamped into the limits) instead of `q0`.
    Seed([f64; MAX_DOF]),
    /// Nothing: the search runs as it would without the closed form.
    Nothing,
}

/// The closed form's answer or first seed (see the module documentation).
/// Allocation-free.
pub(super) fn answer(
    seven: &SevenR,
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    tol: (f64, f64),
) -> First {
    let Goal::Pose(pose) = goal else {
        return First::Nothing;
    };
    if q0.len() != 7 {
        return First::Nothing;
    }
    let (dp, dr) = goal_distance(goal, &tool_pose(model, q0));
    if dp <= FAR_POSITION && dr <= FAR_ORIENTATION {
        return First::Nothing;
    }
    let f0 = seven.free_of(q0);
    let (lo, hi) = seven.free_domain();
    let srs = seven.family() == Family7::Srs;
    let mut nearest: Option<([f64; 7], bool, f64)> = None;
    for off in FREE_OFFSETS {
        // The swivel angle is periodic; the Panda's q7 is held in its limits.
        let f = if srs {
            wrap_angle(f0 + off)
        } else {
            (f0 + off).clamp(lo, hi)
        };
        let (raw, within) = seven.fitted(pose, f, q0);
        // The nearest within limits, else the nearest of any.
        let here = raw
            .items
            .as_slice()
            .iter()
            .zip(within)
            .map(|(r, w)| (r.q, w, super::distance2(&r.q, q0)))
            .min_by(|a, b| b.1.cmp(&a.1).then(a.2.total_cmp(&b.2)));
        if nearest.is_none() {
            nearest = here;
        }
        if let Some(h) = here.filter(|h| h.1) {
            nearest = Some(h);
            break;
        }
    }
    let Some((qs, within, _)) = nearest else {
        return First::Nothing;
    };
    let mut q = [0.0; MAX_DOF];
    for ((x, v), s) in q.iter_mut().zip(model.variables()).zip(qs) {
        *x = s.clamp(v.lower, v.upper);
    }
    if !within {
        return First::Seed(q);
    }
    let (dp, dr) = goal_distance(goal, &tool_pose(model, &q[..7]));
    if dp > tol.0 * local::MARGIN || dr > tol.1 * local::MARGIN {
        return First::Seed(q);
    }
    let score = super::distance2(&q[..7], q0);
    First::Exact(Best {
        q,
        valid: true,
        score,
    })
}

/// The last [`answer`] of a thread for its cached model, with its inputs:
/// the Python binding asks [`super::closed_form_only`] first, then, when it
/// gives no answer, solves in full with the same inputs, which then reuses
/// this rather than solving the closed form again ([`answer`] is a function
/// of the model and these inputs alone).
#[derive(Clone, Copy)]
pub(super) struct Memo {
    goal: Transform,
    q0: [f64; 7],
    tol: (f64, f64),
    first: First,
}

/// [`answer`], from `memo` when it holds the same inputs (else computed and
/// kept there).
pub(super) fn answer_memo(
    memo: &mut Option<Memo>,
    seven: &SevenR,
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    tol: (f64, f64),
) -> First {
    let (Goal::Pose(pose), Ok(q)) = (goal, <[f64; 7]>::try_from(q0)) else {
        return First::Nothing;
    };
    if let Some(m) = memo.as_ref() {
        if m.goal == *pose && m.q0 == q && m.tol == tol {
            return m.first;
        }
    }
    let first = answer(seven, model, goal, q0, tol);
    *memo = Some(Memo {
        goal: *pose,
        q0: q,
        tol,
        first,
    });
    first
}
