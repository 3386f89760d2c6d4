//! `Robot.from_urdf` and `Robot.to_urdf`: URDF import and export.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use smoothik::model::urdf::{self, MimicMode, UrdfImport, UrdfOptions};
use smoothik::Transform;

use crate::convert::{self, ArrayLike};
use crate::document::{warn_all, Document};
use crate::errors::IntoPyResult;
use crate::robot::Robot;
use crate::robot_collision::urdf_collision;

#[pymethods]
impl Robot {
    /// Imports the chain from base_link to tip_link of a URDF document.
    ///
    /// path_or_xml: a file path (str or os.PathLike), or the XML itself (a
    /// str starting with '<'). Only regular files of at most 64 MiB are read;
    /// a .xacro file must go through xacro first. Only kinematic elements
    /// are read: visuals, collisions, inertials, materials, transmissions,
    /// gazebo and unknown tags never make an import fail; elements and
    /// attributes with a namespace prefix (drake:, xacro:, even undeclared,
    /// which warns) are never read as URDF ones. A file is decoded by its
    /// byte-order mark or its declared encoding (ISO-8859-1, UTF-16, ...),
    /// else as UTF-8. base_link defaults
    /// to the root above the tip, tip_link to the single leaf below the base
    /// (several leaves raise, listing them). Fixed joints fold into the
    /// transforms, and so do joints with lower == upper (a <limit> without
    /// lower and upper reads as 0 and 0, as in urdfdom); continuous joints are
    /// unbounded (angles are not wrapped). tool: an optional (4, 4) transform
    /// after the tip link (a TCP).
    ///
    /// mimic: "follow" (default): a mimic joint follows its leader when the
    /// leader is on the chain, and the robot's dof counts independent joints
    /// only; the leader's limits are narrowed so that each follower stays
    /// within its own <limit>; a mimic joint whose leader is off the chain
    /// becomes an independent joint with its own limits. "independent":
    /// every mimic joint is independent. "lock": as "follow", but a mimic
    /// joint whose leader is off the chain is held at its offset.
    ///
    /// What was accepted with a caveat (a second <axis>, a locked joint, a
    /// mimic leader off the chain, narrowed limits) is reported with
    /// warnings.warn (UserWarning), one warning each.
    ///
    /// collision: read the links' <collision> elements into robot.collision
    /// (sphere, capsule, cylinder, box; meshes through the mesh hook, with
    /// a stated fallback and a warning while none is read), None when the
    /// document has none. A collision element that cannot be read is a
    /// warning, never an import error. joint_values: {joint: value} for
    /// joints off the chain (a gripper's fingers), else 0 within limits.
    /// packages: {name: folder} for package:// mesh paths (else found by
    /// walking up from the URDF's folder, as the viewer does).
    /// mesh_spheres, mesh_padding [m]: each mesh is covered by at most
    /// mesh_spheres spheres holding every point within mesh_padding of its
    /// surface (smoothik.collision.fit_mesh).
    #[staticmethod]
    #[pyo3(signature = (path_or_xml, base_link=None, tip_link=None, tool=None, mimic="follow", collision=true, joint_values=None, packages=None, mesh_spheres=8, mesh_padding=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn from_urdf(
        py: Python<'_>,
        path_or_xml: &Bound<'_, PyAny>,
        base_link: Option<String>,
        tip_link: Option<String>,
        tool: Option<ArrayLike<'_>>,
        mimic: &str,
        collision: bool,
        joint_values: Option<Vec<(String, f64)>>,
        packages: Option<Vec<(String, PathBuf)>>,
        mesh_spheres: usize,
        mesh_padding: f64,
    ) -> PyResult<Robot> {
        let tool = tool
            .map(|t| convert::transform("tool", &t))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        let options = UrdfOptions {
            base_link,
            tip_link,
            tool,
            mimic: MimicMode::from_name(mimic).py()?,
        };
        let document = Document::extract(path_or_xml)?;
        let mut imported: UrdfImport = match &document {
            Document::Text(text) => py.detach(|| urdf::import_urdf(text, &options)).py()?,
            Document::Path(path) => py.detach(|| urdf::import_urdf_file(path, &options)).py()?,
        };
        check_mesh_options(mesh_spheres, mesh_padding).py()?;
        let mut proxies = None;
        if collision {
            let (source, base_dir) = (document.source(), document.dir());
            let meshes = smoothik::collision::mesh_hook::MeshOptions {
                packages: packages.unwrap_or_default(),
                base_dir,
                count: mesh_spheres,
                padding: mesh_padding,
                ..Default::default()
            };
            let values = joint_values.unwrap_or_default();
            let known = imported.warnings.len();
            let (found, warnings) =
                py.detach(|| urdf_collision(&source, &options, values, &meshes, known));
            proxies = found;
            imported.warnings.extend(warnings);
        }
        warn_all(py, "URDF", &imported.warnings)?;
        Ok(Robot::with_parts(imported.model, proxies))
    }

    /// Largest speed of every joint, a (dof,) array [rad/s or m/s] with inf
    /// where a joint has none, from the URDF's <limit velocity> (0 there
    /// means "not given") or a built-in robot's data sheet (panda, ur5);
    /// None when no joint has one. `VelocityLimit()` without values uses them.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.model
            .velocity_limits()
            .map(|v| convert::array1(py, &v))
    }

    /// A copy of the robot with speed limits `v` (dof entries > 0 [rad/s or
    /// m/s], None or inf for none).
    fn with_velocity_limits(&self, v: Vec<Option<f64>>) -> PyResult<Robot> {
        let v: Vec<Option<f64>> = v
            .into_iter()
            .map(|x| x.filter(|x| *x != f64::INFINITY))
            .collect();
        Ok(self.derived(self.model.with_velocity_limits(&v).py()?))
    }

    /// The robot as a URDF document (a chain world, base_link, link1..N,
    /// flange, tool) that re-imports with the same FK.
    fn to_urdf(&self) -> String {
        urdf::to_urdf(&self.model)
    }
}

/// `mesh_spheres` in `1..=MAX_PIECES` and `mesh_padding` finite and >= 0,
/// checked before the import (the hook's errors become warnings there).
fn check_mesh_options(count: usize, padding: f64) -> Result<(), smoothik::Error> {
    let bad = |name: &str, value: f64, reason: &str| smoothik::Error::ParameterOutOfRange {
        name: name.into(),
        value,
        reason: reason.into(),
    };
    if !(1..=smoothik::collision::mesh::fit::MAX_PIECES).contains(&count) {
        return Err(bad(
            "mesh_spheres",
            count as f64,
            "must be between 1 and 1024",
        ));
    }
    if !(padding.is_finite() && padding >= 0.0) {
        return Err(bad("mesh_padding", padding, "must be finite and >= 0"));
    }
    Ok(())
}
