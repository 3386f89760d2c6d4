//! The search of method `auto` (its registry entry: [`entry`]): for a model
//! whose analytic family has finitely many, all known solutions (the 6R
//! families: the UR arms, spherical wrists), the within-limits solution
//! nearest the start in closed form ([`ClosedForm::nearest_exact`]), FK-checked
//! against the tolerances, with `iterations = 0`. On the 7R families (iiwa,
//! Panda), for a start far from the goal, the same from the closed form at a
//! few free values near the start's (`seven_first.rs`). Otherwise (or for a
//! singular pose, no solution within limits, a tolerance missed, or
//! parameter `analytic = "seeds"`) a local
//! damped-least-squares solve ([`local`]) from the start, then restarts from
//! new seeds ([`seeds`]) until a solution within limits is confirmed by FK
//! (mode `speed`) or the budget is used up (mode `distance`: the valid
//! solution closest to the start), as TRAC-IK does.
//!
//! A start far from the goal (its tool more than [`FAR_POSITION`] or
//! [`FAR_ORIENTATION`] away) is pulled halfway toward the middle of the
//! ranges before the first local solve: it says little about the solution
//! but may lie next to a limit, where the clamped step stalls. A near start
//! (a previous solution, tracking) is used as given.
//!
//! Budgets: `max_restarts` seeds after the start and `local_iter`
//! iterations per seed (at most `options.max_iter`) are the budget, and the
//! only one by default: the same inputs give bit-identical answers on any
//! machine, load and thread count. `time_budget` (default 0: none) adds a
//! wall-clock cap checked after every seed, which cuts a search that runs
//! longer; it depends on the machine and its load, and so may the answer.
//! `options.max_iter = 0` takes no step: the start is judged and returned.
//! `options.cancel` is asked before every seed ([`crate::Error::Cancelled`]).
//!
//! With collision checks ([`Options::collision`]) the search is the same
//! with three changes (`avoid.rs`): every closed-form branch is checked and
//! the nearest collision-free one answers (the 7R families: at each free
//! value of the sweep in turn); every local solve keeps the checked pairs
//! within the influence distance as velocity-damper inequalities of its
//! step ([`damper`]) and converges only collision-free; and an answer that
//! meets the goal only in collision is kept as status
//! [`Status::Collision`] when nothing better is found.

mod avoid;
mod best;
pub mod cholesky;
pub mod damper;
pub mod entry;
mod far_start;
pub mod local;
pub mod seeds;
mod seven_first;
mod task_terms;

use std::cell::RefCell;
use std::sync::Arc;
use std::time::{Duration, Instant};

use best::Best;
use far_start::pull_far_start;
pub use far_start::{FAR_ORIENTATION, FAR_POSITION, PULL};
use local::{Local, Tolerance};
use seeds::Seeds;

use crate::analytic::{closed_form_for, ClosedForm};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::linalg::MAX_DOF;
use crate::methods::Params;
use crate::model::Model;
use crate::solve::collision::{CollisionCheck, CollisionScratch};
use crate::solve::{IkResult, Options, Status, Stop};

/// What `auto` returns once a solution is valid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The first valid solution.
    Speed,
    /// The valid solution closest to `q0` (Euclidean in joint space) among
    /// all found within the budget.
    Distance,
}

/// `auto`'s settings, read from its parameters and the options.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// The tolerance FK must confirm: the options' \[m, rad\], as passed.
    pub tol_position: f64,
    /// See `tol_position`.
    pub tol_orientation: f64,
    /// Speed or distance.
    pub mode: Mode,
    /// Wall-clock cap \[s\] (0: none).
    pub time_budget: f64,
    /// Seeds tried after the start.
    pub max_restarts: usize,
    /// Iterations per local solve (`local_iter`, at most `options.max_iter`).
    pub local_iter: usize,
    /// Seed of the random restarts.
    pub seed: u64,
    /// Gain of the joint-centring step in the task's kernel.
    pub centring: f64,
    /// Whether a family with finitely many, all known solutions (the 6R
    /// families) answers first ([`ClosedForm::nearest_exact`]); parameter
    /// `analytic` (`first`, the default, or `seeds`).
    pub analytic_first: bool,
    /// With collision checks: the distance beyond the margin (m) within
    /// which a pair constrains the local step (parameter `influence`).
    pub influence: f64,
}

impl Settings {
    /// From `auto`'s parameters and `options` (tolerances: the options').
    pub fn new(params: &Params, options: &Options) -> Settings {
        let mode = match params.choice("mode") {
            Some("distance") => Mode::Distance,
            _ => Mode::Speed,
        };
        let get = |name: &str| params.get(name).unwrap_or(0.0);
        Settings {
            tol_position: options.tol_position,
            tol_orientation: options.tol_orientation,
            mode,
            time_budget: get("time_budget"),
            max_restarts: get("max_restarts") as usize,
            local_iter: (get("local_iter") as usize).min(options.max_iter),
            seed: get("seed") as u64,
            centring: get("centring"),
            analytic_first: params.choice("analytic") != Some("seeds"),
            influence: get("influence"),
        }
    }
}

/// Per-thread state kept between solves: the identity of the model last
/// solved ([`Model::identity`]: a clone of it matches, nothing else does),
/// its analytic family's closed form if it has one ([`closed_form_for`])
/// and the local solver's scratch.
struct Cache {
    model: u64,
    family: Option<Arc<dyn ClosedForm>>,
    /// The 7R closed form's last answer ([`seven_first::Memo`]).
    memo: Option<seven_first::Memo>,
    local: Local,
    /// The collision checks' workspace (empty until a solve checks).
    collision: CollisionScratch,
}

thread_local! {
    static CACHE: RefCell<Option<Cache>> = const { RefCell::new(None) };
}

/// Runs the search (inputs already checked) and wraps the best state in an
/// [`IkResult`] whose errors are measured by independent FK.
///
/// Errors: [`Error::Cancelled`] when `options.cancel` asks to stop.
pub fn run(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    params: &Params,
) -> Result<IkResult> {
    let settings = Settings::new(params, options);
    if let Some(check) = options.collision.as_ref() {
        return avoid::run(model, goal, q0, options, params, &settings, check);
    }
    if options.max_iter == 0 {
        return Ok(judge(
            model,
            goal,
            q0.to_vec(),
            q0,
            0,
            false,
            &settings,
            params,
        ));
    }
    let outcome = CACHE.with(|cell| {
        let mut slot = cell.borrow_mut();
        let cache = cache_for(&mut slot, model);
        let exact = closed_form_answer(model, goal, q0, options, &settings, params, &cache.family);
        if let Some(result) = exact.transpose()? {
            return Ok(Outcome::Done(result));
        }
        let (first, found) = match seven_first::start(cache, model, goal, q0, options, &settings)? {
            seven_first::First::Within(best) => match settings.mode {
                Mode::Speed => match exact_result(model, goal, &best.q, q0, &settings, params) {
                    Some(result) => return Ok(Outcome::Done(result)),
                    None => (Some(best.q), None),
                },
                // A candidate the search may beat: checked without a result.
                Mode::Distance if meets_with_margin(model, goal, &best.q, &settings) => {
                    (None, Some(best))
                }
                Mode::Distance => (Some(best.q), None),
            },
            seven_first::First::Seed(q) => (Some(q), None),
            seven_first::First::Nothing => (None, None),
        };
        let mut seeds = Seeds::new(settings.seed, cache.family.clone());
        let family = &cache.family;
        let mut proves_unreachable = |cheap: bool| {
            family.as_ref().is_some_and(|f| {
                if cheap {
                    f.out_of_reach(goal)
                } else {
                    f.proves_unreachable(goal, q0)
                }
            })
        };
        search(
            model,
            goal,
            (q0, first.as_ref().map(|q| &q[..model.dof()]), found),
            options,
            &settings,
            (&mut cache.local, &mut seeds),
            &mut proves_unreachable,
            None,
        )
        .map(|(best, iterations, unreachable)| Outcome::Searched(best, iterations, unreachable))
    })?;
    let (best, iterations, unreachable) = match outcome {
        Outcome::Done(result) => return Ok(result),
        Outcome::Searched(best, iterations, unreachable) => (best, iterations, unreachable),
    };
    let q = best.q[..model.dof()].to_vec();
    Ok(judge(
        model,
        goal,
        q,
        q0,
        iterations,
        unreachable,
        &settings,
        params,
    ))
}

/// How [`run`]'s search ended: a closed-form answer, already judged by
/// independent FK, or the best state of the numeric search, its
/// iterations and whether the goal was proven unreachable.
enum Outcome {
    Done(IkResult),
    Searched(Best, usize, bool),
}

/// `auto`'s answer when the closed form gives it
/// ([`ClosedForm::nearest_exact`], checked against the tolerances; on the
/// 7R families in mode `speed`, the closed form's at a few free values),
/// without the numeric machinery: `Ok(Some(result))` equal to what
/// `solve(model, goal, "auto", q0, options)` returns in that case, `Ok(None)`
/// when `auto` would search numerically (or `options.max_iter` is 0), and
/// the same errors as that call for bad inputs. Takes microseconds (one
/// closed-form solve), so a caller such as the Python binding may run it
/// without releasing its lock, and solve in full only on `None`.
pub fn closed_form_only(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
) -> Result<Option<IkResult>> {
    crate::solve::validate::check_inputs(model, goal, q0, options)?;
    let params = Params::with_overrides(&entry::INFO, &options.params)?;
    let settings = Settings::new(&params, options);
    if options.max_iter == 0 || !settings.analytic_first {
        return Ok(None);
    }
    if let Some(check) = options.collision.as_ref() {
        return avoid::closed_form_only(model, goal, q0, options, &params, &settings, check);
    }
    CACHE.with(|cell| {
        let mut slot = cell.borrow_mut();
        let cache = cache_for(&mut slot, model);
        let exact = closed_form_answer(model, goal, q0, options, &settings, &params, &cache.family);
        if exact.is_some() || settings.mode != Mode::Speed {
            return exact.transpose();
        }
        Ok(
            match seven_first::start(cache, model, goal, q0, options, &settings)? {
                seven_first::First::Within(best) => {
                    exact_result(model, goal, &best.q, q0, &settings, &params)
                }
                _ => None,
            },
        )
    })
}

/// The per-thread cache, filled for `model` when it holds another model.
fn cache_for<'a>(slot: &'a mut Option<Cache>, model: &Model) -> &'a mut Cache {
    if !slot.as_ref().is_some_and(|c| c.model == model.identity()) {
        *slot = Some(Cache {
            model: model.identity(),
            family: closed_form_for(model),
            memo: None,
            local: Local::new(model),
            collision: CollisionScratch::new(),
        });
    }
    slot.as_mut().expect("filled above")
}

/// The closed-form answer ([`ClosedForm::nearest_exact`]: the within-limits
/// solution nearest `q0` of a family whose solutions are finitely many and
/// all known) when `settings.analytic_first` and it meets the tolerances by
/// independent FK (with the local solve's margin: [`exact_result`]), after
/// no iteration; `None` to search numerically (no such family, a singular
/// pose, no solution within limits, a tolerance missed). Asks
/// `options.cancel` first, as before every seed.
fn closed_form_answer(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    settings: &Settings,
    params: &Params,
    family: &Option<Arc<dyn ClosedForm>>,
) -> Option<Result<IkResult>> {
    let family = family.as_ref().filter(|_| settings.analytic_first)?;
    if options.cancel.requested() {
        return Some(Err(Error::Cancelled));
    }
    let n = model.dof();
    let mut q = [0.0; MAX_DOF];
    if !family.nearest_exact(goal, q0, &mut q[..n]) {
        return None;
    }
    exact_result(model, goal, &q, q0, settings, params).map(Ok)
}

/// The result of a closed-form solution `q` (the first `model.dof()`
/// entries) after no iteration, its errors by independent FK (the one FK of
/// the answer): `Some` when they meet the tolerances with the local solve's
/// margin ([`local::MARGIN`]) and `q` is within limits (then converged),
/// `None` to search numerically.
fn exact_result(
    model: &Model,
    goal: &Goal,
    q: &[f64; MAX_DOF],
    q0: &[f64],
    settings: &Settings,
    params: &Params,
) -> Option<IkResult> {
    let q = q[..model.dof()].to_vec();
    let result = judge(model, goal, q, q0, 0, false, settings, params);
    let margin = local::MARGIN;
    (result.converged
        && result.position_error <= settings.tol_position * margin
        && result.orientation_error <= settings.tol_orientation * margin)
        .then_some(result)
}

/// Whether `q` (the first `model.dof()` entries) meets the tolerances by
/// independent FK with the local solve's margin ([`local::MARGIN`]).
fn meets_with_margin(model: &Model, goal: &Goal, q: &[f64; MAX_DOF], s: &Settings) -> bool {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, &q[..model.dof()]));
    dp <= s.tol_position * local::MARGIN && dr <= s.tol_orientation * local::MARGIN
}

/// The result for `q`, its status by independent FK: converged when it meets
/// the tolerances within limits, else unreachable (when proven) or budget.
#[allow(clippy::too_many_arguments)]
fn judge(
    model: &Model,
    goal: &Goal,
    q: Vec<f64>,
    q0: &[f64],
    iterations: usize,
    unreachable: bool,
    settings: &Settings,
    params: &Params,
) -> IkResult {
    let stop = Stop {
        status: Status::Budget,
        iterations,
    };
    let mut result = IkResult::new(model, goal, q, q0, stop, *params, None);
    let meets = result.position_error <= settings.tol_position
        && result.orientation_error <= settings.tol_orientation;
    result.status = if meets && result.within_limits {
        Status::Converged
    } else if unreachable {
        Status::Unreachable
    } else {
        Status::Budget
    };
    result.converged = result.status == Status::Converged;
    result
}

/// The restart loop; returns the best state, the iterations taken and
/// whether `proves_unreachable` (the family's closed form) showed the goal out
/// of reach: its cheap form (`true`: [`ClosedForm::out_of_reach`]) is asked
/// after the first local solve fails and ends the search at once, the full
/// one when the search ends without a valid state. `first` replaces the
/// (pulled) start as the first seed, `found` is a valid state found before
/// (the 7R closed form's, [`seven_first`]) that only a closer one replaces.
/// With `avoid` (a collision check and this thread's scratch) every local
/// solve keeps the damper's rows, and a local solve that meets the goal
/// only in collision is kept as a colliding candidate.
#[allow(clippy::too_many_arguments)]
fn search(
    model: &Model,
    goal: &Goal,
    (q0, first, found): (&[f64], Option<&[f64]>, Option<Best>),
    options: &Options,
    s: &Settings,
    (local, seeds): (&mut Local, &mut Seeds),
    proves_unreachable: &mut dyn FnMut(bool) -> bool,
    mut avoid: Option<(&CollisionCheck, &mut CollisionScratch)>,
) -> Result<(Best, usize, bool)> {
    let n = model.dof();
    // The wall-clock cap, only when asked for: the default budget never
    // reads the clock, so the answer cannot depend on the load.
    let deadline = (s.time_budget > 0.0).then(|| {
        let cap = Duration::try_from_secs_f64(s.time_budget).unwrap_or(Duration::MAX);
        (Instant::now(), cap)
    });
    let tol = Tolerance {
        position: s.tol_position,
        orientation: s.tol_orientation,
    };
    let mut seed = [0.0; MAX_DOF];
    seed[..n].copy_from_slice(q0);
    let mut best = found.unwrap_or(Best {
        q: seed,
        valid: false,
        colliding: false,
        score: f64::INFINITY,
    });
    let mut iterations = 0;
    local.centring = s.centring;
    let pulled = match first {
        Some(q) => {
            seed[..n].copy_from_slice(q);
            true
        }
        None => pull_far_start(model, goal, &mut seed[..n]),
    };
    for restart in 0..=s.max_restarts {
        if options.cancel.requested() {
            return Err(Error::Cancelled);
        }
        if restart == 1 && pulled && s.mode == Mode::Distance {
            seed[..n].copy_from_slice(q0);
        } else if restart > 0 {
            seeds.next(model, goal, q0, &mut seed[..n]);
        }
        local.load(&seed[..n]);
        let rows = avoid.as_mut().map(|(check, scratch)| local::Avoid {
            check,
            ws: scratch.workspace(check),
            influence: s.influence,
        });
        let out = local.solve(model, goal, &options.weights, tol, s.local_iter, rows);
        iterations += out.iterations;
        let q = &local.q[..n];
        if out.converged {
            best.offer(q, true, distance2(q, q0));
            if s.mode == Mode::Speed {
                break;
            }
        } else if let (true, Some((check, scratch))) = (out.reached, avoid.as_mut()) {
            let d = check.distance(scratch.workspace(check), q);
            best.offer_colliding(q, d);
        } else {
            best.offer(q, false, out.error);
            if restart == 0 && !best.valid && proves_unreachable(true) {
                return Ok((best, iterations, true));
            }
        }
        if deadline.is_some_and(|(start, cap)| start.elapsed() > cap) {
            break;
        }
    }
    let unreachable = !best.valid && proves_unreachable(false);
    Ok((best, iterations, unreachable))
}

fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
