//! The controller: one joint-velocity command per tick from priority levels
//! of tasks, with limits that are never crossed.

use crate::collision::Scene;
use crate::error::{check_finite, check_length, Error, Result};
use crate::kinematics::{compute_jacobian, update_frames};
use crate::linalg::MAX_DOF;
use crate::methods::base::activations;
use crate::model::{Model, Transform};

use super::collision_limit::Damper;
use super::collision_rows::ObjectVelocity;
use super::frames;
use super::limit::{Limit, Limits};
use super::priority::{apply_level, InverseOperator, Level, Targets, Tick};
use super::task::{Target, Task};
use super::workspace::ControlWorkspace;

pub use super::stack_scratch::MAX_LEVEL_ROWS;

/// Settings of a controller besides its tasks and limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOptions {
    /// The inverse operator of every Cartesian level (default: the thesis's smooth one).
    pub inverse: InverseOperator,
    /// `γ_max` of the selective damping as a speed \[rad/s\]; per tick
    /// `γ = γ_max dt`. `None`: 4 times the slowest velocity limit (the
    /// speed limits are enforced after it; a `γ_max` equal to the limit
    /// makes the damping of eq. (37) slow the tracking of well-conditioned
    /// directions, 20 % larger tracking errors on the report's teleop
    /// stream), or 8 rad/s without one.
    pub gamma_max: Option<f64>,
}

/// A differential-IK controller over a [`Model`]: `q̇ = step(q, dt)`.
///
/// Levels are in priority order (level 0 first); the tasks of one level are
/// weighted against each other. See [`super::priority`] for the scheme and
/// [`super::limit`] for the guarantees.
#[derive(Debug, Clone)]
pub struct Controller {
    model: Model,
    levels: Vec<Level>,
    limits: Limits,
    collision: Option<Damper>,
    options: ControlOptions,
    gamma: f64,
    targeted: usize,
    stack_rows: usize,
    ws: Option<Box<ControlWorkspace>>,
}

impl Controller {
    /// Builds a controller. Errors (each naming its field, e.g. `tasks[1]\[0\].gain`):
    /// [`Error::UnknownFrame`], [`Error::ControlParameter`] (negative or NaN
    /// gain or weight, operator parameter `<= 0`, a level stacking more than
    /// [`MAX_LEVEL_ROWS`] rows), [`Error::WrongLength`] / [`Error::NonFinite`] for a posture
    /// target, [`Error::TaskMismatch`] for a task space that does not fit,
    /// [`Error::InvalidLimit`] for a limit that cannot be met.
    pub fn new(
        model: &Model,
        tasks: Vec<Vec<Task>>,
        limits: &[Limit],
        options: ControlOptions,
    ) -> Result<Controller> {
        let n = model.dof();
        if n > MAX_DOF {
            return Err(Error::TaskMismatch {
                reason: format!(
                    "the controller handles at most {MAX_DOF} variables, the robot has {n}"
                ),
            });
        }
        let mut levels = Vec::with_capacity(tasks.len());
        let mut targeted = 0;
        for (l, level) in tasks.into_iter().enumerate() {
            let mut frames_of = Vec::with_capacity(level.len());
            let mut rows = 0;
            for (t, task) in level.iter().enumerate() {
                let field = format!("tasks[{l}][{t}]");
                task.check(n, &field)?;
                targeted += usize::from(task.has_target());
                let frame = match task {
                    Task::Frame(f) => Some((&f.frame, f.space)),
                    Task::Position(p) => Some((&p.frame, p.space)),
                    _ => None,
                };
                frames_of.push(match frame {
                    Some((name, space)) => {
                        rows += space.dim();
                        Some(frames::resolve(model, name, &format!("{field}.frame"))?)
                    }
                    None => None,
                });
            }
            let stack = matches!(options.inverse, InverseOperator::Continuous);
            let level = Level::new(level, frames_of, rows, stack);
            if level.stack_rows(n) > MAX_LEVEL_ROWS {
                return Err(Error::ControlParameter {
                    field: format!("tasks[{l}]"),
                    value: level.stack_rows(n) as f64,
                    reason: format!("a level stacks at most {MAX_LEVEL_ROWS} rows"),
                });
            }
            levels.push(level);
        }
        for (name, value) in options.inverse.parameters() {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::ControlParameter {
                    field: format!("inverse.{name}"),
                    value,
                    reason: "must be finite and > 0".into(),
                });
            }
        }
        let collision = damper(model, limits)?;
        let limits = Limits::new(model, limits)?;
        let gamma = match options.gamma_max {
            Some(g) if !(g.is_finite() && g > 0.0) => {
                return Err(Error::ControlParameter {
                    field: "gamma_max".into(),
                    value: g,
                    reason: "must be finite and > 0".into(),
                })
            }
            Some(g) => g,
            None => limits.slowest(n).map_or(8.0, |v| 4.0 * v),
        };
        let stack_rows = levels.iter().map(|l| l.stack_rows(n)).max().unwrap_or(0);
        let mut ctl = Controller {
            model: model.clone(),
            levels,
            limits,
            collision,
            options,
            gamma,
            targeted,
            stack_rows,
            ws: None,
        };
        ctl.ws = Some(Box::new(ctl.new_workspace()));
        Ok(ctl)
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The levels' tasks, in priority order.
    pub fn tasks(&self) -> impl Iterator<Item = &[Task]> {
        self.levels.iter().map(|l| l.tasks.as_slice())
    }

    /// The options given.
    pub fn options(&self) -> &ControlOptions {
        &self.options
    }

    /// The resolved limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Number of tasks with a target (frame, position, posture): the length
    /// of a row of targets for [`Controller::step_batch`].
    pub fn targeted(&self) -> usize {
        self.targeted
    }

    /// The controller's own workspace (what the last [`Controller::step`] did).
    pub fn workspace(&self) -> &ControlWorkspace {
        self.ws
            .as_deref()
            .expect("the controller keeps its workspace")
    }

    /// A workspace sized for this controller (its stacked levels included);
    /// one made by [`ControlWorkspace::new`] grows on its first step instead.
    pub fn new_workspace(&self) -> ControlWorkspace {
        let mut ws = ControlWorkspace::new(&self.model);
        ws.stack.ensure(self.stack_rows);
        ws.collision = self.collision.as_ref().map(|c| Box::new(c.scratch()));
        ws
    }

    /// Replaces the target of task `index` of level `level`. Errors:
    /// [`Error::ControlParameter`] for indices out of range, and those of [`Task::set_target`].
    pub fn set_target(&mut self, level: usize, index: usize, target: Target) -> Result<()> {
        let n = self.model.dof();
        let field = format!("tasks[{level}][{index}]");
        let task = self
            .levels
            .get_mut(level)
            .and_then(|l| l.tasks.get_mut(index))
            .ok_or_else(|| Error::ControlParameter {
                field: field.clone(),
                value: index as f64,
                reason: "no such task".into(),
            })?;
        task.set_target(target, n, &field)
    }

    /// The collision limit's scene (`None` without a collision limit or scene).
    pub fn scene(&self) -> Option<&Scene> {
        self.collision.as_ref().and_then(Damper::scene)
    }

    /// Replaces the collision limit's scene (new or moved obstacles, in the
    /// frame of [`Model::base`]; every object at rest) without rebuilding the
    /// controller: the robot's compiled proxies and the workspaces are kept,
    /// only the world is compiled again. Errors: [`Error::InvalidLimit`]
    /// when the controller has no collision limit.
    pub fn set_scene(&mut self, scene: Option<Scene>) -> Result<()> {
        self.damper_mut()?.set_scene(scene);
        Ok(())
    }

    /// Moves object `name` of the collision limit's scene to `pose` (its
    /// frame in the world), moving on at `velocity` (world frame; `None`: at
    /// rest). The velocity is the limit's prediction until the next move: a
    /// pair that the object closes at `v` is held to the damper's rate with
    /// `v` included, so the arm retreats before an approaching obstacle
    /// rather than after it has come inside the margin. Errors:
    /// [`Error::InvalidLimit`] without a collision limit,
    /// [`Error::UnknownObject`] for a name not in the scene,
    /// [`Error::NonFinite`] for a velocity that is not finite, and those of
    /// [`Scene::move_object`] for the pose.
    pub fn move_object(
        &mut self,
        name: &str,
        pose: Transform,
        velocity: Option<ObjectVelocity>,
    ) -> Result<()> {
        self.damper_mut()?.move_object(name, pose, velocity)
    }

    fn damper_mut(&mut self) -> Result<&mut Damper> {
        self.collision.as_mut().ok_or_else(|| Error::InvalidLimit {
            field: "limits".into(),
            value: f64::NAN,
            reason: "the controller has no collision limit (add a Limit::Collision)".into(),
        })
    }

    /// One tick: the joint velocity \[rad/s or m/s\] at `q` for a tick of
    /// `dt` \[s\], using the controller's own workspace (which remembers the
    /// command for the acceleration limit). Allocates the result only.
    pub fn step(&mut self, q: &[f64], dt: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.model.dof()];
        self.step_own(q, dt, &mut out).map(|_| out)
    }

    /// [`Controller::step`] into `out` (`dof` entries), without allocating.
    pub fn step_own(&mut self, q: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
        let mut ws = self.ws.take().expect("the controller keeps its workspace");
        let r = self.step_into(&mut ws, q, dt, None, out);
        self.ws = Some(ws);
        r
    }

    /// One tick into `out` (`dof` entries) with scratch `ws`, without
    /// allocating. `targets`, when given, replaces the targets of the
    /// targeted tasks (one per task with a target, in level order).
    /// Errors: [`Error::WrongLength`] / [`Error::NonFinite`] for `q`, `out`
    /// or `targets`, [`Error::ControlParameter`] for `dt <= 0` or non-finite.
    pub fn step_into(
        &self,
        ws: &mut ControlWorkspace,
        q: &[f64],
        dt: f64,
        targets: Option<&[Target]>,
        out: &mut [f64],
    ) -> Result<()> {
        self.check_tick(q, dt, targets)?;
        check_length("out", out, self.model.dof())?;
        ws.stack.ensure(self.stack_rows);
        if let (Some(c), None) = (&self.collision, &ws.collision) {
            ws.collision = Some(Box::new(c.scratch()));
        }
        let tick = Tick {
            q,
            dt,
            gamma: self.gamma * dt,
            op: &self.options.inverse,
        };
        self.command(ws, &tick, targets, out);
        Ok(())
    }

    /// The checks of [`Controller::step_into`] on its inputs (also run on
    /// every row of a batch before any row is stepped).
    pub(super) fn check_tick(&self, q: &[f64], dt: f64, targets: Option<&[Target]>) -> Result<()> {
        check_length("q", q, self.model.dof())?;
        check_finite("q", q)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::ControlParameter {
                field: "dt".into(),
                value: dt,
                reason: "must be finite and > 0 [s]".into(),
            });
        }
        match targets {
            Some(t) if t.len() != self.targeted => Err(Error::WrongLength {
                what: "targets".into(),
                expected: self.targeted,
                got: t.len(),
            }),
            _ => Ok(()),
        }
    }

    /// The unchecked tick of [`Controller::step_into`].
    fn command(
        &self,
        ws: &mut ControlWorkspace,
        tick: &Tick<'_>,
        targets: Option<&[Target]>,
        out: &mut [f64],
    ) {
        let (q, dt, n) = (tick.q, tick.dt, self.model.dof());
        ws.info = Default::default();
        update_frames(&self.model, &mut ws.kin, q);
        compute_jacobian(&self.model, &mut ws.kin);
        ws.dq[..n].fill(0.0);
        ws.h[..n].fill(0.0);
        if let Some((beta, gain)) = self.limits.position {
            activations(&self.model, q, beta, &mut ws.h[..n]);
            for (i, v) in self.model.variables().iter().enumerate() {
                if v.is_bounded() {
                    ws.dq[i] = -gain * (q[i] - v.middle()) * ws.h[i] * dt;
                }
            }
        }
        ws.p_identity = true;
        let mut from = Targets {
            overrides: targets,
            next: 0,
        };
        for level in &self.levels {
            apply_level(&self.model, ws, level, tick, &mut from);
        }
        self.enforce(ws, q, dt, out);
    }

    /// Velocity scaling (direction kept), then the clamp into each joint's
    /// interval of [`Limits::interval`] (velocity, acceleration from the
    /// previous command, viable positions), then, with a collision limit,
    /// the point of that box and the collision rows nearest the scaled
    /// command; a non-finite value becomes a zero command before the clamp.
    fn enforce(&self, ws: &mut ControlWorkspace, q: &[f64], dt: f64, out: &mut [f64]) {
        let n = self.model.dof();
        if !ws.dq[..n].iter().all(|x| x.is_finite()) {
            ws.dq[..n].fill(0.0);
            ws.info.fallback = true;
        }
        let mut scale: f64 = 1.0;
        for ((o, &d), &limit) in out.iter_mut().zip(&ws.dq[..n]).zip(&self.limits.velocity) {
            *o = d / dt;
            if o.abs() > limit {
                scale = scale.min(limit / o.abs());
            }
        }
        ws.info.velocity_scale = scale;
        for i in 0..n {
            let (lo, hi) = self.limits.interval(i, q[i], dt, ws.prev[i]);
            ws.bounds[i] = (lo, hi);
            let v = out[i] * scale;
            ws.v[i] = v;
            out[i] = v.max(lo).min(hi);
            if out[i] != v {
                ws.info.clamped += 1;
            }
        }
        if let (Some(damper), Some(scratch)) = (&self.collision, ws.collision.as_deref_mut()) {
            let accel = self.limits.acceleration.as_ref().map(|a| &a[..n]);
            let (rows, distance, yielded) = damper.enforce(
                scratch,
                q,
                dt,
                accel,
                (&ws.v[..n], &ws.kin.jacobian),
                &ws.bounds[..n],
                out,
            );
            ws.info.collision_rows = rows;
            ws.info.distance = distance;
            ws.info.collision_yielded = yielded;
        }
        ws.prev[..n].copy_from_slice(&out[..n]);
    }
}

/// The compiled collision limit among `limits`, if any. Errors: those of
/// [`Damper::new`], and [`Error::InvalidLimit`] for a second one.
fn damper(model: &Model, limits: &[Limit]) -> Result<Option<Damper>> {
    let mut found = None;
    for (k, limit) in limits.iter().enumerate() {
        if let Limit::Collision(c) = limit {
            if found.is_some() {
                return Err(Error::InvalidLimit {
                    field: format!("limits[{k}]"),
                    value: f64::NAN,
                    reason: "a controller takes one collision limit (one scene)".into(),
                });
            }
            found = Some(Damper::new(model, c, &format!("limits[{k}]"))?);
        }
    }
    Ok(found)
}
