//! Bindings of the analytic solvers of the planar 3R arms (thesis section
//! 4.1.1 and 4.4.1) and the laparoscopic arm (section 4.4.2).

use nalgebra::Vector3;
use pyo3::prelude::*;
use smoothik::analytic::{self, Cost};

use crate::analytic::{optional_config, with_cost, wrap, PySolution};
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

// The signature of analytic_redundant3r spells its default as a literal (so
// Python shows it); this check keeps it equal to the core's constant.
const _: () = assert!(analytic::REDUNDANT3R_SAMPLES == 100);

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

/// Adds the planar and laparoscopic functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for f in [
        wrap_pyfunction!(planar3r, m)?,
        wrap_pyfunction!(redundant3r_interval, m)?,
        wrap_pyfunction!(redundant3r, m)?,
        wrap_pyfunction!(laparoscopic, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
