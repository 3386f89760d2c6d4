//! Python bindings of smoothik: the private extension module `smoothik._core`.
//!
//! A thin layer: conversions (`convert`), one exception class per core error
//! variant (`errors`), and classes over the core's types (`robot`). All
//! behaviour lives in the `smoothik` crate.

mod analytic;
mod analytic_cache;
mod analytic_planar;
mod analytic_wam;
mod array_like;
mod batch;
mod collision;
mod collision_mesh;
mod collision_shapes;
mod control;
mod control_batch;
mod control_limits;
mod control_tasks;
mod convert;
mod document;
mod errors;
mod interrupt;
mod linalg;
mod path;
mod pickle;
mod robot;
mod robot_collision;
mod robot_mjcf;
mod robot_pickle;
mod robot_urdf;
mod solve;
mod trace;

use pyo3::prelude::*;

/// Names of the built-in robots, sorted.
#[pyfunction]
fn robot_names() -> Vec<&'static str> {
    smoothik::model::robots::names()
}

/// Names of the task spaces: planar_position, planar_pose, position, pose.
#[pyfunction]
fn task_names() -> Vec<&'static str> {
    smoothik::kinematics::TaskSpace::ALL
        .iter()
        .map(|t| t.name())
        .collect()
}

/// Names of every exception class the module defines.
#[pyfunction]
fn exception_names() -> Vec<&'static str> {
    errors::EXCEPTION_NAMES.to_vec()
}

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    m.add_function(wrap_pyfunction!(robot_names, m)?)?;
    m.add_function(wrap_pyfunction!(task_names, m)?)?;
    m.add_function(wrap_pyfunction!(exception_names, m)?)?;
    errors::register(m)?;
    analytic::register(m)?;
    solve::register(m)?;
    batch::register(m)?;
    linalg::register(m)?;
    pickle::register(m)?;
    path::register(m)?;
    control::register(m)?;
    collision_mesh::register(m)?;
    collision::register(m)?;
    robot_collision::register(m)?;
    Ok(())
}
