"""The defaults a new user meets (issue 12, items 1, 2, 10, 11): ``auto`` is
the default method of ik, ik_batch and ik_trajectory, with one default
tolerance (1e-5 m, 1e-4 rad); the tolerance passed is the tolerance used;
pose goals on a 5-DOF arm are solved in the least-squares sense; a single
(4, 4) pose is a batch of one."""

import inspect

import numpy as np
import pytest

import smoothik as sik

#: A generous wall-clock cap, so that auto's deterministic budget (restarts)
#: ends every search here, also on a loaded machine (as the cargo tests do).
CAP = {"time_budget": 60.0}


def _signature_defaults(func) -> dict:
    """Defaults from the text signature PyO3 gives the method."""
    sig = inspect.signature(func)
    return {k: p.default for k, p in sig.parameters.items() if p.default is not p.empty}


@pytest.mark.parametrize("name", ["ik", "ik_batch", "ik_trajectory"])
def test_auto_and_one_tolerance_are_the_defaults_everywhere(name):
    """The same defaults on every entry point, in the signature and in the stub."""
    defaults = _signature_defaults(getattr(sik.Robot, name))
    assert defaults["method"] == "auto"
    assert (defaults["tol"], defaults["tol_orientation"]) == (1e-5, 1e-4)
    doc = getattr(sik.Robot, name).__doc__
    assert "1e-5" in doc and "1e-4" in doc and "auto" in doc


def test_the_default_method_is_auto():
    """robot.ik(goal) gives exactly what method="auto" gives."""
    panda = sik.robots.panda()
    goal = panda.fk(panda.middle() + 0.25)
    a, b = panda.ik(goal, params=CAP), panda.ik(goal, method="auto", params=CAP)
    assert a.converged and a.params == b.params
    np.testing.assert_array_equal(a.q, b.q)


def test_the_tolerance_passed_is_the_tolerance_used():
    """auto stops at a loose tolerance (earlier, fewer iterations) and honours a
    tight one; before, it could only tighten its built-in 1e-5 m / 1e-4 rad.
    The UR5's closed-form answer is exact whatever the tolerance, so the numeric
    search is measured with analytic="seeds"; kinematics alone (random goals
    may have no self-collision-free answer)."""
    ur5 = sik.robots.ur5()
    seeds = {**CAP, "analytic": "seeds"}
    ur5 = ur5.with_collision(None)
    rng = np.random.default_rng(3)
    lo, hi = ur5.limits[:, 0], ur5.limits[:, 1]
    loose_iter = default_iter = looser = 0
    for _ in range(10):
        goal = ur5.fk(rng.uniform(lo, hi))
        q0 = rng.uniform(lo, hi)
        loose = ur5.ik(goal, q0=q0, tol=1e-2, tol_orientation=1e-1, params=seeds)
        assert loose.converged
        assert loose.position_error <= 1e-2 and loose.orientation_error <= 1e-1
        looser += loose.position_error > 1e-5 or loose.orientation_error > 1e-4
        loose_iter += loose.iterations
        default_iter += ur5.ik(goal, q0=q0, params=seeds).iterations
        tight = ur5.ik(goal, q0=q0, tol=1e-9, tol_orientation=1e-8, params=seeds)
        assert tight.converged and tight.position_error <= 1e-9
        assert tight.orientation_error <= 1e-8
    assert looser > 0 and loose_iter < default_iter
    goals = np.array([ur5.fk(rng.uniform(lo, hi)) for _ in range(5)])
    batch = ur5.ik_batch(goals, tol=1e-2, tol_orientation=1e-1, params=seeds)
    assert batch.converged.all() and (batch.position_error <= 1e-2).all()


def test_a_single_pose_is_a_batch_of_one():
    """ik_batch(T) with T of shape (4, 4): one answer, equal to ik_batch([T])."""
    panda = sik.robots.panda()
    T = panda.fk(panda.middle() + 0.2)
    one = panda.ik_batch(T, params=CAP)
    assert one.q.shape == (1, 7) and one.converged.all()
    np.testing.assert_array_equal(one.q, panda.ik_batch(T[None], params=CAP).q)


def _arm5():
    """A 5R arm like the SO-101: yaw, three pitches, wrist roll (standard DH, m)."""
    rows = [
        [0.0, np.pi / 2, 0.1, 0.0],
        [0.2, 0.0, 0.0, 0.0],
        [0.2, 0.0, 0.0, 0.0],
        [0.0, np.pi / 2, 0.0, 0.0],
        [0.0, 0.0, 0.1, 0.0],
    ]
    return sik.Robot.from_dh(rows, joint_types="RRRRR", limits=[[-2.5, 2.5]] * 5, name="arm5")


def test_pose_goals_on_a_5_dof_arm():
    """Reachable full poses (FK of random configurations) are met by auto
    (all of 100 here), in ik and ik_batch; an unreachable pose (a reachable one
    turned 0.3 rad) comes back converged False with an error no larger than a
    known configuration's, and no TaskMismatchError."""
    arm = _arm5()
    rng = np.random.default_rng(8)
    qs = rng.uniform(-2.5, 2.5, (100, 5))
    goals = np.array([arm.fk(q) for q in qs])
    batch = arm.ik_batch(goals, params=CAP)
    assert batch.converged.sum() >= 99, batch.converged.sum()
    assert (batch.position_error[batch.converged] <= 1e-5).all()
    assert (batch.orientation_error[batch.converged] <= 1e-4).all()
    for q in batch.q[batch.converged]:
        assert arm.within_limits(q)
    res = arm.ik(goals[0], params=CAP)
    assert res.converged
    c, s = np.cos(0.3), np.sin(0.3)
    turn = np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    for T, q_true in zip(goals[:10], qs[:10], strict=False):
        goal = T @ turn  # about the tool's x axis
        res = arm.ik(goal, params=CAP)
        if res.converged:  # only if the turned pose is reachable after all
            continue
        assert res.status == "budget" and res.within_limits
        kp, kr = arm.goal_distance(goal, q_true)
        best = res.position_error**2 + res.orientation_error**2
        assert best <= (kp**2 + kr**2) * (1 + 1e-6)
