"""Continuous (unbounded revolute) joints come back within half a turn of the
start: in (q0 - pi, q0 + pi], so (-pi, pi] from the default start, by every
solver path (ik, ik_batch, ik_trajectory: there nearest to the previous
waypoint), thesis methods and auto alike (issue 12, item 9)."""

import numpy as np
import pytest

import smoothik as sik

URDF = """<robot name="yaw_pitch_roll">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
  <joint name="yaw" type="continuous">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="end" type="fixed">
    <parent link="l3"/><child link="tip"/><origin xyz="0.25 0 0"/>
  </joint>
</robot>"""

CONTINUOUS = [0, 2]
#: A generous wall-clock cap for auto (its restart budget ends every search).
CAP = {"time_budget": 60.0}


@pytest.fixture(scope="module")
def arm():
    robot = sik.Robot.from_urdf(URDF)
    assert np.isinf(robot.limits[CONTINUOUS]).all()
    return robot


def _goals(arm, count, seed):
    """Reachable positions: FK of configurations with the continuous joints far
    outside (-pi, pi], so that an unwrapped answer would show."""
    rng = np.random.default_rng(seed)
    qs = np.column_stack(
        [rng.uniform(-9, 9, count), rng.uniform(-1.8, 1.8, count), rng.uniform(-9, 9, count)]
    )
    return np.array([arm.fk(q)[:3, 3] for q in qs])


def _within_half_a_turn(q, q0):
    d = np.asarray(q)[..., CONTINUOUS] - np.asarray(q0)[..., CONTINUOUS]
    return bool(np.all((d > -np.pi - 1e-12) & (d <= np.pi + 1e-12)))


@pytest.mark.parametrize("method", ["auto", "dls", "smooth"])
def test_ik_returns_continuous_joints_nearest_to_q0(arm, method):
    """From the default start (0 for a continuous joint) in (-pi, pi]; from a
    start 6 rad away, within half a turn of it; FK meets the tolerance."""
    for goal in _goals(arm, 20, 1):
        for q0 in (None, np.array([6.0, 0.2, -6.0])):
            res = arm.ik(goal, method=method, q0=q0, params=CAP if method == "auto" else None)
            start = arm.middle() if q0 is None else q0
            assert _within_half_a_turn(res.q, start), (method, res.q, start)
            pos, _ = arm.goal_distance(goal, res.q)
            assert pos == res.position_error
            if res.converged:
                assert pos <= 1e-5


def test_ik_batch_wraps_every_answer(arm):
    """Every row of a batch, with one start or one start per goal."""
    goals = _goals(arm, 40, 2)
    batch = arm.ik_batch(goals, params=CAP)
    assert batch.converged.all()
    assert _within_half_a_turn(batch.q, np.zeros(3))
    starts = np.tile([-5.0, 0.0, 4.0], (len(goals), 1))
    batch = arm.ik_batch(goals, q0=starts, params=CAP)
    assert _within_half_a_turn(batch.q, starts)


def test_ik_trajectory_stays_nearest_to_the_previous_waypoint(arm):
    """A path that winds the yaw joint three turns: each waypoint within half a
    turn of the previous one, so the yaw keeps winding past pi (no jump of 2 pi)."""
    t = np.linspace(0, 3 * 2 * np.pi, 120)
    qs = np.column_stack([t, 0.5 + 0 * t, 0.8 + 0 * t])
    poses = np.array([arm.fk(q)[:3, 3] for q in qs])
    path = arm.ik_trajectory(poses, q0=[0.0, 0.5, 0.8], params=CAP)
    assert path.converged.all()
    assert _within_half_a_turn(path.q[1:], path.q[:-1])
    assert len(path.switches) == 0
    assert path.q[-1, 0] > 5 * np.pi
