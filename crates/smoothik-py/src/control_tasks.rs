//! The controller's task classes (`smoothik.control.Frame`, `Position`,
//! `Posture`, `Manipulability`, `JointCentring`, `Damping`), subclasses of
//! `Task`, whose `set_target` the controllers holding them pick up.

use pyo3::prelude::*;
use pyo3::PyClassInitializer;
use smoothik::control::{FrameTask, PositionTask, Target, Task};
use smoothik::kinematics::TaskSpace;
use smoothik::Error;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;

/// Base class of the controller tasks; `set_target` replaces a task's target.
#[pyclass(subclass, module = "smoothik._core", name = "Task")]
pub struct PyTask {
    pub(crate) inner: Task,
    /// The task space was left to the robot (planar robots get planar spaces).
    pub(crate) auto_space: bool,
    /// Bumped by every `set_target`, so controllers copy only what changed.
    pub(crate) version: u64,
    /// How many numbers the position target was given as (2 or 3; 0 for
    /// other tasks): checked against the task's space by the controller.
    pub(crate) target_len: usize,
}

impl PyTask {
    fn new(inner: Task, auto_space: bool) -> PyTask {
        PyTask {
            inner,
            auto_space,
            version: 0,
            target_len: 0,
        }
    }
}

/// A position target of 2 (planar) or 3 numbers, and how many were given.
fn position_target(target: &ArrayLike<'_>) -> PyResult<(nalgebra::Vector3<f64>, usize)> {
    let n = if target.len() == 2 { 2 } else { 3 };
    let v = convert::config("target", target, n)?;
    let z = v.get(2).copied().unwrap_or(0.0);
    Ok((nalgebra::Vector3::new(v[0], v[1], z), n))
}

fn space_of(task: Option<&str>) -> PyResult<Option<TaskSpace>> {
    task.map(TaskSpace::from_name).transpose().py()
}

#[pymethods]
impl PyTask {
    /// Replaces the target: a (4, 4) pose for Frame, a position (3,) or
    /// planar (2,) for Position, a configuration (dof,) for Posture.
    fn set_target(&mut self, target: ArrayLike<'_>) -> PyResult<()> {
        let mut given = self.target_len;
        let t = match &self.inner {
            Task::Frame(_) => Target::Pose(convert::transform("target", &target)?),
            Task::Position(_) => {
                let (p, len) = position_target(&target)?;
                given = len;
                Target::Position(p)
            }
            Task::Posture { target: r, .. } => {
                Target::Configuration(convert::config("target", &target, r.len())?)
            }
            other => {
                return Err(Error::TaskMismatch {
                    reason: format!("a {} task has no target", other.name()),
                })
                .py()
            }
        };
        let dof = match &self.inner {
            Task::Posture { target, .. } => target.len(),
            _ => 0,
        };
        self.inner.set_target(t, dof, "task").py()?;
        self.target_len = given;
        self.version += 1;
        Ok(())
    }

    /// The target as an array, or None for a task without one.
    #[getter]
    fn target<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        match &self.inner {
            Task::Frame(t) => Some(convert::matrix(py, &t.target).into_any()),
            Task::Position(t) => Some(convert::array1(py, t.target.as_slice()).into_any()),
            Task::Posture { target, .. } => Some(convert::array1(py, target).into_any()),
            _ => None,
        }
    }

    /// The class name of the task.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.name()
    }

    fn __repr__(&self) -> String {
        format!("{}({:?})", self.inner.name(), self.inner)
    }
}

/// Pose of a frame (`tool` or a joint name) toward a (4, 4) target.
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct Frame;

#[pymethods]
impl Frame {
    #[new]
    #[pyo3(signature = (frame, target, *, position_weight=1.0, orientation_weight=1.0, gain=1.0, weight=1.0, task=None))]
    fn new(
        frame: String,
        target: ArrayLike<'_>,
        position_weight: f64,
        orientation_weight: f64,
        gain: f64,
        weight: f64,
        task: Option<&str>,
    ) -> PyResult<PyClassInitializer<Frame>> {
        let space = space_of(task)?;
        let inner = Task::Frame(FrameTask {
            frame,
            target: convert::transform("target", &target)?,
            space: space.unwrap_or(TaskSpace::Pose),
            position_weight,
            orientation_weight,
            gain,
            weight,
        });
        Ok(PyClassInitializer::from(PyTask::new(inner, space.is_none())).add_subclass(Frame))
    }
}

/// Position of a frame toward a (3,) target ((2,) on planar robots).
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct Position;

#[pymethods]
impl Position {
    #[new]
    #[pyo3(signature = (frame, target, *, gain=1.0, weight=1.0, task=None))]
    fn new(
        frame: String,
        target: ArrayLike<'_>,
        gain: f64,
        weight: f64,
        task: Option<&str>,
    ) -> PyResult<PyClassInitializer<Position>> {
        let space = space_of(task)?;
        let (target, given) = position_target(&target)?;
        let inner = Task::Position(PositionTask {
            frame,
            target,
            space: space.unwrap_or(TaskSpace::Position),
            gain,
            weight,
        });
        let mut base = PyTask::new(inner, space.is_none());
        base.target_len = given;
        Ok(PyClassInitializer::from(base).add_subclass(Position))
    }
}

/// A reference configuration: asks for `gain (target - q)` [rad/s].
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct Posture;

#[pymethods]
impl Posture {
    #[new]
    #[pyo3(signature = (target, *, gain=1.0, weight=1.0))]
    fn new(target: ArrayLike<'_>, gain: f64, weight: f64) -> PyResult<PyClassInitializer<Posture>> {
        let n = target.len();
        let target = convert::config("target", &target, n)?;
        Ok(PyClassInitializer::from(PyTask::new(
            Task::Posture {
                target,
                gain,
                weight,
            },
            false,
        ))
        .add_subclass(Posture))
    }
}

/// Gradient ascent on Yoshikawa's manipulability of the tool (section 3.3.1).
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct Manipulability;

#[pymethods]
impl Manipulability {
    #[new]
    #[pyo3(signature = (*, gain=1.0, weight=1.0, task=None))]
    fn new(
        gain: f64,
        weight: f64,
        task: Option<&str>,
    ) -> PyResult<PyClassInitializer<Manipulability>> {
        let space = space_of(task)?;
        let inner = Task::Manipulability {
            space: space.unwrap_or(TaskSpace::Pose),
            gain,
            weight,
        };
        Ok(
            PyClassInitializer::from(PyTask::new(inner, space.is_none()))
                .add_subclass(Manipulability),
        )
    }
}

/// Descent of the eq. (6) joint-limit potential, saturated at `gain` [rad/s].
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct JointCentring;

#[pymethods]
impl JointCentring {
    #[new]
    #[pyo3(signature = (*, gain=1.0, weight=1.0))]
    fn new(gain: f64, weight: f64) -> PyClassInitializer<JointCentring> {
        PyClassInitializer::from(PyTask::new(Task::JointCentring { gain, weight }, false))
            .add_subclass(JointCentring)
    }
}

/// Zero joint velocity: pulls the remaining motion of its level toward rest.
#[pyclass(extends = PyTask, module = "smoothik._core")]
pub struct Damping;

#[pymethods]
impl Damping {
    #[new]
    #[pyo3(signature = (*, weight=1.0))]
    fn new(weight: f64) -> PyClassInitializer<Damping> {
        PyClassInitializer::from(PyTask::new(Task::Damping { weight }, false)).add_subclass(Damping)
    }
}
