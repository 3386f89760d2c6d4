//! One Python exception class per Rust error variant, all subclasses of
//! `smoothik.SmoothikError`, itself a subclass of `ValueError`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::{create_exception, PyErr};
use smoothik::Error;

create_exception!(
    smoothik,
    SmoothikError,
    PyValueError,
    "Base class of every smoothik error (a ValueError)."
);

/// Declares each exception class, the mapping from `Error::kind()` and the
/// registration function, from one table.
macro_rules! exceptions {
    ($(($kind:literal, $class:ident, $doc:literal)),* $(,)?) => {
        $(create_exception!(smoothik, $class, SmoothikError, $doc);)*

        /// Converts a core error into the Python exception of its variant.
        pub fn to_py(err: Error) -> PyErr {
            let message = message(&err);
            match err.kind() {
                $($kind => PyErr::new::<$class, _>(message),)*
                _ => PyErr::new::<SmoothikError, _>(message),
            }
        }

        /// Adds `SmoothikError` and every subclass to the module.
        pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
            let py = m.py();
            m.add("SmoothikError", py.get_type::<SmoothikError>())?;
            $(m.add(stringify!($class), py.get_type::<$class>())?;)*
            Ok(())
        }

        /// Names of every exception class (for the stub test).
        pub const EXCEPTION_NAMES: &[&str] = &["SmoothikError", $(stringify!($class)),*];
    };
}

exceptions! {
    ("NonFinite", NonFiniteError, "A value that must be finite is NaN or infinite."),
    ("WrongLength", WrongLengthError, "A vector or table has the wrong number of entries."),
    ("WrongShape", WrongShapeError, "An array has the wrong shape."),
    ("NotRigidTransform", NotRigidTransformError, "A 4x4 matrix is not a rigid transform."),
    ("JointLimitsInverted", JointLimitsInvertedError, "A joint's lower limit is not below its upper limit."),
    ("JointLimitsNonFinite", JointLimitsNonFiniteError, "A joint limit is NaN or infinite where finite limits are required."),
    ("InvalidAxis", InvalidAxisError, "A joint axis is zero or not finite."),
    ("EmptyChain", EmptyChainError, "A robot without joints."),
    ("InvalidJointType", InvalidJointTypeError, "A joint type letter other than 'R' or 'P'."),
    ("UnknownConvention", UnknownConventionError, "A DH convention other than 'standard' or 'modified'."),
    ("UnknownRobot", UnknownRobotError, "A built-in robot name that does not exist."),
    ("UnknownTask", UnknownTaskError, "A task-space name that does not exist."),
    ("TaskMismatch", TaskMismatchError, "A goal that does not fit the task or the robot."),
    ("UnknownMethod", UnknownMethodError, "An IK method id that does not exist."),
    ("UnknownParameter", UnknownParameterError, "A parameter the method does not have."),
    ("ParameterOutOfRange", ParameterOutOfRangeError, "A parameter or option outside its valid range."),
    ("Urdf", UrdfError, "A URDF document that cannot be used."),
    ("UnknownLink", UnknownLinkError, "A link name that does not exist in the URDF document."),
    ("Mjcf", MjcfError, "An MJCF (MuJoCo XML) model that cannot be used."),
    ("UnknownMjcfName", UnknownMjcfNameError, "A body, site or joint name that does not exist in the MJCF model."),
    ("AnalyticNotApplicable", AnalyticNotApplicableError, "An analytic solver applied to a robot it does not solve."),
    ("Cancelled", CancelledError, "A solve stopped by its cancellation hook (Python raises KeyboardInterrupt for Ctrl-C instead)."),
    ("InvalidPath", InvalidPathError, "A path of goals that path mode cannot take (fewer than two, mixed tasks)."),
    ("PathTooLarge", PathTooLargeError, "A path whose search would need more memory than allowed."),
    ("UnknownFrame", UnknownFrameError, "A controller task names a frame the robot does not have."),
    ("ControlParameter", ControlParameterError, "A controller gain, weight, time step or option outside its range."),
    ("InvalidLimit", InvalidLimitError, "A controller limit that cannot be met (zero, negative or NaN, wrong length)."),
    ("Mesh", MeshError, "A mesh file that is missing, unreadable, too large, of an unknown format or invalid."),
    ("InvalidShape", InvalidShapeError, "A collision shape with an impossible size (radius <= 0, box side <= 0, zero normal)."),
    ("UnknownShapeType", UnknownShapeTypeError, "A collision file names a shape type it does not know."),
    ("UnknownObject", UnknownObjectError, "A scene object name the scene does not hold (or holds already)."),
    ("CollisionFile", CollisionFileError, "A collision file (proxy or scene YAML, SRDF, ACM) that cannot be read."),
    ("CollisionModelMismatch", CollisionModelMismatchError, "A collision model that does not fit the robot it is used with."),
}

/// A `ParameterOutOfRangeError` in the core's words (`{name} = {value} is
/// out of range: {reason}`), for values the core's `f64` field would print
/// badly: integers beyond 1e15 (a count of 10**20 as `1e20`, not its digits).
pub fn out_of_range(name: &str, value: impl std::fmt::Display, reason: &str) -> PyErr {
    PyErr::new::<ParameterOutOfRangeError, _>(format!("{name} = {value} is out of range: {reason}"))
}

/// A `ParameterOutOfRangeError` for a string option that is none of its
/// choices, listing them: `cost "bogus" is not a choice: "path_length" or
/// "largest_step"`.
pub fn unknown_choice(name: &str, got: &str, choices: &[&str]) -> PyErr {
    let listed: Vec<String> = choices.iter().map(|c| format!("{c:?}")).collect();
    let listed = match listed.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => "none".into(),
    };
    not_a_choice(name, got, &listed)
}

/// [`unknown_choice`] with the choices in words (`None, "centring" or a
/// callable q -> float`).
pub fn not_a_choice(name: &str, got: &str, listed: &str) -> PyErr {
    PyErr::new::<ParameterOutOfRangeError, _>(format!("{name} {got:?} is not a choice: {listed}"))
}

/// The text of `err`. An unknown option of a choice carries no number (its
/// value is NaN, and its reason says `must be one of ...`): it reads
/// `NAME: must be one of "a", "b", got "x"`, not `NAME = NaN ...`.
fn message(err: &Error) -> String {
    let choice = |value: &f64, reason: &str| value.is_nan() && reason.starts_with(CHOICE);
    match err {
        Error::ParameterOutOfRange {
            name,
            value,
            reason,
        } if choice(value, reason) => format!("{name}: {reason}"),
        Error::ControlParameter {
            field,
            value,
            reason,
        } if choice(value, reason) => format!("{field}: {reason}"),
        other => other.to_string(),
    }
}

/// How the reason of an unknown choice begins (the core's
/// `ParamSpec::range_text`).
const CHOICE: &str = "must be one of ";

/// `Result` alias of the bindings: core errors become their exception class.
pub trait IntoPyResult<T> {
    /// Maps the error to its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
