//! `auto`'s closed-form first answer on the 7R families (the iiwa's S-R-S
//! arms, the Panda): for a full-pose goal far from the start (the
//! conditions of [`super::pull_far_start`]: no tracking), the solutions at
//! the start's own free value (its swivel angle, or the Panda's `q7`) are
//! computed in closed form (the family's
//! [`ClosedForm::nearest_over_free`]: up to eight, revolute values turned
//! into the limits nearest `q0`), then, while none is within limits, at the
//! free values [`FREE_OFFSETS`] away. The within-limits one nearest
//! `q0` (squared joint distance) at the first such free value is the answer
//! when independent FK confirms both tolerances (with the local solve's
//! margin; the caller's check, the answer's one FK), after
//! no iteration (mode `distance`: a candidate the search may still beat).
//! Otherwise (none within limits, a singular pose, a tolerance missed) the
//! numeric search runs, its first local solve starting from the nearest
//! solution at the start's free value (clamped into the limits) when there
//! is one. Only with `analytic = "first"` and no centring. A near start
//! (tracking, a previous solution) goes straight to the local solve: from
//! there it converges in an iteration or two, cheaper than the closed form.
//!
//! On the random goals of `benchmarks/python_calls.py` from the middle of
//! the ranges this answers every iiwa goal and 255 of 256 Panda goals
//! (`benchmarks/auto_results.md`).

use super::{Best, Cache, Settings, FAR_ORIENTATION, FAR_POSITION};
use crate::analytic::ClosedForm;
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::model::{Model, Transform};
use crate::solve::Options;

/// Offsets from the start's free value \[rad\] tried in turn until one has
/// a solution within limits, coarse to fine over about ±3 rad: multiples
/// of 0.9 rad, then the odd multiples of 0.45, then of 0.225. A free value
/// whose solutions all leave the limits costs a fraction of a solve (their
/// roots are dropped when found), and the feasible free values of a random
/// goal form bands about 2 rad wide on average, so a coarse step finds one
/// in fewer tries than an outward walk: on 256 random Panda goals from the
/// middle of the ranges, a median of 2.7 µs in Rust against 3.3 µs for 21
/// offsets 0.3 rad apart and 5.1 µs for the five offsets 0, ±1, ±2 tried
/// before (`examples/analytic_speed.rs` times `auto` on such goals).
pub(super) const FREE_OFFSETS: [f64; 27] = [
    0.0, 0.9, -0.9, 1.8, -1.8, 2.7, -2.7, 0.45, -0.45, 1.35, -1.35, 2.25, -2.25, 0.225, -0.225,
    0.675, -0.675, 1.125, -1.125, 1.575, -1.575, 2.025, -2.025, 2.475, -2.475, 2.925, -2.925,
];

/// The 7R closed form's start ((this module)) with `analytic = "first"`
/// and no centring, after asking `options.cancel`.
pub(super) fn start(
    cache: &mut Cache,
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    s: &Settings,
) -> Result<First> {
    let Some(seven) = cache.family.as_deref().filter(|f| f.answers_over_free()) else {
        return Ok(First::Nothing);
    };
    if !s.analytic_first || s.centring != 0.0 {
        return Ok(First::Nothing);
    }
    if options.cancel.requested() {
        return Err(Error::Cancelled);
    }
    Ok(answer_memo(&mut cache.memo, seven, model, goal, q0))
}

/// What the closed form gives `auto` (see the module documentation).
#[derive(Clone, Copy)]
pub(super) enum First {
    /// A within-limits closed-form solution (FK-confirmed by the closed
    /// form; the caller checks the tolerances by independent FK, which
    /// makes it the answer after no iteration, else the first seed).
    Within(Best),
    /// No confirmed answer, but a solution outside the limits: the first
    /// local solve starts from it (clamped into the limits) instead of `q0`.
    Seed([f64; MAX_DOF]),
    /// Nothing: the search runs as it would without the closed form.
    Nothing,
}

/// The closed form's answer or first seed (see the module documentation).
/// Allocation-free.
pub(super) fn answer(seven: &dyn ClosedForm, model: &Model, goal: &Goal, q0: &[f64]) -> First {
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
    let mut qs = [0.0; 7];
    let Some(within) = seven.nearest_over_free(pose, q0, &FREE_OFFSETS, &mut qs) else {
        return First::Nothing;
    };
    let mut q = [0.0; MAX_DOF];
    for ((x, v), s) in q.iter_mut().zip(model.variables()).zip(qs) {
        *x = s.clamp(v.lower, v.upper);
    }
    if !within {
        return First::Seed(q);
    }
    let score = super::distance2(&q[..7], q0);
    First::Within(Best {
        q,
        valid: true,
        colliding: false,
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
    first: First,
}

/// [`answer`], from `memo` when it holds the same inputs (else computed and
/// kept there).
pub(super) fn answer_memo(
    memo: &mut Option<Memo>,
    seven: &dyn ClosedForm,
    model: &Model,
    goal: &Goal,
    q0: &[f64],
) -> First {
    let (Goal::Pose(pose), Ok(q)) = (goal, <[f64; 7]>::try_from(q0)) else {
        return First::Nothing;
    };
    if let Some(m) = memo.as_ref() {
        if m.goal == *pose && m.q0 == q {
            return m.first;
        }
    }
    let first = answer(seven, model, goal, q0);
    *memo = Some(Memo {
        goal: *pose,
        q0: q,
        first,
    });
    first
}

#[cfg(test)]
mod tests {
    use super::{answer, First};
    use crate::analytic::closed_form_for;
    use crate::kinematics::fk::tool_pose;
    use crate::kinematics::task::goal_distance;
    use crate::kinematics::Goal;
    use crate::model::{robots, LIMIT_TOLERANCE};
    use crate::solve::auto::seeds::SplitMix64;

    #[test]
    fn exact_answers_meet_fk_within_limits_and_near_starts_are_left_alone() {
        for name in ["iiwa14", "panda", "wam"] {
            let model = robots::load(name).expect("built-in");
            let seven = closed_form_for(&model).expect("a 7R family");
            assert!(seven.answers_over_free(), "{name}");
            let mid = model.middle();
            let mut rng = SplitMix64::new(7);
            let mut q = vec![0.0; 7];
            let mut exact = 0;
            for _ in 0..64 {
                rng.configuration(&model, &mut q);
                let goal = Goal::Pose(tool_pose(&model, &q));
                let tol = (1e-5, 1e-4);
                if let First::Within(best) = answer(&*seven, &model, &goal, &mid) {
                    exact += 1;
                    let (dp, dr) = goal_distance(&goal, &tool_pose(&model, &best.q[..7]));
                    assert!(dp <= tol.0 && dr <= tol.1, "{name}: {dp} {dr}");
                    assert!(model.within_limits(&best.q[..7], LIMIT_TOLERANCE), "{name}");
                    assert!(best.valid);
                }
                // A start next to the goal (tracking) goes to the local solve.
                let near: Vec<f64> = q.iter().map(|x| x + 1e-4).collect();
                assert!(matches!(
                    answer(&*seven, &model, &goal, &near),
                    First::Nothing
                ));
            }
            // Most random goals are answered in closed form from the middle.
            assert!(exact >= 32, "{name}: {exact} of 64");
        }
    }

    #[test]
    fn closed_form_only_and_the_memo_give_the_full_solve_answer() {
        use crate::solve::auto::closed_form_only;
        use crate::solve::{solve, Options};
        let bits = |q: &[f64]| q.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for name in ["iiwa14", "panda", "wam"] {
            let model = robots::load(name).expect("built-in");
            let mid = model.middle();
            let opts = Options::default();
            let mut rng = SplitMix64::new(11);
            let mut q = vec![0.0; 7];
            let goals: Vec<Goal> = (0..32)
                .map(|_| {
                    rng.configuration(&model, &mut q);
                    Goal::Pose(tool_pose(&model, &q))
                })
                .collect();
            // Without any memo: each goal on a fresh thread.
            let fresh: Vec<Vec<u64>> = goals
                .iter()
                .map(|g| {
                    std::thread::scope(|s| {
                        s.spawn(|| bits(&solve(&model, g, "auto", &mid, &opts).unwrap().q))
                            .join()
                            .unwrap()
                    })
                })
                .collect();
            for (g, want) in goals.iter().zip(&fresh) {
                let quick = closed_form_only(&model, g, &mid, &opts).unwrap();
                let full = solve(&model, g, "auto", &mid, &opts).unwrap();
                assert_eq!(&bits(&full.q), want, "{name}");
                if let Some(r) = quick {
                    assert_eq!(&bits(&r.q), want, "{name}");
                    assert!(r.converged && r.iterations == 0);
                }
            }
        }
    }
}
