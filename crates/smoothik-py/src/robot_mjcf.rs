//! `Robot.from_mjcf` and `Robot.keyframes`: MJCF (MuJoCo XML) import.

use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use smoothik::collision::CollisionModel;
use smoothik::model::mjcf::{self, MimicMode, MjcfImport, MjcfOptions};
use smoothik::Transform;

use crate::convert::{self, ArrayLike};
use crate::document::{warn_all, Document};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

#[pymethods]
impl Robot {
    /// Imports a serial chain of an MJCF (MuJoCo XML) model, without MuJoCo.
    ///
    /// path_or_xml: a file path (str or os.PathLike), or the XML itself (a
    /// str starting with '<'; its includes are looked up in the current
    /// folder). <include>s are read recursively (at most 64 MiB in all,
    /// cycles refused). base: the body whose frame is the robot's frame
    /// (default: the world). tip: a body or a <site> (default: the single
    /// leaf body below the base; "body:NAME" or "site:NAME" where both
    /// exist). tool: an optional (4, 4) transform after the tip.
    ///
    /// Read as MuJoCo's compiler reads them: <compiler angle> (degree by
    /// default), eulerseq, autolimits; <default> classes with class and
    /// childclass; body pos and quat/axisangle/euler/xyaxes/zaxis; <frame>s;
    /// hinge and slide joints with pos, axis, range, limited and ref;
    /// <replicate> and <attach> (with <asset><model>) expanded with MuJoCo's
    /// name suffixes and prefixes, an attached model read with its own
    /// <compiler> and classes (its keyframes are not attached). Each
    /// joint's variable is MuJoCo's qpos (the joint moves by qpos - ref), so
    /// fk(q) equals MuJoCo's pose of the tip for a base at the world. A
    /// root free joint is held at its XML pose (a warning says so); ball
    /// joints on the chain raise. <equality><joint> with a linear polycoef
    /// makes mimic joints (mimic: "follow", "independent" or "lock", as in
    /// from_urdf); nonlinear couplings, and connects, welds and limited
    /// tendons that bind the chain, raise MjcfError naming them. An unknown
    /// body or site raises UnknownMjcfNameError listing a few close names.
    /// <keyframe> keys become robot.keyframes. The collision geoms (contype
    /// or conaffinity not 0, group 3, a "collision" class) become
    /// robot.collision: spheres and capsules as they are, cylinders, boxes
    /// and ellipsoids as covering capsules, MuJoCo's collision filter as the
    /// ACM (meshes are listed in a warning, not covered yet). Caveats are
    /// reported with warnings.warn (UserWarning).
    #[staticmethod]
    #[pyo3(signature = (path_or_xml, base=None, tip=None, tool=None, mimic="follow"))]
    fn from_mjcf(
        py: Python<'_>,
        path_or_xml: &Bound<'_, PyAny>,
        base: Option<String>,
        tip: Option<String>,
        tool: Option<ArrayLike<'_>>,
        mimic: &str,
    ) -> PyResult<Robot> {
        let tool = tool
            .map(|t| convert::transform("tool", &t))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        let options = MjcfOptions {
            base,
            tip,
            tool,
            mimic: MimicMode::from_name(mimic).py()?,
            dir: None,
        };
        let imported: MjcfImport = match Document::extract(path_or_xml)? {
            Document::Text(text) => py.detach(|| mjcf::import_mjcf(&text, &options)).py()?,
            Document::Path(path) => py.detach(|| mjcf::import_mjcf_file(&path, &options)).py()?,
        };
        let (collision, mut warnings) = (None, imported.warnings.clone());
        let collision = match CollisionModel::from_mjcf(&imported.model, &imported.collision) {
            Ok(proxies) => {
                warnings.extend(proxies.warnings.iter().cloned());
                if !proxies.skipped.is_empty() {
                    warnings.push(format!(
                        "collision geoms without proxies: {}",
                        smoothik::error::list_names(proxies.skipped.iter())
                    ));
                }
                (proxies.model.n_proxies() > 0).then(|| Arc::new(proxies.model))
            }
            Err(e) => {
                warnings.push(format!(
                    "collision geometry not read ({e}); robot.collision is None"
                ));
                collision
            }
        };
        warn_all(py, "MJCF", &warnings)?;
        Ok(Robot::with_parts(imported.model, collision))
    }

    /// Named configurations (MJCF <keyframe> keys): a dict name -> (dof,)
    /// array [rad or m], in the order the model gives them; empty when the
    /// robot has none.
    #[getter]
    fn keyframes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for key in self.model.keyframes() {
            out.set_item(&key.name, convert::array1(py, &key.q))?;
        }
        Ok(out)
    }
}
