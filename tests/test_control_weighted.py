"""Weighted levels, the robot's own speed limits and step(out=) from Python.

A level is the weighted least-squares stack of its tasks (rows scaled by
sqrt(w / w_max)); checked against numpy's lstsq of the same stack, with the
Jacobian from finite differences of FK."""

import re
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from smoothik.control import Controller, Frame, Position, PositionLimit, Posture, VelocityLimit

DT = 0.01
DATA = Path(__file__).parent / "data" / "urdf"
Q = np.array([0.3, 0.6, -0.4, 1.2, 0.2, 0.5, -0.3])


def position_jacobian(robot, q, h=1e-6):
    """3 x n Jacobian of the tool position, by central differences of FK."""
    cols = []
    for k in range(len(q)):
        d = np.zeros(len(q))
        d[k] = h
        cols.append((robot.fk(q + d)[:3, 3] - robot.fk(q - d)[:3, 3]) / (2 * h))
    return np.array(cols).T


def test_a_position_and_a_posture_in_one_level_solve_the_weighted_least_squares():
    wam = sik.robots.wam()
    dp = np.array([0.04, -0.02, 0.03])
    ref = np.linspace(-0.3, 0.3, 7)
    w, gain = 0.2, 2.0
    level = [Position("tool", wam.fk(Q)[:3, 3] + dp), Posture(ref, gain=gain, weight=w)]
    ctl = Controller(wam, [level], [], inverse="pinv")
    got = ctl.step(Q, DT) * DT
    a = np.vstack([position_jacobian(wam, Q), np.sqrt(w) * np.eye(7)])
    b = np.concatenate([dp * DT, np.sqrt(w) * gain * (ref - Q) * DT])
    expected = np.linalg.lstsq(a, b, rcond=None)[0]
    assert np.allclose(got, expected, atol=1e-9)
    # The weighted normal equations hold.
    assert np.allclose(a.T @ (a @ got - b), 0.0, atol=1e-9)


def test_a_dominant_weight_leaves_the_first_task_alone_and_scaling_changes_nothing():
    wam = sik.robots.wam()
    frame = Frame("tool", wam.fk(Q + 0.05), gain=5.0)
    alone = Controller(wam, [[frame]], [PositionLimit()]).step(Q, DT)
    for ratio in (1e-6, 1e-10):
        elbow = Position("j4", [0.1, 0.2, 0.3], weight=ratio)
        mixed = Controller(wam, [[frame, elbow]], [PositionLimit()]).step(Q, DT)
        assert np.abs(mixed - alone).max() < 10 * np.sqrt(ratio)

    def level(c):
        return [
            Frame("tool", wam.fk(Q + 0.05), gain=5.0, weight=2 * c),
            Position("j4", [0.1, 0.2, 0.3], weight=0.5 * c),
            Posture(np.zeros(7), weight=0.1 * c),
        ]

    base = Controller(wam, [level(1.0)], [PositionLimit(), VelocityLimit(2.0)]).step(Q, DT)
    for c in (1e-3, 40.0):
        scaled = Controller(wam, [level(c)], [PositionLimit(), VelocityLimit(2.0)]).step(Q, DT)
        assert np.allclose(base, scaled, atol=1e-10)


def test_a_mixed_level_tracks_within_limits():
    panda = sik.robots.panda()
    q = panda.middle()
    goal = panda.fk(q + 0.3)
    ctl = Controller(
        panda,
        [[Frame("tool", goal, gain=5.0), Posture(q, weight=1e-4)]],
        [PositionLimit(), VelocityLimit()],
    )
    v = panda.velocity_limits
    lim = panda.limits
    for _ in range(600):
        dq = ctl.step(q, DT)
        assert np.all(np.abs(dq) <= v * (1 + 1e-12))
        q = q + dq * DT
        assert np.all(q >= lim[:, 0] - 1e-12) and np.all(q <= lim[:, 1] + 1e-12)
    assert np.linalg.norm(panda.fk(q)[:3, 3] - goal[:3, 3]) < 1e-3


def test_velocity_limits_come_from_the_urdf():
    path = DATA / "panda" / "panda.urdf"
    robot = sik.Robot.from_urdf(str(path), "panda_link0", "panda_link8")
    text = path.read_text()
    expected = []
    for name in robot.joint_names:
        block = text[text.index(f'<joint name="{name}"') :]
        block = block[: block.index("</joint>")]
        expected.append(float(re.search(r'velocity="([^"]+)"', block).group(1)))
    assert np.array_equal(robot.velocity_limits, expected)
    assert np.array_equal(sik.robots.panda().velocity_limits, expected)
    assert sik.robots.wam().velocity_limits is None
    xml = robot.to_urdf().replace('velocity="2.61"', 'velocity="0"')
    back = sik.Robot.from_urdf(xml)
    assert np.isinf(back.velocity_limits[4:]).all() and np.allclose(back.velocity_limits[:4], 2.175)
    slow = sik.robots.wam().with_velocity_limits([0.5] * 6 + [None])
    assert np.allclose(slow.velocity_limits[:6], 0.5) and np.isinf(slow.velocity_limits[6])
    with pytest.raises(sik.InvalidLimitError, match=r"velocity_limits\[1\]"):
        sik.robots.wam().with_velocity_limits([1.0, 0.0] + [1.0] * 5)


def test_velocity_limit_without_values_uses_the_robots_and_needs_them():
    wam = sik.robots.wam()
    with pytest.raises(sik.InvalidLimitError, match=r"limits\[1\]\.velocity"):
        Controller(wam, [Posture(np.zeros(7))], [PositionLimit(), VelocityLimit()])
    panda = sik.robots.panda()
    q = panda.middle()
    ctl = Controller(panda, [Frame("tool", panda.fk(q + 1.0), gain=50.0)], [VelocityLimit()])
    dq = ctl.step(q, DT)
    assert np.all(np.abs(dq) <= panda.velocity_limits * (1 + 1e-12))
    assert ctl.info["velocity_scale"] < 1.0


def test_step_writes_into_out_and_reads_any_array_like():
    wam = sik.robots.wam()
    ctl = Controller(wam, [[Frame("tool", wam.fk(Q + 0.1))], [Posture(Q)]], [PositionLimit()])
    out = np.full(7, np.nan)
    assert ctl.step(Q, DT, out=out) is out
    assert np.array_equal(out, ctl.step(list(Q), DT))
    q32 = Q.astype(np.float32)
    assert np.array_equal(ctl.step(q32, DT), ctl.step(q32.astype(np.float64), DT))
    strided = np.zeros(14)
    strided[::2] = Q
    assert np.array_equal(out, ctl.step(strided[::2], DT))
    with pytest.raises(sik.WrongLengthError, match="out"):
        ctl.step(Q, DT, out=np.zeros(6))
    with pytest.raises(sik.WrongLengthError, match="q"):
        ctl.step(Q[:6], DT)
    bad = Q.copy()
    bad[3] = np.inf
    with pytest.raises(sik.NonFiniteError, match=r"q\[3\]"):
        ctl.step(bad, DT)
