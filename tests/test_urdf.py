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


SMALL = DATA / "small"


def test_path_like_and_str_paths_give_the_same_robot():
    """from_urdf accepts os.PathLike (pathlib.Path) as well as str."""
    path = DATA / "panda" / "panda.urdf"
    a = sik.Robot.from_urdf(path, "panda_link0", "panda_link8")
    b = sik.Robot.from_urdf(str(path), "panda_link0", "panda_link8")
    q = a.middle()
    np.testing.assert_array_equal(a.fk(q), b.fk(q))
    with pytest.raises(TypeError, match=r"os\.PathLike"):
        sik.Robot.from_urdf(42)  # type: ignore[arg-type]


def test_non_kinematic_elements_are_ignored():
    """Empty <texture/>, bad visuals, transmissions, gazebo, unknown tags: no effect."""
    robot = sik.Robot.from_urdf(SMALL / "non_kinematic.urdf")
    assert robot.dof == 3
    np.testing.assert_allclose(robot.fk([0.0, 0.0, 0.0])[:3, 3], [0.5, 0.0, 0.3], atol=1e-12)


def test_a_second_axis_warns_and_the_first_is_used():
    with pytest.warns(UserWarning, match=r"j2.*second <axis> \(line 21\)"):
        robot = sik.Robot.from_urdf(SMALL / "two_axes.urdf")
    # j2 turns about y (the first axis): at j2 = pi/2 the tip points down.
    np.testing.assert_allclose(robot.fk([0.0, np.pi / 2, 0.0])[:3, 3], [0.3, 0.0, -0.3], atol=1e-12)


def test_parse_errors_name_the_joint_the_attribute_and_the_line():
    with pytest.raises(
        sik.UrdfError,
        match=r'<limit> \(line 20\) of <joint name="knee"> \(line 15\).*lower="-1.57."',
    ):
        sik.Robot.from_urdf(SMALL / "bad_float.urdf")


def test_mimic_option():
    path = SMALL / "mimic_off_chain.urdf"
    with pytest.warns(UserWarning, match="independent joint"):
        follow = sik.Robot.from_urdf(path, tip_link="right_tip")
    with pytest.warns(UserWarning, match="locked at 0.01"):
        lock = sik.Robot.from_urdf(path, tip_link="right_tip", mimic="lock")
    independent = sik.Robot.from_urdf(path, tip_link="right_tip", mimic="independent")
    assert (follow.dof, lock.dof, independent.dof) == (3, 2, 3)
    np.testing.assert_allclose(lock.fk([0.3, -0.6]), follow.fk([0.3, -0.6, 0.01]), atol=1e-12)
    with pytest.raises(sik.UrdfError, match="follow"):
        sik.Robot.from_urdf(path, mimic="mirror")


def test_follower_limits_bound_the_leader():
    """A follower past its own limit makes within_limits false.

    In mimic.urdf, follow = -0.5 lead + 0.25 must stay within [-1, 1].
    """
    with pytest.warns(UserWarning, match="narrowed"):
        robot = sik.Robot.from_urdf(SMALL / "mimic.urdf")
    assert robot.within_limits([-1.4, 0.0])
    assert not robot.within_limits([-1.8, 0.0])
    assert robot.limits[0, 0] == -1.5


def test_locked_joints_and_inverted_limits():
    with pytest.warns(UserWarning) as record:
        robot = sik.Robot.from_urdf(SMALL / "limits_locked.urdf")
    messages = " | ".join(str(w.message) for w in record)
    assert "fixed at 0.3" in messages and "without lower and upper" in messages, messages
    assert robot.dof == 2
    inverted = (
        (SMALL / "limits_locked.urdf")
        .read_text()
        .replace('lower="0.3" upper="0.3"', 'lower="1" upper="-1"')
    )
    with pytest.raises(sik.UrdfError, match="pybullet"):
        sik.Robot.from_urdf(inverted)


def test_xacro_asks_for_xacro_first():
    with pytest.raises(sik.UrdfError, match="run xacro first"):
        sik.Robot.from_urdf(SMALL / "xacro_only.urdf.xacro")


def test_only_regular_files_are_read():
    """/dev/zero would be read until memory runs out: it is refused at once."""
    for path in ["/dev/zero", "/"]:
        with pytest.raises(sik.UrdfError, match="not a regular file"):
            sik.Robot.from_urdf(path)


def test_long_name_lists_are_cut():
    links = "".join(f'<link name="l{i}"/>' for i in range(5000))
    with pytest.raises(sik.UnknownLinkError, match=r"\.\.\. and 4970 more") as info:
        sik.Robot.from_urdf(f'<robot name="many">{links}</robot>', base_link="nope")
    assert len(str(info.value)) < 1000
