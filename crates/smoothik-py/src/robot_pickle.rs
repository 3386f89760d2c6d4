//! Pickling of `Robot` (`copy.copy`, `copy.deepcopy`, multiprocessing):
//! `__reduce__` returns `smoothik._core._restore("Robot", state)` with the
//! model's content as plain Python values (its name; base, flange and tool
//! as 4x4 row-major numbers; per joint its name, kind, origin, axis,
//! variable, multiplier and offset; per variable its name, kind, limits and
//! speed limit); the restored model is the same model, bit for bit (FK,
//! Jacobians, family and URDF export agree exactly).

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use pyo3::exceptions::{PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use smoothik::model::{JointKind, JointSpec, Mimic, Model};
use smoothik::Transform;

use crate::errors::IntoPyResult;
use crate::robot::Robot;

/// A transform's 4x4 matrix, row-major, without its last row.
type TransformState = [f64; 12];

/// name, kind letter, origin, axis, variable, multiplier, offset.
type JointState = (String, char, TransformState, [f64; 3], usize, f64, f64);

/// name, kind letter, lower, upper, speed limit.
type VariableState = (String, char, f64, f64, Option<f64>);

/// name, base, flange, tool, joints, variables.
pub type RobotState = (
    String,
    [TransformState; 3],
    Vec<JointState>,
    Vec<VariableState>,
);

fn transform_state(t: &Transform) -> TransformState {
    let r = t.rotation.matrix();
    let p = t.translation.vector;
    std::array::from_fn(|k| {
        let (row, col) = (k / 4, k % 4);
        if col == 3 {
            p[row]
        } else {
            r[(row, col)]
        }
    })
}

fn transform_from(s: &TransformState) -> Transform {
    let r = Matrix3::new(s[0], s[1], s[2], s[4], s[5], s[6], s[8], s[9], s[10]);
    Transform::from_parts(
        Translation3::new(s[3], s[7], s[11]),
        Rotation3::from_matrix_unchecked(r),
    )
}

fn kind_from(letter: char) -> PyResult<JointKind> {
    match letter {
        'R' => Ok(JointKind::Revolute),
        'P' => Ok(JointKind::Prismatic),
        other => Err(PyValueError::new_err(format!(
            "cannot restore a Robot: joint kind {other:?}"
        ))),
    }
}

/// The model's content as plain values.
pub fn robot_state(model: &Model) -> RobotState {
    let joints = model
        .joints()
        .iter()
        .map(|j| {
            let a = j.axis.into_inner();
            (
                j.name.clone(),
                j.kind.letter(),
                transform_state(&j.origin),
                [a.x, a.y, a.z],
                j.variable,
                j.multiplier,
                j.offset,
            )
        })
        .collect();
    let variables = model
        .variables()
        .iter()
        .map(|v| {
            (
                v.name.clone(),
                v.kind.letter(),
                v.lower,
                v.upper,
                v.velocity,
            )
        })
        .collect();
    (
        model.name().to_string(),
        [model.base(), model.flange(), model.tool()].map(transform_state),
        joints,
        variables,
    )
}

/// The joint that owns each variable: the first joint driven by it, with
/// multiplier 1, that carries the variable's name (as `Model::new` names
/// variables after their joints).
fn owners(state: &RobotState) -> PyResult<Vec<usize>> {
    let (_, _, joints, variables) = state;
    variables
        .iter()
        .enumerate()
        .map(|(v, (name, ..))| {
            joints
                .iter()
                .position(|j| j.4 == v && j.5 == 1.0 && &j.0 == name)
                .ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "cannot restore a Robot: no joint owns variable {v} ({name:?})"
                    ))
                })
        })
        .collect()
}

/// A mimic joint's own offset such that `Model::new`'s
/// `multiplier * leader_offset + offset` is exactly `combined`.
fn mimic_offset(multiplier: f64, leader_offset: f64, combined: f64) -> f64 {
    let lead = multiplier * leader_offset;
    let mut offset = combined - lead;
    for _ in 0..8 {
        let got = lead + offset;
        if got == combined {
            break;
        }
        offset += combined - got;
    }
    offset
}

/// A unit axis `a` given so that `Model::new`'s normalisation (divide by
/// the largest magnitude, then normalise) returns it unchanged: `a` itself
/// when it does, else the direction with its largest entry exactly `±1`
/// and the other two within a few ulps of `a`'s ratios (where the model's
/// own preimage lies: the axis it was built from, divided by its largest
/// magnitude, normalises to `a`), else a fixed sequence of scalings of `a`.
fn exact_axis(a: [f64; 3]) -> Vector3<f64> {
    let axis = Vector3::from(a);
    let model_unit = |v: &Vector3<f64>| (v / v.amax()).normalize();
    if model_unit(&axis) == axis {
        return axis;
    }
    let k = axis.iamax();
    let ratios = axis / axis.amax();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    for di in -8i64..=8 {
        for dj in -8i64..=8 {
            let mut u = ratios;
            u[i] = ulps_from(ratios[i], di);
            u[j] = ulps_from(ratios[j], dj);
            if model_unit(&u) == axis {
                return u;
            }
        }
    }
    let scales = (1..=64)
        .map(f64::from)
        .chain((1..=100_000).map(|k| 1.0 + f64::from(k) * 1e-7));
    scales
        .map(|s| axis * s)
        .find(|v| model_unit(v) == axis)
        .unwrap_or(axis)
}

/// `x` moved by `d` units in the last place (through zero by subnormals).
fn ulps_from(x: f64, d: i64) -> f64 {
    if x == 0.0 {
        return f64::from_bits(d.unsigned_abs()).copysign(d as f64);
    }
    let bits = x.to_bits() as i64;
    f64::from_bits(bits.saturating_add(d) as u64)
}

/// Rebuilds the model of `state`.
pub fn model_from(state: &RobotState) -> PyResult<Model> {
    let owners = owners(state)?;
    let (name, [base, flange, tool], joints, variables) = state;
    let specs = joints
        .iter()
        .enumerate()
        .map(|(i, (jname, kind, origin, axis, v, multiplier, offset))| {
            let var = variables.get(*v).ok_or_else(|| {
                PyValueError::new_err(format!("cannot restore a Robot: variable {v} missing"))
            })?;
            let owner = owners[*v];
            let (offset, mimic) = if owner == i {
                (*offset, None)
            } else {
                let lead = joints[owner].6;
                let m = Mimic {
                    leader: owner,
                    multiplier: *multiplier,
                    offset: mimic_offset(*multiplier, lead, *offset),
                };
                (0.0, Some(m))
            };
            let bounded = var.2.is_finite() && var.3.is_finite();
            Ok(JointSpec {
                name: jname.clone(),
                kind: kind_from(*kind)?,
                origin: transform_from(origin),
                axis: exact_axis(*axis),
                offset,
                limits: (owner == i && bounded).then_some((var.2, var.3)),
                mimic,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let [base, flange, tool] = [base, flange, tool].map(transform_from);
    let model = Model::new(name.clone(), base, specs, flange, tool).py()?;
    if variables.iter().all(|v| v.4.is_none()) {
        return Ok(model);
    }
    let speeds: Vec<Option<f64>> = variables.iter().map(|v| v.4).collect();
    model.with_velocity_limits(&speeds).py()
}

#[pymethods]
impl Robot {
    /// `(smoothik._core._restore, ("Robot", state))`: pickles the model's
    /// content, checked to rebuild this very model (a RuntimeWarning if it
    /// would rebuild it only to rounding, which no test has met).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let state = robot_state(&self.model);
        if model_from(&state)? != *self.model {
            let message = format!(
                "robot {:?} unpickles equal to rounding only (an axis 1 ulp off)",
                self.model.name()
            );
            let message = std::ffi::CString::new(message).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &message, 1)?;
        }
        crate::pickle::reduce(py, "Robot", state)
    }
}
