//! `Robot.ik` and `smoothik.methods()`: the control-based solvers of thesis
//! section 5 (and every registered method) from Python.

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeWarning, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyComplex, PyDict, PyString};
use smoothik::kinematics::TaskWeights;
use smoothik::methods::{MethodInfo, ParamValue};
use smoothik::solve::{self, registry, CollisionCheck, CollisionScratch, IkResult, Options, Trace};
use std::cell::RefCell;
use std::sync::OnceLock;

use crate::collision::PyScene;
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::interrupt;
use crate::robot::Robot;
pub use crate::trace::PyTrace;

/// The result of one IK solve. position_error (m) and orientation_error
/// (rad) are measured by independent FK of q against the goal; converged
/// means they meet the tolerances.
#[pyclass(frozen, module = "smoothik._core", name = "IkResult")]
pub struct PyIkResult {
    /// The core result, its trace moved into `trace`.
    pub(crate) inner: IkResult,
    /// The trace, one Python object for every access (`r.trace is r.trace`).
    pub(crate) trace: Option<Py<PyTrace>>,
    /// The distances a deferred check left to measure on first read (boxed:
    /// the result is moved a few times on its way into its Python object,
    /// and most results have none).
    pub(crate) deferred: Option<Box<Deferred>>,
}

/// What measures a result's distances on first read, when its solve's
/// check deferred them ([`CollisionCheck::deferred`]): the check (at the
/// row's base) and the start.
pub(crate) struct Deferred {
    check: CollisionCheck,
    q0: Vec<f64>,
    distance: OnceLock<f64>,
    start: OnceLock<f64>,
}

impl Deferred {
    /// For a result solved from `q0` with `check`; `None` unless deferred.
    pub(crate) fn of(check: Option<&CollisionCheck>, q0: &[f64]) -> Option<Box<Deferred>> {
        check.filter(|c| c.is_deferred()).map(|c| {
            Box::new(Deferred {
                check: c.clone(),
                q0: q0.to_vec(),
                distance: OnceLock::new(),
                start: OnceLock::new(),
            })
        })
    }
}

thread_local! {
    /// The collision scratch of the distances measured on read.
    static SCRATCH: RefCell<CollisionScratch> = RefCell::new(CollisionScratch::new());
}

/// `check`'s padded distance at a result's `q` (`-inf` when not finite).
pub(crate) fn measure(check: &CollisionCheck, q: &[f64]) -> f64 {
    SCRATCH.with(|s| check.result_distance(s.borrow_mut().workspace(check), q))
}

impl PyIkResult {
    /// Wraps a core result; its trace (when recorded) becomes one `Trace`
    /// object, moved, not copied.
    pub fn new(py: Python<'_>, mut inner: IkResult) -> PyResult<PyIkResult> {
        let trace = match inner.trace.take() {
            Some(t) => Some(Py::new(py, PyTrace::new(t))?),
            None => None,
        };
        Ok(PyIkResult {
            inner,
            trace,
            deferred: None,
        })
    }

    /// [`PyIkResult::new`] with the distances `deferred` left to measure.
    pub fn with_deferred(
        py: Python<'_>,
        inner: IkResult,
        deferred: Option<Box<Deferred>>,
    ) -> PyResult<PyIkResult> {
        let mut out = PyIkResult::new(py, inner)?;
        out.deferred = deferred;
        Ok(out)
    }

    /// The distance at `q`: the solve's, else measured once on first read.
    pub(crate) fn distance_value(&self) -> Option<f64> {
        let d = self.deferred.as_ref();
        self.inner
            .distance
            .or_else(|| d.map(|d| *d.distance.get_or_init(|| measure(&d.check, &self.inner.q))))
    }

    /// The distance at `q0`, as [`PyIkResult::distance_value`].
    pub(crate) fn start_distance_value(&self) -> Option<f64> {
        let d = self.deferred.as_ref();
        self.inner
            .start_distance
            .or_else(|| d.map(|d| *d.start.get_or_init(|| measure(&d.check, &d.q0))))
    }

    /// The core result with every distance measured (for pickling).
    pub(crate) fn resolved(&self) -> IkResult {
        let mut r = self.inner.clone();
        r.distance = self.distance_value();
        r.start_distance = self.start_distance_value();
        r
    }

    /// The recorded trace, if any.
    pub(crate) fn core_trace(&self) -> Option<&Trace> {
        self.trace.as_ref().map(|t| &t.get().inner)
    }
}

#[pymethods]
impl PyIkResult {
    /// The configuration found, shape (n,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.q)
    }
    /// Why the solve stopped: converged, iteration_limit, stalled, non_finite, unreachable, budget or collision.
    #[getter]
    fn status(&self) -> &'static str {
        self.inner.status.name()
    }
    /// Whether FK of q meets the tolerances.
    #[getter]
    fn converged(&self) -> bool {
        self.inner.converged
    }
    /// Whether q lies within the joint limits (slack 1e-9).
    #[getter]
    fn within_limits(&self) -> bool {
        self.inner.within_limits
    }
    /// Whether the start q0 lay within the joint limits.
    #[getter]
    fn q0_within_limits(&self) -> bool {
        self.inner.q0_within_limits
    }
    /// Iterations taken.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }
    /// Position error of q by FK [m].
    #[getter]
    fn position_error(&self) -> f64 {
        self.inner.position_error
    }
    /// Orientation error of q by FK [rad] (0 for position-only tasks).
    #[getter]
    fn orientation_error(&self) -> f64 {
        self.inner.orientation_error
    }
    /// The method id used.
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method
    }
    /// Every parameter of the method with the value used (choices by name).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let p = &self.inner.params;
        for (name, value) in p.iter() {
            match p.choice(name) {
                Some(c) => d.set_item(name, c)?,
                None => d.set_item(name, value)?,
            }
        }
        Ok(d)
    }
    /// With collision checks: the least signed distance at q over every
    /// checked pair less the margin [m] (>= 0 collision-free, < 0 in
    /// collision, inf when no pair is checked); None without checks.
    #[getter]
    fn distance(&self) -> Option<f64> {
        self.distance_value()
    }
    /// The same at the start q0 (< 0: the start collides; the solver still
    /// searches); None without checks.
    #[getter]
    fn start_distance(&self) -> Option<f64> {
        self.start_distance_value()
    }
    /// The per-iteration trace, or None when not requested.
    #[getter]
    fn trace(&self, py: Python<'_>) -> Option<Py<PyTrace>> {
        self.trace.as_ref().map(|t| t.clone_ref(py))
    }
    fn __repr__(&self) -> String {
        let distance = self
            .inner
            .distance
            .map_or(String::new(), |d| format!(", distance={d:.3e}"));
        format!(
            "IkResult(method={:?}, status={:?}, converged={}, within_limits={}, iterations={}, position_error={:.3e}, orientation_error={:.3e}{distance})",
            self.inner.method, self.inner.status.name(), self.inner.converged, self.inner.within_limits,
            self.inner.iterations, self.inner.position_error, self.inner.orientation_error
        )
    }
}

/// Reads `params={"name": value}` for `method`: a real number (int or
/// float; integers only for a count or seed, checked by the core), or the
/// option name (a string) of a choice parameter.
///
/// Errors: `TypeError` naming the type for a value that is neither (a
/// string for a number, a number for a choice, a bool, a complex);
/// `UnknownMethodError` / `UnknownParameterError` from the core.
fn read_params(
    method: &str,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(String, ParamValue)>> {
    let Some(params) = params else {
        return Ok(Vec::new());
    };
    read_params_of(registry::info(method).py()?, params)
}

/// [`read_params`] for the parameters `info` lists (a method's, or a
/// controller operator's).
pub(crate) fn read_params_of(
    info: &MethodInfo,
    params: &Bound<'_, PyDict>,
) -> PyResult<Vec<(String, ParamValue)>> {
    let mut out = Vec::with_capacity(params.len());
    for (k, v) in params.iter() {
        let name: String = k.extract()?;
        let Some(spec) = info.params.iter().find(|s| s.name == name) else {
            // The core names the method's parameters.
            out.push((name, ParamValue::Number(0.0)));
            continue;
        };
        let type_name = v.get_type().name()?.to_string();
        let value = if spec.is_choice() {
            if !v.is_instance_of::<PyString>() {
                let options: Vec<String> = spec.choices.iter().map(|c| format!("{c:?}")).collect();
                return Err(PyTypeError::new_err(format!(
                    "params[{name:?}] is a choice: give one of {} as a string, got {type_name} {}",
                    options.join(", "),
                    v.repr()?
                )));
            }
            ParamValue::Choice(v.extract()?)
        } else if !v.is_instance_of::<PyBool>()
            && !v.is_instance_of::<PyComplex>()
            && !v.is_instance_of::<PyString>()
            && v.extract::<f64>().is_ok()
        {
            ParamValue::Number(v.extract()?)
        } else {
            return Err(PyTypeError::new_err(format!(
                "params[{name:?}] must be a real number, got {type_name} {}",
                v.repr()?
            )));
        };
        out.push((name, value));
    }
    Ok(out)
}

/// `trace=True` with a method that records no trace (`auto`, the analytic
/// ones) warns (`RuntimeWarning`) that `result.trace` will be None.
fn warn_if_no_trace(py: Python<'_>, method: &str, trace: bool) -> PyResult<()> {
    let info = registry::info(method).py()?;
    if trace && !info.iterative {
        let message = format!(
            "method {:?} records no trace (only the iterative methods do): result.trace is None",
            info.id
        );
        let message = std::ffi::CString::new(message).expect("no NUL in a method id");
        let category = py.get_type::<PyRuntimeWarning>();
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(())
}

/// Core options from the arguments `ik`, `ik_batch` and `ik_trajectory`
/// share (tolerances, iteration limit, stall window, trace, method parameters, task
/// weights); errors for bad parameter values surface when the solve checks them.
#[allow(clippy::too_many_arguments)]
pub fn ik_options(
    method: &str,
    tol: f64,
    tol_orientation: f64,
    max_iter: usize,
    stall_window: usize,
    trace: bool,
    params: Option<Bound<'_, PyDict>>,
    position_weight: f64,
    orientation_weight: f64,
) -> PyResult<Options> {
    Ok(Options {
        tol_position: tol,
        tol_orientation,
        max_iter,
        stall_window,
        trace,
        weights: TaskWeights {
            position: position_weight,
            orientation: orientation_weight,
        },
        params: read_params(method, params.as_ref())?,
        ..Options::default()
    })
}

impl Robot {
    /// The start configuration: q0, or the middle of the joint ranges.
    pub fn start(&self, q0: Option<ArrayLike<'_>>) -> PyResult<Vec<f64>> {
        match q0 {
            Some(q) => convert::config("q0", &q, self.model.dof()),
            None => Ok(self.model.middle()),
        }
    }
}

#[pymethods]
impl Robot {
    /// Solves the IK of one goal with a method of `smoothik.methods()`.
    ///
    /// goal: a (4, 4) pose, or coordinates of the task `task` ("pose",
    /// "position", "planar_position", "planar_pose"; inferred from the goal's
    /// shape when None). A pose on a chain with fewer than 6 joints is solved
    /// in the weighted least-squares sense: converged where FK meets the
    /// tolerances, else the best state found with converged False.
    /// method: default "auto" (restarts, limits at every step); the thesis's
    /// methods by name ("smooth", "pinv", ...). q0: the start (default: the
    /// middle of the joint ranges). tol (m, default 1e-5) and tol_orientation
    /// (rad, default 1e-4): converged means FK of q meets both, exactly the
    /// values passed, for every method (auto included; the thesis's
    /// experiments use 1e-4 and 1e-3). max_iter: iteration limit of the
    /// iterative methods. stall_window: stop as stalled after this many
    /// iterations without progress (0: never; the thesis's experiments stop
    /// only on tolerance or max_iter). trace: record every iteration (the
    /// iterative methods, with max_iter <= 100000; auto and the analytic
    /// methods record none and warn). params: method parameters by name, e.g.
    /// {"gamma_max": 0.5}. position_weight / orientation_weight scale the task
    /// rows. Continuous (unbounded revolute) joints come back within half a
    /// turn of q0, in (q0 - pi, q0 + pi]. scene (a Scene, world frame),
    /// self_collision (None: on whenever robot.collision is set, as on
    /// every built-in; False checks the scene alone) and margin
    /// (clearance [m]): converged then also means collision-free by the
    /// proxies (every checked pair at least margin apart); res.distance is
    /// the least signed distance less the margin at q, res.start_distance
    /// the same at q0, and a goal met only in collision ends with status
    /// "collision" (q: the best colliding candidate). "auto" avoids
    /// collisions while it searches (closed-form branches filtered, a
    /// velocity damper in its local step); the other methods are judged when
    /// they stop (docs/collision.md, "Collision-free IK"). The GIL is released while solving
    /// (except for auto's closed-form answer on a 6R family arm, which takes
    /// microseconds).
    #[pyo3(signature = (goal, method="auto", q0=None, task=None, tol=1e-5, tol_orientation=1e-4, max_iter=1000, stall_window=200, trace=false, params=None, position_weight=1.0, orientation_weight=1.0, scene=None, self_collision=None, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn ik(
        &self,
        py: Python<'_>,
        goal: ArrayLike<'_>,
        method: &str,
        q0: Option<ArrayLike<'_>>,
        task: Option<&str>,
        tol: f64,
        tol_orientation: f64,
        #[pyo3(from_py_with = convert::max_iter)] max_iter: usize,
        #[pyo3(from_py_with = convert::stall_window)] stall_window: usize,
        trace: bool,
        params: Option<Bound<'_, PyDict>>,
        position_weight: f64,
        orientation_weight: f64,
        scene: Option<PyRef<'_, PyScene>>,
        self_collision: Option<bool>,
        margin: f64,
    ) -> PyResult<PyIkResult> {
        let goal = convert::goal(&self.model, &goal, task)?;
        let q0 = self.start(q0)?;
        warn_if_no_trace(py, method, trace)?;
        let collision = self.solve_check(scene.as_deref(), self_collision, margin)?;
        let mut options = ik_options(
            method,
            tol,
            tol_orientation,
            max_iter,
            stall_window,
            trace,
            params,
            position_weight,
            orientation_weight,
        )?;
        // Distances deferred: measured on first read of res.distance.
        options.collision = collision.map(|c| c.deferred());
        let deferred = Deferred::of(options.collision.as_ref(), &q0);
        // auto's closed-form answer (6R families; 7R families from a far
        // start, whose closed form the full solve reuses when it gives no
        // answer) takes microseconds: given holding the GIL, whose release and retake would cost a good part
        // of it; the numeric search runs with the GIL released.
        if method == "auto" {
            if let Some(inner) =
                solve::auto::closed_form_only(&self.model, &goal, &q0, &options).py()?
            {
                return PyIkResult::with_deferred(py, inner, deferred);
            }
        }
        let model = self.model.clone();
        let method = method.to_string();
        interrupt::inline(py, move |cancel| {
            options.cancel = cancel;
            solve::solve(&model, &goal, &method, &q0, &options)
        })
        .and_then(|inner| PyIkResult::with_deferred(py, inner, deferred))
    }
}

/// Every registered method: a list of dicts with id, description,
/// handles_limits, iterative, section and params (name -> default, with
/// choices by name).
#[pyfunction]
pub fn method_list(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    registry::all()
        .map(|info| {
            let d = PyDict::new(py);
            d.set_item("id", info.id)?;
            d.set_item("description", info.description)?;
            d.set_item("handles_limits", info.handles_limits)?;
            d.set_item("iterative", info.iterative)?;
            d.set_item("section", info.section)?;
            let p = PyDict::new(py);
            for spec in info.params {
                match spec.choices.get(spec.default as usize) {
                    Some(c) if !spec.choices.is_empty() => p.set_item(spec.name, *c)?,
                    _ => p.set_item(spec.name, spec.default)?,
                }
            }
            d.set_item("params", p)?;
            Ok(d)
        })
        .collect()
}

/// Adds the solver classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIkResult>()?;
    m.add_class::<PyTrace>()?;
    m.add_function(wrap_pyfunction!(method_list, m)?)?;
    Ok(())
}
