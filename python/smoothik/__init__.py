"""smoothik: smooth inverse kinematics for serial redundant robots.

A Rust core (forward kinematics, geometric Jacobians, task errors, redundancy
criteria, and the IK methods of the thesis *Smooth Inverse Kinematics
Algorithms for Serial Redundant Robots*) with a numpy API.

Units: metres and radians. Poses are (4, 4) homogeneous transforms in the world
frame; Jacobians are (6, n) with rows [v; w] in world axes.

>>> import smoothik as sik
>>> robot = sik.robots.wam()
>>> round(float(robot.fk([0.0] * 7)[2, 3]), 6)
0.91
"""

from smoothik import analytic, path, robots
from smoothik import collision as collision
from smoothik import control as control
from smoothik._core import (
    AnalyticNotApplicableError,
    BatchResult,
    CancelledError,
    CollisionFileError,
    CollisionModelMismatchError,
    Controller,
    ControlParameterError,
    EmptyChainError,
    IkResult,
    InvalidAxisError,
    InvalidJointTypeError,
    InvalidLimitError,
    InvalidPathError,
    InvalidShapeError,
    JointLimitsInvertedError,
    JointLimitsNonFiniteError,
    MeshError,
    MjcfError,
    NonFiniteError,
    NotRigidTransformError,
    ParameterOutOfRangeError,
    PathResult,
    PathTooLargeError,
    Robot,
    Scene,
    SmoothikError,
    TaskMismatchError,
    Trace,
    TrajectoryResult,
    UnknownConventionError,
    UnknownFrameError,
    UnknownLinkError,
    UnknownMethodError,
    UnknownMjcfNameError,
    UnknownObjectError,
    UnknownParameterError,
    UnknownRobotError,
    UnknownShapeTypeError,
    UnknownTaskError,
    UrdfError,
    WrongLengthError,
    WrongShapeError,
    __version__,
    task_names,
)
from smoothik._core import method_list as methods

__all__ = [
    "AnalyticNotApplicableError",
    "BatchResult",
    "CancelledError",
    "CollisionFileError",
    "CollisionModelMismatchError",
    "ControlParameterError",
    "Controller",
    "EmptyChainError",
    "IkResult",
    "InvalidAxisError",
    "InvalidJointTypeError",
    "InvalidLimitError",
    "InvalidPathError",
    "InvalidShapeError",
    "JointLimitsInvertedError",
    "JointLimitsNonFiniteError",
    "MeshError",
    "MjcfError",
    "NonFiniteError",
    "NotRigidTransformError",
    "ParameterOutOfRangeError",
    "PathResult",
    "PathTooLargeError",
    "Robot",
    "Scene",
    "SmoothikError",
    "TaskMismatchError",
    "Trace",
    "TrajectoryResult",
    "UnknownConventionError",
    "UnknownFrameError",
    "UnknownLinkError",
    "UnknownMethodError",
    "UnknownMjcfNameError",
    "UnknownObjectError",
    "UnknownParameterError",
    "UnknownRobotError",
    "UnknownShapeTypeError",
    "UnknownTaskError",
    "UrdfError",
    "WrongLengthError",
    "WrongShapeError",
    "__version__",
    "analytic",
    "methods",
    "path",
    "robots",
    "task_names",
]

# Last: the viewer's modules use the names above. A module, so not in __all__.
from smoothik import viewer  # noqa: F401
