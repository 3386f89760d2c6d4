"""Path mode from Python: Robot.ik_path, PathResult and smoothik.path."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import smoothik as sik
from smoothik.path import arc, circle, interpolate, line, slerp


def _start(robot):
    q = robot.middle().copy()
    if robot.name.lower().startswith(("iiwa", "ur5")):
        q[1] += 0.6
        q[3 if robot.dof == 7 else 2] += 0.9
    return q


def _circle(robot, q0, n=30, radius=0.04):
    p0 = robot.fk(q0)
    out = []
    for i in range(n):
        a = 2 * np.pi * i / (n - 1)
        p = p0.copy()
        p[:3, 3] += [radius * (np.cos(a) - 1), radius * np.sin(a), 0.0]
        out.append(p)
    return np.asarray(out)


@pytest.mark.parametrize("name", ["panda", "iiwa14", "ur5"])
def test_circle_is_reached_and_never_worse_than_greedy(name):
    robot = getattr(sik.robots, name)()
    q0 = _start(robot)
    poses = _circle(robot, q0)
    r = robot.ik_path(poses, q0=q0)
    assert r.q.shape[1] == robot.dof and len(r.rows) == len(poses)
    assert r.reached.all() and r.unreachable == []
    for k, row in enumerate(r.rows):
        assert r.source[row] == k
        assert np.allclose(robot.fk(r.q[row])[:3, 3], poses[k][:3, 3], atol=1e-4)
        assert robot.within_limits(r.q[row], 1e-9)
    assert np.all(np.diff(r.source) > 0)
    assert len(r.continuous) == len(r.q)
    assert int((~r.continuous).sum()) == len(r.reconfigurations)
    # Continuous steps are short and follow the segment within the precision.
    ok = r.continuous
    assert np.all(r.largest_step[ok] <= 0.25 + 1e-12)
    assert np.all(r.position_deviation[ok] <= 1e-3 + 1e-9)
    g = robot.ik_trajectory(poses, q0=q0)
    big = int((np.abs(np.diff(np.vstack([q0, r.q]), axis=0)).max(axis=1) > 0.25).sum())
    greedy_big = int((np.abs(np.diff(np.vstack([q0, g.q]), axis=0)).max(axis=1) > 0.25).sum())
    assert big <= greedy_big or len(r.reconfigurations) == 0


def test_bad_inputs_name_the_problem():
    robot = sik.robots.panda()
    q = robot.middle()
    pose = robot.fk(q)
    with pytest.raises(sik.InvalidPathError):
        robot.ik_path(np.zeros((0, 4, 4)))
    with pytest.raises(sik.InvalidPathError):
        robot.ik_path(pose[None])
    bad = np.array([pose, pose, pose])
    bad[2, 0, 3] = np.nan
    with pytest.raises(sik.NonFiniteError, match=r"poses\[2\]"):
        robot.ik_path(bad)
    skew = np.array([pose, pose])
    skew[1, 0, 0] = 2.0
    with pytest.raises(sik.NotRigidTransformError, match=r"poses\[1\]"):
        robot.ik_path(skew)
    with pytest.raises(sik.WrongLengthError):
        robot.ik_path(np.array([pose, pose]), q0=[0.0, 0.0])
    with pytest.raises(sik.PathTooLargeError):
        robot.ik_path(np.array([pose, pose]), memory_limit=10)
    with pytest.raises(sik.ParameterOutOfRangeError):
        robot.ik_path(np.array([pose, pose]), cost="fastest")


def test_unreachable_waypoint_is_reported_and_the_path_resumes():
    robot = sik.robots.panda()
    q0 = robot.middle()
    poses = _circle(robot, q0, n=12)
    poses[6] = poses[6].copy()
    poses[6][:3, 3] = [5.0, 0.0, 0.0]
    r = robot.ik_path(poses, q0=q0)
    assert r.unreachable == [6]
    assert not r.reached[6] and r.reached[7:].all() and r.reached[:6].all()


def test_budget_returns_a_flagged_path():
    robot = sik.robots.panda()
    q0 = robot.middle()
    poses = _circle(robot, q0, n=20)
    # Sub-steps of at most 1e-4 rad (64 of them a step): the reference paths
    # break, so the full ladder is searched and the budget runs out in it.
    r = robot.ik_path(poses, q0=q0, candidate_budget=1, max_step=1e-4)
    assert not r.complete and len(r.rows) == 20 and r.reached.all()
    # Followed continuously by the reference paths: no search, complete.
    r = robot.ik_path(poses, q0=q0, candidate_budget=1)
    assert r.complete and not r.reconfigurations


def test_interpolate_keeps_waypoints_and_bounds_steps():
    a = np.eye(4)
    b = np.eye(4)
    b[:3, 3] = [0.1, 0.0, 0.05]
    c = slerp(a, b, 1.0)
    assert np.allclose(c, b)
    w = interpolate([a, b], max_step=0.01, max_angle=0.02)
    assert np.allclose(w[0], a) and np.allclose(w[-1], b)
    steps = np.linalg.norm(np.diff(w[:, :3, 3], axis=0), axis=1)
    assert steps.max() <= 0.01 + 1e-12
    assert line(a, b).shape[0] >= 2
    ring = circle(b, [0.0, 0.0, 0.05], [0, 0, 1], max_step=0.01)
    assert np.allclose(ring[0], ring[-1])
    assert np.allclose(np.linalg.norm(ring[:, :2, 3], axis=1), 0.1)
    half = arc(b, [0.0, 0.0, 0.05], [0, 0, 1], np.pi)
    assert np.allclose(half[-1][:3, 3], [-0.1, 0.0, 0.05])
    with pytest.raises(ValueError):
        interpolate(np.zeros((2, 3, 3)))


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3),
    st.floats(0.05, 3.0),
    st.floats(0.01, 0.2),
)
def test_interpolate_rotation_steps_are_bounded(axis_angle, angle, max_angle):
    axis = np.asarray(axis_angle)
    if np.linalg.norm(axis) < 1e-3:
        return
    u = axis / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    b = np.eye(4)
    b[:3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)
    w = interpolate([np.eye(4), b], max_step=1.0, max_angle=max_angle)
    for p, q in itertools.pairwise(w):
        c = (np.trace(p[:3, :3].T @ q[:3, :3]) - 1) / 2
        assert np.arccos(np.clip(c, -1, 1)) <= max_angle + 1e-6  # arccos near 1: ~1e-7
    assert np.allclose(w[-1], b, atol=1e-9)


def test_the_path_is_the_same_on_any_number_of_threads():
    robot = sik.robots.panda()
    q0 = robot.middle()
    poses = _circle(robot, q0, n=40)
    one = robot.ik_path(poses, q0=q0, threads=1)
    two = robot.ik_path(poses, q0=q0, threads=2)
    assert np.array_equal(one.q, two.q) and one.complete and two.complete
    with pytest.raises(ValueError):
        robot.ik_path(poses, q0=q0, threads=0)


def test_position_goals_path_length_and_reconfiguration_fields():
    robot = sik.robots.panda()
    q0 = robot.middle()
    points = _circle(robot, q0, n=25)[:, :3, 3]
    r = robot.ik_path(points, q0=q0, task="position")
    assert r.reached.all() and not r.reconfigurations
    for k, row in enumerate(r.rows):
        assert np.linalg.norm(robot.fk(r.q[row])[:3, 3] - points[k]) <= 1e-5 * 1.01
    steps = np.diff(np.vstack([q0, r.q]), axis=0)
    assert np.isclose(r.path_length, np.linalg.norm(steps, axis=1).sum(), rtol=1e-12)
    assert np.allclose(r.largest_step, np.abs(steps).max(axis=1))
    # Breaks: sub-steps of at most 1e-4 rad cannot be verified (as in the budget test).
    r = robot.ik_path(_circle(robot, q0, n=8), q0=q0, candidate_budget=1, max_step=1e-4)
    assert r.reached.all() and len(r.reconfigurations) >= 1
    for c in r.reconfigurations:
        assert set(c) >= {"row", "waypoint", "reason", "established"}
        assert c["reason"] in ("joint_limit", "tracking_lost", "deviation")
        assert c["established"] in ("exhaustive", "analytic")
        assert not r.continuous[c["row"]] and r.rows[c["waypoint"]] == c["row"]


def test_goals_of_the_wrong_dimension_are_errors():
    robot = sik.robots.panda()
    with pytest.raises(sik.TaskMismatchError):
        robot.ik_path(np.zeros((3, 5)))
    with pytest.raises(ValueError):
        robot.ik_path(np.zeros((3, 3)), task="pose")


def _thesis_wam():
    """The thesis's WAM trajectory (section 6.2), 50 waypoints."""
    robot = sik.robots.wam()
    q0 = np.array([0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0])
    p0 = robot.fk(q0)
    poses = []
    for t in np.linspace(0.0, 1.0, 50):
        p = p0.copy()
        p[:3, 3] += [
            -0.05 * t,
            0.2 * t * np.cos(4 * np.pi * t),
            0.1 * np.sin(4 * np.pi * t),
        ]
        poses.append(p)
    return robot, q0, np.asarray(poses)


def test_self_motion_removes_the_wam_break_and_holds_the_pose():
    robot, q0, poses = _thesis_wam()
    r = robot.ik_path(poses, q0=q0)
    assert r.reconfigurations == []
    assert r.continuous.all() and r.reached.all()
    held = np.flatnonzero(r.self_motion)
    assert held.size > 0
    q = np.asarray(r.q)
    for i in held:
        k = int(r.source[i])
        assert r.source[i - 1] == k
        for t in np.linspace(0.0, 1.0, 17):
            qt = q[i - 1] + t * (q[i] - q[i - 1])
            p = robot.fk(qt)
            assert np.linalg.norm(p[:3, 3] - poses[k][:3, 3]) <= 1e-3
            assert robot.within_limits(qt)
    off = robot.ik_path(poses, q0=q0, self_motion=False)
    assert [c["waypoint"] for c in off.reconfigurations] == [24]
    assert off.reconfigurations[0]["self_motion"] is False
    assert not np.asarray(off.self_motion).any()


def _rigid_by_the_core(m: np.ndarray) -> bool:
    try:
        sik.robots.wam().ik(m, method="dls", max_iter=1)
    except sik.NotRigidTransformError:
        return False
    return True


@pytest.mark.parametrize("scale", [1e-8, 4e-7, 6e-7, 2e-6, 1e-4])
@pytest.mark.parametrize("where", ["rotation", "last_row", "reflection"])
def test_the_helpers_refuse_exactly_the_poses_the_core_refuses(scale, where):
    """The path helpers' rigid rule is the core's (NotRigidTransformError)."""
    m = np.eye(4)
    m[:3, 3] = [0.3, 0.1, 0.5]
    if where == "rotation":
        m[:3, :3] *= 1.0 + scale
    elif where == "last_row":
        m[3, 0] = scale * 1e-3
    else:
        m[:3, :3] = np.diag([1.0, 1.0, -1.0]) if scale > 1e-5 else m[:3, :3]
    core = _rigid_by_the_core(m)
    try:
        interpolate([np.eye(4), m])
        helper = True
    except sik.NotRigidTransformError:
        helper = False
    assert helper == core
    try:
        arc(m, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.1)
        assert core
    except sik.NotRigidTransformError:
        assert not core


def test_path_helper_errors_are_the_library_errors():
    b = np.eye(4)
    b[0, 3] = 1.0
    cases = [
        (lambda: interpolate([np.eye(4), b], max_step=1e-6), sik.ParameterOutOfRangeError),
        (lambda: interpolate([np.eye(4), b], max_step=float("nan")), sik.NonFiniteError),
        (lambda: interpolate([np.eye(4), b], max_angle=0.0), sik.ParameterOutOfRangeError),
        (lambda: arc(b, [0, 0, 0], [0, 0, 1], 1e9), sik.ParameterOutOfRangeError),
        (lambda: arc(b, [0, 0, 0], [0, 0, 1], np.pi, max_step=-1), sik.ParameterOutOfRangeError),
        (lambda: arc(b, [0, 0, 0], [0, 0, 0], np.pi), sik.InvalidAxisError),
        (lambda: arc(b, [0, 0, 0], [0, 0, 1], np.inf), sik.NonFiniteError),
        (lambda: circle(b, [0, 0], [0, 0, 1]), sik.WrongShapeError),
        (lambda: line(b, np.zeros((4, 4))), sik.NotRigidTransformError),
    ]
    for call, error in cases:
        with pytest.raises(error):
            call()
    # Every step stays within max_step; the work is counted before it is done.
    ring = arc(b, [0, 0, 0], [0, 0, 1], 2 * np.pi, max_step=1e-3)
    steps = np.linalg.norm(np.diff(ring[:, :3, 3], axis=0), axis=1)
    assert len(ring) <= sik.path.MAX_POSES and steps.max() <= 1e-3 + 1e-12
    assert np.allclose(ring[:, :3, :3], np.eye(3))  # orientation kept
    assert np.allclose(np.linalg.norm(ring[:, :2, 3], axis=1), 1.0)
