//! Conversions between numpy arrays and core types, with shape checks that
//! raise `WrongShapeError` naming the argument.

use nalgebra::Matrix4;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::transform::transform_from_matrix;
use smoothik::{Error, Model, Transform};

use crate::errors::IntoPyResult;

/// Any array-like of floats (lists, tuples, int arrays are converted).
pub type ArrayLike<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

fn shape_error(what: &str, expected: &str, got: &[usize]) -> Error {
    Error::WrongShape {
        what: what.into(),
        expected: expected.into(),
        got: shape_string(got),
    }
}

/// A numpy-style shape string: `(7,)`, `(4, 4)`.
fn shape_string(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        dims => format!(
            "({})",
            dims.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A 1-D array of exactly `n` entries, checked finite.
pub fn config(what: &str, a: &ArrayLike<'_>, n: usize) -> PyResult<Vec<f64>> {
    if a.ndim() != 1 {
        return Err(shape_error(what, &format!("({n},)"), a.shape())).py();
    }
    if a.shape()[0] != n {
        return Err(Error::WrongLength {
            what: what.into(),
            expected: n,
            got: a.shape()[0],
        })
        .py();
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    smoothik::error::check_finite(what, &v).py()?;
    Ok(v)
}

/// A 2-D array with `cols` columns, as rows.
pub fn table(what: &str, a: &ArrayLike<'_>, cols: usize) -> PyResult<Vec<Vec<f64>>> {
    if a.ndim() != 2 || a.shape()[1] != cols {
        return Err(shape_error(what, &format!("(n, {cols})"), a.shape())).py();
    }
    let view = a.as_array();
    Ok(view
        .outer_iter()
        .map(|row| row.iter().copied().collect())
        .collect())
}

/// A (4, 4) array as a validated rigid transform.
pub fn transform(what: &str, a: &ArrayLike<'_>) -> PyResult<Transform> {
    if a.shape() != [4, 4] {
        return Err(shape_error(what, "(4, 4)", a.shape())).py();
    }
    let view = a.as_array();
    let m = Matrix4::from_fn(|r, c| view[[r, c]]);
    transform_from_matrix(what, &m).py()
}

/// A transform as a (4, 4) numpy array.
pub fn matrix<'py>(py: Python<'py>, t: &Transform) -> Bound<'py, PyArray2<f64>> {
    let m = t.to_homogeneous();
    let rows: Vec<Vec<f64>> = (0..4)
        .map(|r| (0..4).map(|c| m[(r, c)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("4x4 rows are rectangular")
}

/// Several transforms as a (k, 4, 4) numpy array.
pub fn matrices<'py>(py: Python<'py>, ts: &[Transform]) -> Bound<'py, PyArray3<f64>> {
    let data: Vec<Vec<Vec<f64>>> = ts
        .iter()
        .map(|t| {
            let m = t.to_homogeneous();
            (0..4)
                .map(|r| (0..4).map(|c| m[(r, c)]).collect())
                .collect()
        })
        .collect();
    PyArray3::from_vec3(py, &data).expect("4x4 blocks are rectangular")
}

/// A slice as a 1-D numpy array.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A dense column-major matrix as a 2-D numpy array.
pub fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    get: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    let data: Vec<Vec<f64>> = (0..rows)
        .map(|r| (0..cols).map(|c| get(r, c)).collect())
        .collect();
    PyArray2::from_vec2(py, &data).expect("rows are rectangular")
}

/// Reads a goal: a (4, 4) pose, or a vector whose task is `task` or, when
/// `task` is `None`, inferred from its length (2: planar position; 3: planar
/// pose on a planar robot, else position). A (4, 4) goal with `task =
/// "position"` uses its translation.
pub fn goal(model: &Model, a: &ArrayLike<'_>, task: Option<&str>) -> PyResult<Goal> {
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    goal_from_data(model, a.shape(), &data, task)
}

/// [`goal`] from a shape and its row-major data (one row of a batch).
pub fn goal_from_data(
    model: &Model,
    shape: &[usize],
    data: &[f64],
    task: Option<&str>,
) -> PyResult<Goal> {
    let task = task.map(TaskSpace::from_name).transpose().py()?;
    if shape.len() == 2 {
        if shape != [4, 4] {
            return Err(shape_error("goal", "(4, 4)", shape)).py();
        }
        let m = Matrix4::from_row_slice(data);
        let t = transform_from_matrix("goal", &m).py()?;
        return match task {
            None | Some(TaskSpace::Pose) => Ok(Goal::Pose(t)),
            Some(other) => Ok(Goal::of_pose(other, &t)),
        };
    }
    if shape.len() != 1 {
        return Err(shape_error("goal", "(4, 4) or (m,)", shape)).py();
    }
    let inferred = match (task, data.len()) {
        (Some(t), _) => t,
        (None, 2) => TaskSpace::PlanarPosition,
        (None, 3) if model.is_planar() => TaskSpace::PlanarPose,
        (None, 3) => TaskSpace::Position,
        (None, n) => {
            return Err(Error::TaskMismatch {
                reason: format!("cannot infer a task from a goal of length {n}: give a (4, 4) pose or a vector of 2 or 3 coordinates"),
            })
            .py()
        }
    };
    if inferred == TaskSpace::Pose {
        return Err(Error::TaskMismatch {
            reason: "a pose goal must be a (4, 4) transform".into(),
        })
        .py();
    }
    Goal::from_coordinates(inferred, data).py()
}

/// Reads a batch of goals: (N, 4, 4) poses or (N, m) coordinates.
pub fn goals(model: &Model, a: &ArrayLike<'_>, task: Option<&str>) -> PyResult<Vec<Goal>> {
    let shape = a.shape();
    if !(shape.len() == 3 || shape.len() == 2) {
        return Err(shape_error("goals", "(N, 4, 4) or (N, m)", shape)).py();
    }
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    let inner = &shape[1..];
    let size: usize = inner.iter().product();
    data.chunks(size.max(1))
        .take(shape[0])
        .map(|row| goal_from_data(model, inner, row, task))
        .collect()
}
