"""URDF import and export from Python, on the real URDFs under tests/data/urdf."""

from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from conftest import random_config

DATA = Path(__file__).parent / "data" / "urdf"


def test_panda_urdf_matches_built_in(rng):
    """The imported Panda (link0 to link8) equals the built-in modified-DH Panda."""
    urdf = sik.Robot.from_urdf(str(DATA / "panda" / "panda.urdf"), "panda_link0", "panda_link8")
    builtin = sik.robots.panda()
    assert urdf.dof == 7
    np.testing.assert_allclose(urdf.limits, builtin.limits, atol=1e-4)
    for _ in range(20):
        q = random_config(builtin, rng)
        np.testing.assert_allclose(urdf.fk(q), builtin.fk(q), atol=1e-9)


def test_round_trip_of_every_built_in(robot, rng):
    """to_urdf then from_urdf keeps FK and limits."""
    back = sik.Robot.from_urdf(robot.to_urdf())
    assert back.dof == robot.dof
    np.testing.assert_allclose(back.limits, robot.limits)
    q = random_config(robot, rng)
    np.testing.assert_allclose(back.fk(q), robot.fk(q), atol=1e-12)


def test_tool_option_and_errors():
    """A tool transform is appended; bad documents raise specific errors."""
    path = str(DATA / "panda" / "panda.urdf")
    tool = np.eye(4)
    tool[2, 3] = 0.1
    a = sik.Robot.from_urdf(path, "panda_link0", "panda_link8")
    b = sik.Robot.from_urdf(path, "panda_link0", "panda_link8", tool=tool)
    q = a.middle()
    np.testing.assert_allclose(b.fk(q), a.fk(q) @ tool, atol=1e-12)
    with pytest.raises(sik.UnknownLinkError, match="panda_link0"):
        sik.Robot.from_urdf(path, "panda_link0", "no_such_link")
    with pytest.raises(sik.UrdfError):
        sik.Robot.from_urdf("<robot name='x'><link name='a'/>")
    with pytest.raises(sik.SmoothikError):
        sik.Robot.from_urdf("/no/such/file.urdf")
