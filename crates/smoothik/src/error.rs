//! The one error type of the crate.
//!
//! Every variant names the problem and carries the data needed to explain it.
//! The Python layer maps each variant to its own exception class (a subclass
//! of `ValueError`), so the variant names are part of the public API.

use thiserror::Error;

/// Result alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong when building a model or asking it a question.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// The field, e.g. `q[3]` or `base[1, 2]`.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A vector or table has the wrong number of entries.
    #[error("{what} has length {got}, expected {expected}")]
    WrongLength {
        /// The field, e.g. `q`.
        what: String,
        /// The length the model needs.
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// An array has the wrong shape (reported by the bindings for numpy input).
    #[error("{what} has shape {got}, expected {expected}")]
    WrongShape {
        /// The field, e.g. `goal`.
        what: String,
        /// The expected shape, e.g. `(4, 4)`.
        expected: String,
        /// The shape that was given.
        got: String,
    },
    /// A 4x4 matrix is not a rigid transform (rotation not orthonormal with
    /// determinant +1, or last row not `[0, 0, 0, 1]`).
    #[error("{what} is not a rigid transform: {reason}")]
    NotRigidTransform {
        /// The field, e.g. `tool`.
        what: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A joint's lower limit is not strictly below its upper limit.
    #[error("joint {joint}: lower limit {lower} must be below upper limit {upper}")]
    JointLimitsInverted {
        /// Joint name.
        joint: String,
        /// Lower limit [rad or m].
        lower: f64,
        /// Upper limit [rad or m].
        upper: f64,
    },
    /// A joint limit is NaN, or infinite where finite limits are required.
    #[error("joint {joint}: limits must be finite, got [{lower}, {upper}]")]
    JointLimitsNonFinite {
        /// Joint name.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A joint axis is zero or not finite.
    #[error("joint {joint}: axis must be a finite non-zero vector")]
    InvalidAxis {
        /// Joint name.
        joint: String,
    },
    /// A chain without joints was given.
    #[error("a robot needs at least one joint, the chain is empty")]
    EmptyChain,
    /// A joint type letter other than `R` or `P`.
    #[error("joint_types[{index}] is {got:?}: use 'R' (revolute) or 'P' (prismatic)")]
    InvalidJointType {
        /// Position in the joint-type string.
        index: usize,
        /// What was given.
        got: String,
    },
    /// A DH convention name other than `standard` or `modified`.
    #[error("unknown DH convention {got:?}: valid conventions are 'standard', 'modified'")]
    UnknownConvention {
        /// What was given.
        got: String,
    },
    /// A built-in robot name that does not exist.
    #[error("unknown robot {name:?}; valid robots: {}", list_names(valid.iter()))]
    UnknownRobot {
        /// What was asked for.
        name: String,
        /// Every valid name.
        valid: Vec<String>,
    },
    /// A task-space name that does not exist.
    #[error("unknown task {name:?}; valid tasks: {}", list_names(valid.iter()))]
    UnknownTask {
        /// What was asked for.
        name: String,
        /// Every valid name.
        valid: Vec<String>,
    },
    /// A goal of the wrong dimension for the task, or a task the robot cannot do.
    #[error("task mismatch: {reason}")]
    TaskMismatch {
        /// What does not fit.
        reason: String,
    },
    /// An IK method name that does not exist.
    #[error("unknown method {name:?}; valid methods: {}", list_names(valid.iter()))]
    UnknownMethod {
        /// What was asked for.
        name: String,
        /// Every valid method id.
        valid: Vec<String>,
    },
    /// A method parameter that the method does not have.
    #[error("method {method:?} has no parameter {name:?}; valid parameters: {}", list_names(valid.iter()))]
    UnknownParameter {
        /// Method id.
        method: String,
        /// The parameter given.
        name: String,
        /// Every valid parameter of the method.
        valid: Vec<String>,
    },
    /// A parameter or option outside its valid range.
    #[error("{name} = {} is out of range: {reason}", compact(*value))]
    ParameterOutOfRange {
        /// Parameter or option name.
        name: String,
        /// The value given.
        value: f64,
        /// The valid range in words.
        reason: String,
    },
    /// A URDF document that cannot be used.
    #[error("URDF: {reason}")]
    Urdf {
        /// What is wrong with the document.
        reason: String,
    },
    /// A link name that does not exist in a URDF document, an SRDF or a
    /// collision file.
    #[error("unknown link {name:?}; available links: {}", list_names(available.iter()))]
    UnknownLink {
        /// The link asked for.
        name: String,
        /// Every link of the document.
        available: Vec<String>,
    },
    /// An MJCF (MuJoCo XML) document that cannot be used.
    #[error("MJCF: {reason}")]
    Mjcf {
        /// What is wrong with the document.
        reason: String,
    },
    /// A body, site or joint name that does not exist in an MJCF document.
    #[error(
        "MJCF: unknown {kind} {name:?}; {}",
        close_names_text(kind, closest, *count)
    )]
    UnknownMjcfName {
        /// What was looked for: `body`, `site`, `body or site` or `joint`.
        kind: String,
        /// The name asked for.
        name: String,
        /// The few names of that kind closest to it (at most five).
        closest: Vec<String>,
        /// How many names of that kind the document has.
        count: usize,
    },
    /// An analytic solver applied to a robot it is not made for.
    #[error("analytic solver {solver:?} does not apply: {reason}")]
    AnalyticNotApplicable {
        /// Solver name.
        solver: String,
        /// Why it does not apply.
        reason: String,
    },
    /// A solve stopped because its cancellation hook asked it to
    /// ([`crate::solve::options::Cancel`]; Ctrl-C in Python).
    #[error("cancelled")]
    Cancelled,
    /// A path of goals that path mode cannot take: fewer than two goals, or
    /// goals of different tasks.
    #[error("invalid path: {reason}")]
    InvalidPath {
        /// What is wrong with it.
        reason: String,
    },
    /// A path whose ladder would need more memory than allowed.
    #[error(
        "a path of {waypoints} waypoints may need {needed} bytes, more than the limit of {limit}"
    )]
    PathTooLarge {
        /// Number of waypoints.
        waypoints: usize,
        /// Bytes the ladder may need.
        needed: usize,
        /// The limit \[bytes\].
        limit: usize,
    },
    /// A controller task names a frame the robot does not have.
    #[error("{field}: unknown frame {name:?}; the robot's frames: {}", list_names(valid.iter()))]
    UnknownFrame {
        /// The field, e.g. `tasks[0][1].frame`.
        field: String,
        /// The frame asked for.
        name: String,
        /// Every frame the robot has (`tool` and its joint names).
        valid: Vec<String>,
    },
    /// A controller setting (gain, weight, time step, option) outside its range.
    #[error("{field} = {}: {reason}", compact(*value))]
    ControlParameter {
        /// The field, e.g. `dt` or `tasks[0][0].gain`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must be.
        reason: String,
    },
    /// A controller limit that cannot be met (a zero, negative or NaN
    /// velocity or acceleration limit, a wrong number of entries).
    #[error("{field} = {}: {reason}", compact(*value))]
    InvalidLimit {
        /// The field, e.g. `velocity[2]`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must be.
        reason: String,
    },
    /// A mesh file that cannot be used: missing, not a regular file, larger
    /// than the limit, of an unknown format, unreadable, or with invalid
    /// contents (non-finite vertices, face indices out of range, no triangle).
    #[error("mesh {path:?}: {reason}")]
    Mesh {
        /// The file as given (or as resolved from a URDF `filename`).
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A collision shape with an impossible size: a negative or zero radius,
    /// a box with a side <= 0, a half-space with a zero normal.
    #[error("{what}: {reason}")]
    InvalidShape {
        /// The field, e.g. `scene object "table" size[2]`.
        what: String,
        /// What the value must be.
        reason: String,
    },
    /// A collision file names a shape type it does not know.
    #[error("{what}: unknown shape type {got:?} (known: {})", list_names(valid.iter()))]
    UnknownShapeType {
        /// Where, e.g. `scene.yaml: world.collision_objects[3].primitives[0].type`.
        what: String,
        /// The type given.
        got: String,
        /// The types that are read there.
        valid: Vec<String>,
    },
    /// A scene object name that the scene does not hold (or holds already).
    #[error("scene object {name:?}: {reason}")]
    UnknownObject {
        /// The name given.
        name: String,
        /// Why: not in the scene (listing the names it holds), or a duplicate.
        reason: String,
    },
    /// A collision file (proxy YAML, scene YAML, SRDF, ACM) that cannot be read.
    #[error("{what}: {reason}")]
    CollisionFile {
        /// The file or text and the place in it.
        what: String,
        /// What is wrong.
        reason: String,
    },
    /// A collision model that does not fit the robot it is used with.
    #[error("collision model does not fit robot {robot:?}: {reason}")]
    CollisionModelMismatch {
        /// The robot's name.
        robot: String,
        /// What differs.
        reason: String,
    },
}

/// A number for a message: as Rust prints it up to 1e15 in magnitude, in
/// scientific notation beyond (`1.8e308`, not 309 digits), NaN as `NaN`.
pub fn compact(value: f64) -> String {
    if value.is_finite() && value != 0.0 && !(1e-6..1e15).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// `closest bodies: "a", "b" (of 12)`: the tail of [`Error::UnknownMjcfName`].
fn close_names_text(kind: &str, closest: &[String], count: usize) -> String {
    if count == 0 {
        return format!("the document has no {kind} with a name");
    }
    if closest.is_empty() {
        return format!("no {kind} name is close to it (the document has {count})");
    }
    let quoted: Vec<String> = closest.iter().map(|n| format!("{n:?}")).collect();
    format!("closest: {} (of {count})", list_names(quoted))
}

impl Error {
    /// The variant's name, used by the bindings to pick the exception class.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::NonFinite { .. } => "NonFinite",
            Error::WrongLength { .. } => "WrongLength",
            Error::WrongShape { .. } => "WrongShape",
            Error::NotRigidTransform { .. } => "NotRigidTransform",
            Error::JointLimitsInverted { .. } => "JointLimitsInverted",
            Error::JointLimitsNonFinite { .. } => "JointLimitsNonFinite",
            Error::InvalidAxis { .. } => "InvalidAxis",
            Error::EmptyChain => "EmptyChain",
            Error::InvalidJointType { .. } => "InvalidJointType",
            Error::UnknownConvention { .. } => "UnknownConvention",
            Error::UnknownRobot { .. } => "UnknownRobot",
            Error::UnknownTask { .. } => "UnknownTask",
            Error::TaskMismatch { .. } => "TaskMismatch",
            Error::UnknownMethod { .. } => "UnknownMethod",
            Error::UnknownParameter { .. } => "UnknownParameter",
            Error::ParameterOutOfRange { .. } => "ParameterOutOfRange",
            Error::Urdf { .. } => "Urdf",
            Error::UnknownLink { .. } => "UnknownLink",
            Error::Mjcf { .. } => "Mjcf",
            Error::UnknownMjcfName { .. } => "UnknownMjcfName",
            Error::AnalyticNotApplicable { .. } => "AnalyticNotApplicable",
            Error::Cancelled => "Cancelled",
            Error::InvalidPath { .. } => "InvalidPath",
            Error::PathTooLarge { .. } => "PathTooLarge",
            Error::UnknownFrame { .. } => "UnknownFrame",
            Error::ControlParameter { .. } => "ControlParameter",
            Error::InvalidLimit { .. } => "InvalidLimit",
            Error::Mesh { .. } => "Mesh",
            Error::InvalidShape { .. } => "InvalidShape",
            Error::UnknownShapeType { .. } => "UnknownShapeType",
            Error::UnknownObject { .. } => "UnknownObject",
            Error::CollisionFile { .. } => "CollisionFile",
            Error::CollisionModelMismatch { .. } => "CollisionModelMismatch",
        }
    }
}

/// Checks that every entry of `values` is finite; `what` names the field.
pub fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::NonFinite {
            what: format!("{what}[{i}]"),
            value: values[i],
        }),
    }
}

/// Checks that `values` has `expected` entries; `what` names the field.
pub fn check_length(what: &str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(Error::WrongLength {
            what: what.to_string(),
            expected,
            got: values.len(),
        })
    }
}

/// Most names an error message lists; the rest are counted (`... and N more`).
pub const MAX_LISTED_NAMES: usize = 30;

/// `a, b, c`: the names an error message lists, at most
/// [`MAX_LISTED_NAMES`] of them, then `... and N more`, so that a message
/// about a document with millions of links stays short.
pub fn list_names<I>(names: I) -> String
where
    I: IntoIterator,
    I::IntoIter: ExactSizeIterator,
    I::Item: std::fmt::Display,
{
    let names = names.into_iter();
    let total = names.len();
    let mut text = names
        .take(MAX_LISTED_NAMES)
        .map(|n| n.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    if total > MAX_LISTED_NAMES {
        text.push_str(&format!(", ... and {} more", total - MAX_LISTED_NAMES));
    }
    text
}
