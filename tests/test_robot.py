"""Robot: FK, frames, Jacobians, task errors and criteria on numpy arrays."""

import numpy as np
import pytest

import smoothik as sik
from conftest import random_config


def fd_jacobian(robot: sik.Robot, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central finite differences of FK: linear velocity and vee(dR R^T)."""
    J = np.zeros((6, robot.dof))
    R = robot.fk(q)[:3, :3]
    for k in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[k] = h
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        J[:3, k] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ R.T
        J[3:, k] = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
    return J


def test_shapes(robot, rng):
    """fk is (4, 4), fk_frames (n + 1, 4, 4) starting at the base, jacobian (6, n)."""
    q = random_config(robot, rng)
    assert robot.fk(q).shape == (4, 4)
    frames = robot.fk_frames(q)
    assert frames.shape == (robot.dof + 1, 4, 4)
    np.testing.assert_allclose(frames[0], robot.base)
    assert robot.jacobian(q).shape == (6, robot.dof)


def test_jacobian_matches_finite_differences(robot, rng):
    """The geometric Jacobian equals central differences of FK to 1e-6."""
    for _ in range(5):
        q = random_config(robot, rng)
        np.testing.assert_allclose(robot.jacobian(q), fd_jacobian(robot, q), atol=1e-6)


def test_task_jacobian_selects_rows():
    """Task Jacobians keep the rows of their task, scaled by the weights."""
    wam = sik.robots.wam()
    q = np.full(7, 0.3)
    J = wam.jacobian(q)
    np.testing.assert_allclose(wam.task_jacobian(q, "position"), J[:3])
    np.testing.assert_allclose(wam.task_jacobian(q, "planar_pose"), J[[0, 1, 5]])
    Jw = wam.task_jacobian(q, "pose", position_weight=2.0, orientation_weight=0.5)
    np.testing.assert_allclose(Jw, np.vstack([2 * J[:3], 0.5 * J[3:]]))


def test_task_error_and_goal_distance():
    """Eq. (3) for position; the goal distance is zero at the goal and the geodesic angle off it."""
    wam = sik.robots.wam()
    q = np.full(7, 0.2)
    T = wam.fk(q)
    np.testing.assert_allclose(wam.task_error(T, q), np.zeros(6), atol=1e-12)
    assert wam.goal_distance(T, q) == pytest.approx((0.0, 0.0), abs=1e-12)
    target = T[:3, 3] + [0.1, 0.0, 0.0]
    np.testing.assert_allclose(wam.task_error(target, q), [0.1, 0.0, 0.0], atol=1e-12)
    c, s = np.cos(0.3), np.sin(0.3)
    Rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    _, rot = wam.goal_distance(Rz @ T, q)
    assert rot == pytest.approx(0.3, abs=1e-12)
    planar = sik.robots.planar4r()
    assert planar.task_error([1.0, 0.0], np.zeros(4)).shape == (2,)
    assert planar.task_error([1.0, 0.0, 0.0], np.zeros(4)).shape == (3,)


def test_criteria_gradients_match_finite_differences(robot, rng):
    """Manipulability, eq. (6) potential and centring gradients match central differences."""
    q = random_config(robot, rng)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    q = np.clip(q, lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))
    h = 1e-6
    for f, g in [
        (robot.manipulability, robot.manipulability_gradient),
        (robot.joint_limit_potential, robot.joint_limit_potential_gradient),
        (robot.joint_centring, robot.joint_centring_gradient),
    ]:
        fd = np.array([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(robot.dof)])
        np.testing.assert_allclose(g(q), fd, rtol=1e-4, atol=1e-6)
    assert robot.joint_limit_potential(robot.middle()) <= robot.joint_limit_potential(q)


def test_from_dh_standard_and_modified_agree(rng):
    """A standard DH table and its modified equivalent give the same FK."""
    std = np.array([[0.4, 0.3, 0.1, 0.0], [0.3, -0.7, 0.0, 0.2], [0.2, 1.1, 0.05, 0.0]])
    mod = std.copy()
    mod[:, 0] = [0.0, *std[:-1, 0]]
    mod[:, 1] = [0.0, *std[:-1, 1]]
    a, alpha = std[-1, 0], std[-1, 1]
    c, s = np.cos(alpha), np.sin(alpha)
    tool = np.array([[1, 0, 0, a], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    r2 = sik.Robot.from_dh(
        mod, convention="modified", joint_types="RPR", tool=tool, limits=[[-3, 3]] * 3
    )
    with pytest.raises(sik.JointLimitsNonFiniteError):
        sik.Robot.from_dh(std, joint_types="RPR", limits=None)
    r1 = sik.Robot.from_dh(std, joint_types="RPR", limits=[[-3, 3]] * 3)
    for _ in range(20):
        q = rng.uniform(-1, 1, 3)
        np.testing.assert_allclose(r1.fk(q), r2.fk(q), atol=1e-12)


def test_prismatic_joint_moves_tool_along_axis():
    """A prismatic joint moves the tool along its axis by exactly its value."""
    lap = sik.robots.laparoscopic()
    q = lap.middle()
    dq = np.zeros(lap.dof)
    dq[0] = 0.07
    axis = lap.fk_frames(q)[1][:3, 2]
    np.testing.assert_allclose(lap.fk(q + dq)[:3, 3] - lap.fk(q)[:3, 3], 0.07 * axis, atol=1e-12)


def test_base_and_tool_compose():
    """with_base and with_tool multiply on the left and right of the chain."""
    wam = sik.robots.wam()
    B = np.eye(4)
    B[:3, 3] = [0.1, 0.2, 0.3]
    Tt = np.eye(4)
    Tt[2, 3] = 0.05
    q = np.full(7, 0.4)
    np.testing.assert_allclose(wam.with_base(B).with_tool(Tt).fk(q), B @ wam.fk(q) @ Tt, atol=1e-12)
