"""The 7R analytic families from Python: robot.analytic_family on the
built-ins and the real URDFs, analytic.solve at a free value (every solution
FK-confirmed, the original configuration among them at its own free value),
the free bands, the unreachable pose with its reason, the singular flag,
AnalyticNotApplicableError with its reason, and the direct method ids."""

from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

DATA = Path(__file__).parent / "data" / "urdf"


def arms():
    return {
        "iiwa14": sik.robots.iiwa14(),
        "iiwa_urdf": sik.Robot.from_urdf(str(DATA / "iiwa" / "model.urdf")),
        "panda": sik.robots.panda(),
        "panda_urdf": sik.Robot.from_urdf(
            str(DATA / "panda" / "panda.urdf"), "panda_link0", "panda_hand_tcp"
        ),
    }


FAMILY = {"iiwa14": "srs", "iiwa_urdf": "srs", "panda": "panda", "panda_urdf": "panda"}


@pytest.mark.parametrize("name", list(FAMILY))
def test_family_and_every_solution_matches_fk(name):
    robot = arms()[name]
    assert robot.analytic_family == FAMILY[name]
    rng = np.random.default_rng(7)
    lo, hi = np.maximum(robot.limits[:, 0], -np.pi), np.minimum(robot.limits[:, 1], np.pi)
    for _ in range(20):
        q = rng.uniform(lo, hi)
        pose = robot.fk(q)
        free = sik.analytic.free_value(robot, q)
        # Every kinematic solution (the default also filters self-collision).
        solutions = sik.analytic.solve(robot, pose, free=free, hint=q, self_collision=False)
        assert 1 <= len(solutions) <= 8
        for s in solutions:
            assert np.allclose(robot.fk(s.q), pose, atol=1e-10)
            assert np.all(np.isfinite(s.q))
        wrapped = [np.angle(np.exp(1j * (s.q - q))) for s in solutions]
        assert any(np.abs(w).max() < 1e-6 for w in wrapped)
        # free=None takes the hint's own free value.
        again = sik.analytic.solve(robot, pose, hint=q, self_collision=False)
        assert len(again) == len(solutions)


@pytest.mark.parametrize("name", list(FAMILY))
def test_bands_contain_the_original_free_value(name):
    robot = arms()[name]
    q = np.array([0.3, 0.6, -0.4, -1.6, 0.5, 1.8, 0.1])
    pose = robot.fk(q)
    free = sik.analytic.free_value(robot, q)
    bands = sik.analytic.free_bands(robot, pose, samples=90)
    assert bands
    for branch, lo, hi in bands:
        assert len(branch) == 3 and lo <= hi
    assert any(lo <= f <= hi for _, lo, hi in bands for f in (free, free + 2 * np.pi))


def test_unreachable_pose_reason_and_singular_flag():
    robot = sik.robots.iiwa14()
    q = np.array([0.1, 0.0, 0.3, -0.9, 0.2, 0.5, 0.1])
    solutions, singular = sik.analytic.solve_singular(robot, robot.fk(q), hint=q)
    assert singular and solutions  # q2 = 0: axes 1 and 3 aligned
    far = robot.fk(q)
    far[0, 3] += 5.0
    solutions, _, free, reason = sik.analytic.solve_all(robot, far, free=0.3)
    assert solutions == [] and free == 0.3 and reason.startswith("out of reach")


def test_not_in_a_family_raises_with_the_reason():
    with pytest.raises(sik.AnalyticNotApplicableError, match="not a 7R arm"):
        sik.analytic.free_value(sik.robots.planar3r(), np.zeros(3))
    wam = sik.robots.wam()
    with pytest.raises(sik.AnalyticNotApplicableError, match="in the panda family, not srs"):
        wam.ik(wam.fk(np.zeros(7)), method="srs_analytic")
    with pytest.raises(sik.AnalyticNotApplicableError, match="not a 7R arm"):
        sik.robots.ur5().ik(np.eye(4), method="srs_analytic")


@pytest.mark.parametrize(
    ("name", "method"), [("iiwa14", "srs_analytic"), ("panda", "panda_analytic")]
)
def test_direct_methods_and_auto_answer(name, method):
    robot = sik.robots.load(name)
    q = np.array([0.3, 0.6, -0.4, -1.6, 0.5, 1.8, 0.1])
    pose = robot.fk(q)
    for m in (method, "analytic", "auto"):
        r = robot.ik(pose, method=m)
        assert r.converged and r.within_limits, m
        assert np.allclose(robot.fk(r.q), pose, atol=1e-5)
