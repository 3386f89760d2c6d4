//! `Robot.ik_batch` and `Robot.ik_trajectory`: many goals at once (in
//! parallel, GIL released) and a path of poses solved in sequence.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use smoothik::solve::batch::{solve_batch_on, Seeds};
use smoothik::solve::trajectory::{solve_trajectory, SwitchReason, TrajectoryResult};
use smoothik::solve::{CollisionCheck, IkResult};
use smoothik::Transform;
use std::sync::OnceLock;

use crate::collision::PyScene;
use crate::convert::{self, ArrayLike};
use crate::interrupt;
use crate::robot::Robot;
use crate::robot_collision::bases_of;
use crate::solve::{ik_options, measure, Deferred, PyIkResult};

/// The answers of a batch, as arrays: q (N, n), converged, within_limits,
/// position_error (m), orientation_error (rad), iterations, each (N,), and
/// status (list of N names).
#[pyclass(frozen, module = "smoothik._core", name = "BatchResult")]
pub struct PyBatchResult {
    pub(crate) results: Vec<IkResult>,
    pub(crate) dof: usize,
    /// The distances the batch's deferred check left to measure on read.
    deferred: Option<BatchDeferred>,
}

/// What measures a batch's distances on first read
/// ([`CollisionCheck::deferred`]): the check, the per-row bases (empty:
/// the check's own) and the starts (one, or one per row, flat).
pub(crate) struct BatchDeferred {
    check: CollisionCheck,
    bases: Vec<Transform>,
    q0s: Vec<f64>,
    distance: OnceLock<Vec<f64>>,
}

impl BatchDeferred {
    /// Row `i`'s check (at its base) and start.
    fn row(&self, i: usize, dof: usize) -> (CollisionCheck, &[f64]) {
        let check = match self.bases.get(i) {
            Some(b) => self.check.with_base(*b),
            None => self.check.clone(),
        };
        let q0 = if self.q0s.len() == dof {
            &self.q0s[..]
        } else {
            &self.q0s[i * dof..(i + 1) * dof]
        };
        (check, q0)
    }
}

impl PyBatchResult {
    /// The results of a batch solved with `check` (distances measured on
    /// read when it deferred them), rows with `bases` and starts `q0s`.
    pub(crate) fn new(
        results: Vec<IkResult>,
        dof: usize,
        deferred: Option<(CollisionCheck, Vec<Transform>, Vec<f64>)>,
    ) -> PyBatchResult {
        let deferred = deferred
            .filter(|(c, _, _)| c.is_deferred())
            .map(|(check, bases, q0s)| BatchDeferred {
                check,
                bases,
                q0s,
                distance: OnceLock::new(),
            });
        PyBatchResult {
            results,
            dof,
            deferred,
        }
    }

    /// Each row's distance at its answer: the solve's, else measured.
    fn distances(&self) -> Option<Vec<f64>> {
        let Some(d) = self.deferred.as_ref() else {
            return self.results.iter().map(|r| r.distance).collect();
        };
        let all = d.distance.get_or_init(|| {
            let rows = self.results.iter().enumerate();
            rows.map(|(i, r)| {
                r.distance
                    .unwrap_or_else(|| measure(&d.row(i, self.dof).0, &r.q))
            })
            .collect()
        });
        Some(all.clone())
    }

    /// The core results with every distance measured (for pickling).
    pub(crate) fn resolved(&self) -> Vec<IkResult> {
        let Some(d) = self.deferred.as_ref() else {
            return self.results.clone();
        };
        let distances = self.distances().unwrap_or_default();
        let rows = self.results.iter().zip(distances).enumerate();
        rows.map(|(i, (r, distance))| {
            let (check, q0) = d.row(i, self.dof);
            let mut r = r.clone();
            r.distance = Some(distance);
            r.start_distance = r.start_distance.or_else(|| Some(measure(&check, q0)));
            r
        })
        .collect()
    }

    /// Row `k` as an `IkResult` object (its distances measured on read).
    fn row_result(&self, py: Python<'_>, k: usize) -> PyResult<PyIkResult> {
        let deferred = self.deferred.as_ref().and_then(|d| {
            let (check, q0) = d.row(k, self.dof);
            Deferred::of(Some(&check), q0)
        });
        PyIkResult::with_deferred(py, self.results[k].clone(), deferred)
    }
}

#[pymethods]
impl PyBatchResult {
    /// Configurations, shape (N, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::array2(py, self.results.len(), self.dof, |r, c| {
            self.results[r].q[c]
        })
    }
    /// Whether FK of each answer meets the tolerances, shape (N,).
    #[getter]
    fn converged<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        convert::flags(py, self.results.iter().map(|r| r.converged))
    }
    /// Whether each answer lies within the joint limits, shape (N,).
    #[getter]
    fn within_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        convert::flags(py, self.results.iter().map(|r| r.within_limits))
    }
    /// Position error of each answer by FK (m), shape (N,).
    #[getter]
    fn position_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.results.iter().map(|r| r.position_error))
    }
    /// Orientation error of each answer by FK (rad), shape (N,).
    #[getter]
    fn orientation_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.results.iter().map(|r| r.orientation_error))
    }
    /// Iterations of each solve, shape (N,).
    #[getter]
    fn iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        PyArray1::from_iter(py, self.results.iter().map(|r| r.iterations as u64))
    }
    /// With collision checks: each answer's least signed distance less the
    /// margin [m] (>= 0 free), shape (N,); None without checks.
    #[getter]
    fn distance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.distances()
            .filter(|_| !self.results.is_empty())
            .map(|d| PyArray1::from_vec(py, d))
    }
    /// Status name of each solve.
    #[getter]
    fn status(&self) -> Vec<&'static str> {
        self.results.iter().map(|r| r.status.name()).collect()
    }
    fn __len__(&self) -> usize {
        self.results.len()
    }
    /// The answer for goal i as an IkResult (negative i counts from the end).
    fn __getitem__(&self, py: Python<'_>, i: isize) -> PyResult<PyIkResult> {
        let n = self.results.len();
        let k = if i < 0 {
            i.checked_add_unsigned(n)
        } else {
            Some(i)
        };
        match k.and_then(|k| usize::try_from(k).ok()).filter(|&k| k < n) {
            Some(k) => self.row_result(py, k),
            None => Err(PyIndexError::new_err(format!(
                "batch index {i} out of range for {n} results"
            ))),
        }
    }
}

/// A joint path through a sequence of poses: q (K, n), per-waypoint
/// converged, position_errors (m), orientation_errors (rad), jumps (largest
/// joint change from the previous waypoint), iterations, switches (the
/// waypoints reached only by leaving the continuous branch: a jump above
/// max_jump that no continuous solution was found to avoid, or on the WAM a
/// jump above half of it that the analytic check proves to change band; a
/// large jump tracked continuously through sub-goals or the WAM's analytic
/// continuation is not one), switch_reasons and switches_proven
/// (per switch: why, and whether the WAM's analytic check proved it
/// unavoidable), and the bound max_jump.
#[pyclass(frozen, module = "smoothik._core", name = "TrajectoryResult")]
pub struct PyTrajectoryResult {
    pub(crate) inner: TrajectoryResult,
    pub(crate) dof: usize,
}

#[pymethods]
impl PyTrajectoryResult {
    /// Configurations, shape (K, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::nested_rows(py, &self.inner.q, self.dof)
    }
    /// Whether each waypoint was reached within tolerance and limits, shape (K,).
    #[getter]
    fn converged<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.inner.converged)
    }
    /// Position error per waypoint by FK (m), shape (K,).
    #[getter]
    fn position_errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.position_errors)
    }
    /// Orientation error per waypoint by FK (rad), shape (K,).
    #[getter]
    fn orientation_errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.orientation_errors)
    }
    /// Largest joint change from the previous waypoint (from q0 for the first), shape (K,).
    #[getter]
    fn jumps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.jumps)
    }
    /// With collision checks: each waypoint's least signed distance less
    /// the margin [m] (< 0: in collision, not converged), shape (K,); NaN
    /// entries without checks.
    #[getter]
    fn distances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.distances)
    }
    /// Iterations per waypoint, shape (K,).
    #[getter]
    fn iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        PyArray1::from_iter(py, self.inner.iterations.iter().map(|&i| i as u64))
    }
    /// Waypoints reached only by an assembly-mode switch (a discontinuous jump above max_jump).
    #[getter]
    fn switches(&self) -> Vec<usize> {
        self.inner.switches.clone()
    }
    /// Per switch, why it is listed: "no_continuous_path" (the WAM's analytic
    /// check found none within limits from the previous configuration),
    /// "avoidable" (the check found one, which the method does not follow) or
    /// "unchecked" (not a WAM or not a pose goal).
    #[getter]
    fn switch_reasons(&self) -> Vec<&'static str> {
        self.inner.switch_reasons.iter().map(|r| r.name()).collect()
    }
    /// Per switch: whether the analytic check proved it unavoidable.
    #[getter]
    fn switches_proven(&self) -> Vec<bool> {
        self.inner
            .switch_reasons
            .iter()
            .map(|r| matches!(r, SwitchReason::NoContinuousPath { .. }))
            .collect()
    }
    /// The jump bound used (rad or m).
    #[getter]
    fn max_jump(&self) -> f64 {
        self.inner.max_jump
    }
}

#[pymethods]
impl Robot {
    /// Solves N goals, in parallel on `threads` threads (None: one per core)
    /// with the GIL released; answer i equals robot.ik(goals[i], q0=seed_i, ...).
    ///
    /// goals: (N, 4, 4) poses (a single (4, 4) pose is a batch of one) or
    /// (N, m) coordinates (N = 0: an empty result, q of shape (0, n)); q0:
    /// one start (n,) or one per goal (N, n) (default: the middle of the
    /// ranges). method: default "auto". tol (m, default 1e-5) and
    /// tol_orientation (rad, default 1e-4): the tolerances FK must confirm,
    /// exactly as passed, as in Robot.ik. threads: 1 to 1024, above the core
    /// count the core count (the answers do not depend on it); the pools are
    /// kept between calls. Ctrl-C stops the batch (KeyboardInterrupt).
    /// scene, self_collision, margin: as Robot.ik, for every row. bases:
    /// optional (N, 4, 4) world poses of the robot's root, one per goal
    /// (pose and position goals): goal i and the scene are in the world
    /// frame, the robot standing at bases[i] (the answers are those of the
    /// robot with that base). Other arguments as Robot.ik.
    #[pyo3(signature = (goals, q0=None, method="auto", threads=None, task=None, tol=1e-5, tol_orientation=1e-4, max_iter=1000, stall_window=200, params=None, position_weight=1.0, orientation_weight=1.0, scene=None, self_collision=None, margin=0.0, bases=None))]
    #[allow(clippy::too_many_arguments)]
    fn ik_batch(
        &self,
        py: Python<'_>,
        goals: ArrayLike<'_>,
        q0: Option<ArrayLike<'_>>,
        method: &str,
        #[pyo3(from_py_with = convert::threads)] threads: Option<usize>,
        task: Option<&str>,
        tol: f64,
        tol_orientation: f64,
        #[pyo3(from_py_with = convert::max_iter)] max_iter: usize,
        #[pyo3(from_py_with = convert::stall_window)] stall_window: usize,
        params: Option<Bound<'_, PyDict>>,
        position_weight: f64,
        orientation_weight: f64,
        scene: Option<PyRef<'_, PyScene>>,
        self_collision: Option<bool>,
        margin: f64,
        bases: Option<ArrayLike<'_>>,
    ) -> PyResult<PyBatchResult> {
        // A single (4, 4) pose is a batch of one (no task has 4 coordinates).
        let goals = match goals.shape() {
            [4, 4] => vec![convert::goal(&self.model, &goals, task)?],
            _ => convert::goals(py, &self.model, &goals, task, "goals")?,
        };
        let n = self.model.dof();
        let (seeds, each) = match q0 {
            Some(a) if a.ndim() != 1 => (convert::config_rows("q0", &a, n, goals.len())?, true),
            one => (self.start(one)?, false),
        };
        let mut options = ik_options(
            method,
            tol,
            tol_orientation,
            max_iter,
            stall_window,
            false,
            params,
            position_weight,
            orientation_weight,
        )?;
        // Distances deferred: measured on first read of batch.distance.
        let check = self.solve_check(scene.as_deref(), self_collision, margin)?;
        options.collision = check.map(|c| c.deferred());
        let bases = bases_of(bases)?;
        let deferred = options
            .collision
            .clone()
            .map(|c| (c, bases.clone(), seeds.clone()));
        let model = self.model.clone();
        let method = method.to_string();
        let single = goals.len() == 1;
        let work = move |cancel| {
            options.cancel = cancel;
            let seeds = if each {
                Seeds::Each(&seeds)
            } else {
                Seeds::One(&seeds)
            };
            solve_batch_on(&model, &goals, seeds, &bases, &method, &options, threads)
        };
        // One goal runs on the calling thread (the core does not hand it to
        // a pool): no helper thread to start either.
        let results = if single {
            interrupt::inline(py, work)?
        } else {
            interrupt::watched(py, work)?
        };
        Ok(PyBatchResult::new(results, n, deferred))
    }

    /// Solves a sequence of poses, each waypoint seeded by the previous
    /// solution (q0 for the first; default the middle of the ranges; after a
    /// waypoint not reached, by the last reached one, solved once). With
    /// method "auto", a jump above max_jump (rad, default 0.5) is retried by
    /// tracking sub-goals, on the WAM by the analytic continuation, then for
    /// the solution closest to the previous one; jumps that remain are listed
    /// in `switches`, with, on the WAM, smaller band changes the analytic
    /// check proves. poses: (K, 4, 4) or (K, m) coordinates. method: default
    /// "auto". tol (m, default 1e-5) and tol_orientation (rad, default 1e-4):
    /// each waypoint is reached when FK meets both, exactly as passed, as in
    /// Robot.ik. Continuous joints come back within half a turn of the
    /// previous waypoint (of q0 for the first). scene, self_collision,
    /// margin: as Robot.ik, for every waypoint (a waypoint reached only in
    /// collision is not converged).
    #[pyo3(signature = (poses, q0=None, method="auto", max_jump=None, task=None, tol=1e-5, tol_orientation=1e-4, max_iter=1000, stall_window=200, params=None, position_weight=1.0, orientation_weight=1.0, scene=None, self_collision=None, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn ik_trajectory(
        &self,
        py: Python<'_>,
        poses: ArrayLike<'_>,
        q0: Option<ArrayLike<'_>>,
        method: &str,
        max_jump: Option<f64>,
        task: Option<&str>,
        tol: f64,
        tol_orientation: f64,
        #[pyo3(from_py_with = convert::max_iter)] max_iter: usize,
        #[pyo3(from_py_with = convert::stall_window)] stall_window: usize,
        params: Option<Bound<'_, PyDict>>,
        position_weight: f64,
        orientation_weight: f64,
        scene: Option<PyRef<'_, PyScene>>,
        self_collision: Option<bool>,
        margin: f64,
    ) -> PyResult<PyTrajectoryResult> {
        let poses = convert::goals(py, &self.model, &poses, task, "goals")?;
        let q0 = self.start(q0)?;
        let mut options = ik_options(
            method,
            tol,
            tol_orientation,
            max_iter,
            stall_window,
            false,
            params,
            position_weight,
            orientation_weight,
        )?;
        options.collision = self.solve_check(scene.as_deref(), self_collision, margin)?;
        let model = self.model.clone();
        let method = method.to_string();
        let inner = interrupt::inline(py, move |cancel| {
            options.cancel = cancel;
            solve_trajectory(&model, &poses, &q0, &method, &options, max_jump)
        })?;
        Ok(PyTrajectoryResult {
            inner,
            dof: self.model.dof(),
        })
    }
}

/// Adds the batch and trajectory result classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBatchResult>()?;
    m.add_class::<PyTrajectoryResult>()?;
    Ok(())
}
