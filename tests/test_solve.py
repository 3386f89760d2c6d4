"""Robot.ik from Python: the thesis's 4R scenarios (the same JSON cases as the
cargo tests), traces, methods listing, bad input."""

import json
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from conftest import random_config

CASES = json.loads((Path(__file__).parent / "data" / "thesis_scenarios.json").read_text())


def scenario_cases():
    """(scenario name, q0, goal, expectation) for every expectation of every goal."""
    for sc in CASES["scenarios"]:
        for goal in sc["goals"]:
            for exp in sc["expect"]:
                label = f"{sc['name']}-{goal}-{exp['method']}-{exp.get('params', '')}"
                yield pytest.param(sc["q0"], goal, exp, id=label)


@pytest.mark.parametrize(("q0", "goal", "exp"), list(scenario_cases()))
def test_thesis_scenario(q0, goal, exp):
    """Each scenario outcome, asserted from the trace and re-checked by independent FK."""
    robot = sik.robots.load(CASES["robot"])
    tol = CASES["tol_position"]
    # The thesis's scenarios have no obstacles and check no collisions (its
    # planar arms' capsules overlap when an answer folds the arm).
    res = robot.ik(
        goal,
        method=exp["method"],
        q0=q0,
        tol=tol,
        max_iter=CASES["max_iter"],
        trace=True,
        params=exp.get("params"),
        self_collision=False,
    )
    trace = res.trace
    fk_error, _ = robot.goal_distance(goal, res.q)
    assert fk_error == pytest.approx(res.position_error, abs=1e-12)
    np.testing.assert_array_equal(trace.q[-1], res.q)
    if "converged" in exp:
        assert (res.converged and fk_error <= tol) == exp["converged"], res
    if "within_limits" in exp:
        assert robot.within_limits(res.q, 1e-9) == exp["within_limits"]
    if "within_limits_throughout" in exp:
        inside = all(robot.within_limits(q, 1e-9) for q in trace.q)
        assert inside == exp["within_limits_throughout"]
    if "moves" in exp:
        assert (not np.all(trace.q == np.asarray(q0))) == exp["moves"]
    if "max_iterations" in exp:
        assert res.iterations <= exp["max_iterations"]
    if "min_error" in exp:
        assert fk_error >= exp["min_error"]
    if "first_joint_increases" in exp:
        assert (res.q[0] > q0[0]) == exp["first_joint_increases"]
    if "at_limit" in exp:
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        near = np.minimum(res.q - lo, hi - res.q) <= 0.1 * (hi - lo)
        assert bool(near.any()) == exp["at_limit"]


def test_methods_listing():
    """sik.methods() lists the thirteen thesis methods and the analytic ones, with defaults."""
    listing = {m["id"]: m for m in sik.methods()}
    for mid in ["pinv", "transpose", "dls", "filtered", "sdls", "gradient_projection"]:
        assert mid in listing
    for mid in ["tp_clamping", "weighting", "clamping", "cont_tp_clamping", "smooth"]:
        assert listing[mid]["handles_limits"]
    assert listing["smooth_filter"]["params"]["nu"] == 10.0
    assert listing["smooth_filter"]["params"]["sigma0"] == 0.005
    assert listing["sdls"]["params"]["gamma_max"] == pytest.approx(np.pi / 4)
    assert not listing["wam_analytic"]["iterative"]


def test_wam_pose_goals_fk_checked(rng):
    """Pose goals on the WAM: converged answers meet the goal by FK; params are recorded."""
    robot = sik.robots.wam()
    for _ in range(10):
        goal = robot.fk(random_config(robot, rng))
        res = robot.ik(goal, method="dls", q0=np.zeros(7), tol=1e-5, tol_orientation=1e-4)
        pos, rot = robot.goal_distance(goal, res.q)
        assert (pos, rot) == pytest.approx((res.position_error, res.orientation_error), abs=1e-12)
        if res.converged:
            assert pos <= 1e-5 and rot <= 1e-4
        assert "lambda" in res.params
        analytic = robot.ik(goal, method="wam_analytic", q0=np.zeros(7))
        assert analytic.converged and analytic.within_limits


def test_parameters_are_applied_and_recorded():
    """A parameter set per call is used and recorded; choices are strings."""
    robot = sik.robots.planar4r()
    res = robot.ik([0.3, 0.5], method="gradient_projection", params={"secondary": "joint_centring"})
    assert res.params["secondary"] == "joint_centring"
    res = robot.ik([0.3, 0.5], method="sdls", params={"gamma_max": 0.3})
    assert res.params["gamma_max"] == 0.3


def test_bad_input_raises_specific_errors():
    """Unknown methods and parameters, out-of-range values, wrong task sizes, NaN."""
    robot = sik.robots.planar4r()
    with pytest.raises(sik.UnknownMethodError, match="smooth_filter"):
        robot.ik([0.3, 0.5], method="newton")
    with pytest.raises(sik.UnknownParameterError, match="alpha"):
        robot.ik([0.3, 0.5], method="pinv", params={"beta": 1.0})
    with pytest.raises(sik.ParameterOutOfRangeError):
        robot.ik([0.3, 0.5], method="pinv", params={"alpha": -1.0})
    with pytest.raises(sik.TaskMismatchError):
        robot.ik([0.3, 0.5, 0.1, 0.2], method="pinv")  # no task has 4 coordinates
    with pytest.raises(sik.NonFiniteError):
        robot.ik([np.nan, 0.5], method="pinv")
    with pytest.raises(sik.WrongLengthError):
        robot.ik([0.3, 0.5], q0=np.zeros(3))
    res = robot.ik([0.3, 0.5], method="pinv", q0=np.full(4, 2.0))
    assert not res.q0_within_limits
