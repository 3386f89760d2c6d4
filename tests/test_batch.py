"""Robot.ik_batch and Robot.ik_trajectory: the same answers as one at a time,
FK-checked, and the thesis's WAM trajectory (section 6.2) followed."""

import json
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from conftest import random_config


def goals_of(robot, rng, n):
    """n reachable poses: FK of random configurations within the limits."""
    return np.array([robot.fk(random_config(robot, rng)) for _ in range(n)])


@pytest.mark.parametrize("name", ["panda", "iiwa14", "ur5", "wam"])
def test_auto_solves_reachable_goals_within_limits(name, rng):
    """`auto` returns, for every reachable pose, an answer within limits that FK
    confirms (kinematics alone: a random configuration's pose may have no
    self-collision-free answer, tests/test_solve_collision.py has those)."""
    robot = sik.robots.load(name)
    goals = goals_of(robot, rng, 40)
    res = robot.ik_batch(goals, method="auto", self_collision=False)
    assert len(res) == 40
    for i, T in enumerate(goals):
        pos, rot = robot.goal_distance(T, res.q[i])
        assert (pos, rot) == pytest.approx(
            (res.position_error[i], res.orientation_error[i]), abs=1e-12
        )
        if res.converged[i]:
            assert pos <= 1e-5 and rot <= 1e-4
            assert robot.within_limits(res.q[i], 1e-9)
    assert res.converged.mean() >= 0.95


def test_batch_equals_one_at_a_time(rng):
    """Batch answers equal single solves, whatever the thread count."""
    robot = sik.robots.panda()
    goals = goals_of(robot, rng, 12)
    seeds = np.array([random_config(robot, rng) for _ in range(12)])
    params = {"time_budget": 1.0, "max_restarts": 50}
    one = [
        robot.ik(T, method="auto", q0=s, params=params).q
        for T, s in zip(goals, seeds, strict=False)
    ]
    for threads in [1, 2]:
        res = robot.ik_batch(goals, q0=seeds, method="auto", threads=threads, params=params)
        np.testing.assert_array_equal(res.q, np.array(one))


def test_batch_of_planar_coordinates_and_bad_shapes():
    """(N, 2) goals for a planar arm; bad shapes and seed counts raise."""
    robot = sik.robots.planar4r()
    res = robot.ik_batch(np.array([[0.5, 0.3], [0.2, 0.6]]), q0=np.zeros(4), method="dls")
    assert res.q.shape == (2, 4)
    with pytest.raises(sik.WrongShapeError):
        robot.ik_batch(np.zeros(5), method="dls")
    with pytest.raises(sik.WrongLengthError):
        robot.ik_batch(np.array([[0.5, 0.3]]), q0=np.zeros((3, 4)), method="dls")


def test_thesis_wam_trajectory_is_followed_smoothly():
    """Section 6.2: x(t) = x0 + (-0.05 t, 0.2 t cos 4 pi t, 0.1 sin 4 pi t), 50 steps,
    orientation held; every waypoint reached within limits, with small joint jumps."""
    robot = sik.robots.wam()
    q0 = np.array([0, 0, 0, 2.2, 0, 0, 0.0])
    T0 = robot.fk(q0)
    poses = []
    for t in np.linspace(0, 1, 50):
        T = T0.copy()
        T[:3, 3] += [-0.05 * t, 0.2 * t * np.cos(4 * np.pi * t), 0.1 * np.sin(4 * np.pi * t)]
        poses.append(T)
    res = robot.ik_trajectory(np.array(poses), q0=q0, method="auto")
    assert res.q.shape == (50, 7)
    assert res.converged.all()
    for T, q in zip(poses, res.q, strict=False):
        pos, rot = robot.goal_distance(T, q)
        assert pos <= 1e-5 and rot <= 1e-4
        assert robot.within_limits(q, 1e-9)
    # A switch is a waypoint reached only by leaving the continuous branch:
    # a jump above the bound, or on the WAM a smaller one that the analytic
    # check proves to change band (waypoint 24, 0.33 rad). Large jumps that
    # were tracked continuously are not switches.
    above = [k for k, jump in enumerate(res.jumps) if jump > res.max_jump]
    assert res.switches == [24, 37, 47]
    # On the WAM each switch is classified by the analytic continuity check:
    # auto continues wherever a continuous path exists, so every switch left
    # is proven unavoidable, and every large unlisted jump is continuous.
    assert len(res.switch_reasons) == len(res.switches_proven) == len(res.switches)
    assert all(res.switches_proven)
    assert all(r == "no_continuous_path" for r in res.switch_reasons)
    for k in set(above) - set(res.switches):
        assert sik.analytic.wam_continuous(robot, res.q[k - 1], res.q[k])
    assert np.median(res.jumps) < 0.2


def test_recorded_hard_goals_are_reached():
    """tests/data/auto_hard_goals.json (shared with cargo): every goal reached
    within limits (kinematics alone, as the cargo side solves)."""
    doc = json.loads((Path(__file__).parent / "data" / "auto_hard_goals.json").read_text())
    assert len(doc["cases"]) >= 32
    for case in doc["cases"]:
        robot = sik.robots.load(case["robot"])
        goal = robot.fk(np.array(case["q_goal"]))
        q0, params = np.array(case["q0"]), {"time_budget": 60.0}
        res = robot.ik(goal, method="auto", q0=q0, params=params, self_collision=False)
        assert res.converged and res.within_limits, (case["robot"], res)
        pos, rot = robot.goal_distance(goal, res.q)
        assert pos <= 1e-5 and rot <= 1e-4


def test_empty_batches_and_trajectories_have_shape_zero_by_dof():
    """No goals give no answers, shaped (0, dof); goals with no coordinates are errors."""
    wam = sik.robots.wam()
    for goals in [np.zeros((0, 4, 4)), np.zeros((0, 3))]:
        res = wam.ik_batch(goals)
        assert len(res) == 0 and res.q.shape == (0, 7) and res.converged.shape == (0,)
    assert wam.ik_trajectory(np.zeros((0, 4, 4))).q.shape == (0, 7)
    for shape in [(5, 0), (5, 4, 0)]:
        with pytest.raises(sik.WrongShapeError, match=r"\(N, 4, 4\)"):
            wam.ik_batch(np.zeros(shape))


def test_batch_items_are_ik_results_and_results_pickle(rng):
    """batch[i] is the IkResult of goal i; every result class survives pickling."""
    import pickle

    panda = sik.robots.panda()
    goals = goals_of(panda, rng, 3)
    batch = panda.ik_batch(goals, method="auto")
    for i in range(-3, 3):
        item = batch[i]
        assert isinstance(item, sik.IkResult)
        np.testing.assert_array_equal(item.q, batch.q[i])
        assert item.status == batch.status[i]
    with pytest.raises(IndexError):
        batch[3]
    again = pickle.loads(pickle.dumps(batch))
    np.testing.assert_array_equal(again.q, batch.q)
    assert again.status == batch.status
    path = pickle.loads(pickle.dumps(panda.ik_trajectory(goals, method="auto")))
    assert path.q.shape == (3, 7)


def test_threads_are_checked_and_clamped():
    """threads beyond 1024 or below 1 are errors; above the core count they run on the cores."""
    wam = sik.robots.wam()
    goals = np.array([wam.fk(wam.middle())] * 2)
    for bad in [0, -1, 1025, 10**6]:
        with pytest.raises(sik.ParameterOutOfRangeError, match="threads"):
            wam.ik_batch(goals, threads=bad)
    np.testing.assert_array_equal(wam.ik_batch(goals, threads=1024).q, wam.ik_batch(goals).q)
