//! Bindings of the WAM's analytic solvers (thesis section 4.4.3):
//! `smoothik.analytic.wam*`.

use pyo3::prelude::*;
use smoothik::analytic::{
    self, Cost, FixedJoint, WAM_BAND_SAMPLES, WAM_SEARCH_STEP, WAM_SWIVEL_SAMPLES,
};

use crate::analytic::{optional_config, with_cost, wrap, PySolution};
use crate::convert::{self, ArrayLike};
use crate::errors::{self, IntoPyResult};
use crate::interrupt;
use crate::robot::Robot;

// The signatures below spell the defaults as literals (so Python shows them);
// these checks keep them equal to the core's constants.
const _: () = assert!(WAM_SWIVEL_SAMPLES == 72);
const _: () = assert!(WAM_BAND_SAMPLES == 360);
const _: () = assert!(WAM_SEARCH_STEP == 0.01);

/// The most `sub_poses * samples` of `analytic.wam_continuous`.
pub const CONTINUITY_WORK: usize = 10_000_000;

/// The WAM joint held fixed, by name.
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

/// Adds the WAM's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for f in [
        wrap_pyfunction!(wam, m)?,
        wrap_pyfunction!(wam_fixed, m)?,
        wrap_pyfunction!(wam_search, m)?,
        wrap_pyfunction!(wam_at_swivel, m)?,
        wrap_pyfunction!(wam_swivel_angle, m)?,
        wrap_pyfunction!(wam_self_motion, m)?,
        wrap_pyfunction!(wam_feasible_bands, m)?,
        wrap_pyfunction!(wam_continuous, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
