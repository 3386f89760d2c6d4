//! `auto` with collision checks ([`Options::collision`]): the closed-form
//! branches filtered by the proxies, then the numeric search with the
//! velocity damper in every local step ([`super::damper`]).
//!
//! - **6R families** (finitely many, all known solutions): every
//!   within-limits solution, nearest `q0` first
//!   ([`ClosedForm::within_limits_at`]); the first collision-free one that
//!   meets the tolerances by independent FK answers with `iterations = 0`.
//!   When every one collides and the pose is not singular, no configuration
//!   is free: status [`Status::Collision`] at once, the least-penetrating
//!   solution returned (a proof, as `unreachable` is).
//! - **7R families** (and the WAM through its `q7` form), from a start far
//!   from the goal: the free parameter swept over `q0`'s own value and the
//!   offsets of `seven_first.rs` (about ±3 rad, coarse to fine); at each
//!   value every within-limits solution, nearest `q0` first, and in mode
//!   `speed` the first collision-free one answers (mode `distance`: the
//!   nearest found over the whole sweep, a candidate the search may beat).
//!   When none is free, the free parameter is swept densely over its whole
//!   domain (its limits, or a whole turn of the swivel), down to 0.014 rad
//!   apart: a narrow free band, or one beyond ±3 rad of `q0`'s own value
//!   near a limit), and when still
//!   none is free the numeric search starts from the nearest colliding
//!   solution, from which the damper slides the arm out along its
//!   self-motion, with at most [`SWEPT_RESTARTS`] seeds.
//! - **The numeric search**: as without checks, every local solve
//!   constrained and converged only collision-free; one that meets the
//!   goal only in collision is a candidate of its own rank. When nothing
//!   meets the goal, one unconstrained local solve from the best state
//!   tells a goal reachable only in collision (status `collision`: a goal
//!   inside an obstacle) from one not reached (`budget`).
//!
//! The result's [`IkResult::distance`] and [`IkResult::start_distance`] are
//! the least signed distance less the margin at the answer and at `q0`.

use super::{
    cache_for, distance2, exact_result, judge, search, seven_first, Best, Mode, Settings, CACHE,
    FAR_ORIENTATION, FAR_POSITION,
};
use crate::analytic::{ClosedForm, SeedSet};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::methods::Params;
use crate::model::Model;
use crate::solve::auto::seeds::Seeds;
use crate::solve::collision::{CollisionCheck, CollisionScratch};
use crate::solve::{IkResult, Options, Status};

/// The seeds the numeric search tries (at most `max_restarts`) after the
/// 7R sweep met the goal within limits at its free values, every solution
/// in collision (see [`run`]).
pub const SWEPT_RESTARTS: usize = 20;

/// What the closed forms leave to the search.
struct Leftover {
    /// The first seed (the nearest colliding 7R solution), if any.
    first: Option<[f64; MAX_DOF]>,
    /// A collision-free candidate the search may beat (mode `distance`).
    found: Option<Best>,
    /// The best colliding candidate met.
    colliding: Option<Best>,
    /// Whether the 7R sweep ran in full and met the goal within limits,
    /// every solution in collision ([`SWEPT_RESTARTS`]).
    swept: bool,
}

/// The closed forms' verdict.
enum Closed {
    /// An answer, judged (free, or a proof that every solution collides).
    Done(IkResult),
    /// Search on.
    Search(Leftover),
}

/// `auto`'s search with `check` (inputs checked by the caller).
pub(super) fn run(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    params: &Params,
    settings: &Settings,
    check: &CollisionCheck,
) -> Result<IkResult> {
    CACHE.with(|cell| {
        let mut slot = cell.borrow_mut();
        let cache = cache_for(&mut slot, model);
        let start = check.start_distance(cache.collision.workspace(check), q0);
        if options.max_iter == 0 {
            let result = judge(model, goal, q0.to_vec(), q0, 0, false, settings, params);
            let verdict = check.assess(cache.collision.workspace(check), q0);
            return Ok(finish(result, verdict, start));
        }
        let family = cache.family.clone();
        let left = match closed_forms(
            family.as_deref(),
            check,
            &mut cache.collision,
            (model, goal, q0),
            options,
            settings,
            params,
        )? {
            Closed::Done(result) => return Ok(finish_start(result, start)),
            Closed::Search(left) => left,
        };
        // A sweep that met the goal within limits at every free value
        // tried, always in collision, leaves little to the seeds: they
        // explore the same self-motion, and on the collision test beds of
        // `examples/collision_ik_profile.rs` restarts past the 20th found
        // one free answer in 100 goals (Panda; none on the iiwa) for ten
        // times the time. The cap cuts the tail of goals with no free answer.
        let mut capped = *settings;
        if left.swept {
            capped.max_restarts = settings.max_restarts.min(SWEPT_RESTARTS);
        }
        let settings = &capped;
        let mut seeds = Seeds::new(settings.seed, family.clone());
        let mut proves_unreachable = |cheap: bool| {
            family.as_ref().is_some_and(|f| {
                if cheap {
                    f.out_of_reach(goal)
                } else {
                    f.proves_unreachable(goal, q0)
                }
            })
        };
        let n = model.dof();
        let (mut best, iterations, unreachable) = search(
            model,
            goal,
            (q0, left.first.as_ref().map(|q| &q[..n]), left.found),
            options,
            settings,
            (&mut cache.local, &mut seeds),
            &mut proves_unreachable,
            Some((check, &mut cache.collision)),
        )?;
        if let Some(c) = left.colliding {
            best.offer_colliding(&c.q[..n], -c.score);
        }
        if !best.valid && !best.colliding && !unreachable {
            // Reached at all, collisions aside? One unconstrained local solve.
            cache.local.load(&best.q[..n]);
            let tol = super::local::Tolerance {
                position: settings.tol_position,
                orientation: settings.tol_orientation,
            };
            let out = cache.local.solve(
                model,
                goal,
                &options.weights,
                tol,
                settings.local_iter,
                None,
            );
            if out.reached {
                let q = &cache.local.q[..n];
                let d = check.distance(cache.collision.workspace(check), q);
                if d >= 0.0 {
                    best.offer(q, true, distance2(q, q0));
                } else {
                    best.offer_colliding(q, d);
                }
            }
        }
        let q = best.q[..n].to_vec();
        let verdict = check.assess(cache.collision.workspace(check), &q);
        let result = judge(
            model,
            goal,
            q,
            q0,
            iterations,
            unreachable,
            settings,
            params,
        );
        Ok(finish(result, verdict, start))
    })
}

/// [`super::closed_form_only`] with `check`: the closed forms' answer when
/// they give one the full solve would return (see there).
pub(super) fn closed_form_only(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    params: &Params,
    settings: &Settings,
    check: &CollisionCheck,
) -> Result<Option<IkResult>> {
    CACHE.with(|cell| {
        let mut slot = cell.borrow_mut();
        let cache = cache_for(&mut slot, model);
        let family = cache.family.clone();
        let closed = closed_forms(
            family.as_deref(),
            check,
            &mut cache.collision,
            (model, goal, q0),
            options,
            settings,
            params,
        )?;
        Ok(match closed {
            Closed::Done(result) => {
                let start = check.start_distance(cache.collision.workspace(check), q0);
                Some(finish_start(result, start))
            }
            Closed::Search(_) => None,
        })
    })
}

/// `result` with its verdict (free, and its padded distance unless
/// deferred: [`CollisionCheck::assess`]) and the start's distance:
/// converged only when also free (else [`Status::Collision`]).
fn finish(mut result: IkResult, (free, d): (bool, Option<f64>), start: Option<f64>) -> IkResult {
    result.distance = d;
    result.start_distance = start;
    if result.converged && !free {
        result.status = Status::Collision;
        result.converged = false;
    }
    result
}

/// `result` (its distance already set) with the start's distance.
fn finish_start(mut result: IkResult, start: Option<f64>) -> IkResult {
    result.start_distance = start;
    result
}

/// The closed forms with `check` (see the module documentation); asks
/// `options.cancel` first.
fn closed_forms(
    family: Option<&dyn ClosedForm>,
    check: &CollisionCheck,
    scratch: &mut CollisionScratch,
    (model, goal, q0): (&Model, &Goal, &[f64]),
    options: &Options,
    s: &Settings,
    params: &Params,
) -> Result<Closed> {
    let nothing = Closed::Search(Leftover {
        first: None,
        found: None,
        colliding: None,
        swept: false,
    });
    let (Some(family), Goal::Pose(pose)) = (family, goal) else {
        return Ok(nothing);
    };
    if !s.analytic_first {
        return Ok(nothing);
    }
    if options.cancel.requested() {
        return Err(Error::Cancelled);
    }
    // A free solution's result when it meets the tolerances by
    // independent FK (`d`: its padded distance, unless deferred).
    let judge_free = |q: &[f64; MAX_DOF], d: Option<f64>| -> Option<IkResult> {
        let result = exact_result(model, goal, q, q0, s, params)?;
        Some(finish(result, (true, d), None))
    };
    let n = model.dof();
    let mut set = SeedSet::default();
    if !family.answers_over_free() {
        let Some(complete) = family.within_limits_at(pose, q0, 0.0, &mut set) else {
            return Ok(nothing);
        };
        // One query per solution, nearest q0 first: the boolean check
        // when deferred (the colliding ones measured after, only when none
        // is free), else its distance, which decides free or not, is the
        // answer's and ranks the least-penetrating candidate.
        let mut colliding: Option<Best> = None;
        for q in set.as_slice() {
            let (free, d) = check.assess(scratch.workspace(check), &q[..n]);
            if let Some(result) = free.then(|| judge_free(q, d)).flatten() {
                return Ok(Closed::Done(result));
            }
            let Some(d) = d else {
                continue;
            };
            if colliding.map_or(true, |c| -d < c.score) {
                colliding = Some(Best {
                    q: *q,
                    valid: false,
                    colliding: true,
                    score: -d,
                });
            }
        }
        if check.is_deferred() {
            colliding = least_penetrating(check, scratch, &set, n);
        }
        if let (true, Some(c)) = (complete, colliding) {
            let result = judge(model, goal, c.q[..n].to_vec(), q0, 0, false, s, params);
            if result.converged {
                let verdict = (false, Some(-c.score));
                return Ok(Closed::Done(finish(result, verdict, None)));
            }
        }
        return Ok(Closed::Search(Leftover {
            first: None,
            found: None,
            colliding,
            swept: false,
        }));
    }
    if s.centring != 0.0 || near_goal(model, goal, q0) {
        return Ok(nothing);
    }
    let mut left = Leftover {
        first: None,
        found: None,
        colliding: None,
        swept: false,
    };
    // The coarse offsets, then (only while nothing free is found) the
    // dense ones: a goal whose free values are free only in a narrow band
    // is found here, for a fraction of the numeric search's cost.
    let mut first_set: Option<SeedSet> = None;
    let coarse = seven_first::FREE_OFFSETS.len();
    let span = family.free_offset_span(q0);
    let offsets = seven_first::FREE_OFFSETS
        .into_iter()
        .chain(dense_offsets(span));
    for (i, off) in offsets.enumerate() {
        if i >= coarse && left.found.is_some() {
            break;
        }
        if family.within_limits_at(pose, q0, off, &mut set).is_none() {
            return Ok(nothing);
        }
        if set.as_slice().is_empty() {
            continue;
        }
        // The first free value with solutions within limits: its nearest is
        // the search's first seed, and its colliding solutions the colliding
        // candidates (measured only when no free answer ends the sweep here).
        let first_value = left.first.is_none();
        if first_value {
            left.first = Some(set.as_slice()[0]);
        }
        // The boolean check first (it stops at the first overlap), the
        // distance only for the free solution.
        let free = set
            .as_slice()
            .iter()
            .find(|q| !check.collides(scratch.workspace(check), &q[..n]));
        let answer = free.and_then(|q| {
            let d =
                (!check.is_deferred()).then(|| check.distance(scratch.workspace(check), &q[..n]));
            judge_free(q, d).map(|result| (q, result))
        });
        if first_value && !(s.mode == Mode::Speed && answer.is_some()) {
            // Measured after the sweep, and only when it finds nothing
            // free: a free answer outranks every colliding candidate, and
            // each measure may refine pairs on the meshes.
            first_set = Some(set);
        }
        let Some((q, result)) = answer else {
            continue;
        };
        match s.mode {
            Mode::Speed => return Ok(Closed::Done(result)),
            Mode::Distance => {
                let score = distance2(&q[..n], q0);
                if left.found.map_or(true, |f| score < f.score) {
                    left.found = Some(Best {
                        q: *q,
                        valid: true,
                        colliding: false,
                        score,
                    });
                }
            }
        }
    }
    if left.found.is_some() {
        left.first = None;
    } else if let Some(first) = &first_set {
        left.colliding = least_penetrating(check, scratch, first, n);
    }
    left.swept = left.found.is_none() && left.first.is_some();
    Ok(Closed::Search(left))
}

/// The finest step of [`seven_first::FREE_OFFSETS`] \[rad\].
const COARSE_STEP: f64 = 0.225;
/// How many times the dense sweep halves [`COARSE_STEP`]: down to 0.014
/// rad, so that a free band of the free parameter that wide is met.
const DENSE_LEVELS: i32 = 4;

/// The offsets of the dense sweep \[rad\], after
/// [`seven_first::FREE_OFFSETS`] (the multiples of `COARSE_STEP` within
/// ±2.925 rad), over the whole `span` of offsets that reach distinct free
/// values ([`ClosedForm::free_offset_span`]; the coarse span without one):
/// level by level (`COARSE_STEP / 2`, then `/ 4`, ...) the grid's values
/// not tried before, each level nearest first, both signs; the span's two
/// ends (a joint limit, where a free band may start) with the first level.
fn dense_offsets(span: Option<(f64, f64)>) -> impl Iterator<Item = f64> {
    let coarse = seven_first::FREE_OFFSETS
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let (below, above) = span.unwrap_or((-coarse, coarse));
    let reach = below.abs().max(above.abs());
    let inside = move |off: &f64| *off >= below && *off <= above;
    let finest = COARSE_STEP / f64::from(1 << DENSE_LEVELS);
    let on_grid = move |e: &f64| ((e / finest).round() * finest - e).abs() < 1e-9;
    let ends = [below, above]
        .into_iter()
        .filter(move |e| span.is_some() && !on_grid(e));
    (1..=DENSE_LEVELS)
        .flat_map(move |level| {
            let step = COARSE_STEP / f64::from(1 << level);
            (1..)
                .map(move |m: i32| (m, step * f64::from(m)))
                .take_while(move |(_, off)| *off <= reach)
                // Odd multiples are new at this level; even ones are the
                // coarser grid's, new only beyond the coarse span at level 1.
                .filter(move |(m, off)| m % 2 == 1 || (level == 1 && *off > coarse + 1e-9))
                .flat_map(|(_, off)| [off, -off])
        })
        .filter(inside)
        .chain(ends)
}

/// Whether `q0`'s tool is near the goal (tracking): the 7R sweep is skipped,
/// as without checks.
fn near_goal(model: &Model, goal: &Goal, q0: &[f64]) -> bool {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, q0));
    dp <= FAR_POSITION && dr <= FAR_ORIENTATION
}

/// The solution of `set` (`n` values each) farthest from collision, as a
/// colliding candidate (score: minus its padded distance); `None` for an
/// empty set. Every entry is measured (at most 16).
fn least_penetrating(
    check: &CollisionCheck,
    scratch: &mut CollisionScratch,
    set: &SeedSet,
    n: usize,
) -> Option<Best> {
    set.as_slice()
        .iter()
        .map(|q| (check.distance(scratch.workspace(check), &q[..n]), q))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(d, q)| Best {
            q: *q,
            valid: false,
            colliding: true,
            score: -d,
        })
}

#[cfg(test)]
mod tests {
    use super::{dense_offsets, seven_first, COARSE_STEP, DENSE_LEVELS};

    /// Every offset of the sweep, the coarse ones first.
    fn sweep(span: Option<(f64, f64)>) -> Vec<f64> {
        seven_first::FREE_OFFSETS
            .into_iter()
            .chain(dense_offsets(span))
            .collect()
    }

    #[test]
    fn the_dense_sweep_covers_the_whole_span_at_its_finest_step_once() {
        let finest = COARSE_STEP / f64::from(1 << DENSE_LEVELS);
        // The Panda's q7 from a start near one limit, a swivel, none.
        for span in [
            Some((-2.8973 - 2.5, 2.8973 - 2.5)),
            Some((-2.8973 + 0.3, 2.8973 + 0.3)),
            Some((-std::f64::consts::PI, std::f64::consts::PI)),
            None,
        ] {
            let all = sweep(span);
            let (lo, hi) = span.unwrap_or((-2.925, 2.925));
            let dense = &all[seven_first::FREE_OFFSETS.len()..];
            assert!(dense.iter().all(|o| *o >= lo - 1e-12 && *o <= hi + 1e-12));
            let mut sorted: Vec<f64> = all
                .iter()
                .copied()
                .filter(|o| *o >= lo && *o <= hi)
                .collect();
            sorted.sort_by(f64::total_cmp);
            for w in sorted.windows(2) {
                assert!(w[1] - w[0] > 1e-9, "{span:?}: {} twice", w[0]);
                assert!(w[1] - w[0] <= finest + 1e-9, "{span:?}: a gap at {}", w[0]);
            }
            assert!(
                sorted[0] - lo <= 1e-12 && hi - sorted[sorted.len() - 1] <= 1e-12 || span.is_none()
            );
        }
    }
}
