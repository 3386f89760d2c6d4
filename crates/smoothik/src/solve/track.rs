//! Tracking one waypoint of a trajectory from the previous solution: the
//! pose interpolated in [`SUBSTEPS`] sub-goals, each reached by one local
//! solve seeded by the last, a sub-step that moves the joints fast halved
//! (issue 25 item 5). Used by [`super::trajectory`].

use super::options::Options;
use super::result::IkResult;
use super::solver::Solver;
use super::workspace::SolverWorkspace;
use crate::error::Result;
use crate::kinematics::fk::tool_pose;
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

/// A waypoint tracked from the previous solution ([`track`]).
pub(super) struct Tracked {
    /// The answer at the waypoint.
    pub(super) result: IkResult,
    /// The configurations tracked, `prev` first and the answer last, at
    /// uniform fractions of the segment (see [`super::trajectory::GreedyRun::continuations`]);
    /// where a sub-step was halved, only its end is listed.
    pub(super) points: Vec<Vec<f64>>,
    /// The largest joint change of one tracked step [rad or m].
    pub(super) largest: f64,
}

/// Tracks `goal` from `prev` through [`SUBSTEPS`] interpolated sub-goals by
/// local solves, each seeded by the last, a sub-step that moves the joints
/// by more than `small` halved (up to [`TRACK_HALVINGS`] times); the final
/// result when every sub-goal is reached with a step jump within `bound` (a
/// continuous path), else `None`. Full-pose and position goals only.
#[allow(clippy::too_many_arguments)]
pub(super) fn track(
    model: &Model,
    goal: &Goal,
    prev: &[f64],
    local: &Solver,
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
        options,
        ws,
        bound,
        small,
        largest: 0.0,
    };
    let mut points = vec![prev.to_vec()];
    let mut last = None;
    for s in 1..=SUBSTEPS {
        let (ta, tb) = ((s - 1) as f64 / SUBSTEPS as f64, s as f64 / SUBSTEPS as f64);
        let from = points.last().expect("prev first");
        let Some(r) = walk.sub_step(&at, from, ta, tb, 0)? else {
            return Ok(None);
        };
        points.push(r.q.clone());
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
    options: &'a Options,
    ws: &'w mut SolverWorkspace,
    bound: f64,
    small: f64,
    /// The largest joint change of a step taken so far.
    largest: f64,
}

impl Walk<'_, '_> {
    /// From `q` (at fraction `ta`) to the sub-goal at `tb`: one local solve,
    /// halved while its jump exceeds `small` (at most [`TRACK_HALVINGS`]
    /// deep; where the halves fail, the whole step within `bound` is
    /// taken). The result at `tb`, or `None` where tracking fails.
    fn sub_step(
        &mut self,
        at: &dyn Fn(f64) -> Option<Goal>,
        q: &[f64],
        ta: f64,
        tb: f64,
        depth: usize,
    ) -> Result<Option<IkResult>> {
        let goal = at(tb).expect("checked by track");
        let r = self
            .local
            .solve_with(self.model, &goal, q, self.options, self.ws)?;
        let jump = largest_jump(&r.q, q);
        let ok = r.converged && jump <= self.bound;
        if (ok && jump <= self.small) || depth >= TRACK_HALVINGS {
            if ok {
                self.largest = self.largest.max(jump);
            }
            return Ok(ok.then_some(r));
        }
        let tm = 0.5 * (ta + tb);
        let mark = self.largest;
        if let Some(m) = self.sub_step(at, q, ta, tm, depth + 1)? {
            if let Some(end) = self.sub_step(at, &m.q, tm, tb, depth + 1)? {
                return Ok(Some(end));
            }
        }
        self.largest = mark;
        if ok {
            self.largest = self.largest.max(jump);
        }
        Ok(ok.then_some(r))
    }
}

/// The largest absolute joint change between two configurations.
pub fn largest_jump(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
