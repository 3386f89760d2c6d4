//! Conversions between numpy arrays and core types, with shape checks that
//! raise `WrongShapeError` naming the argument, and the count arguments.

use nalgebra::Matrix4;
use numpy::ndarray::{aview2, ArrayView2, ArrayView3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyUntypedArray, PyUntypedArrayMethods, ToPyArray,
};
use pyo3::exceptions::{PyOverflowError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat};
use smallvec::SmallVec;
use smoothik::error::compact;
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::model::transform::transform_from_matrix;
use smoothik::path::CostKind;
use smoothik::{Error, Model, Transform};

pub use crate::array_like::ArrayLike;
use crate::errors::{self, IntoPyResult};

/// A count argument (`max_iter`, `samples`, `threads`...): a Python int or
/// numpy integer. Errors: `TypeError` naming the type for anything else
/// (float, bool, str); `ParameterOutOfRangeError` for a negative count or one
/// beyond `u64` (never `OverflowError`).
pub fn count(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let type_name = || obj.get_type().name().map(|n| n.to_string());
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyFloat>() {
        return Err(PyTypeError::new_err(format!(
            "{name} must be an integer, got {} {}",
            type_name()?,
            obj.repr()?
        )));
    }
    let reason = format!("a count must be an integer in [0, {}]", u64::MAX);
    match obj.extract::<i128>() {
        Ok(v) => usize::try_from(v).map_err(|_| errors::out_of_range(name, v, &reason)),
        Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => {
            // Beyond i128: digits would not help; the value as a float.
            let value = obj
                .call_method0("__float__")
                .and_then(|f| f.extract::<f64>())
                .unwrap_or(f64::INFINITY);
            Err(errors::out_of_range(name, compact(value), &reason))
        }
        Err(_) => Err(PyTypeError::new_err(format!(
            "{name} must be an integer, got {}",
            type_name()?
        ))),
    }
}

/// Declares `from_py_with` extractors of count arguments, one per name.
macro_rules! counts {
    ($($fn_name:ident),* $(,)?) => {
        $(
            #[doc = concat!("The `", stringify!($fn_name), "` argument, see [`count`].")]
            pub fn $fn_name(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
                count(stringify!($fn_name), obj)
            }
        )*
    };
}

counts!(
    max_iter,
    stall_window,
    samples,
    sub_poses,
    max_candidates,
    seed
);

/// Declares `from_py_with` extractors of optional count arguments (None or a
/// count, see [`count`]), one per name.
macro_rules! optional_counts {
    ($($fn_name:ident),* $(,)?) => {
        $(
            #[doc = concat!("The `", stringify!($fn_name), "` argument: None or a count, see [`count`].")]
            pub fn $fn_name(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
                if obj.is_none() {
                    return Ok(None);
                }
                count(stringify!($fn_name), obj).map(Some)
            }
        )*
    };
}

optional_counts!(candidate_budget, memory_limit);

/// The `threads` argument: None, or a count (see [`count`]).
pub fn threads(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if obj.is_none() {
        Ok(None)
    } else {
        count("threads", obj).map(Some)
    }
}

/// The `cost` of `ik_path`: "path_length" or "largest_step".
pub fn path_cost(name: &str) -> PyResult<CostKind> {
    match name {
        "path_length" => Ok(CostKind::PathLength),
        "largest_step" => Ok(CostKind::LargestStep),
        other => Err(errors::unknown_choice(
            "cost",
            other,
            &["path_length", "largest_step"],
        )),
    }
}

/// The `out` argument of a call that writes into the caller's array: a 1-D
/// float64 numpy array of `n` entries. Anything else is a `TypeError` naming
/// what was given (type, or dtype and dimensions); another length is
/// `WrongLengthError`.
pub fn out_array<'py>(obj: &Bound<'py, PyAny>, n: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let Ok(array) = obj.cast::<PyArray1<f64>>() else {
        let got = match obj.cast::<PyUntypedArray>() {
            Ok(a) => format!(
                "an array of dtype {} with {} dimension(s)",
                a.dtype().str()?,
                a.ndim()
            ),
            Err(_) => obj.get_type().name()?.to_string(),
        };
        return Err(PyTypeError::new_err(format!(
            "out must be a 1-D float64 numpy array of {n} entries, got {got}"
        )));
    };
    if array.len() != n {
        return Err(Error::WrongLength {
            what: "out".into(),
            expected: n,
            got: array.len(),
        })
        .py();
    }
    Ok(array.clone())
}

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
    config_slice(what, a, n).map(<[f64]>::to_vec)
}

/// [`config`] without a copy: the array's own entries.
pub fn config_slice<'a>(what: &str, a: &'a ArrayLike<'_>, n: usize) -> PyResult<&'a [f64]> {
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
    smoothik::error::check_finite(what, a.data()).py()?;
    Ok(a.data())
}

/// A 2-D array with `cols` columns, as rows.
pub fn table(what: &str, a: &ArrayLike<'_>, cols: usize) -> PyResult<Vec<Vec<f64>>> {
    let data = table_data(what, a, cols)?;
    if cols == 0 {
        return Ok(vec![Vec::new(); a.shape()[0]]);
    }
    Ok(data.chunks(cols).map(<[f64]>::to_vec).collect())
}

/// [`table`] as its row-major entries (`rows * cols` of them).
pub fn table_data<'a>(what: &str, a: &'a ArrayLike<'_>, cols: usize) -> PyResult<&'a [f64]> {
    if a.ndim() != 2 || a.shape()[1] != cols {
        return Err(shape_error(what, &format!("(n, {cols})"), a.shape())).py();
    }
    Ok(a.data())
}

/// A (4, 4) array as a validated rigid transform.
pub fn transform(what: &str, a: &ArrayLike<'_>) -> PyResult<Transform> {
    if a.shape() != [4, 4] {
        return Err(shape_error(what, "(4, 4)", a.shape())).py();
    }
    transform_from_matrix(what, &Matrix4::from_row_slice(a.data())).py()
}

/// A transform as a (4, 4) numpy array (one allocation, C order).
pub fn matrix<'py>(py: Python<'py>, t: &Transform) -> Bound<'py, PyArray2<f64>> {
    aview2(&homogeneous_rows(t)[..]).to_pyarray(py)
}

/// The rows of a transform's homogeneous matrix.
fn homogeneous_rows(t: &Transform) -> [[f64; 4]; 4] {
    let m = t.to_homogeneous();
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// Several transforms as a (k, 4, 4) numpy array.
pub fn matrices<'py>(py: Python<'py>, ts: &[Transform]) -> Bound<'py, PyArray3<f64>> {
    let data: Vec<f64> = ts
        .iter()
        .flat_map(|t| homogeneous_rows(t).into_iter().flatten())
        .collect();
    ArrayView3::from_shape((ts.len(), 4, 4), &data)
        .expect("16 entries per transform")
        .to_pyarray(py)
}

/// A slice as a 1-D numpy array.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// Arrays up to this many entries are copied into numpy's own memory
/// (one allocation); larger ones hand their buffer over instead of copying.
const COPY_ENTRIES: usize = 4096;

/// A dense matrix as a 2-D numpy array of shape `(rows, cols)`, also when
/// `rows` is 0 (an empty batch has shape `(0, dof)`).
pub fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    get: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    let mut data = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        data.extend((0..cols).map(|c| get(r, c)));
    }
    rows_array(py, rows, cols, data)
}

/// Row-major `data` (`rows * cols` entries) as a `(rows, cols)` numpy array.
pub fn rows_array<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> Bound<'py, PyArray2<f64>> {
    if data.len() <= COPY_ENTRIES {
        return copied_rows(py, rows, cols, &data);
    }
    numpy::ndarray::Array2::from_shape_vec((rows, cols), data)
        .expect("rows * cols entries")
        .into_pyarray(py)
}

/// `rows * cols` row-major entries copied into a new `(rows, cols)` numpy
/// array (one allocation, numpy's).
pub fn copied_rows<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: &[f64],
) -> Bound<'py, PyArray2<f64>> {
    ArrayView2::from_shape((rows, cols), data)
        .expect("rows * cols entries")
        .to_pyarray(py)
}

/// Equal-length rows (`cols` entries each) as a `(rows.len(), cols)` numpy array.
pub fn nested_rows<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    cols: usize,
) -> Bound<'py, PyArray2<f64>> {
    rows_array(py, rows.len(), cols, rows.concat())
}

/// Flags as a 1-D numpy bool array (copied: one allocation).
pub fn flags<'py>(py: Python<'py>, v: impl Iterator<Item = bool>) -> Bound<'py, PyArray1<bool>> {
    let v: SmallVec<[bool; 8]> = v.collect();
    PyArray1::from_slice(py, &v)
}

/// Reads a goal: a (4, 4) pose, or a vector whose task is `task` or, when
/// `task` is `None`, inferred from its length (2: planar position; 3: planar
/// pose on a planar robot, else position). A (4, 4) goal with `task =
/// "position"` uses its translation.
pub fn goal(model: &Model, a: &ArrayLike<'_>, task: Option<&str>) -> PyResult<Goal> {
    goal_from_data(model, a.shape(), a.data(), task)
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

/// Reads a batch of goals: (N, 4, 4) poses or (N, m) coordinates (m >= 1);
/// N = 0 is an empty batch. Errors name the argument `what` and the row: a
/// non-finite entry by goal and coordinate (`goals[50][1, 3]`, `goals[7][2]`),
/// any other bad row as `goals[k]: ...` (not rigid, a task that does not fit).
pub fn goals(
    py: Python<'_>,
    model: &Model,
    a: &ArrayLike<'_>,
    task: Option<&str>,
    what: &str,
) -> PyResult<Vec<Goal>> {
    let shape = a.shape();
    let inner = &shape[1.min(shape.len())..];
    if !(shape.len() == 3 || shape.len() == 2) || inner.contains(&0) {
        return Err(shape_error(what, "(N, 4, 4) or (N, m) with m >= 1", shape)).py();
    }
    let data = a.data();
    check_rows_finite(what, data, inner).py()?;
    let size: usize = inner.iter().product();
    data.chunks(size)
        .enumerate()
        .map(|(k, row)| {
            goal_from_data(model, inner, row, task).map_err(|e| {
                PyErr::from_type(e.get_type(py), format!("{what}[{k}]: {}", e.value(py)))
            })
        })
        .collect()
}

/// A `(rows, n)` array of configurations with `rows` rows, checked finite
/// (naming `what[i][j]`), as its row-major entries.
pub fn config_rows(what: &str, a: &ArrayLike<'_>, n: usize, rows: usize) -> PyResult<Vec<f64>> {
    let data = table_data(what, a, n)?;
    if a.shape()[0] != rows {
        return Err(Error::WrongLength {
            what: format!("{what} rows"),
            expected: rows,
            got: a.shape()[0],
        })
        .py();
    }
    check_rows_finite(what, data, &[n]).py()?;
    Ok(data.to_vec())
}

/// [`Error::NonFinite`] naming the row and the entry of the first non-finite
/// value of `data`, rows of shape `inner` (`what[i][j]` or `what[i][r, c]`).
pub fn check_rows_finite(what: &str, data: &[f64], inner: &[usize]) -> Result<(), Error> {
    let Some(k) = data.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let size: usize = inner.iter().product::<usize>().max(1);
    let (row, j) = (k / size, k % size);
    let entry = match inner {
        [_, cols] => format!("{}, {}", j / cols, j % cols),
        _ => j.to_string(),
    };
    Err(Error::NonFinite {
        what: format!("{what}[{row}][{entry}]"),
        value: data[k],
    })
}
