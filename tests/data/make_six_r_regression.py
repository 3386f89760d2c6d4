"""Writes tests/data/six_r_regression.json: the 6R closed forms' answers, recorded
from a build before a change to their internals, so that the change can be
checked against them (tests/test_analytic_six_r_regression.py and
crates/smoothik/tests/analytic_six_r_regression.rs compare to 1e-10).

For the built-in UR5 and Puma 560 and the UR5 URDF: random in-limit
configurations' poses (and a few at the wrist singularity q5 = 0 and out of
reach), each with a hint; recorded are `analytic.solve_array` (every solution,
ranked, with its within-limits flag) from the hint, and `ik` from
the hint (q and status). Run: ``python tests/data/make_six_r_regression.py``
(``PYTHONPATH`` chooses the build recorded).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import smoothik as sik

DATA = Path(__file__).resolve().parent
URDF = DATA / "urdf" / "ur5" / "ur5_robot.urdf"


def robots() -> dict[str, sik.Robot]:
    return {
        "ur5": sik.robots.load("ur5"),
        "puma560": sik.robots.load("puma560"),
        "ur5_urdf": sik.Robot.from_urdf(
            str(URDF), base_link="base_link", tip_link="tool0", collision=False
        ),
    }


def cases(robot: sik.Robot, rng: np.random.Generator, n: int) -> list[dict]:
    lo = np.maximum(robot.limits[:, 0], -np.pi)
    hi = np.minimum(robot.limits[:, 1], np.pi)
    out = []
    for i in range(n):
        q = rng.uniform(lo, hi)
        if i % 10 == 0:
            q[4] = 0.0  # the wrist singularity
        pose = robot.fk(q)
        if i % 10 == 1:
            pose[:3, 3] *= 3.0  # out of reach
        hint = np.clip(q + rng.normal(0.0, 0.3, robot.dof), robot.limits[:, 0], robot.limits[:, 1])
        sq, sw = sik.analytic.solve_array(robot, pose, hint=hint)
        r = robot.ik(pose, q0=hint)
        out.append(
            {
                "pose": pose.tolist(),
                "hint": hint.tolist(),
                "solutions_hint": sq.tolist(),
                "within_hint": sw.tolist(),
                "ik_q": list(map(float, r.q)),
                "ik_status": r.status,
            }
        )
    return out


def main() -> None:
    rng = np.random.default_rng(25)
    data = {name: cases(robot, rng, 40) for name, robot in robots().items()}
    (DATA / "six_r_regression.json").write_text(json.dumps(data) + "\n")


if __name__ == "__main__":
    main()
