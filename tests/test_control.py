"""The controller from Python: tracking, limits as guarantees, targets
changed between ticks, batches in parallel, and bad input named."""

import numpy as np
import pytest

import smoothik as sik
from smoothik.control import (
    AccelerationLimit,
    Controller,
    Damping,
    Frame,
    JointCentring,
    Manipulability,
    Position,
    PositionLimit,
    Posture,
    VelocityLimit,
)

DT = 0.01


def run(ctl, q, ticks, dt=DT):
    qs, dqs = [], []
    for _ in range(ticks):
        dq = ctl.step(q, dt)
        q = q + dq * dt
        qs.append(q)
        dqs.append(dq)
    return np.array(qs), np.array(dqs)


def test_frame_task_reaches_a_reachable_target_within_limits():
    wam = sik.robots.wam()
    q0 = np.full(7, 0.2)
    goal = wam.fk(np.full(7, 0.5))
    ctl = Controller(
        wam, [[Frame("tool", goal, gain=5.0)], [Posture(q0)]], [PositionLimit(), VelocityLimit(1.5)]
    )
    qs, dqs = run(ctl, q0, 400)
    assert np.linalg.norm(wam.fk(qs[-1])[:3, 3] - goal[:3, 3]) < 1e-5
    assert np.abs(dqs).max() <= 1.5 + 1e-12
    lim = wam.limits
    assert np.all(qs >= lim[:, 0] - 1e-12) and np.all(qs <= lim[:, 1] + 1e-12)


def test_set_target_moves_the_goal_between_ticks():
    arm = sik.robots.planar4r()
    q = np.array([0.3, 0.4, 0.2, 0.1])
    task = Position("tool", arm.fk(q)[:2, 3], gain=5.0)
    ctl = Controller(arm, [task], [PositionLimit(), VelocityLimit(3.0)])
    assert np.allclose(ctl.step(q, DT), 0.0, atol=1e-9)
    new = arm.fk(q + 0.2)[:2, 3]
    task.set_target(new)
    assert np.allclose(task.target[:2], new)
    qs, _ = run(ctl, q, 600)
    assert np.linalg.norm(arm.fk(qs[-1])[:2, 3] - new) < 1e-5


def test_out_of_reach_target_saturates_without_nan_or_limit_violation():
    wam = sik.robots.wam()
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 1.0]
    limits = [PositionLimit(), VelocityLimit(2.0), AccelerationLimit(40.0)]
    ctl = Controller(
        wam, [[Frame("tool", far)], [JointCentring(gain=0.5), Damping(weight=0.1)]], limits
    )
    qs, dqs = run(ctl, np.zeros(7), 500)
    assert np.isfinite(dqs).all()
    assert np.abs(dqs).max() <= 2.0 + 1e-12
    assert np.abs(np.diff(dqs, axis=0)).max() <= 40.0 * DT + 1e-9
    lim = wam.limits
    assert np.all(qs >= lim[:, 0] - 1e-12) and np.all(qs <= lim[:, 1] + 1e-12)


def test_start_outside_the_limits_moves_back_without_error():
    wam = sik.robots.wam()
    q = np.zeros(7)
    q[3] = wam.limits[3, 1] + 0.4
    ctl = Controller(wam, [[Posture(np.zeros(7))]], [PositionLimit(), VelocityLimit(1.0)])
    qs, _ = run(ctl, q, 100)
    assert qs[-1, 3] <= wam.limits[3, 1] + 1e-12
    assert np.all(np.diff(qs[:, 3]) <= 1e-12)


def test_manipulability_task_raises_manipulability_in_the_null_space():
    arm = sik.robots.planar4r()
    q = np.array([0.0, 0.05, 0.05, 1.2])
    point = arm.fk(q)[:2, 3]
    ctl = Controller(
        arm,
        [[Position("tool", point)], [Manipulability(gain=5.0)]],
        [PositionLimit(), VelocityLimit(1.0)],
    )

    def w(q):
        j = arm.jacobian(q)[:2]
        return np.sqrt(np.linalg.det(j @ j.T))

    qs, _ = run(ctl, q, 500)
    assert w(qs[-1]) > 1.3 * w(q)
    assert np.linalg.norm(arm.fk(qs[-1])[:2, 3] - point) < 1e-4


def test_step_batch_matches_step_row_by_row():
    wam = sik.robots.wam()
    rng = np.random.default_rng(3)
    Q = rng.uniform(-0.5, 0.5, (16, 7))
    goals = np.array([wam.fk(q + 0.1) for q in Q])
    task = Frame("tool", goals[0])
    ctl = Controller(wam, [[task], [Damping()]], [PositionLimit(), VelocityLimit(2.0)])
    out = ctl.step_batch(Q, DT, targets=[goals])
    assert out.shape == (16, 7)
    assert np.array_equal(ctl.step_batch(Q, DT, targets=[None]), ctl.step_batch(Q, DT))
    for i in range(16):
        one = Controller(
            wam, [[Frame("tool", goals[i])], [Damping()]], [PositionLimit(), VelocityLimit(2.0)]
        )
        assert np.allclose(out[i], one.step(Q[i], DT), atol=1e-12)


def test_every_inverse_option_runs_and_is_named():
    arm = sik.robots.planar4r()
    q = np.full(4, 0.2)
    for name in ["smooth", "smooth_filter", "continuous", "pinv", "dls", "filtered"]:
        ctl = Controller(arm, [Position("tool", [1.0, 1.0])], inverse=name)
        assert ctl.inverse == name
        assert np.isfinite(ctl.step(q, DT)).all()
    assert set(ctl.info) == {
        "velocity_scale",
        "clamped",
        "sigma_min",
        "fallback",
        "collision_rows",
        "distance",
        "collision_yielded",
    }


@pytest.mark.parametrize(
    ("build", "error", "field"),
    [
        (
            lambda w: Controller(w, [Frame("hand", np.eye(4))]),
            sik.UnknownFrameError,
            "tasks[0][0].frame",
        ),
        (
            lambda w: Controller(w, [Frame("tool", np.eye(4), gain=-1.0)]),
            sik.ControlParameterError,
            "gain",
        ),
        (lambda w: Controller(w, [Damping(weight=-1.0)]), sik.ControlParameterError, "weight"),
        (
            lambda w: Controller(w, [Posture(np.zeros(7))], [VelocityLimit(0.0)]),
            sik.InvalidLimitError,
            "velocity[0]",
        ),
        (lambda w: Controller(w, [Posture(np.zeros(6))]), sik.WrongLengthError, "target"),
        (lambda w: Frame("tool", np.ones((4, 4))), sik.NotRigidTransformError, "target"),
        (lambda w: Frame("tool", np.eye(3)), sik.WrongShapeError, "target"),
        (
            lambda w: Controller(w, [Frame("tool", np.eye(4))], inverse="magic"),
            sik.UnknownMethodError,
            '"magic"; valid methods: smooth, smooth_filter, continuous, pinv, dls, filtered',
        ),
    ],
)
def test_bad_input_names_the_field(build, error, field):
    with pytest.raises(error, match=field.replace("[", r"\[").replace("]", r"\]")):
        build(sik.robots.wam())


def test_bad_dt_q_and_targets_are_errors():
    wam = sik.robots.wam()
    task = Frame("tool", np.eye(4))
    ctl = Controller(wam, [task])
    for dt in [0.0, -1.0, float("nan")]:
        with pytest.raises(sik.ControlParameterError, match="dt"):
            ctl.step(np.zeros(7), dt)
    q = np.zeros(7)
    q[2] = np.nan
    with pytest.raises(sik.NonFiniteError, match=r"q\[2\]"):
        ctl.step(q, DT)
    with pytest.raises(sik.WrongShapeError):
        task.set_target(np.zeros(3))
    with pytest.raises(sik.TaskMismatchError):
        Damping().set_target(np.zeros(3))
    with pytest.raises(sik.WrongLengthError, match="targets"):
        ctl.step_batch(np.zeros((2, 7)), DT, targets=[])
