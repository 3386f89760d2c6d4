//! A path of goals solved waypoint by waypoint, each seeded by the previous
//! solution, keeping the joint path continuous where a continuous solution
//! exists. On a model with a closed form (the WAM), a waypoint that the
//! local solves cannot reach continuously is decided by the family's
//! analytic continuity check ([`ClosedForm::continuity`]).

use super::collision::{judge, CollisionScratch};
use super::options::Options;
use super::result::IkResult;
use super::result::Status;
use super::solver::Solver;
use super::workspace::SolverWorkspace;
use crate::analytic::{closed_form_for, ClosedForm, Continuity};
use crate::error::{Error, Result};
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::methods::ParamValue;
use crate::model::Model;

pub use super::track::{exact_projection, largest_jump, SUBSTEPS, TRACK_HALVINGS};
use super::track::{local_solver, track, Reached};
pub use super::trajectory_result::{SwitchReason, TrajectoryResult};

/// The joint-jump bound used when none is given \[rad or m, largest joint change per step\].
pub const DEFAULT_MAX_JUMP: f64 = 0.5;

/// The gain of `auto`'s joint-centring step used along a trajectory unless
/// the caller sets `centring`: it keeps the joints away from their limits,
/// so that the tracked assembly mode does not run into one.
///
/// It is also why `solve_trajectory` jumps more than a plain loop of
/// [`super::solve`] seeded by the previous answer (issue 14): the centring
/// step pulls the arm along its self-motion towards the middle of the
/// ranges, by more than 0.25 rad in one waypoint when the start is far from
/// it. Over 20 Panda paths of 200 waypoints, 13 jumps above 0.25 rad with
/// 0.1 against the loop's 5, and 5 with `centring = 0`; on the thesis's WAM
/// trajectory the switches stay at waypoints 24, 37 and 47 either way and
/// the largest jump is 1.13 rad with 0.1 against 0.83 with 0
/// (`benchmarks/trajectory_centring_check.py`). Pass `centring = 0` for the
/// loop's behaviour; path mode ([`crate::path`]) avoids such jumps globally.
/// The default stays 0.1 because path mode's edge verifier, which tracks
/// with it and includes the greedy path among its candidates, was verified
/// with it (with 0 its UR5 test bed reports a step that dense re-solving
/// does not confirm: the verifier checks sub-step midpoints only).
pub const TRAJECTORY_CENTRING: f64 = 0.1;

/// Solves `poses` in order with `method` (`"auto"` recommended, as the Python
/// API's default; parameters from `options.params`; tolerances as in
/// [`super::solve`]), waypoint `k` seeded by the solution of waypoint `k - 1`
/// (`q0` for the first; after waypoints not reached, by the last reached
/// one, and such a waypoint is solved only once: no segment leads to it),
/// so continuous joints come back nearest to the
/// previous waypoint ([`super::wrap`]). When the answer jumps by more than `max_jump` (default
/// [`DEFAULT_MAX_JUMP`]) or is not reached and the method is `auto`, the
/// waypoint is tracked from the previous solution through interpolated
/// sub-goals ([`SUBSTEPS`], a sub-step whose joints move by more than
/// [`CHECKED_FRACTION`] of the bound halved up to [`TRACK_HALVINGS`]
/// times; a waypoint tracked in steps that small is not examined further,
/// as a jump that small is not); with a closed form and a goal it solves (the
/// WAM, a pose goal), then by the analytic continuation
/// ([`ClosedForm::continuity`]: the end of the continuous path within
/// limits, exact); when no continuous path is found, it is
/// solved again in mode `distance` (the valid solution closest to the
/// previous one within the budget), the better answer kept, and the
/// waypoint listed in [`TrajectoryResult::switches`] (see there) with its
/// [`SwitchReason`] (for every method, the family's check classifies each
/// switch). With `auto`, `centring` defaults to
/// [`TRAJECTORY_CENTRING`] here.
///
/// Errors: those of [`super::solve`]; [`Error::ParameterOutOfRange`] for a
/// `max_jump` that is not finite and positive.
pub fn solve_trajectory(
    model: &Model,
    poses: &[Goal],
    q0: &[f64],
    method: &str,
    options: &Options,
    max_jump: Option<f64>,
) -> Result<TrajectoryResult> {
    let run = solve_trajectory_with(model, poses, q0, method, options, max_jump, true)?;
    run.ended.map(|()| run.result)
}

/// A greedy trajectory as path mode uses it ([`solve_trajectory_with`]).
#[derive(Debug)]
pub struct GreedyRun {
    /// The trajectory, over the waypoints solved before `ended` failed.
    pub result: TrajectoryResult,
    /// Per waypoint of `result`: where it was reached by the family's
    /// analytic continuation ([`ClosedForm::continuity`]) or by tracking
    /// interpolated sub-goals ([`SUBSTEPS`], halved sub-steps included),
    /// that path: `(t, q)` in order of `t`, `q` a solution of the goal at
    /// the fraction `t` of the segment from the previous configuration's
    /// pose to the waypoint, `(0, previous configuration)` first and
    /// `(1, the waypoint's answer)` last; else empty.
    pub continuations: Vec<Vec<(f64, Vec<f64>)>>,
    /// Per waypoint of `result`: whether its solve proved it to have no
    /// within-limits solution at all ([`Status::Unreachable`], the family's
    /// proof: a property of the goal, whatever the seed).
    pub unreachable: Vec<bool>,
    /// How the run ended: the error of the solve that stopped it, if one did.
    pub ended: Result<()>,
}

/// [`solve_trajectory`], with the check of jumps that looked continuous
/// ([`CHECKED_FRACTION`], the family's analytic check) only when
/// `check_joined` (path mode, which verifies every step itself, leaves it
/// to its verifier), keeping what was solved when a solve fails part way
/// (typically [`Error::Cancelled`] from `options.cancel`, which path mode
/// wires to its time budget): the result for the waypoints before the one
/// that failed, the analytic continuations, and how the run ended. Errors
/// before any work (the bound, `q0`, the method) are returned as errors.
pub fn solve_trajectory_with(
    model: &Model,
    poses: &[Goal],
    q0: &[f64],
    method: &str,
    options: &Options,
    max_jump: Option<f64>,
    check_joined: bool,
) -> Result<GreedyRun> {
    let ws = &mut SolverWorkspace::new(model);
    let check = (max_jump, check_joined);
    solve_trajectory_in(model, poses, q0, method, options, check, ws)
}

/// [`solve_trajectory_with`] (its `max_jump` and `check_joined` in
/// `check`) in the caller's workspace `ws` (path mode shares one between
/// its stages: building one costs about half an analytic solve).
pub fn solve_trajectory_in(
    model: &Model,
    poses: &[Goal],
    q0: &[f64],
    method: &str,
    options: &Options,
    (max_jump, check_joined): (Option<f64>, bool),
    ws: &mut SolverWorkspace,
) -> Result<GreedyRun> {
    let bound = max_jump.unwrap_or(DEFAULT_MAX_JUMP);
    if !(bound.is_finite() && bound > 0.0) {
        return Err(Error::ParameterOutOfRange {
            name: "max_jump".into(),
            value: bound,
            reason: "must be finite and > 0".into(),
        });
    }
    model.check_q(q0)?;
    let params = trajectory_params(method, options);
    let greedy = Greedy {
        model,
        options,
        bound,
        solver: Solver::with_params(method, &params)?,
        closest: closest_solver(method, &params)?,
        local: local_solver(method, &params)?,
        family: closed_form_for(model),
        check_joined,
    };
    ws.fit(model);
    let mut out = TrajectoryResult {
        q: Vec::with_capacity(poses.len()),
        converged: Vec::with_capacity(poses.len()),
        position_errors: Vec::with_capacity(poses.len()),
        orientation_errors: Vec::with_capacity(poses.len()),
        jumps: Vec::with_capacity(poses.len()),
        iterations: Vec::with_capacity(poses.len()),
        distances: Vec::with_capacity(poses.len()),
        switches: Vec::new(),
        switch_reasons: Vec::new(),
        max_jump: bound,
    };
    let mut continuations = Vec::with_capacity(poses.len());
    let mut unreachable = Vec::with_capacity(poses.len());
    // The last reached configuration (`q0` before any): every waypoint is
    // solved from it, so that a waypoint after one not reached starts from
    // where the arm last was, not from a failed attempt.
    let mut prev = q0.to_vec();
    let mut after_gap = false;
    for (k, goal) in poses.iter().enumerate() {
        let step = match greedy.waypoint(goal, &prev, after_gap, ws) {
            Ok(step) => step,
            Err(e) => {
                return Ok(GreedyRun {
                    result: out,
                    continuations,
                    unreachable,
                    ended: Err(e),
                })
            }
        };
        unreachable.push(step.res.status == Status::Unreachable);
        if let Some(reason) = step.switch {
            out.switches.push(k);
            out.switch_reasons.push(reason);
        }
        push(&mut out, &step.res, step.jump);
        after_gap = !(step.res.converged && step.res.within_limits);
        if !after_gap {
            prev.clone_from(&step.res.q);
        }
        continuations.push(step.continuation);
    }
    Ok(GreedyRun {
        result: out,
        continuations,
        unreachable,
        ended: Ok(()),
    })
}

/// One waypoint of a greedy trajectory.
struct GreedyStep {
    res: IkResult,
    jump: f64,
    /// Its reason when it is a switch ([`TrajectoryResult::switches`]).
    switch: Option<SwitchReason>,
    /// The continuation that reached it, if one did ([`GreedyRun::continuations`]).
    continuation: Vec<(f64, Vec<f64>)>,
}

/// The solvers of one greedy trajectory.
struct Greedy<'a> {
    model: &'a Model,
    options: &'a Options,
    bound: f64,
    solver: Solver,
    closest: Option<Solver>,
    local: Option<Solver>,
    family: Option<std::sync::Arc<dyn ClosedForm>>,
    check_joined: bool,
}

impl Greedy<'_> {
    /// Waypoint `goal` from `prev`, the last reached configuration;
    /// `after_gap` when the waypoint before this one was not reached.
    fn waypoint(
        &self,
        goal: &Goal,
        prev: &[f64],
        after_gap: bool,
        ws: &mut SolverWorkspace,
    ) -> Result<GreedyStep> {
        let (model, options, bound) = (self.model, self.options, self.bound);
        let mut res = self.solver.solve_with(model, goal, prev, options, ws)?;
        let mut jump = largest_jump(&res.q, prev);
        let mut continuous = jump <= bound && res.converged;
        let unreachable = res.status == Status::Unreachable;
        if unreachable || after_gap {
            // Proven to have no within-limits solution: no continuous path
            // reaches it, and no other solve finds one. After a waypoint not
            // reached there is no segment to follow: the solve from the last
            // reached configuration is the answer. Either way the cost of
            // the solve is the whole cost.
            let switched = unreachable || !continuous && jump > bound;
            return Ok(GreedyStep {
                res,
                jump,
                switch: switched.then_some(if unreachable {
                    SwitchReason::NoContinuousPath { fraction: 1.0 }
                } else {
                    SwitchReason::Unchecked
                }),
                continuation: Vec::new(),
            });
        }
        // Tracked through sub-goals whose every sub-step moves the joints by
        // at most the checked fraction of the bound: examined no further, as
        // a waypoint that small is not (its points are the continuation).
        let mut tracked_small = false;
        let mut continuation = Vec::new();
        if !continuous {
            if let Some((end, points, largest)) = self.track(goal, prev, &res, ws)? {
                jump = largest_jump(&end.q, prev);
                (res, continuous) = (end, true);
                tracked_small = largest <= CHECKED_FRACTION * bound;
                continuation = points;
            }
        }
        let mut reason = SwitchReason::Unchecked;
        // The analytic continuation `res` is the end of: joined by
        // construction, not checked again.
        let mut continued = false;
        if !continuous && (self.local.is_some() || jump > bound) {
            let check = self.continuity(goal, prev)?;
            match check {
                Some(Continuity::Path(path)) if self.local.is_some() => {
                    let end = path.last().expect("a path ends on the waypoint");
                    res = analytic_checked(model, goal, end, options, prev, res);
                    (jump, continuous) = (largest_jump(&res.q, prev), res.converged);
                    (continuation, continued) = (uniform(path), true);
                }
                Some(Continuity::Path(_)) => reason = SwitchReason::Avoidable,
                Some(Continuity::Vanishes { fraction, .. }) => {
                    reason = SwitchReason::NoContinuousPath { fraction };
                }
                None => {}
            }
        }
        if !continuous {
            if let Some(closest) = &self.closest {
                let other = closest.solve_with(model, goal, prev, options, ws)?;
                let other_jump = largest_jump(&other.q, prev);
                if prefer(&other, other_jump, &res, jump) {
                    (res, jump) = (other, other_jump);
                }
            }
        }
        // Not continuous: listed when the jump exceeds the bound or the
        // check proved that no continuous path exists, whatever the jump.
        let proven = matches!(reason, SwitchReason::NoContinuousPath { .. });
        let mut switched = !continuous && (jump > bound || proven);
        let mut examined = !continued && !tracked_small;
        if self.check_joined && continuous && examined && jump > CHECKED_FRACTION * bound {
            // Tracked in steps that small instead (a few analytic
            // projections on the WAM): not examined further, as a jump that
            // small is not; the family's check only where that fails.
            if let Some((end, points, largest)) = self.track(goal, prev, &res, ws)? {
                if largest <= CHECKED_FRACTION * bound {
                    (jump, res, examined) = (largest_jump(&end.q, prev), end, false);
                    continuation = points;
                }
            }
        }
        if self.check_joined && continuous && examined && jump > CHECKED_FRACTION * bound {
            if let Some(check) = self.check_joined(goal, prev, &res.q)? {
                match check {
                    Continuity::Path(path) if self.local.is_some() => {
                        let end = path.last().expect("a path ends on the waypoint");
                        res = analytic_checked(model, goal, end, options, prev, res);
                        jump = largest_jump(&res.q, prev);
                        switched = !res.converged;
                        continuation = uniform(path);
                    }
                    Continuity::Path(_) => (switched, reason) = (true, SwitchReason::Avoidable),
                    Continuity::Vanishes { fraction, .. } => {
                        switched = true;
                        reason = SwitchReason::NoContinuousPath { fraction };
                    }
                }
            }
        }
        if !continuous || !res.converged {
            continuation.clear();
        }
        Ok(GreedyStep {
            res,
            jump,
            switch: switched.then_some(reason),
            continuation,
        })
    }

    /// `goal` tracked from `prev` (`auto` only: [`track`], the family's
    /// analytic projections first, a sub-step above [`CHECKED_FRACTION`] of
    /// the bound halved): the answer (`fallback`'s fields where an analytic
    /// projection reached it), its points and the largest joint change of
    /// one tracked step; `None` where tracking fails or the method is not
    /// `auto`.
    #[allow(clippy::type_complexity)]
    fn track(
        &self,
        goal: &Goal,
        prev: &[f64],
        fallback: &IkResult,
        ws: &mut SolverWorkspace,
    ) -> Result<Option<(IkResult, Vec<(f64, Vec<f64>)>, f64)>> {
        let Some(local) = &self.local else {
            return Ok(None);
        };
        let (model, options, bound) = (self.model, self.options, self.bound);
        let solvers = (local, self.family.as_deref());
        let small = CHECKED_FRACTION * bound;
        let Some(t) = track(model, goal, prev, solvers, options, ws, bound, small)? else {
            return Ok(None);
        };
        let end = match t.result {
            Reached::Solved(r) => *r,
            Reached::Exact(q) => analytic_result(model, goal, &q, options, fallback.clone()),
        };
        Ok(Some((end, t.points, t.largest)))
    }

    /// The family's continuity check from `prev` to `goal` at its default
    /// resolution; `None` when it does not apply (no closed form, a goal it
    /// does not solve, `prev` outside the limits). Asks `options.cancel`
    /// during the check.
    fn continuity(&self, goal: &Goal, prev: &[f64]) -> Result<Option<Continuity>> {
        let Some(f) = &self.family else {
            return Ok(None);
        };
        let stop = || self.options.cancel.requested();
        f.continuity_until(prev, goal, f.default_resolution(), &stop)
    }

    /// For a step from `prev` to `q` that looked continuous: `None` when the
    /// family's check does not apply or joins the two configurations; else the
    /// continuity check from `prev` to the goal (a path the step did not
    /// follow, or where the band holding `prev` vanishes).
    fn check_joined(&self, goal: &Goal, prev: &[f64], q: &[f64]) -> Result<Option<Continuity>> {
        let Some(f) = self.family.as_ref().filter(|f| f.solves(goal)) else {
            return Ok(None);
        };
        let stop = || self.options.cancel.requested();
        if !self.model.respects_limits(prev)
            || f.continuous_between_until(prev, q, f.default_resolution(), &stop)?
        {
            return Ok(None);
        }
        self.continuity(goal, prev)
    }
}

/// With a closed form (the WAM), a step whose jump exceeds this fraction of the bound (but not
/// the bound) is checked analytically too: a change of band can be smaller
/// than the bound (thesis trajectory, waypoint 24: 0.33 rad).
pub const CHECKED_FRACTION: f64 = 0.5;

/// [`analytic_result`] judged by the collision checks when there are any
/// (an analytic replacement of a waypoint from `prev` must be free too).
fn analytic_checked(
    model: &Model,
    goal: &Goal,
    q: &[f64],
    options: &Options,
    prev: &[f64],
    fallback: IkResult,
) -> IkResult {
    let mut res = analytic_result(model, goal, q, options, fallback);
    if let Some(check) = options.collision.as_ref() {
        judge(check, &mut CollisionScratch::new(), prev, &mut res);
    }
    res
}

/// `fallback` with its configuration replaced by the analytic `q`, its
/// errors by independent FK and its status by whether they meet the
/// tolerances (within limits by construction).
fn analytic_result(
    model: &Model,
    goal: &Goal,
    q: &[f64],
    options: &Options,
    fallback: IkResult,
) -> IkResult {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, q));
    let converged = dp <= options.tol_position && dr <= options.tol_orientation;
    IkResult {
        q: q.to_vec(),
        status: if converged {
            Status::Converged
        } else {
            fallback.status
        },
        converged,
        within_limits: model.respects_limits(q),
        position_error: dp,
        orientation_error: dr,
        ..fallback
    }
}

/// The caller's parameters; for `auto`, with `centring` =
/// [`TRAJECTORY_CENTRING`] unless the caller set it.
fn trajectory_params(method: &str, options: &Options) -> Vec<(String, ParamValue)> {
    let mut params = options.params.clone();
    if method == "auto" && !params.iter().any(|(k, _)| k == "centring") {
        params.insert(
            0,
            ("centring".into(), ParamValue::Number(TRAJECTORY_CENTRING)),
        );
    }
    params
}

/// `auto` in mode `distance` with the other parameters; `None` for other methods.
fn closest_solver(method: &str, params: &[(String, ParamValue)]) -> Result<Option<Solver>> {
    if method != "auto" {
        return Ok(None);
    }
    let mut params = params.to_vec();
    params.push(("mode".into(), ParamValue::from("distance")));
    Solver::with_params(method, &params).map(Some)
}

/// An analytic continuation (one configuration per sub-pose) with the
/// sub-poses' fractions of the segment.
fn uniform(path: Vec<Vec<f64>>) -> Vec<(f64, Vec<f64>)> {
    let steps = path.len().saturating_sub(1).max(1) as f64;
    path.into_iter()
        .enumerate()
        .map(|(i, q)| (i as f64 / steps, q))
        .collect()
}

/// Whether `a` (jump `ja`) is better than `b`: converged first, then the smaller jump.
fn prefer(a: &IkResult, ja: f64, b: &IkResult, jb: f64) -> bool {
    match (a.converged, b.converged) {
        (true, false) => true,
        (false, true) => false,
        _ => ja < jb,
    }
}

fn push(out: &mut TrajectoryResult, res: &IkResult, jump: f64) {
    out.q.push(res.q.clone());
    out.converged.push(res.converged && res.within_limits);
    out.position_errors.push(res.position_error);
    out.orientation_errors.push(res.orientation_error);
    out.jumps.push(jump);
    out.iterations.push(res.iterations);
    out.distances.push(res.distance.unwrap_or(f64::NAN));
}
