//! `Robot.from_urdf` and `Robot.to_urdf`: URDF import and export.

use pyo3::prelude::*;
use smoothik::model::urdf::{self, UrdfOptions};
use smoothik::Transform;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

#[pymethods]
impl Robot {
    /// Imports the chain from base_link to tip_link of a URDF document.
    ///
    /// path_or_xml: a file path, or the XML itself (text starting with '<').
    /// base_link defaults to the root above the tip, tip_link to the single
    /// leaf below the base (several leaves raise, listing them). Fixed joints
    /// fold into the transforms; continuous joints are unbounded (angles are
    /// not wrapped); mimic joints follow their leader, and the robot's dof
    /// counts independent joints only. tool: an optional (4, 4) transform
    /// after the tip link (a TCP).
    #[staticmethod]
    #[pyo3(signature = (path_or_xml, base_link=None, tip_link=None, tool=None))]
    fn from_urdf(
        path_or_xml: &str,
        base_link: Option<String>,
        tip_link: Option<String>,
        tool: Option<ArrayLike<'_>>,
    ) -> PyResult<Robot> {
        let tool = tool
            .map(|t| convert::transform("tool", &t))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        let options = UrdfOptions {
            base_link,
            tip_link,
            tool,
        };
        urdf::from_urdf(path_or_xml, &options).map(Robot::new).py()
    }

    /// The robot as a URDF document (a chain world, base_link, link1..N,
    /// flange, tool) that re-imports with the same FK.
    fn to_urdf(&self) -> String {
        urdf::to_urdf(&self.model)
    }
}
