"""Bad input raises a specific ValueError subclass naming the field; nothing panics."""

import numpy as np
import pytest

import smoothik as sik
from smoothik import _core


def test_every_exception_is_exported_and_a_value_error():
    """Each Rust error variant has an exception class, exported by the package."""
    for name in _core.exception_names():
        cls = getattr(sik, name)
        assert issubclass(cls, sik.SmoothikError)
        assert issubclass(cls, ValueError)
        assert cls.__module__ == "smoothik"


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_q(bad):
    """NaN or infinite joint values raise NonFiniteError naming the entry."""
    q = np.zeros(7)
    q[2] = bad
    with pytest.raises(sik.NonFiniteError, match=r"q\[2\]"):
        sik.robots.wam().fk(q)


def test_wrong_length_and_shape():
    """A q of the wrong length or dimension, a goal that is not 4x4."""
    wam = sik.robots.wam()
    with pytest.raises(sik.WrongLengthError, match="q has length 6, expected 7"):
        wam.jacobian(np.zeros(6))
    with pytest.raises(sik.WrongShapeError, match=r"\(7, 1\)"):
        wam.fk(np.zeros((7, 1)))
    with pytest.raises(sik.WrongShapeError, match="goal"):
        wam.task_error(np.eye(3), np.zeros(7))
    with pytest.raises(sik.TaskMismatchError):
        wam.task_error(np.zeros(5), np.zeros(7))


def test_not_rigid_transforms():
    """A tool or base matrix that is not a rigid transform is rejected, naming the field."""
    wam = sik.robots.wam()
    shear = np.eye(4)
    shear[0, 1] = 0.2
    with pytest.raises(sik.NotRigidTransformError, match="tool"):
        wam.with_tool(shear)
    bottom = np.eye(4)
    bottom[3, 0] = 1.0
    with pytest.raises(sik.NotRigidTransformError, match="base"):
        wam.with_base(bottom)
    nan = np.eye(4)
    nan[1, 3] = np.nan
    with pytest.raises(sik.NonFiniteError, match="base"):
        wam.with_base(nan)


def test_bad_dh_tables():
    """Inverted or non-finite limits, an empty chain, bad joint types and conventions."""
    rows = [[0.3, 0.0, 0.0, 0.0]]
    with pytest.raises(sik.JointLimitsInvertedError, match="joint1"):
        sik.Robot.from_dh(rows, limits=[[1.0, -1.0]])
    with pytest.raises(sik.JointLimitsNonFiniteError):
        sik.Robot.from_dh(rows, limits=[[-np.inf, 1.0]])
    with pytest.raises(sik.JointLimitsNonFiniteError):
        sik.Robot.from_dh(rows, limits=[[np.nan, 1.0]])
    with pytest.raises(sik.EmptyChainError):
        sik.Robot.from_dh(np.zeros((0, 4)))
    with pytest.raises(sik.InvalidJointTypeError):
        sik.Robot.from_dh(rows, joint_types="X")
    with pytest.raises(sik.WrongLengthError, match="joint_types"):
        sik.Robot.from_dh(rows, joint_types="RR")
    with pytest.raises(sik.UnknownConventionError, match="standard"):
        sik.Robot.from_dh(rows, convention="hartenberg")
    with pytest.raises(sik.NonFiniteError):
        sik.Robot.from_dh([[np.nan, 0, 0, 0]])
    with pytest.raises(sik.WrongShapeError, match="rows"):
        sik.Robot.from_dh([[0.3, 0.0, 0.0]])


def test_unknown_task_lists_valid_ones():
    """An unknown task name raises UnknownTaskError listing the valid names."""
    with pytest.raises(sik.UnknownTaskError) as info:
        sik.robots.wam().task_jacobian(np.zeros(7), "orientation")
    for name in sik.task_names():
        assert name in str(info.value)


@pytest.mark.parametrize("arg", ["max_iter", "stall_window"])
def test_counts_are_checked_as_values_and_typed(arg):
    """A negative count is a ParameterOutOfRangeError (a ValueError), never an
    OverflowError; a float or a string is a TypeError naming the type."""
    wam = sik.robots.wam()
    goal = wam.fk(wam.middle())
    with pytest.raises(sik.ParameterOutOfRangeError, match=arg):
        wam.ik(goal, **{arg: -1})
    for bad, kind in [(2.5, "float"), ("10", "str")]:
        with pytest.raises(TypeError, match=kind):
            wam.ik(goal, **{arg: bad})


def test_batch_nan_names_the_goal_and_the_coordinate():
    """goals[50][1, 3], not goal[1]; q0 rows likewise."""
    wam = sik.robots.wam()
    goals = np.array([wam.fk(wam.middle())] * 60)
    goals[50][1, 3] = np.nan
    with pytest.raises(sik.NonFiniteError, match=r"goals\[50\]\[1, 3\]"):
        wam.ik_batch(goals)
    q0 = np.zeros((60, 7))
    q0[3, 2] = np.inf
    with pytest.raises(sik.NonFiniteError, match=r"q0\[3\]\[2\]"):
        wam.ik_batch(goals[:1].repeat(60, axis=0), q0=q0)


def test_complex_and_choice_mistakes_are_type_errors():
    """Complex values are rejected, not truncated; a choice takes its option's name."""
    wam = sik.robots.wam()
    goal = wam.fk(wam.middle())
    with pytest.raises(TypeError, match="complex"):
        wam.ik(goal.astype(complex))
    with pytest.raises(TypeError, match="choice"):
        wam.ik(goal, method="auto", params={"mode": 1})
    with pytest.raises(sik.ParameterOutOfRangeError, match="integer"):
        wam.ik(goal, method="auto", params={"max_restarts": 2.5})
