"""The 6R analytic families from Python: robot.analytic_family, analytic.solve
(every solution FK-confirmed, the original configuration among them),
analytic.solve_array (the same solutions as one array, also on the 7R arms), the
unreachable pose, AnalyticNotApplicableError with its reason, and auto's
closed-form answer on the UR5."""

import numpy as np
import pytest

import smoothik as sik


@pytest.mark.parametrize(
    ("name", "family"),
    [
        ("ur5", "ur"),
        ("puma560", "spherical_wrist"),
        ("panda", "panda"),
        ("iiwa14", "srs"),
        ("wam", "wam"),
        ("planar3r", None),
    ],
)
def test_analytic_family_of_built_ins(name, family):
    assert sik.robots.load(name).analytic_family == family


def random_poses(robot, seed, n=20):
    """n (q, FK pose) pairs of seeded uniform random configurations within the
    limits (revolute ranges cut to one turn)."""
    rng = np.random.default_rng(seed)
    lo, hi = np.maximum(robot.limits[:, 0], -np.pi), np.minimum(robot.limits[:, 1], np.pi)
    return [(q, robot.fk(q)) for q in rng.uniform(lo, hi, size=(n, robot.dof))]


@pytest.mark.parametrize("name", ["ur5", "puma560"])
def test_every_solution_matches_fk_and_contains_the_original(name):
    robot = sik.robots.load(name)
    for q, pose in random_poses(robot, seed=3):
        # Every kinematic solution (the default also filters self-collision).
        solutions = sik.analytic.solve(robot, pose, hint=q, self_collision=False)
        assert 1 <= len(solutions) <= 8
        for s in solutions:
            assert np.allclose(robot.fk(s.q), pose, atol=1e-10)
        wrapped = [np.angle(np.exp(1j * (s.q - q))) for s in solutions]
        assert any(np.abs(w).max() < 1e-6 for w in wrapped)


@pytest.mark.parametrize("name", ["ur5", "puma560", "iiwa14", "panda"])
def test_solve_array_holds_the_solutions_of_solve_in_order(name):
    robot = sik.robots.load(name)
    hints = random_poses(robot, seed=6)
    for (q, pose), (hint, _) in zip(random_poses(robot, seed=5), hints, strict=True):
        free = sik.analytic.free_value(robot, q) if robot.dof == 7 else None
        # solve_array gives every kinematic solution: solve's without the
        # default self-collision filter.
        solutions = sik.analytic.solve(robot, pose, free=free, hint=hint, self_collision=False)
        qs, within = sik.analytic.solve_array(robot, pose, free=free, hint=hint)
        assert qs.shape == (len(solutions), robot.dof) and within.shape == (len(solutions),)
        assert within.dtype == np.bool_ and within.any()
        for row, w, s in zip(qs, within, solutions, strict=True):
            assert np.array_equal(row, s.q) and w == s.within_limits
            assert np.allclose(robot.fk(row), pose, atol=1e-10)
    far = robot.fk(q)
    far[0, 3] += 5.0
    qs, within = sik.analytic.solve_array(robot, far)
    assert qs.shape == (0, robot.dof) and within.shape == (0,)


def test_unreachable_pose_has_no_solutions_and_singular_flag():
    robot = sik.robots.ur5()
    pose = robot.fk([0.1, -1.0, 1.0, 0.2, 0.0, 0.3])
    solutions, singular = sik.analytic.solve_singular(robot, pose)
    assert singular and solutions
    far = pose.copy()
    far[0, 3] += 5.0
    assert sik.analytic.solve(robot, far) == []


def test_not_in_a_family_raises_with_the_reason():
    with pytest.raises(sik.AnalyticNotApplicableError, match="not a 6R arm"):
        sik.analytic.solve(sik.robots.planar3r(), np.eye(4))
    assert issubclass(sik.AnalyticNotApplicableError, ValueError)


def test_auto_on_the_ur5_answers_with_the_nearest_within_limits_solution():
    """robot.ik (auto) on the UR5 answers in closed form (no iteration), with
    the within-limits solution of analytic.solve nearest the start; with
    params analytic="seeds" it searches numerically and still converges. Both
    with the default self-collision check (the nearest free solution, or
    status "collision" when every one collides) and without it."""
    ur5 = sik.robots.ur5()
    rng = np.random.default_rng(4)
    lo, hi = ur5.limits[:, 0], ur5.limits[:, 1]
    for _ in range(20):
        q, q0 = rng.uniform(lo, hi), rng.uniform(lo, hi)
        pose = ur5.fk(q)
        for check in (False, None):
            res = ur5.ik(pose, q0=q0, self_collision=check)
            solutions = sik.analytic.solve(ur5, pose, hint=q0, self_collision=check)
            within = [s.q for s in solutions if s.within_limits]
            if not within:  # every within-limits solution self-collides
                assert check is None and res.status == "collision" and res.distance < 0
                continue
            assert res.converged and res.within_limits and res.iterations == 0
            assert np.allclose(ur5.fk(res.q), pose, atol=1e-9)
            nearest = min(within, key=lambda s: float(np.sum((s - q0) ** 2)))
            assert np.allclose(res.q, nearest, atol=1e-12)
        params = {"analytic": "seeds"}
        numeric = ur5.ik(pose, q0=q0, params=params, self_collision=False)
        assert numeric.converged and numeric.within_limits and numeric.iterations > 0
