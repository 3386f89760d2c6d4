//! `IkResult.trace` from Python: the per-iteration record of a solve
//! ([`smoothik::solve::Trace`]), its arrays converted on first access.

use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use smoothik::solve::Trace;

use crate::convert;

/// Per-iteration record of a solve. State arrays (q, error) have
/// iterations + 1 rows (the start, then after each step); step arrays
/// (step, sigma_min, condition, activation) have iterations rows. Each
/// array is converted on its first access and the same read-only array is
/// returned after (a record of the solve, not a buffer to edit).
#[pyclass(frozen, module = "smoothik._core", name = "Trace")]
pub struct PyTrace {
    pub(crate) inner: Trace,
    /// The converted arrays, in the order of [`TraceArray`].
    arrays: [PyOnceLock<Py<PyAny>>; 6],
}

/// The arrays of a trace, as indices into [`PyTrace::arrays`].
#[derive(Clone, Copy)]
enum TraceArray {
    Q,
    Error,
    Step,
    SigmaMin,
    Condition,
    Activation,
}

impl PyTrace {
    /// Wraps a core trace; nothing is converted yet.
    pub fn new(inner: Trace) -> PyTrace {
        PyTrace {
            inner,
            arrays: std::array::from_fn(|_| PyOnceLock::new()),
        }
    }

    /// The array `which`, converted once (read-only).
    fn array<'py>(&self, py: Python<'py>, which: TraceArray) -> PyResult<Bound<'py, PyAny>> {
        let t = &self.inner;
        let slot = &self.arrays[which as usize];
        let array = slot.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            let array = match which {
                TraceArray::Q => rows(py, &t.q, t.dof).into_any(),
                TraceArray::Error => convert::array1(py, &t.error).into_any(),
                TraceArray::Step => rows(py, &t.step, t.step_width).into_any(),
                TraceArray::SigmaMin => convert::array1(py, &t.sigma_min).into_any(),
                TraceArray::Condition => convert::array1(py, &t.condition).into_any(),
                TraceArray::Activation => rows(py, &t.activation, t.dof).into_any(),
            };
            let kwargs = PyDict::new(py);
            kwargs.set_item("write", false)?;
            array.call_method("setflags", (), Some(&kwargs))?;
            Ok(array.unbind())
        })?;
        Ok(array.bind(py).clone())
    }
}

fn rows<'py>(py: Python<'py>, data: &[f64], width: usize) -> Bound<'py, PyArray2<f64>> {
    let n = data.len().checked_div(width).unwrap_or(0);
    convert::rows_array(py, n, width, data.to_vec())
}

#[pymethods]
impl PyTrace {
    /// Configurations, shape (iterations + 1, n) [rad or m].
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::Q)
    }
    /// Norm of the weighted task error at each state, shape (iterations + 1,).
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::Error)
    }
    /// Step of each iteration, shape (iterations, w): alpha (w = 1) or the
    /// gamma_s of selectively damped methods (w = task dimension).
    #[getter]
    fn step<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::Step)
    }
    /// Smallest singular value of the task Jacobian at each step, shape (iterations,).
    #[getter]
    fn sigma_min<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::SigmaMin)
    }
    /// Condition number of the inverse operator used at each step, shape (iterations,).
    #[getter]
    fn condition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::Condition)
    }
    /// Joint-limit activations h_i at each step, shape (iterations, n).
    #[getter]
    fn activation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, TraceArray::Activation)
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }
}
