//! `smoothik.Controller` (`smoothik.control`): the core's differential-IK
//! controller, one joint velocity per tick; its tasks are in
//! `control_tasks.rs`, its limits in `control_limits.rs`.

use std::sync::{Mutex, MutexGuard, TryLockError};

use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use smoothik::control::operator::operator_info;
use smoothik::control::{
    ControlOptions, Controller, InverseOperator, Limit, ObjectVelocity, StepBatch, Target, Task,
};
use smoothik::kinematics::TaskSpace;
use smoothik::linalg::MAX_DOF;
use smoothik::{Error, Model};

use crate::collision::PyScene;
use crate::control_batch;
use crate::control_limits::{core_limit, PyLimit};
use crate::control_tasks::{
    Damping, Frame, JointCentring, Manipulability, Position, Posture, PyTask,
};
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::interrupt;
use crate::robot::Robot;
use crate::solve::read_params_of;

/// The inverse operator `name` with `params` read as an IK method's (the
/// same checks and messages: `UnknownMethodError` listing the operators,
/// `UnknownParameterError` listing the operator's parameters, a
/// `TypeError` for a value that is not a real number).
fn operator(name: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<InverseOperator> {
    let info = operator_info(name).py()?;
    let overrides = match params {
        Some(p) => read_params_of(info, p)?,
        None => Vec::new(),
    };
    InverseOperator::named(name, &overrides).py()
}

/// A task with its space resolved for `model` when it was left open.
/// Errors: `WrongLengthError` for a position target whose length (2 or 3)
/// is not the space's (3 on a spatial robot, 2 on a planar one).
fn resolved(task: &PyTask, model: &Model, field: &str) -> PyResult<Task> {
    let mut t = task.inner.clone();
    if task.auto_space {
        let planar = model.is_planar();
        match &mut t {
            Task::Frame(f) if planar => f.space = TaskSpace::PlanarPose,
            Task::Position(p) if planar => p.space = TaskSpace::PlanarPosition,
            Task::Manipulability { space, .. } => {
                *space = if planar {
                    TaskSpace::PlanarPosition
                } else if model.dof() < 6 {
                    TaskSpace::Position
                } else {
                    TaskSpace::Pose
                }
            }
            _ => {}
        }
    }
    if let Task::Position(p) = &t {
        position_length(p.space, task.target_len, field)?;
    }
    Ok(t)
}

/// `WrongLengthError` unless a position target of `got` numbers fits `space`.
pub(crate) fn position_length(space: TaskSpace, got: usize, field: &str) -> PyResult<()> {
    let expected = space.dim();
    if got == expected {
        return Ok(());
    }
    Err(Error::WrongLength {
        what: format!("{field}.target (a {} task)", space.name()),
        expected,
        got,
    })
    .py()
}

/// What a Python controller holds behind its lock: the core controller
/// and the Python tasks whose targets it follows.
struct State {
    ctl: Controller,
    /// `(level, index, task, version copied)` of every task with a target.
    tracked: Vec<(usize, usize, Py<PyTask>, u64)>,
}

impl State {
    /// Copies into the core controller the targets changed since the last step.
    fn sync(&mut self, py: Python<'_>) -> PyResult<()> {
        for (l, i, task, seen) in self.tracked.iter_mut() {
            let t = task.try_borrow(py)?;
            if t.version != *seen {
                let field = format!("tasks[{l}][{i}]");
                let target = match &t.inner {
                    Task::Frame(f) => Target::Pose(f.target),
                    Task::Position(p) => {
                        let space = match self.ctl.tasks().nth(*l).map(|level| &level[*i]) {
                            Some(Task::Position(own)) => own.space,
                            _ => p.space,
                        };
                        position_length(space, t.target_len, &field)?;
                        Target::Position(p.target)
                    }
                    Task::Posture { target, .. } => Target::Configuration(target.clone()),
                    _ => continue,
                };
                self.ctl.set_target(*l, *i, target).py()?;
                *seen = t.version;
            }
        }
        Ok(())
    }
}

/// A differential-IK controller: `dq = ctl.step(q, dt)` [rad/s] for levels
/// of tasks in priority order under limits that are never crossed.
///
/// Safe to share between threads: calls on one controller take turns (a
/// lock, waited for with the GIL released), so that its workspace (the
/// previous command of the acceleration limit) sees one call at a time.
#[pyclass(frozen, module = "smoothik._core", name = "Controller")]
pub struct PyController {
    state: Mutex<State>,
}

impl PyController {
    /// The controller's state, once no other call holds it (waiting with
    /// the GIL released; a call that panicked leaves the state usable).
    fn lock(&self, py: Python<'_>) -> MutexGuard<'_, State> {
        loop {
            match self.state.try_lock() {
                Ok(guard) => return guard,
                Err(TryLockError::Poisoned(p)) => return p.into_inner(),
                Err(TryLockError::WouldBlock) => py.detach(|| {
                    drop(self.state.lock());
                }),
            }
        }
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (robot, tasks, limits=None, *, inverse="smooth", params=None, gamma_max=None))]
    fn new(
        robot: &Robot,
        tasks: &Bound<'_, PyAny>,
        limits: Option<Vec<Bound<'_, PyLimit>>>,
        inverse: &str,
        params: Option<&Bound<'_, PyDict>>,
        gamma_max: Option<f64>,
    ) -> PyResult<PyController> {
        let model = &robot.model;
        let mut levels = Vec::new();
        let mut tracked = Vec::new();
        for (l, level) in tasks.try_iter()?.enumerate() {
            let level = level?;
            let items: Vec<Bound<'_, PyAny>> = match level.cast::<PyTask>() {
                Ok(_) => vec![level.clone()],
                Err(_) => level.try_iter()?.collect::<PyResult<_>>()?,
            };
            let mut core = Vec::new();
            for (i, item) in items.iter().enumerate() {
                let task: Bound<'_, PyTask> = item.cast::<PyTask>()?.clone();
                let t = task.try_borrow()?;
                core.push(resolved(&t, model, &format!("tasks[{l}][{i}]"))?);
                if t.inner.has_target() {
                    tracked.push((l, i, task.clone().unbind(), t.version));
                }
            }
            levels.push(core);
        }
        let limits: Vec<Limit> = match limits {
            Some(ls) => ls
                .iter()
                .map(|l| core_limit(l.get(), robot))
                .collect::<PyResult<_>>()?,
            None => vec![Limit::position()],
        };
        let options = ControlOptions {
            inverse: operator(inverse, params)?,
            gamma_max,
        };
        let ctl = Controller::new(model, levels, &limits, options).py()?;
        Ok(PyController {
            state: Mutex::new(State { ctl, tracked }),
        })
    }

    /// One tick: the joint velocity (dof,) [rad/s or m/s] at `q` for a tick of `dt` [s].
    ///
    /// `q` is copied first, so `out` may be `q` itself; `out`, a writable
    /// contiguous float64 array of shape (dof,), receives the command and
    /// is returned (no new array per tick).
    #[pyo3(signature = (q, dt, out=None))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dt: f64,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut state = self.lock(py);
        state.sync(py)?;
        let n = state.ctl.model().dof();
        let mut qs = [0.0; MAX_DOF];
        read_configuration(q, n, &mut qs)?;
        let out = match out {
            Some(o) => convert::out_array(&o, n)?,
            None => PyArray1::<f64>::zeros(py, n, false),
        };
        {
            let mut w = out.try_readwrite().map_err(|_| {
                PyValueError::new_err("out must be a writable array that no other view holds")
            })?;
            let slice = w
                .as_slice_mut()
                .map_err(|_| PyValueError::new_err("out must be a contiguous float64 array"))?;
            state.ctl.step_own(&qs[..n], dt, slice).py()?;
        }
        Ok(out)
    }

    /// Many robots at once (one per row of `Q`, shape (B, dof)), in parallel
    /// with the GIL released, on the thread pool `Robot.ik_batch` uses (rebuilt
    /// in a forked child). `targets`: one array per task with a target
    /// (level order), each with B rows ((B, 4, 4), (B, 3) or (B, dof)), or
    /// None to keep that task's own target for every row;
    /// `previous` (B, dof): last commands, for the acceleration limit (zero,
    /// at rest, when not given). Ctrl-C stops the batch (KeyboardInterrupt).
    #[pyo3(signature = (q, dt, targets=None, previous=None))]
    fn step_batch<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
        dt: f64,
        targets: Option<Vec<Option<ArrayLike<'_>>>>,
        previous: Option<ArrayLike<'_>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut state = self.lock(py);
        state.sync(py)?;
        let n = state.ctl.model().dof();
        let qs: Vec<f64> = convert::table("q", &q, n)?.concat();
        let rows = qs.len() / n;
        let targets = targets
            .map(|t| control_batch::targets(&state.ctl, &t, rows))
            .transpose()?;
        let previous = previous
            .map(|p| convert::table("previous", &p, n).map(|t| t.concat()))
            .transpose()?;
        let mut out = vec![0.0; qs.len()];
        let batch = StepBatch {
            qs: &qs,
            dt,
            targets: targets.as_deref(),
            previous: previous.as_deref(),
        };
        let ctl = &state.ctl;
        // The calling thread works too and checks signals every
        // CHECK_PERIOD (interrupt::inline); the pool's threads read the flag.
        interrupt::inline(py, |cancel| ctl.step_batch_with(&batch, &mut out, &cancel))?;
        Ok(convert::array2(py, rows, n, |r, c| out[r * n + c]))
    }

    /// Replaces the CollisionLimit's scene (copied; every object at rest; None:
    /// self-collision only) without rebuilding the controller: the robot's
    /// proxies and the previous command are kept. InvalidLimitError without a
    /// CollisionLimit.
    fn set_scene(&self, py: Python<'_>, scene: Option<PyRef<'_, PyScene>>) -> PyResult<()> {
        let scene = scene.map(|s| s.scene.clone());
        self.lock(py).ctl.set_scene(scene).py()
    }

    /// Moves object `name` of the CollisionLimit's scene to `pose` (4, 4),
    /// moving on at `velocity` (6,): the origin's linear velocity [m/s] and
    /// the angular velocity [rad/s], world frame (None: at rest). The limit
    /// predicts the object's pose after each tick from it, so that the arm
    /// retreats before an approaching obstacle. UnknownObjectError for a name
    /// not in the scene, NonFiniteError for a NaN velocity, InvalidLimitError
    /// without a CollisionLimit.
    #[pyo3(signature = (name, pose, velocity=None))]
    fn move_object(
        &self,
        py: Python<'_>,
        name: &str,
        pose: ArrayLike<'_>,
        velocity: Option<ArrayLike<'_>>,
    ) -> PyResult<()> {
        let pose = convert::transform("pose", &pose)?;
        let velocity = velocity
            .map(|v| {
                let v = convert::config("velocity", &v, 6)?;
                Ok::<_, PyErr>(ObjectVelocity {
                    linear: Vector3::new(v[0], v[1], v[2]),
                    angular: Vector3::new(v[3], v[4], v[5]),
                })
            })
            .transpose()?;
        self.lock(py).ctl.move_object(name, pose, velocity).py()
    }

    /// What the last `step` did: velocity_scale (1: not saturated), clamped
    /// (joints changed by the final clamp), sigma_min, fallback, and for a
    /// CollisionLimit collision_rows (pairs constrained), distance (least
    /// signed distance [m] of a pair within the influence distance, inf for
    /// none) and collision_yielded (the rows gave way to the joint box).
    #[getter]
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let i = self.lock(py).ctl.workspace().info;
        let d = PyDict::new(py);
        d.set_item("velocity_scale", i.velocity_scale)?;
        d.set_item("clamped", i.clamped)?;
        d.set_item("sigma_min", i.sigma_min)?;
        d.set_item("fallback", i.fallback)?;
        d.set_item("collision_rows", i.collision_rows)?;
        d.set_item("distance", i.distance)?;
        d.set_item("collision_yielded", i.collision_yielded)?;
        Ok(d)
    }

    /// Number of degrees of freedom.
    #[getter]
    fn dof(&self, py: Python<'_>) -> usize {
        self.lock(py).ctl.model().dof()
    }

    /// Name of the inverse operator of the Cartesian levels.
    #[getter]
    fn inverse(&self, py: Python<'_>) -> &'static str {
        self.lock(py).ctl.options().inverse.name()
    }
}

/// `q` (dof,) copied into `into`: in place from a contiguous float64 array,
/// else converted. Errors: `WrongLengthError`, `NonFiniteError` (checked by
/// the step), the conversion's for anything else.
fn read_configuration(q: &Bound<'_, PyAny>, n: usize, into: &mut [f64; MAX_DOF]) -> PyResult<()> {
    let fast = q
        .cast::<PyArray1<f64>>()
        .ok()
        .and_then(|a| a.try_readonly().ok());
    let mut copy = |values: &[f64]| {
        if values.len() != n {
            return Err(Error::WrongLength {
                what: "q".into(),
                expected: n,
                got: values.len(),
            })
            .py();
        }
        into[..n].copy_from_slice(values);
        Ok(())
    };
    match fast.as_ref().and_then(|r| r.as_slice().ok()) {
        Some(values) => copy(values),
        None => {
            let q: ArrayLike<'_> = q.extract()?;
            copy(&convert::config("q", &q, n)?)
        }
    }
}

/// Adds the controller classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTask>()?;
    m.add_class::<Frame>()?;
    m.add_class::<Position>()?;
    m.add_class::<Posture>()?;
    m.add_class::<Manipulability>()?;
    m.add_class::<JointCentring>()?;
    m.add_class::<Damping>()?;
    crate::control_limits::register(m)?;
    m.add_class::<PyController>()?;
    Ok(())
}
