//! Bindings of the analytic solvers (thesis section 4): `smoothik.analytic`.

use std::cell::RefCell;

use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use smoothik::analytic::{
    self, Cost, FixedJoint, SevenR, SixR, Solution, WAM_BAND_SAMPLES, WAM_SEARCH_STEP,
    WAM_SWIVEL_SAMPLES,
};
use smoothik::{Error, Model};

use smoothik::solve::CollisionScratch;

use crate::analytic_cache::{cached, SEVEN_R, SIX_R};
use crate::collision::PyScene;
use crate::convert::{self, ArrayLike};
use crate::errors::{self, IntoPyResult};
use crate::interrupt;
use crate::robot::Robot;

/// One analytic IK solution: q (rad or m), whether it is within the joint
/// limits, its cost (lower is better), the swivel angle phi (rad, WAM only),
/// the branch signs (elbow, shoulder, wrist) and whether it is exact.
#[pyclass(frozen, module = "smoothik._core", name = "AnalyticSolution")]
pub struct PySolution {
    pub(crate) inner: Solution,
    /// With collision checks (analytic.solve with a scene): the least
    /// signed distance less the margin [m]; None without.
    pub(crate) distance: Option<f64>,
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
    /// With collision checks (analytic.solve with scene= or
    /// self_collision=True): the least signed distance at q over every
    /// checked pair less the margin [m], >= 0 (only free solutions are
    /// returned); None without checks.
    #[getter]
    fn distance(&self) -> Option<f64> {
        self.distance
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
/// with a scene or self_collision=True only the collision-free solutions
/// are returned (by the proxies: every checked pair at least margin
/// apart), in the same order, each with its distance (the least signed
/// distance less the margin, >= 0). self_collision None is on when a scene
/// is given and the robot has a collision model, as in Robot.ik.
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
    let mut scratch = CollisionScratch::new();
    let ws = scratch.workspace(&check);
    Ok(solutions
        .into_iter()
        .filter_map(|inner| {
            let d = check.distance(ws, &inner.q);
            (d >= 0.0).then_some(PySolution {
                inner,
                distance: Some(d),
            })
        })
        .collect())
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
        let q = convert::rows_array(
            py,
            ranked.len(),
            n,
            ranked.iter().flat_map(|s| s.q).collect(),
        );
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
const _: () = assert!(WAM_SWIVEL_SAMPLES == 72);
const _: () = assert!(WAM_BAND_SAMPLES == 360);
const _: () = assert!(analytic::SEVEN_R_BAND_SAMPLES == 360);
const _: () = assert!(analytic::REDUNDANT3R_SAMPLES == 100);
const _: () = assert!(WAM_SEARCH_STEP == 0.01);

/// The most `sub_poses * samples` of `analytic.wam_continuous`.
pub const CONTINUITY_WORK: usize = 10_000_000;

fn wrap(solutions: Vec<Solution>) -> Vec<PySolution> {
    solutions
        .into_iter()
        .map(|inner| PySolution {
            inner,
            distance: None,
        })
        .collect()
}

fn fixed_joint(name: &str) -> PyResult<FixedJoint> {
    match name {
        "theta1" => Ok(FixedJoint::Theta1),
        "theta3" => Ok(FixedJoint::Theta3),
        other => Err(errors::unknown_choice(
            "joint",
            other,
            &["theta1", "theta3"],
        )),
    }
}

fn optional_config(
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
fn with_cost<T>(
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

/// WAM (thesis section 4.4.3): the optimum over the swivel angle of every
/// branch, best first. Default cost: (q - reference)^T diag(weights) (q - reference)
/// with reference zeros and weights (2.5, 2, 2, 1.5, 1, 1, 1); or pass cost.
#[pyfunction(name = "analytic_wam")]
#[pyo3(signature = (robot, goal, reference=None, weights=None, cost=None, samples=72))]
pub fn wam(
    py: Python<'_>,
    robot: &Robot,
    goal: ArrayLike<'_>,
    reference: Option<ArrayLike<'_>>,
    weights: Option<ArrayLike<'_>>,
    cost: Option<Bound<'_, PyAny>>,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
) -> PyResult<Vec<PySolution>> {
    let m = &robot.model;
    let goal = convert::transform("goal", &goal)?;
    let reference = optional_config(m, "reference", reference)?;
    let weights = optional_config(m, "weights", weights)?;
    let zeros = vec![0.0; m.dof()];
    let default = Cost::Weighted {
        reference: reference.as_deref().unwrap_or(&zeros),
        weights: weights.as_deref().unwrap_or(&analytic::WAM_WEIGHTS),
    };
    with_cost(py, cost.as_ref(), default, |c| {
        analytic::wam_with_cost(m, &goal, c, samples).py()
    })
    .map(wrap)
}

/// WAM with theta1 or theta3 ("theta1"/"theta3") fixed at value [rad]: up to eight solutions.
#[pyfunction(name = "analytic_wam_fixed")]
#[pyo3(signature = (robot, goal, value, joint="theta1", reference=None))]
pub fn wam_fixed(
    robot: &Robot,
    goal: ArrayLike<'_>,
    value: f64,
    joint: &str,
    reference: Option<ArrayLike<'_>>,
) -> PyResult<Vec<PySolution>> {
    let goal = convert::transform("goal", &goal)?;
    let reference = optional_config(&robot.model, "reference", reference)?;
    analytic::wam_fixed(
        &robot.model,
        &goal,
        fixed_joint(joint)?,
        value,
        reference.as_deref(),
    )
    .map(wrap)
    .py()
}

/// WAM: search outward from the reference's theta1 (or theta3) in steps of
/// step [rad] until a solution within limits is found (thesis section 4.4.3).
#[pyfunction(name = "analytic_wam_search")]
#[pyo3(signature = (robot, goal, reference=None, joint="theta1", step=0.01))]
pub fn wam_search(
    robot: &Robot,
    goal: ArrayLike<'_>,
    reference: Option<ArrayLike<'_>>,
    joint: &str,
    step: f64,
) -> PyResult<Vec<PySolution>> {
    let goal = convert::transform("goal", &goal)?;
    let reference = optional_config(&robot.model, "reference", reference)?
        .unwrap_or_else(|| vec![0.0; robot.model.dof()]);
    analytic::wam_search(&robot.model, &goal, fixed_joint(joint)?, &reference, step)
        .map(wrap)
        .py()
}

/// WAM: the (up to) eight solutions at swivel angle phi [rad].
#[pyfunction(name = "analytic_wam_at_swivel")]
#[pyo3(signature = (robot, goal, phi, reference=None))]
pub fn wam_at_swivel(
    robot: &Robot,
    goal: ArrayLike<'_>,
    phi: f64,
    reference: Option<ArrayLike<'_>>,
) -> PyResult<Vec<PySolution>> {
    let goal = convert::transform("goal", &goal)?;
    let reference = optional_config(&robot.model, "reference", reference)?;
    analytic::wam_at_swivel(&robot.model, &goal, phi, reference.as_deref())
        .map(wrap)
        .py()
}

/// WAM: the swivel angle of configuration q [rad].
#[pyfunction(name = "analytic_wam_swivel_angle")]
pub fn wam_swivel_angle(robot: &Robot, q: ArrayLike<'_>) -> PyResult<f64> {
    let q = convert::config("q", &q, robot.model.dof())?;
    analytic::wam_swivel_angle(&robot.model, &q).py()
}

/// WAM: the self-motion of a pose sampled at `samples` swivel angles.
#[pyfunction(name = "analytic_wam_self_motion")]
#[pyo3(signature = (robot, goal, samples=72, reference=None))]
pub fn wam_self_motion(
    robot: &Robot,
    goal: ArrayLike<'_>,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
    reference: Option<ArrayLike<'_>>,
) -> PyResult<Vec<PySolution>> {
    let goal = convert::transform("goal", &goal)?;
    let reference = optional_config(&robot.model, "reference", reference)?;
    analytic::wam_self_motion(&robot.model, &goal, samples, reference.as_deref())
        .map(wrap)
        .py()
}

/// WAM: per joint, the list of intervals (lo, hi) [rad] the joint takes over
/// the whole self-motion within limits (the blue stripes of thesis Figures 48-54).
#[pyfunction(name = "analytic_wam_feasible_bands")]
#[pyo3(signature = (robot, goal, samples=360))]
pub fn wam_feasible_bands(
    robot: &Robot,
    goal: ArrayLike<'_>,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
) -> PyResult<Vec<Vec<(f64, f64)>>> {
    let goal = convert::transform("goal", &goal)?;
    let bands = analytic::wam_feasible_bands(&robot.model, &goal, samples).py()?;
    Ok(bands
        .into_iter()
        .map(|joint| joint.into_iter().map(|b| (b.lo, b.hi)).collect())
        .collect())
}

/// WAM: whether q_end is joined to q_start (both within limits, rad) by a
/// continuous path within the joint limits as the pose moves along the
/// segment from q_start's to q_end's (sampled with sub_poses steps and
/// samples swivel angles per turn: a proof by sampling, see the Rust
/// `Wam::continuity`); False when q_end is outside the limits. sub_poses: 1
/// to 10000, samples: 4 to 100000, sub_poses * samples at most 1e7.
#[pyfunction(name = "analytic_wam_continuous")]
#[pyo3(signature = (robot, q_start, q_end, sub_poses=100, samples=1440))]
pub fn wam_continuous(
    py: Python<'_>,
    robot: &Robot,
    q_start: ArrayLike<'_>,
    q_end: ArrayLike<'_>,
    #[pyo3(from_py_with = convert::sub_poses)] sub_poses: usize,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
) -> PyResult<bool> {
    if sub_poses.saturating_mul(samples) > CONTINUITY_WORK {
        return Err(errors::out_of_range(
            "sub_poses * samples",
            sub_poses as u128 * samples as u128,
            &format!(
                "must be at most {CONTINUITY_WORK} (about a second of work; the defaults use 144000)"
            ),
        ));
    }
    let dof = robot.model.dof();
    let q_start = convert::config("q_start", &q_start, dof)?;
    let q_end = convert::config("q_end", &q_end, dof)?;
    let model = robot.model.clone();
    // Ctrl-C stops the graph's search (it asks the hook every few dozen nodes).
    interrupt::inline(py, move |cancel| {
        let stop = || cancel.requested();
        analytic::Wam::new(&model)?
            .continuous_between_until(&q_start, &q_end, sub_poses, samples, &stop)
    })
}

/// 3R planar arm, planar pose (x, y, phi) [m, rad]: both assembly modes (thesis section 4.1.1).
#[pyfunction(name = "analytic_planar3r")]
pub fn planar3r(robot: &Robot, x: f64, y: f64, phi: f64) -> PyResult<Vec<PySolution>> {
    analytic::planar3r(&robot.model, x, y, phi).map(wrap).py()
}

/// Redundant 3R, position (x, y) [m]: the feasible intervals of q1 [rad] (thesis section 4.4.1).
#[pyfunction(name = "analytic_redundant3r_interval")]
pub fn redundant3r_interval(robot: &Robot, x: f64, y: f64) -> PyResult<Vec<(f64, f64)>> {
    let iv = analytic::redundant3r_interval(&robot.model, x, y).py()?;
    Ok(iv.into_iter().map(|i| (i.lo, i.hi)).collect())
}

/// Redundant 3R, position (x, y): the optimum over q1 of cost (default:
/// distance to reference, or joint centring when reference is None), or with
/// family=True the whole sampled family. samples: 1 to 100000.
#[pyfunction(name = "analytic_redundant3r")]
#[pyo3(signature = (robot, x, y, reference=None, cost=None, samples=100, family=false))]
#[allow(clippy::too_many_arguments)]
pub fn redundant3r(
    py: Python<'_>,
    robot: &Robot,
    x: f64,
    y: f64,
    reference: Option<ArrayLike<'_>>,
    cost: Option<Bound<'_, PyAny>>,
    #[pyo3(from_py_with = convert::samples)] samples: usize,
    family: bool,
) -> PyResult<Vec<PySolution>> {
    let m = &robot.model;
    let reference = optional_config(m, "reference", reference)?;
    let ones = vec![1.0; m.dof()];
    let default = match &reference {
        Some(r) => Cost::Weighted {
            reference: r,
            weights: &ones,
        },
        None => Cost::JointCentring,
    };
    with_cost(py, cost.as_ref(), default, |c| {
        if family {
            analytic::redundant3r_family(m, x, y, c, samples).py()
        } else {
            analytic::redundant3r(m, x, y, c, samples).py()
        }
    })
    .map(wrap)
}

/// Laparoscopic arm (thesis section 4.4.2): position IK of the tool tip
/// through the trocar point (both (3,) in the world, m), d1, theta4 and the
/// wrist taken from reference (default: mid-range).
#[pyfunction(name = "analytic_laparoscopic")]
#[pyo3(signature = (robot, trocar, tip, reference=None))]
pub fn laparoscopic(
    robot: &Robot,
    trocar: ArrayLike<'_>,
    tip: ArrayLike<'_>,
    reference: Option<ArrayLike<'_>>,
) -> PyResult<Vec<PySolution>> {
    let m = &robot.model;
    let t = convert::config("trocar", &trocar, 3)?;
    let p = convert::config("tip", &tip, 3)?;
    let reference = optional_config(m, "reference", reference)?.unwrap_or_else(|| m.middle());
    analytic::laparoscopic(
        m,
        &Vector3::new(t[0], t[1], t[2]),
        &Vector3::new(p[0], p[1], p[2]),
        &reference,
    )
    .map(wrap)
    .py()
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
        wrap_pyfunction!(wam, m)?,
        wrap_pyfunction!(wam_fixed, m)?,
        wrap_pyfunction!(wam_search, m)?,
        wrap_pyfunction!(wam_at_swivel, m)?,
        wrap_pyfunction!(wam_swivel_angle, m)?,
        wrap_pyfunction!(wam_self_motion, m)?,
        wrap_pyfunction!(wam_feasible_bands, m)?,
        wrap_pyfunction!(wam_continuous, m)?,
        wrap_pyfunction!(planar3r, m)?,
        wrap_pyfunction!(redundant3r_interval, m)?,
        wrap_pyfunction!(redundant3r, m)?,
        wrap_pyfunction!(laparoscopic, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
