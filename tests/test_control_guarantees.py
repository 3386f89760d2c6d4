"""The controller's guarantees from Python (issue 26): the position, velocity
and acceleration limits hold together on every tick (the first from rest),
through ``step`` and ``step_batch``; a forked child steps a batch; threads
share one controller; ``step(q, dt, out=q)`` works. Bad inputs are probes of
tests/data/robustness_probes.json, Ctrl-C one of test_robustness.py's long calls."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import smoothik as sik
from smoothik.control import (
    AccelerationLimit,
    Controller,
    Frame,
    Position,
    PositionLimit,
    Posture,
    VelocityLimit,
)


def limits_of(mask: int, v: float, a: float) -> list:
    """The limits of a subset (bit 0 position, 1 velocity, 2 acceleration)."""
    out = []
    if mask & 1:
        out.append(PositionLimit())
    if mask & 2:
        out.append(VelocityLimit(v))
    if mask & 4:
        out.append(AccelerationLimit(a))
    return out


def tool_task(robot: sik.Robot, q: np.ndarray):
    pose = robot.fk(q)
    if robot.is_planar:
        return Position("tool", pose[:2, 3], gain=20.0)
    if robot.dof < 6:
        return Position("tool", pose[:3, 3], gain=20.0)
    return Frame("tool", pose, gain=20.0)


def check_tick(robot, mask, rates, q, prev, dq):
    """Every bound of `mask` on one tick (to rounding)."""
    dt, v, a = rates
    assert np.isfinite(dq).all()
    if mask & 2:
        assert np.abs(dq).max() <= v * (1 + 1e-12)
    if mask & 4:
        jump = np.abs(dq - prev)
        assert (jump <= a * dt * (1 + 1e-9) + 1e-12 * (1 + np.abs(prev))).all(), jump / (a * dt)
    if mask & 1:
        lim = robot.limits
        nxt = q + dq * dt
        tol = 1e-12 * (1 + np.abs(lim).max(axis=1))
        bounded = np.isfinite(lim).all(axis=1)
        assert (nxt[bounded] >= lim[bounded, 0] - tol[bounded]).all()
        assert (nxt[bounded] <= lim[bounded, 1] + tol[bounded]).all()


def place(robot, u, reach):
    lim = robot.limits
    mid = np.where(np.isfinite(lim).all(axis=1), lim.mean(axis=1), 0.0)
    half = np.where(np.isfinite(lim).all(axis=1), 0.5 * (lim[:, 1] - lim[:, 0]), 3.0)
    return mid + reach * u * half


@settings(max_examples=12, deadline=None)
@given(
    name=st.sampled_from(sik.robots.names()),
    dt=st.sampled_from([0.002, 0.01, 0.03]),
    v=st.sampled_from([0.5, 2.0, 6.0]),
    a=st.sampled_from([0.5, 5.0, 60.0]),
    seed=st.integers(0, 2**32 - 1),
)
def test_every_combination_of_limits_holds_through_step_and_step_batch(name, dt, v, a, seed):
    """Posture targets jumping up to a quarter of the range beyond the
    limits (gain 50) under a tool task; 3 robots in a batch, the first the
    same as the `step` stream (equal commands)."""
    robot = sik.robots.load(name)
    rng = np.random.default_rng(seed)
    n, ticks = robot.dof, 240
    refs = [place(robot, rng.uniform(-1, 1, n), 1.5) for _ in range(6)]
    starts = np.array([place(robot, rng.uniform(-1, 1, n), 0.95) for _ in range(3)])
    for mask in range(8):
        posture = Posture(refs[0], gain=50.0)
        ctl = Controller(robot, [[tool_task(robot, starts[0])], [posture]], limits_of(mask, v, a))
        batch = Controller(
            robot,
            [[tool_task(robot, starts[0])], [Posture(refs[0], gain=50.0)]],
            limits_of(mask, v, a),
        )
        q, qs = starts[0].copy(), starts.copy()
        prev, prevs = np.zeros(n), None
        for k in range(ticks):
            ref = refs[k * len(refs) // ticks]
            posture.set_target(ref)
            dq = ctl.step(q, dt)
            check_tick(robot, mask, (dt, v, a), q, prev, dq)
            out = batch.step_batch(qs, dt, targets=[None, np.tile(ref, (3, 1))], previous=prevs)
            for r in range(3):
                last = np.zeros(n) if prevs is None else prevs[r]
                check_tick(robot, mask, (dt, v, a), qs[r], last, out[r])
            np.testing.assert_array_equal(out[0], dq)
            q, qs, prev, prevs = q + dq * dt, qs + out * dt, dq, out


def test_the_first_tick_starts_from_rest():
    """a = 1 rad/s², dt = 0.01 s: no first command above 0.01 rad/s (was 2 rad/s)."""
    wam = sik.robots.wam()
    lim = [PositionLimit(), VelocityLimit(2.0), AccelerationLimit(1.0)]
    ctl = Controller(wam, [Frame("tool", wam.fk(np.ones(7)))], lim)
    dq = ctl.step(wam.middle(), 0.01)
    assert np.abs(dq).max() <= 0.01 + 1e-15 and np.abs(dq).max() > 0.009
    out = ctl.step_batch(np.tile(wam.middle(), (4, 1)), 0.01)
    np.testing.assert_array_equal(out, np.tile(dq, (4, 1)))


def test_the_wam_brakes_onto_its_upper_limits():
    """The issue's reproducer: a posture 1 rad beyond the upper limits (gain
    100) from mid-range with all three limits (was 145x the acceleration bound
    with step, 135x with step_batch)."""
    wam = sik.robots.wam()
    lim = wam.limits
    rates = (0.01, 2.0, 1.0)
    limits = [PositionLimit(), VelocityLimit(2.0), AccelerationLimit(1.0)]
    ctl = Controller(wam, [Posture(lim[:, 1] + 1.0, gain=100.0)], limits)
    batch = Controller(wam, [Posture(lim[:, 1] + 1.0, gain=100.0)], limits)
    q, qb = wam.middle(), wam.middle()[None, :]
    prev, prev_b = np.zeros(7), np.zeros((1, 7))
    for _ in range(1500):
        dq = ctl.step(q, 0.01)
        check_tick(wam, 7, rates, q, prev, dq)
        out = batch.step_batch(qb, 0.01, previous=prev_b)
        check_tick(wam, 7, rates, qb[0], prev_b[0], out[0])
        q, qb, prev, prev_b = q + dq * 0.01, qb + out * 0.01, dq, out
    assert np.abs(prev).max() < 1e-3
    assert (q > lim[:, 1] - 0.1 * (lim[:, 1] - lim[:, 0])).all()
    np.testing.assert_array_equal(q, qb[0])


FORK_CHILD = textwrap.dedent(
    """
    import multiprocessing as mp
    import numpy as np, smoothik as sik
    from smoothik.control import Controller, Frame, PositionLimit

    panda = sik.robots.panda()
    G = panda.fk(panda.middle() + 0.1)
    Q = panda.middle() + 0.01 * np.arange(64)[:, None] * np.ones(7)

    def make():
        return Controller(panda, [Frame("tool", G)], [PositionLimit()])

    parent = make().step_batch(Q, 0.01)

    def child(out):
        out.put((make().step_batch(Q, 0.01).tolist(), panda.ik_batch(np.array([G])).q.tolist()))

    ctx = mp.get_context("fork")
    out = ctx.Queue()
    p = ctx.Process(target=child, args=(out,))
    p.start()
    got, ik = out.get(timeout=45)
    p.join(45)
    assert p.exitcode == 0
    assert np.array_equal(np.array(got), parent)
    print("fork ok")
    """
)


@pytest.mark.skipif(sys.platform != "linux", reason="fork start method")
def test_a_forked_child_steps_a_batch_after_its_parent():
    """E1: the parent steps a 64-row batch, a fork-context child builds its own
    controller and steps 64 rows: an answer, the parent's (was: no answer in 45 s)."""
    res = subprocess.run(
        [sys.executable, "-c", FORK_CHILD], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0 and "fork ok" in res.stdout, res.stderr[-2000:]


def test_step_may_write_into_q():
    """E5: `step(q, dt, out=q)` reads q before it writes (was a PanicException)."""
    wam = sik.robots.wam()
    goal = wam.fk(wam.middle() + 0.2)
    ref = Controller(wam, [Frame("tool", goal)]).step(wam.middle(), 0.01)
    ctl = Controller(wam, [Frame("tool", goal)])
    q = wam.middle().copy()
    assert ctl.step(q, 0.01, out=q) is q
    np.testing.assert_array_equal(q, ref)
    view = np.zeros(7)
    view.flags.writeable = False
    with pytest.raises(ValueError, match="writable"):
        ctl.step(wam.middle(), 0.01, out=view)


def test_threads_share_one_controller():
    """E11: step_batch (and step) on one controller from 4 threads: every call
    answers, each the answer it gives alone (was: RuntimeError Already borrowed)."""
    wam = sik.robots.wam()
    goal = wam.fk(wam.middle() + 0.2)
    limits = [PositionLimit(), VelocityLimit(2.0), AccelerationLimit(10.0)]
    ctl = Controller(wam, [[Frame("tool", goal)], [Posture(wam.middle())]], limits)
    Q = wam.middle() + np.random.default_rng(3).uniform(-0.3, 0.3, (3000, 7))
    alone = ctl.step_batch(Q, 0.01)
    results, errors = [], []

    def batch():
        try:
            for _ in range(3):
                results.append(ctl.step_batch(Q, 0.01))
        except Exception as e:
            errors.append(e)

    def steps():
        try:
            for k in range(300):
                ctl.step(Q[k], 0.01)
        except Exception as e:
            errors.append(e)

    threads = [threading.Thread(target=batch) for _ in range(3)] + [threading.Thread(target=steps)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not errors, errors
    assert len(results) == 9
    for r in results:
        np.testing.assert_array_equal(r, alone)
