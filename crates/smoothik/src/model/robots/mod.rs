//! The built-in robots, each a function returning its [`Model`], and a
//! registry to load them by name.
//!
//! Every robot's doc comment gives the source of its numbers.

mod iiwa14;
mod laparoscopic;
mod panda;
mod planar;
mod puma560;
mod ur5;
mod wam;

pub use iiwa14::iiwa14;
pub use laparoscopic::{laparoscopic, LaparoscopicDims, LAPAROSCOPIC};
pub use panda::panda;
pub use planar::{planar3r, planar4r};
pub use puma560::puma560;
pub use ur5::ur5;
pub use wam::{wam, wam_barrett, WAM_A, WAM_D3, WAM_D5, WAM_D7};

use super::Model;
use crate::error::{Error, Result};

/// A built-in robot: its name and its constructor.
type Entry = (&'static str, fn() -> Model);

/// Every built-in robot, sorted by name.
const REGISTRY: &[Entry] = &[
    ("iiwa14", iiwa14),
    ("laparoscopic", laparoscopic),
    ("panda", panda),
    ("planar3r", planar3r),
    ("planar4r", planar4r),
    ("puma560", puma560),
    ("ur5", ur5),
    ("wam", wam),
    ("wam_barrett", wam_barrett),
];

/// Names of every built-in robot, sorted.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|(name, _)| *name).collect()
}

/// Loads a built-in robot by name; [`Error::UnknownRobot`] lists the valid names.
pub fn load(name: &str) -> Result<Model> {
    REGISTRY
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, build)| build())
        .ok_or_else(|| Error::UnknownRobot {
            name: name.to_string(),
            valid: names().into_iter().map(String::from).collect(),
        })
}

/// Every built-in robot, in name order (for tests and benchmarks).
pub fn all() -> Vec<Model> {
    REGISTRY.iter().map(|(_, build)| build()).collect()
}

/// Builds a DH robot whose table is known to be valid (built-ins only).
fn built_in(
    name: &str,
    convention: super::dh::Convention,
    rows: &[super::dh::DhRow],
    names: &[&str],
) -> Model {
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    super::dh::from_dh(
        name,
        convention,
        rows,
        &names,
        super::Transform::identity(),
        super::Transform::identity(),
    )
    .expect("built-in DH tables are valid")
}
