"""The 6R closed forms against answers recorded before a change to their
internals (tests/data/six_r_regression.json, written by
tests/data/make_six_r_regression.py): the same solutions in the same order
to 1e-10 with the same within-limits flags, and `ik`'s closed-form answer
with the same status and q to 1e-10. The cargo side is
crates/smoothik/tests/analytic_six_r_regression.rs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

DATA = Path(__file__).resolve().parent / "data"
RECORDED = json.loads((DATA / "six_r_regression.json").read_text())


def robot(name: str) -> sik.Robot:
    if name == "ur5_urdf":
        urdf = DATA / "urdf" / "ur5" / "ur5_robot.urdf"
        return sik.Robot.from_urdf(
            str(urdf), base_link="base_link", tip_link="tool0", collision=False
        )
    return sik.robots.load(name)


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_solutions_and_ik_equal_the_recorded_ones(name: str) -> None:
    r = robot(name)
    for case in RECORDED[name]:
        pose, hint = np.array(case["pose"]), np.array(case["hint"])
        q, within = sik.analytic.solve_array(r, pose, hint=hint)
        want = np.array(case["solutions_hint"]).reshape(-1, r.dof)
        assert q.shape == want.shape
        np.testing.assert_allclose(q, want, rtol=0, atol=1e-10)
        assert within.tolist() == case["within_hint"]
        # Recorded without collision checks (as the cargo side solves).
        got = r.ik(pose, q0=hint, self_collision=False)
        assert got.status == case["ik_status"]
        np.testing.assert_allclose(got.q, case["ik_q"], rtol=0, atol=1e-10)
