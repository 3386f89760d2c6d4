//! Pickling of the result classes (`IkResult`, `Trace`, `BatchResult`,
//! `TrajectoryResult`, `AnalyticSolution`) and of `Robot` (its state in
//! `robot_pickle`): each `__reduce__` returns
//! `smoothik._core._restore` and a state made of plain Python values, so that
//! results cross process boundaries (multiprocessing) and files unchanged.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::IntoPyObjectExt;
use smoothik::analytic::{Branch, Solution};
use smoothik::methods::{ParamValue, Params};
use smoothik::solve::trajectory::{SwitchReason, TrajectoryResult};
use smoothik::solve::{registry, IkResult, Status, Trace};

use crate::analytic::{OnRead, PySolution};
use crate::batch::{PyBatchResult, PyTrajectoryResult};
use crate::errors::IntoPyResult;
use crate::robot::Robot;
use crate::robot_pickle::model_from;
use crate::solve::{PyIkResult, PyTrace};

/// Every status, to read one back by name.
const STATUSES: [Status; 7] = [
    Status::Converged,
    Status::IterationLimit,
    Status::Stalled,
    Status::NonFinite,
    Status::Unreachable,
    Status::Budget,
    Status::Collision,
];

type TraceState = (usize, usize, [Vec<f64>; 6]);

fn trace_state(t: &Trace) -> TraceState {
    let v = [
        t.q.clone(),
        t.error.clone(),
        t.step.clone(),
        t.sigma_min.clone(),
        t.condition.clone(),
        t.activation.clone(),
    ];
    (t.dof, t.step_width, v)
}

fn trace_from(state: TraceState) -> Trace {
    let (dof, step_width, [q, error, step, sigma_min, condition, activation]) = state;
    Trace {
        dof,
        step_width,
        q,
        error,
        step,
        sigma_min,
        condition,
        activation,
    }
}

type ResultState = (
    Vec<f64>,
    String,
    (bool, bool, bool),
    usize,
    (f64, f64, Option<f64>, Option<f64>),
    String,
    Vec<f64>,
    Option<TraceState>,
);

fn result_state(r: &IkResult, trace: Option<&Trace>) -> ResultState {
    (
        r.q.clone(),
        r.status.name().to_string(),
        (r.converged, r.within_limits, r.q0_within_limits),
        r.iterations,
        (
            r.position_error,
            r.orientation_error,
            r.distance,
            r.start_distance,
        ),
        r.method.to_string(),
        r.params.iter().map(|(_, v)| v).collect(),
        trace.or(r.trace.as_ref()).map(trace_state),
    )
}

fn result_from(state: ResultState) -> PyResult<IkResult> {
    let (q, status, flags, iterations, errors, method, values, trace) = state;
    let status = STATUSES
        .into_iter()
        .find(|s| s.name() == status)
        .ok_or_else(|| PyValueError::new_err(format!("unknown status {status:?}")))?;
    let info = registry::info(&method).py()?;
    let overrides: Vec<(String, ParamValue)> = info
        .params
        .iter()
        .zip(values)
        .map(|(spec, v)| (spec.name.to_string(), ParamValue::Number(v)))
        .collect();
    let params = Params::with_overrides(info, &overrides).py()?;
    Ok(IkResult {
        q,
        status,
        converged: flags.0,
        within_limits: flags.1,
        q0_within_limits: flags.2,
        iterations,
        position_error: errors.0,
        orientation_error: errors.1,
        method: info.id,
        params,
        trace: trace.map(trace_from),
        distance: errors.2,
        start_distance: errors.3,
    })
}

type SolutionState = (
    Vec<f64>,
    bool,
    f64,
    Option<f64>,
    (i8, i8, i8),
    bool,
    Option<f64>,
);

fn solution_state(s: &Solution, distance: Option<f64>) -> SolutionState {
    let b = s.branch;
    (
        s.q.clone(),
        s.within_limits,
        s.cost,
        s.swivel,
        (b.elbow, b.shoulder, b.wrist),
        s.exact,
        distance,
    )
}

type TrajectoryState = (
    Vec<Vec<f64>>,
    Vec<bool>,
    [Vec<f64>; 4],
    Vec<usize>,
    Vec<usize>,
    Vec<(String, f64)>,
    f64,
    usize,
);

fn trajectory_state(t: &TrajectoryResult, dof: usize) -> TrajectoryState {
    let reasons = t
        .switch_reasons
        .iter()
        .map(|r| match r {
            SwitchReason::NoContinuousPath { fraction } => (r.name().to_string(), *fraction),
            other => (other.name().to_string(), f64::NAN),
        })
        .collect();
    (
        t.q.clone(),
        t.converged.clone(),
        [
            t.position_errors.clone(),
            t.orientation_errors.clone(),
            t.jumps.clone(),
            t.distances.clone(),
        ],
        t.iterations.clone(),
        t.switches.clone(),
        reasons,
        t.max_jump,
        dof,
    )
}

fn trajectory_from(state: TrajectoryState) -> PyResult<PyTrajectoryResult> {
    let (
        q,
        converged,
        [position_errors, orientation_errors, jumps, distances],
        iterations,
        switches,
        reasons,
        max_jump,
        dof,
    ) = state;
    let switch_reasons = reasons
        .into_iter()
        .map(|(name, fraction)| match name.as_str() {
            "no_continuous_path" => Ok(SwitchReason::NoContinuousPath { fraction }),
            "avoidable" => Ok(SwitchReason::Avoidable),
            "unchecked" => Ok(SwitchReason::Unchecked),
            other => Err(PyValueError::new_err(format!(
                "unknown switch reason {other:?}"
            ))),
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyTrajectoryResult {
        inner: TrajectoryResult {
            q,
            converged,
            position_errors,
            orientation_errors,
            jumps,
            iterations,
            distances,
            switches,
            switch_reasons,
            max_jump,
        },
        dof,
    })
}

/// Rebuilds a pickled result from its class name and state.
#[pyfunction]
#[pyo3(name = "_restore")]
fn restore(py: Python<'_>, kind: &str, state: Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let object = match kind {
        "IkResult" => {
            Bound::new(py, PyIkResult::new(py, result_from(state.extract()?)?)?)?.into_any()
        }
        "Trace" => Bound::new(py, PyTrace::new(trace_from(state.extract()?)))?.into_any(),
        "BatchResult" => {
            let (states, dof): (Vec<ResultState>, usize) = state.extract()?;
            let results = states
                .into_iter()
                .map(result_from)
                .collect::<PyResult<_>>()?;
            Bound::new(py, PyBatchResult::new(results, dof, None))?.into_any()
        }
        "TrajectoryResult" => Bound::new(py, trajectory_from(state.extract()?)?)?.into_any(),
        "AnalyticSolution" => {
            let (q, within_limits, cost, swivel, (elbow, shoulder, wrist), exact, distance): SolutionState =
                state.extract()?;
            let inner = Solution {
                q,
                within_limits,
                cost,
                swivel,
                branch: Branch {
                    elbow,
                    shoulder,
                    wrist,
                },
                exact,
            };
            Bound::new(
                py,
                PySolution {
                    inner,
                    distance: distance.map(OnRead::known),
                },
            )?
            .into_any()
        }
        "Robot" => Bound::new(py, Robot::new(model_from(&state.extract()?)?))?.into_any(),
        other => return Err(PyValueError::new_err(format!("cannot restore a {other:?}"))),
    };
    Ok(object.unbind())
}

/// `(smoothik._core._restore, (kind, state))`.
pub(crate) fn reduce<'py>(
    py: Python<'py>,
    kind: &str,
    state: impl IntoPyObject<'py>,
) -> PyResult<Bound<'py, PyTuple>> {
    let restore = py.import("smoothik._core")?.getattr("_restore")?;
    let state = state.into_bound_py_any(py)?;
    PyTuple::new(
        py,
        [
            restore,
            PyTuple::new(py, [kind.into_bound_py_any(py)?, state])?.into_any(),
        ],
    )
}

#[pymethods]
impl PyIkResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py,
            "IkResult",
            result_state(&self.resolved(), self.core_trace()),
        )
    }
}

#[pymethods]
impl PyTrace {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(py, "Trace", trace_state(&self.inner))
    }
}

#[pymethods]
impl PyBatchResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let states: Vec<ResultState> = self
            .resolved()
            .iter()
            .map(|r| result_state(r, None))
            .collect();
        reduce(py, "BatchResult", (states, self.dof))
    }
}

#[pymethods]
impl PyTrajectoryResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py,
            "TrajectoryResult",
            trajectory_state(&self.inner, self.dof),
        )
    }
}

#[pymethods]
impl PySolution {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py,
            "AnalyticSolution",
            solution_state(&self.inner, self.distance_value()),
        )
    }
}

/// Adds `_restore` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(restore, m)?)
}
