"""The built-in robot zoo: names, loading, known poses."""

import inspect

import numpy as np
import pytest

import smoothik as sik
from smoothik import robots


def test_every_name_has_a_documented_function():
    """Each built-in has a function of the same name with a docstring, and names() is sorted."""
    names = robots.names()
    assert names == sorted(names)
    assert {"iiwa14", "laparoscopic", "panda", "planar3r", "planar4r", "puma560", "ur5"} <= set(
        names
    )
    for name in names:
        fn = getattr(robots, name)
        assert inspect.getdoc(fn)
        robot = fn()
        assert robot.name == name
        assert robot.dof == len(robot.joint_names) == len(robot.joint_types)


def test_unknown_name_lists_valid_ones():
    """load() of an unknown name raises UnknownRobotError (a ValueError) listing every name."""
    with pytest.raises(sik.UnknownRobotError) as info:
        robots.load("wam8")
    assert isinstance(info.value, ValueError)
    for name in robots.names():
        assert name in str(info.value)


def test_wam_tool_at_zero():
    """FK of the WAM at q = 0 puts the tool at z = 0.91 m (thesis section 4.4.3)."""
    T = robots.wam().fk(np.zeros(7))
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 0.91], atol=1e-12)


def test_limits_and_published_numbers():
    """Limits have shape (n, 2) and carry the thesis's and manufacturers' numbers."""
    wam = robots.wam()
    assert wam.limits.shape == (7, 2)
    np.testing.assert_allclose(wam.limits[3], [-0.9, 3.1])
    np.testing.assert_allclose(robots.wam_barrett().limits[4], [-4.76, 1.24])
    np.testing.assert_allclose(robots.planar4r().limits, [[-np.pi / 2, np.pi / 2]] * 4)
    assert robots.laparoscopic().joint_types == "P" + "R" * 9
    assert robots.planar4r().is_planar and not wam.is_planar
