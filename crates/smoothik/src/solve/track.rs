//! Tracking one waypoint of a trajectory from the previous solution: the
//! pose interpolated in [`SUBSTEPS`] sub-goals, each reached by one local
//! solve seeded by the last (on a model with a closed form over a free
//! parameter, the WAM, its analytic projection first: [`exact_projection`]),
//! a sub-step that moves the joints fast halved (issue 25 item 5). Used by
//! [`super::trajectory`] and path mode's verifier.

use super::options::Options;
use super::result::IkResult;
use super::solver::Solver;
use super::workspace::SolverWorkspace;
use crate::analytic::ClosedForm;
use crate::error::Result;
use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::methods::ParamValue;
use crate::model::{Model, Transform};

/// Sub-goals a waypoint is split into when its direct solve jumps: the
/// pose is interpolated (translation linearly, rotation by slerp) from the
/// previous solution's pose and tracked by local solves.
pub const SUBSTEPS: usize = 10;

/// `auto` limited to one local solve (no restarts) with the other
/// parameters; `None` for other methods.
pub(super) fn local_solver(
    method: &str,
    params: &[(String, ParamValue)],
) -> Result<Option<Solver>> {
    if method != "auto" {
        return Ok(None);
    }
    let mut params = params.to_vec();
    params.push(("max_restarts".into(), ParamValue::Number(0.0)));
    Solver::with_params(method, &params).map(Some)
}

/// Most halvings of one of the [`SUBSTEPS`] sub-steps while tracking: a
/// sub-step whose joints move by more than the checked fraction of the
/// bound (fast motion near a singularity, the WAM's wrist) is halved, so
/// that its motion is followed in steps that small (issue 25 item 5).
pub const TRACK_HALVINGS: usize = 3;

/// How a tracked step reached its sub-goal.
pub(super) enum Reached {
    /// By the local numeric solve.
    Solved(Box<IkResult>),
    /// By the family's analytic projection ([`exact_projection`]).
    Exact(Vec<f64>),
}

impl Reached {
    /// The configuration reached.
    pub(super) fn q(&self) -> &[f64] {
        match self {
            Reached::Solved(r) => &r.q,
            Reached::Exact(q) => q,
        }
    }
}

/// A waypoint tracked from the previous solution ([`track`]).
pub(super) struct Tracked {
    /// The answer at the waypoint.
    pub(super) result: Reached,
    /// The configurations tracked with their fractions of the segment
    /// (`(t, q)`, in order: `(0, prev)` first, `(1, answer)` last, the
    /// halved sub-steps' points included; see
    /// [`super::trajectory::GreedyRun::continuations`]).
    pub(super) points: Vec<(f64, Vec<f64>)>,
    /// The largest joint change of one tracked step [rad or m].
    pub(super) largest: f64,
}

/// Tracks `goal` from `prev` through [`SUBSTEPS`] interpolated sub-goals by
/// local solves, each seeded by the last (`family`'s analytic projection
/// first, [`exact_projection`], taken when within `bound` of the seed;
/// where it is confirmed but farther, the sub-step is halved without a
/// numeric solve, which runs only at the deepest halving), a
/// sub-step that moves the joints by more than `small` halved (up to
/// [`TRACK_HALVINGS`] times); the final result when every sub-goal is
/// reached with a step jump within `bound` (a continuous path), else
/// `None`. Full-pose and position goals only.
#[allow(clippy::too_many_arguments)]
pub(super) fn track(
    model: &Model,
    goal: &Goal,
    prev: &[f64],
    (local, family): (&Solver, Option<&dyn ClosedForm>),
    options: &Options,
    ws: &mut SolverWorkspace,
    bound: f64,
    small: f64,
) -> Result<Option<Tracked>> {
    let start = tool_pose(model, prev);
    let at = |t: f64| -> Option<Goal> {
        Some(match goal {
            _ if t >= 1.0 => *goal,
            Goal::Pose(end) => {
                let p = start.translation.vector.lerp(&end.translation.vector, t);
                let r = start.rotation.slerp(&end.rotation, t);
                Goal::Pose(Transform::from_parts(p.into(), r))
            }
            Goal::Position(end) => Goal::Position(start.translation.vector.lerp(end, t)),
            _ => return None,
        })
    };
    if at(0.5).is_none() {
        return Ok(None);
    }
    let mut walk = Walk {
        model,
        local,
        family,
        exact: vec![0.0; model.dof()],
        options,
        ws,
        bound,
        small,
        largest: 0.0,
        inner: Vec::new(),
    };
    let mut points = vec![(0.0, prev.to_vec())];
    let mut last = None;
    for s in 1..=SUBSTEPS {
        let (ta, tb) = ((s - 1) as f64 / SUBSTEPS as f64, s as f64 / SUBSTEPS as f64);
        let from = &points.last().expect("prev first").1;
        let Some(r) = walk.sub_step(&at, from, ta, tb, 0)? else {
            return Ok(None);
        };
        points.append(&mut walk.inner);
        points.push((tb, r.q().to_vec()));
        last = Some(r);
    }
    Ok(last.map(|result| Tracked {
        result,
        points,
        largest: walk.largest,
    }))
}

/// The local solves of one [`track`].
struct Walk<'a, 'w> {
    model: &'a Model,
    local: &'a Solver,
    family: Option<&'a dyn ClosedForm>,
    /// Scratch of the analytic projection.
    exact: Vec<f64>,
    options: &'a Options,
    ws: &'w mut SolverWorkspace,
    bound: f64,
    small: f64,
    /// The largest joint change of a step taken so far.
    largest: f64,
    /// The points inside the current sub-step where it was halved, `(t, q)` in order.
    inner: Vec<(f64, Vec<f64>)>,
}

impl Walk<'_, '_> {
    /// From `q` (at fraction `ta`) to the sub-goal at `tb`: the analytic
    /// projection of `q` when it moves the joints by at most `bound`; when
    /// it is confirmed but farther, the halves (above the deepest halving);
    /// else one local solve, halved while its jump exceeds `small` (at most
    /// [`TRACK_HALVINGS`] deep; where the halves fail, the whole step within
    /// `bound` is taken). The result at `tb`, or `None` where tracking fails.
    fn sub_step(
        &mut self,
        at: &dyn Fn(f64) -> Option<Goal>,
        q: &[f64],
        ta: f64,
        tb: f64,
        depth: usize,
    ) -> Result<Option<Reached>> {
        let goal = at(tb).expect("checked by track");
        let (model, options, within) = (self.model, self.options, (self.small, self.bound));
        let found = match self.family {
            Some(f) => projection(f, model, &goal, q, options, within, &mut self.exact)?,
            None => Projection::Failed,
        };
        let r = if found == Projection::Taken {
            Reached::Exact(self.exact.clone())
        } else if found == Projection::Far && depth < TRACK_HALVINGS {
            // The nearest solution of the sub-goal lies beyond the bound:
            // the joints move fast here (a singularity), and a numeric
            // solve would land on the same self-motion farther still or on
            // another piece of it; the halves are tracked instead.
            return self.halve(at, q, (ta, tb, depth), None);
        } else {
            let r = self
                .local
                .solve_with(self.model, &goal, q, self.options, self.ws)?;
            if !r.converged {
                return self.halve(at, q, (ta, tb, depth), None);
            }
            Reached::Solved(Box::new(r))
        };
        self.halve(at, q, (ta, tb, depth), Some(r))
    }

    /// The rest of [`Self::sub_step`] (its fractions and depth) for its
    /// attempt `r` (`None`: not converged).
    fn halve(
        &mut self,
        at: &dyn Fn(f64) -> Option<Goal>,
        q: &[f64],
        (ta, tb, depth): (f64, f64, usize),
        r: Option<Reached>,
    ) -> Result<Option<Reached>> {
        let jump = r.as_ref().map_or(f64::INFINITY, |r| largest_jump(r.q(), q));
        let ok = r.is_some() && jump <= self.bound;
        if (ok && jump <= self.small) || depth >= TRACK_HALVINGS {
            if ok {
                self.largest = self.largest.max(jump);
            }
            return Ok(r.filter(|_| ok));
        }
        let tm = 0.5 * (ta + tb);
        let mark = (self.largest, self.inner.len());
        if let Some(m) = self.sub_step(at, q, ta, tm, depth + 1)? {
            self.inner.push((tm, m.q().to_vec()));
            if let Some(end) = self.sub_step(at, m.q(), tm, tb, depth + 1)? {
                return Ok(Some(end));
            }
        }
        (self.largest, _) = mark;
        self.inner.truncate(mark.1);
        if ok {
            self.largest = self.largest.max(jump);
        }
        Ok(r.filter(|_| ok))
    }
}

/// Whether `family`'s analytic projection of `seed` onto `goal`
/// ([`ClosedForm::project_exact`], refined until within `enough` of
/// `seed`, into `out`, `dof` values) can stand for a local solve from
/// `seed`: confirmed by independent FK within the tolerances of `options`,
/// within the limits, and within `near` (largest joint change) of `seed`.
/// Not tried with `options`' collision checks (the numeric solve judges
/// them). Asks `options.cancel` once, as a solve does:
/// [`crate::Error::Cancelled`] when it says stop. Allocation-free.
pub fn exact_projection(
    family: &dyn ClosedForm,
    model: &Model,
    goal: &Goal,
    seed: &[f64],
    options: &Options,
    within: (f64, f64),
    out: &mut [f64],
) -> Result<bool> {
    let p = projection(family, model, goal, seed, options, within, out)?;
    Ok(p == Projection::Taken)
}

/// What [`projection`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Projection {
    /// A solution that can stand for a local solve ([`exact_projection`]).
    Taken,
    /// A solution confirmed by independent FK within the tolerances and the
    /// limits, but farther than `near` from the seed.
    Far,
    /// None (no projection, outside the limits, FK not confirming it,
    /// collision checks on).
    Failed,
}

/// [`exact_projection`], telling a confirmed solution beyond `near` of the
/// seed ([`Projection::Far`]) from no solution.
pub(super) fn projection(
    family: &dyn ClosedForm,
    model: &Model,
    goal: &Goal,
    seed: &[f64],
    options: &Options,
    (enough, near): (f64, f64),
    out: &mut [f64],
) -> Result<Projection> {
    if options.collision.is_some() {
        return Ok(Projection::Failed);
    }
    if options.cancel.requested() {
        return Err(crate::Error::Cancelled);
    }
    if !family.project_exact(goal, seed, enough, out) || !model.respects_limits(out) {
        return Ok(Projection::Failed);
    }
    let (dp, dr) = goal_distance(goal, &tool_pose(model, out));
    Ok(
        if !(dp <= options.tol_position && dr <= options.tol_orientation) {
            Projection::Failed
        } else if largest_jump(out, seed) > near {
            Projection::Far
        } else {
            Projection::Taken
        },
    )
}

/// The largest absolute joint change between two configurations.
pub fn largest_jump(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
