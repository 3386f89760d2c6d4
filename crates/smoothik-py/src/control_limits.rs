//! The controller's limit classes (`smoothik.control`): `PositionLimit`,
//! `VelocityLimit`, `AccelerationLimit`, `CollisionLimit`, their base
//! `Limit`, and their conversion to the core's [`Limit`].

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::PyClassInitializer;
use smoothik::collision::Scene;
use smoothik::control::collision_limit::{
    CollisionLimit as CoreCollisionLimit, DEFAULT_COLLISION_GAIN, DEFAULT_INFLUENCE,
};
use smoothik::control::{velocity_limits_from_urdf, Limit};

use crate::collision::PyScene;
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

/// A controller limit: `PositionLimit`, `VelocityLimit`, `AccelerationLimit` or `CollisionLimit`.
#[pyclass(frozen, subclass, module = "smoothik._core", name = "Limit")]
#[derive(Clone)]
pub struct PyLimit {
    kind: &'static str,
    values: Vec<f64>,
    beta: f64,
    gain: f64,
    /// A collision limit's scene (copied when the limit is made), margin and influence.
    collision: Option<(Option<Scene>, f64, f64)>,
}

#[pymethods]
impl PyLimit {
    /// Which limit: position, velocity, acceleration or collision.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }
    fn __repr__(&self) -> String {
        format!("Limit({}, {:?})", self.kind, self.values)
    }
}

fn rates(value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(x) = value.extract::<f64>() {
        return Ok(vec![x]);
    }
    let a: ArrayLike<'_> = value.extract()?;
    Ok(a.as_array().iter().copied().collect())
}

/// Joint ranges kept: `q + dq dt` never leaves them (band `beta`, joint-limit gain `gain` [1/s]).
#[pyclass(frozen, extends = PyLimit, module = "smoothik._core")]
pub struct PositionLimit;

#[pymethods]
impl PositionLimit {
    #[new]
    #[pyo3(signature = (*, beta=0.1, gain=1.0))]
    fn new(beta: f64, gain: f64) -> PyClassInitializer<PositionLimit> {
        PyClassInitializer::from(PyLimit {
            kind: "position",
            values: vec![],
            beta,
            gain,
            collision: None,
        })
        .add_subclass(PositionLimit)
    }
}

/// Joint speeds `|dq_i| <= v_i` [rad/s or m/s]: a number for every joint or one
/// per joint; without `v`, the robot's own limits (`Robot.velocity_limits`,
/// from the URDF's <limit velocity>), inf where a joint has none.
#[pyclass(frozen, extends = PyLimit, module = "smoothik._core")]
pub struct VelocityLimit;

#[pymethods]
impl VelocityLimit {
    #[new]
    #[pyo3(signature = (v=None))]
    fn new(v: Option<&Bound<'_, PyAny>>) -> PyResult<PyClassInitializer<VelocityLimit>> {
        let l = PyLimit {
            kind: "velocity",
            values: v.map(rates).transpose()?.unwrap_or_default(),
            beta: 0.0,
            gain: 0.0,
            collision: None,
        };
        Ok(PyClassInitializer::from(l).add_subclass(VelocityLimit))
    }
}

/// Joint accelerations `|dq_i - dq_i^prev| <= a_i dt` [rad/s² or m/s²].
#[pyclass(frozen, extends = PyLimit, module = "smoothik._core")]
pub struct AccelerationLimit;

#[pymethods]
impl AccelerationLimit {
    #[new]
    fn new(a: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<AccelerationLimit>> {
        let l = PyLimit {
            kind: "acceleration",
            values: rates(a)?,
            beta: 0.0,
            gain: 0.0,
            collision: None,
        };
        Ok(PyClassInitializer::from(l).add_subclass(AccelerationLimit))
    }
}

/// Collision avoidance as a guarantee: every pair closer than `influence` [m]
/// (robot links against each other and against `scene`'s objects; the
/// robot's ACM and the scene's allowed pairs skipped) keeps the velocity
/// damper d_dot >= -gain (d - margin) / (influence - margin), gain [m/s],
/// joined to the joint limits' box (the distance stays >= margin; a start
/// closer moves out). The scene is copied when the limit is made. The
/// robot's collision model (`Robot.collision`) is used; errors when the
/// Controller is made: InvalidLimitError for a NaN or negative value or
/// margin >= influence, CollisionModelMismatchError without a collision model.
#[pyclass(frozen, extends = PyLimit, module = "smoothik._core")]
pub struct CollisionLimit;

#[pymethods]
impl CollisionLimit {
    #[new]
    // The core's defaults, as literals so that the signature shows them
    // (the assertion below keeps them equal).
    #[pyo3(signature = (scene=None, margin=0.0, influence=0.05, gain=0.5))]
    fn new(
        scene: Option<PyRef<'_, PyScene>>,
        margin: f64,
        influence: f64,
        gain: f64,
    ) -> PyClassInitializer<CollisionLimit> {
        let l = PyLimit {
            kind: "collision",
            values: vec![],
            beta: 0.0,
            gain,
            collision: Some((scene.map(|s| s.scene.clone()), margin, influence)),
        };
        PyClassInitializer::from(l).add_subclass(CollisionLimit)
    }
}

const _: () = assert!(DEFAULT_INFLUENCE == 0.05 && DEFAULT_COLLISION_GAIN == 0.5);

/// Speed limits of a robot's joints read from URDF `<limit velocity>` (inf where absent or 0).
/// A robot imported with `Robot.from_urdf` already has them (`Robot.velocity_limits`).
#[pyfunction]
fn velocity_limits_from_urdf_text<'py>(
    py: Python<'py>,
    robot: &Robot,
    xml: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(convert::array1(
        py,
        &velocity_limits_from_urdf(&robot.model, xml).py()?,
    ))
}

pub(crate) fn core_limit(l: &PyLimit, robot: &Robot) -> PyResult<Limit> {
    let n = robot.model.dof();
    if let Some((scene, margin, influence)) = &l.collision {
        let collision = robot.collision_model()?.clone();
        return Ok(Limit::Collision(CoreCollisionLimit {
            collision,
            scene: scene.clone(),
            margin: *margin,
            influence: *influence,
            gain: l.gain,
        }));
    }
    let v = if l.values.len() == 1 {
        vec![l.values[0]; n]
    } else {
        l.values.clone()
    };
    Ok(match l.kind {
        "position" => Limit::Position {
            beta: l.beta,
            gain: l.gain,
        },
        "velocity" if l.values.is_empty() => Limit::ModelVelocity,
        "velocity" => Limit::Velocity(v),
        _ => Limit::Acceleration(v),
    })
}

/// Adds the limit classes and `velocity_limits_from_urdf_text` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLimit>()?;
    m.add_class::<PositionLimit>()?;
    m.add_class::<VelocityLimit>()?;
    m.add_class::<AccelerationLimit>()?;
    m.add_class::<CollisionLimit>()?;
    m.add_function(wrap_pyfunction!(velocity_limits_from_urdf_text, m)?)?;
    Ok(())
}
