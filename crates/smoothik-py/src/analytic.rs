//! Bindings of the analytic solvers (thesis section 4): `smoothik.analytic`,
//! the solution class and the 6R and 7R families' solve functions; the
//! WAM's in `analytic_wam.rs`, the planar and laparoscopic arms' in
//! `analytic_planar.rs`.

use std::cell::RefCell;
use std::sync::OnceLock;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use smoothik::analytic::{self, Cost, SevenR, SixR, Solution};
use smoothik::{Error, Model};

use smoothik::solve::{CollisionCheck, CollisionScratch};

use crate::analytic_cache::{cached, SEVEN_R, SIX_R};
use crate::collision::PyScene;
use crate::convert::{self, ArrayLike};
use crate::errors::{self, IntoPyResult};
use crate::robot::Robot;
use crate::solve::measure;

/// One analytic IK solution: q (rad or m), whether it is within the joint
/// limits, its cost (lower is better), the swivel angle phi (rad, WAM only),
/// the branch signs (elbow, shoulder, wrist) and whether it is exact.
#[pyclass(frozen, module = "smoothik._core", name = "AnalyticSolution")]
pub struct PySolution {
    pub(crate) inner: Solution,
    /// With collision checks (analytic.solve with a scene or the
    /// self-check): the check that measures the distance on first read;
    /// None without checks.
    pub(crate) distance: Option<OnRead>,
}

/// A solution's distance, measured on first read: solving decides free or
/// not by the boolean check alone (it stops at the first colliding pair),
/// so a caller that never reads `distance` does not pay for it.
pub(crate) struct OnRead {
    /// The check that measures it; None for a distance already known.
    check: Option<CollisionCheck>,
    value: OnceLock<f64>,
}

impl OnRead {
    fn new(check: &CollisionCheck) -> OnRead {
        OnRead {
            check: Some(check.clone()),
            value: OnceLock::new(),
        }
    }

    /// A distance already measured (an unpickled solution's).
    pub(crate) fn known(distance: f64) -> OnRead {
        OnRead {
            check: None,
            value: OnceLock::from(distance),
        }
    }

    /// The distance at `q`, measured on the first call.
    fn value(&self, q: &[f64]) -> f64 {
        *self.value.get_or_init(|| match &self.check {
            Some(check) => measure(check, q),
            None => f64::NAN, // unreachable: `known` sets the value
        })
    }
}

impl PySolution {
    /// The distance ([`OnRead`]), None without collision checks.
    pub(crate) fn distance_value(&self) -> Option<f64> {
        self.distance.as_ref().map(|d| d.value(&self.inner.q))
    }
}

#[pymethods]
impl PySolution {
    /// Joint values, shape (n,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.q)
    }
    /// Whether q lies within the joint limits.
    #[getter]
    fn within_limits(&self) -> bool {
        self.inner.within_limits
    }
    /// Cost of the solution under the solver's criterion.
    #[getter]
    fn cost(&self) -> f64 {
        self.inner.cost
    }
    /// Swivel (elbow) angle about the shoulder-wrist axis [rad], or None.
    #[getter]
    fn swivel(&self) -> Option<f64> {
        self.inner.swivel
    }
    /// Branch signs (elbow, shoulder, wrist), each -1, 0 or +1.
    #[getter]
    fn branch(&self) -> (i8, i8, i8) {
        let b = self.inner.branch;
        (b.elbow, b.shoulder, b.wrist)
    }
    /// With collision checks (analytic.solve with a scene or
    /// self-collision on, the default with a collision model): the least signed distance at q over every
    /// checked pair less the margin [m], >= 0 (only free solutions are
    /// returned); None without checks.
    #[getter]
    fn distance(&self) -> Option<f64> {
        self.distance_value()
    }
    /// Whether the solution meets the goal exactly (False: closest in a least-squares sense).
    #[getter]
    fn exact(&self) -> bool {
        self.inner.exact
    }
    fn __repr__(&self) -> String {
        format!(
            "AnalyticSolution(q={:?}, within_limits={}, cost={:.6e}, swivel={:?})",
            self.inner.q, self.inner.within_limits, self.inner.cost, self.inner.swivel
        )
    }
}

#[pymethods]
impl Robot {
    /// The analytic family recognised from the joint axes: "wam" (the
    /// Barrett WAM's DH family), "ur" (axes 2-4 parallel, axes 5 and 6
    /// meeting), "spherical_wrist" (axes 4-6 meeting, axes 1 and 2 meeting),
    /// "srs" (7R: axes 1-3 and 5-7 meeting, elbow axis 4 meeting 3 and 5;
    /// the iiwa), "panda" (7R: axes 1-3 meeting, axes 5 and 6 meeting, the
    /// shoulder off axis 4), or None.
    #[getter]
    fn analytic_family(&self) -> Option<&'static str> {
        analytic::family_name(&self.model)
    }
}

/// Every solution of one pose: the solutions, the singular flag, the free
/// value used (None for 6R) and why there are none (None when some).
type Found = (Vec<Solution>, bool, Option<f64>, Option<String>);

/// [`Found`] as Python sees it.
type PyFound = (Vec<PySolution>, bool, Option<f64>, Option<String>);

/// One free band for Python: (elbow, shoulder, wrist) signs, lo, hi (rad).
type PyBand = ((i8, i8, i8), f64, f64);

/// The solutions of a 6R family (`free` must be None) or of a 7R family at
/// `free` (the hint's free value when None).
fn solve_any(
    robot: &Robot,
    goal: &ArrayLike<'_>,
    free: Option<f64>,
    hint: Option<ArrayLike<'_>>,
) -> PyResult<Found> {
    let goal = convert::transform("goal", goal)?;
    let hint = optional_config(&robot.model, "hint", hint)?;
    if robot.model.dof() == 7 {
        let solver = cached(&SEVEN_R, &robot.model, SevenR::new)?;
        let found = solver.solve(&goal, free, hint.as_deref()).py()?;
        return Ok((
            found.solutions,
            found.singular,
            Some(found.free),
            found.reason,
        ));
    }
    if let Some(v) = free {
        return Err(Error::ParameterOutOfRange {
            name: "free".into(),
            value: v,
            reason: "the 6R families have no free parameter: pass None".into(),
        })
        .py();
    }
    let solver = cached(&SIX_R, &robot.model, SixR::new)?;
    let found = solver.solve(&goal, hint.as_deref()).py()?;
    Ok((found.solutions, found.singular, None, found.reason))
}

/// Every solution of the 4x4 world pose `goal` of an arm in an analytic
/// family (robot.analytic_family), each confirmed by FK, best first (within
/// limits, then nearest `hint`, shape (n,), rad; the middle of the limits by
/// default), joint angles moved by whole turns into the limits nearest the
/// hint; up to 8; empty when unreachable. For the 7R families `free` is the
/// free parameter (rad): the swivel angle ("srs") or q7 ("panda", and the
/// WAM, whose axes have the Panda's geometry); None takes the hint's. The
/// 6R families have none (free must be None). Raises
/// AnalyticNotApplicableError with the reason for a robot in no family.
///
/// scene (a Scene, world frame), self_collision, margin (clearance [m]):
/// with a scene or self-collision checked only the collision-free
/// solutions are returned (by the proxies: every checked pair at least
/// margin apart; decided by the boolean check), in the same order, each
/// with its distance (the least signed distance less the margin, >= 0,
/// measured on first read of `distance`). self_collision None is on when
/// the robot has a collision model (every built-in), as in Robot.ik:
/// self_collision=False without a scene gives every kinematic solution.
#[pyfunction(name = "analytic_solve")]
#[pyo3(signature = (robot, goal, free=None, hint=None, scene=None, self_collision=None, margin=0.0))]
pub fn solve(
    robot: &Robot,
    goal: ArrayLike<'_>,
    free: Option<f64>,
    hint: Option<ArrayLike<'_>>,
    scene: Option<PyRef<'_, PyScene>>,
    self_collision: Option<bool>,
    margin: f64,
) -> PyResult<Vec<PySolution>> {
    let check = robot.solve_check(scene.as_deref(), self_collision, margin)?;
    let solutions = solve_any(robot, &goal, free, hint)?.0;
    let Some(check) = check else {
        return Ok(wrap(solutions));
    };
    Ok(SCRATCH.with(|cell| {
        let mut scratch = cell.borrow_mut();
        let ws = scratch.workspace(&check);
        solutions
            .into_iter()
            .filter(|s| !check.collides(ws, &s.q))
            .map(|inner| PySolution {
                inner,
                distance: Some(OnRead::new(&check)),
            })
            .collect()
    }))
}

thread_local! {
    /// analytic_solve's collision scratch: made once per thread and
    /// robot (the robot's checker is cached), not per call.
    static SCRATCH: RefCell<CollisionScratch> = RefCell::new(CollisionScratch::new());
}

/// analytic_solve_array's answer: every solution's q, shape (k, n), and
/// whether each is within limits, shape (k,).
type SolutionArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// As analytic_solve, as two arrays: the joint values of every solution,
/// shape (k, n) (rad; best first, as analytic_solve ranks them; k = 0 when
/// unreachable), and whether each is within the joint limits, shape (k,).
/// One array for all solutions instead of a Python object per solution
/// (the fast path for code that wants the set, as EAIK's and ik-geo's
/// solution arrays).
#[pyfunction(name = "analytic_solve_array")]
#[pyo3(signature = (robot, goal, free=None, hint=None))]
pub fn solve_array<'py>(
    py: Python<'py>,
    robot: &Robot,
    goal: ArrayLike<'_>,
    free: Option<f64>,
    hint: Option<ArrayLike<'_>>,
) -> PyResult<SolutionArrays<'py>> {
    let n = robot.model.dof();
    if n == 6 && free.is_none() {
        // The 6R families: ranked without a Solution per solution.
        let goal = convert::transform("goal", &goal)?;
        let hint = optional_config(&robot.model, "hint", hint)?;
        let solver = cached(&SIX_R, &robot.model, SixR::new)?;
        let (ranked, _) = solver.solve_ranked(&goal, hint.as_deref()).py()?;
        let ranked = ranked.as_slice();
        let mut rows = [0.0; 48];
        for (row, s) in rows.chunks_exact_mut(6).zip(ranked) {
            row.copy_from_slice(&s.q);
        }
        let q = convert::copied_rows(py, ranked.len(), n, &rows[..6 * ranked.len()]);
        let within = convert::flags(py, ranked.iter().map(|s| s.within_limits));
        return Ok((q, within));
    }
    let solutions = solve_any(robot, &goal, free, hint)?.0;
    let q = convert::array2(py, solutions.len(), n, |r, c| solutions[r].q[c]);
    let within = convert::flags(py, solutions.iter().map(|s| s.within_limits));
    Ok((q, within))
}

/// As analytic_solve, with whether the pose is singular for the family (a
/// continuum of solutions, of which representatives are returned, the free
/// angle taken from the hint).
#[pyfunction(name = "analytic_solve_singular")]
#[pyo3(signature = (robot, goal, hint=None, free=None))]
pub fn solve_singular(
    robot: &Robot,
    goal: ArrayLike<'_>,
    hint: Option<ArrayLike<'_>>,
    free: Option<f64>,
) -> PyResult<(Vec<PySolution>, bool)> {
    let found = solve_any(robot, &goal, free, hint)?;
    Ok((wrap(found.0), found.1))
}

/// As analytic_solve, as a tuple (solutions, singular, free, reason): the
/// free value used (None for 6R) and why there is no solution (None when
/// there are some: "out of reach: ..." when the wrist point is unreachable
/// for every free value).
#[pyfunction(name = "analytic_solve_all")]
#[pyo3(signature = (robot, goal, free=None, hint=None))]
pub fn solve_all(
    robot: &Robot,
    goal: ArrayLike<'_>,
    free: Option<f64>,
    hint: Option<ArrayLike<'_>>,
) -> PyResult<PyFound> {
    let (s, singular, free, reason) = solve_any(robot, &goal, free, hint)?;
    Ok((wrap(s), singular, free, reason))
}

/// The free value (rad) of configuration `q` (shape (7,)) of a 7R family's
/// arm: its swivel angle ("srs") or q7 ("panda").
#[pyfunction(name = "analytic_free_value")]
pub fn free_value(robot: &Robot, q: ArrayLike<'_>) -> PyResult<f64> {
    let solver = cached(&SEVEN_R, &robot.model, SevenR::new)?;
    let q = convert::config("q", &q, 7)?;
    Ok(solver.free_of(&q))
}

/// The feasible bands of the free parameter of a 7R family's arm for the
/// 4x4 world pose `goal`: a list of (branch, lo, hi), branch the (elbow,
/// shoulder, wrist) signs, [lo, hi] (rad) the free values with a solution of
/// that branch within the joint limits; `samples` (4 to 100000) samples over
/// the free domain, edges refined by bisection, every band scanned at 1e-3
/// rad and cut where it has no solution: a window without one inside a band,
/// or with one outside every band, is narrower than 1e-3 rad.
#[pyfunction(name = "analytic_free_bands")]
#[pyo3(signature = (robot, goal, samples=360))]
pub fn free_bands(
    robot: &Robot,
    goal: ArrayLike<'_>,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
) -> PyResult<Vec<PyBand>> {
    let goal = convert::transform("goal", &goal)?;
    let solver = cached(&SEVEN_R, &robot.model, SevenR::new)?;
    let bands = solver.feasible_bands(&goal, samples).py()?;
    Ok(bands
        .into_iter()
        .map(|b| {
            (
                (b.branch.elbow, b.branch.shoulder, b.branch.wrist),
                b.lo,
                b.hi,
            )
        })
        .collect())
}

// The signatures above spell the defaults as literals (so Python shows them);
// these checks keep them equal to the core's constants.
const _: () = assert!(analytic::SEVEN_R_BAND_SAMPLES == 360);

/// The core's solutions as Python objects (no collision distance).
pub(crate) fn wrap(solutions: Vec<Solution>) -> Vec<PySolution> {
    solutions
        .into_iter()
        .map(|inner| PySolution {
            inner,
            distance: None,
        })
        .collect()
}

/// A configuration argument of `model`'s length, or `None`.
pub(crate) fn optional_config(
    model: &Model,
    what: &str,
    a: Option<ArrayLike<'_>>,
) -> PyResult<Option<Vec<f64>>> {
    a.map(|a| convert::config(what, &a, model.dof()))
        .transpose()
}

/// Runs `f` with the caller's cost: None (the solver's default, given by
/// `default`), "centring", or a Python callable q -> float. An exception
/// raised by the callable is re-raised after the solve.
pub(crate) fn with_cost<T>(
    py: Python<'_>,
    cost: Option<&Bound<'_, PyAny>>,
    default: Cost<'_>,
    f: impl FnOnce(&Cost<'_>) -> PyResult<T>,
) -> PyResult<T> {
    let Some(cost) = cost else { return f(&default) };
    if let Ok(name) = cost.extract::<String>() {
        return match name.as_str() {
            "centring" | "centering" => f(&Cost::JointCentring),
            other => Err(errors::not_a_choice(
                "cost",
                other,
                "None, \"centring\" or a callable q -> float",
            )),
        };
    }
    let failure: RefCell<Option<PyErr>> = RefCell::new(None);
    let call = |q: &[f64]| -> f64 {
        let result = cost
            .call1((convert::array1(py, q),))
            .and_then(|v| v.extract::<f64>());
        result.unwrap_or_else(|err| {
            failure.borrow_mut().get_or_insert(err);
            f64::INFINITY
        })
    };
    let out = f(&Cost::Custom(&call))?;
    match failure.into_inner() {
        Some(err) => Err(err),
        None => Ok(out),
    }
}

/// Adds the analytic functions and the solution class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySolution>()?;
    for f in [
        wrap_pyfunction!(solve, m)?,
        wrap_pyfunction!(solve_array, m)?,
        wrap_pyfunction!(solve_singular, m)?,
        wrap_pyfunction!(solve_all, m)?,
        wrap_pyfunction!(free_value, m)?,
        wrap_pyfunction!(free_bands, m)?,
    ] {
        m.add_function(f)?;
    }
    crate::analytic_wam::register(m)?;
    crate::analytic_planar::register(m)
}
