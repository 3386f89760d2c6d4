"""Hypothesis property tests over random configurations of every built-in robot."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import smoothik as sik

ROBOTS = {name: sik.robots.load(name) for name in sik.robots.names()}


@st.composite
def robot_and_q(draw):
    """A built-in robot and a configuration within its limits."""
    name = draw(st.sampled_from(sorted(ROBOTS)))
    robot = ROBOTS[name]
    q = [draw(st.floats(float(lo), float(hi))) for lo, hi in robot.limits]
    return robot, np.array(q)


@settings(max_examples=150, deadline=None)
@given(robot_and_q())
def test_rotations_stay_orthonormal(case):
    """Every frame's rotation is orthonormal with determinant 1 to 1e-12."""
    robot, q = case
    for T in [*robot.fk_frames(q), robot.fk(q)]:
        R = T[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert abs(np.linalg.det(R) - 1.0) < 1e-12
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


@settings(max_examples=100, deadline=None)
@given(robot_and_q())
def test_last_frame_and_tool_differ_by_fixed_transform(case):
    """The tool pose is the last joint frame times a constant (flange and tool)."""
    robot, q = case
    rel = np.linalg.inv(robot.fk_frames(q)[-1]) @ robot.fk(q)
    rel0 = np.linalg.inv(robot.fk_frames(robot.middle())[-1]) @ robot.fk(robot.middle())
    np.testing.assert_allclose(rel, rel0, atol=1e-9)


def natural_goal(robot, q):
    """The goal of `q` in the robot's natural task: planar position, position or full pose."""
    T = robot.fk(q)
    if robot.is_planar:
        return T[:2, 3], "planar_position"
    if robot.dof >= 6:
        return T, "pose"
    return T[:3, 3], "position"


@settings(max_examples=120, deadline=None)
@given(robot_and_q(), robot_and_q())
def test_auto_answers_are_confirmed_by_fk_within_limits(case, start):
    """auto reaches FK of any configuration from a random start within limits (1e-5 m,
    1e-4 rad) without collision checks; with the default self-collision check an
    answer is free by the proxies, or its status is "collision" or "budget"."""
    robot, q = case
    _, q0 = start
    if len(q0) != robot.dof:
        q0 = robot.middle()
    goal, task = natural_goal(robot, q)
    checked = robot.ik(goal, method="auto", q0=q0, task=task)
    if checked.converged and robot.collision is not None:
        assert checked.distance >= 0.0 and not robot.in_collision(checked.q)
    else:
        # Met only in collision, or not met within the budget by free states.
        assert checked.status in ("collision", "budget"), (robot.name, q, q0, checked)
    res = robot.ik(goal, method="auto", q0=q0, task=task, self_collision=False)
    assert res.converged and res.within_limits, (robot.name, q, q0, res)
    T = robot.fk(res.q)
    assert np.linalg.norm(T[:3, 3] - robot.fk(q)[:3, 3]) <= 1e-5
    if task == "pose":
        R = T[:3, :3].T @ goal[:3, :3]
        assert np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)) <= 1e-4
    lo, hi = np.array(robot.limits).T
    assert np.all(res.q >= lo - 1e-9) and np.all(res.q <= hi + 1e-9)
