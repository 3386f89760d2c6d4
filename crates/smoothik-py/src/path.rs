//! `Robot.ik_path`: a whole path of goals solved globally (path mode).

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use smoothik::path::{solve_path_avoiding, PathCollision, PathOptions, PathResult};

use crate::collision::PyScene;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::interrupt;
use crate::robot::Robot;
use crate::solve::ik_options;

/// A joint path through a sequence of goals: q (M, n) with M >= N rows (the
/// waypoints and the midpoints inserted between them), source (M,) (k for
/// waypoint k, k + t for a point inserted between k and k + 1), rows (N,),
/// per waypoint reached / position_errors (m) / orientation_errors (rad),
/// per row the step into it (continuous, largest_step, position_deviation
/// (m), orientation_deviation (rad)), reconfigurations, unreachable,
/// path_length, complete and candidates; in a scene, per row the
/// certificate of the step into it (certified, clearance (m), distance (m),
/// certificate_samples).
#[pyclass(frozen, module = "smoothik._core", name = "PathResult")]
pub struct PyPathResult {
    inner: PathResult,
    dof: usize,
}

#[pymethods]
impl PyPathResult {
    /// Configurations, shape (M, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::nested_rows(py, &self.inner.q, self.dof)
    }
    /// Per row, its place along the input (k: waypoint k; k + t: inserted), shape (M,).
    #[getter]
    fn source<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.source)
    }
    /// Per input waypoint, its row in q.
    #[getter]
    fn rows(&self) -> Vec<usize> {
        self.inner.rows.clone()
    }
    /// Per waypoint: reached within tolerance (FK) and within limits, shape (N,).
    #[getter]
    fn reached<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.inner.reached)
    }
    /// Per waypoint: position error by FK (m), shape (N,).
    #[getter]
    fn position_errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.position_errors)
    }
    /// Per waypoint: orientation error by FK (rad), shape (N,).
    #[getter]
    fn orientation_errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.orientation_errors)
    }
    /// Per row: whether the step into it is verified continuous, shape (M,).
    #[getter]
    fn continuous<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        convert::flags(py, self.inner.steps.iter().map(|s| s.continuous))
    }
    /// Per row: whether the step into it is a self-motion holding the pose
    /// of the waypoint the row maps to (its source), shape (M,).
    #[getter]
    fn self_motion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        convert::flags(py, self.inner.steps.iter().map(|s| s.self_motion))
    }
    /// Per row: the largest joint change of the step into it, shape (M,).
    #[getter]
    fn largest_step<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.steps.iter().map(|s| s.largest_step))
    }
    /// Per row: position deviation of the step's joint midpoint from the Cartesian segment (m).
    #[getter]
    fn position_deviation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.steps.iter().map(|s| s.position_deviation))
    }
    /// Per row: orientation deviation, as position_deviation (rad).
    #[getter]
    fn orientation_deviation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.steps.iter().map(|s| s.orientation_deviation))
    }
    /// The breaks of continuity: one dict per break with row, waypoint,
    /// reason ("joint_limit", "tracking_lost", "deviation") and established
    /// ("exhaustive" over the sampled candidates, or "analytic": the band
    /// joined to the previous configuration vanishes, or with prove_minimum
    /// no within-limits path has fewer breaks).
    #[getter]
    fn reconfigurations<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .reconfigurations
            .iter()
            .map(|r| {
                let d = PyDict::new(py);
                d.set_item("row", r.row)?;
                d.set_item("waypoint", r.waypoint)?;
                d.set_item("reason", r.reason.name())?;
                d.set_item("established", r.established.name())?;
                d.set_item("self_motion", r.self_motion)?;
                Ok(d)
            })
            .collect()
    }
    /// Waypoints not reached (the path holds the best attempt and resumes after).
    #[getter]
    fn unreachable(&self) -> Vec<usize> {
        self.inner.unreachable.clone()
    }
    /// Sum of the Euclidean joint changes of the steps (rad or m).
    #[getter]
    fn path_length(&self) -> f64 {
        self.inner.path_length
    }
    /// False when a time or candidate budget ran out.
    #[getter]
    fn complete(&self) -> bool {
        self.inner.complete
    }
    /// Candidates per waypoint in the search.
    #[getter]
    fn candidates(&self) -> Vec<usize> {
        self.inner.candidates.clone()
    }
    /// With prove_minimum and an analytic family: the fewest
    /// reconfigurations any within-limits path needs, over every piece of
    /// the solution set reached (else None). Such a path may hold a pose
    /// while moving along the self-motion, which this path's steps do not,
    /// so reconfigurations can be more (the thesis's WAM trajectory: 0, 1).
    #[getter]
    fn minimum_reconfigurations(&self) -> Option<usize> {
        self.inner.minimum_reconfigurations
    }
    /// In a scene (or with self_collision): per row, whether the joint
    /// interpolation of the step into it (from the previous row; row 0 from
    /// q0, else its configuration alone) is certified collision-free, shape
    /// (M,); None without collision checking.
    #[getter]
    fn certified<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<bool>>> {
        let c = self.inner.collision.as_ref()?;
        Some(PyArray1::from_slice(py, &c.certified))
    }
    /// Per row: a lower bound on the signed distance along the step into it
    /// (m; >= margin when certified, -inf when not), shape (M,); None without
    /// collision checking.
    #[getter]
    fn clearance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let c = self.inner.collision.as_ref()?;
        Some(PyArray1::from_slice(py, &c.clearance))
    }
    /// Per row: the signed distance of its configuration (m; the nearest
    /// checked pair, inf when nothing is checked), shape (M,); None without
    /// collision checking.
    #[getter]
    fn distance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let c = self.inner.collision.as_ref()?;
        Some(PyArray1::from_slice(py, &c.distance))
    }
    /// Per row: collision queries of the step's certificate, shape (M,);
    /// None without collision checking.
    #[getter]
    fn certificate_samples<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<u64>>> {
        let c = self.inner.collision.as_ref()?;
        Some(PyArray1::from_iter(py, c.samples.iter().map(|&n| n as u64)))
    }
    fn __len__(&self) -> usize {
        self.inner.q.len()
    }
}

#[pymethods]
impl Robot {
    /// Solves a whole path of goals globally: candidates per waypoint, edges
    /// verified to follow the Cartesian segment within the precision
    /// (midpoints inserted where needed), then the fewest reconfigurations
    /// and the least joint cost. poses: (N, 4, 4) or (N, m); q0: the start
    /// (the first step must be continuous from it; None: a free start).
    /// cost: "path_length" or "largest_step"; weights: per joint. threads:
    /// of the parallel stages (None: one per core); the path is the same on
    /// any number. prove_minimum: also establish the fewest reconfigurations
    /// from the robot's analytic family (seconds on the WAM). self_motion:
    /// where it removes a reconfiguration, hold a waypoint's pose while the
    /// joints move along its self-motion (redundant robots only).
    /// scene: every node collision-free and every continuous step certified
    /// collision-free with clearance margin [m] (an uncertifiable step is a
    /// reconfiguration with reason "collision"); self_collision: check the
    /// robot's own links too (None: whenever the robot has a collision
    /// model, as `ik` decides).
    #[pyo3(signature = (poses, q0=None, task=None, tol=1e-5, tol_orientation=1e-4, params=None, precision=1e-3, precision_orientation=1e-2, max_step=0.25, cost="path_length", weights=None, max_candidates=6, time_budget=None, candidate_budget=None, memory_limit=None, seed=0, threads=None, prove_minimum=false, self_motion=true, scene=None, self_collision=None, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn ik_path(
        &self,
        py: Python<'_>,
        poses: ArrayLike<'_>,
        q0: Option<ArrayLike<'_>>,
        task: Option<&str>,
        tol: f64,
        tol_orientation: f64,
        params: Option<Bound<'_, PyDict>>,
        precision: f64,
        precision_orientation: f64,
        max_step: f64,
        cost: &str,
        weights: Option<Vec<f64>>,
        #[pyo3(from_py_with = convert::max_candidates)] max_candidates: usize,
        time_budget: Option<f64>,
        #[pyo3(from_py_with = convert::candidate_budget)] candidate_budget: Option<usize>,
        #[pyo3(from_py_with = convert::memory_limit)] memory_limit: Option<usize>,
        #[pyo3(from_py_with = convert::seed)] seed: usize,
        #[pyo3(from_py_with = convert::threads)] threads: Option<usize>,
        prove_minimum: bool,
        self_motion: bool,
        scene: Option<PyRef<'_, PyScene>>,
        self_collision: Option<bool>,
        margin: f64,
    ) -> PyResult<PyPathResult> {
        let goals = convert::goals(py, &self.model, &poses, task, "poses")?;
        let q0 = match q0 {
            Some(a) => Some(self.start(Some(a))?),
            None => None,
        };
        let mut options = ik_options(
            "auto",
            tol,
            tol_orientation,
            1000,
            200,
            false,
            params,
            1.0,
            1.0,
        )?;
        let defaults = PathOptions::default();
        let path = PathOptions {
            precision_position: precision,
            precision_orientation,
            max_step,
            cost: convert::path_cost(cost)?,
            weights,
            max_candidates,
            time_budget: time_budget.unwrap_or(defaults.time_budget),
            candidate_budget: candidate_budget.unwrap_or(defaults.candidate_budget),
            memory_limit: memory_limit.unwrap_or(defaults.memory_limit),
            seed: seed as u64,
            threads,
            prove_minimum,
            self_motion,
            ..defaults
        };
        let collision = self.path_collision(scene.as_deref(), self_collision, margin)?;
        let model = self.model.clone();
        // Ctrl-C stops the search (KeyboardInterrupt): every solve and every
        // few dozen nodes of a continuity graph ask the hook, on whichever
        // thread of the pool they run; the calling thread checks the
        // signals meanwhile (watched, not inline: the parallel stages keep
        // the calling thread waiting).
        let inner = interrupt::watched(py, move |cancel| {
            options.cancel = cancel;
            solve_path_avoiding(
                &model,
                &goals,
                q0.as_deref(),
                &options,
                &path,
                collision.as_ref(),
            )
        })?;
        Ok(PyPathResult {
            inner,
            dof: self.model.dof(),
        })
    }
}

impl Robot {
    /// The checks of a path: with a scene or self-collision, else none.
    /// self_collision=None follows `ik` (on whenever the robot has a
    /// collision model, issue 29's rule); the check
    /// itself is the solves' (`solve_check`: the robot's cached checker, the
    /// margin's refusal).
    fn path_collision(
        &self,
        scene: Option<&PyScene>,
        self_collision: Option<bool>,
        margin: f64,
    ) -> PyResult<Option<PathCollision>> {
        match self.solve_check(scene, self_collision, margin)? {
            Some(check) => PathCollision::from_check(&check).map(Some).py(),
            None => Ok(None),
        }
    }
}

/// Adds the path result class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPathResult>()?;
    Ok(())
}
