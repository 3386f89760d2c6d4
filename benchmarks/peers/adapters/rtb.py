"""Robotics Toolbox for Python (PyPI ``roboticstoolbox-python``): the C++ ``ETS.ik_LM``.

Levenberg-Marquardt (Chan's damping) with up to ``slimit`` random restarts, joint limits on.
Its ``tol`` bounds the residual E = 0.5 e^T e (e = [position; rotation vector]); 1e-12 makes
|e| <= 1.4e-6, well inside the check's 1e-5 m and 1e-4 rad, so its successes can pass the check.
"""

from __future__ import annotations

import numpy as np

NAME = "RTB ik_LM"
PACKAGES = ("roboticstoolbox-python", "spatialmath-python")
TOL = 1e-12
ILIMIT = 30
SLIMIT = 100


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str):
        import roboticstoolbox as rtb
        from roboticstoolbox.models.URDF.URDFRobot import URDF_file

        links, name, _ = URDF_file(urdf_path)
        robot = rtb.Robot(links, name=name)
        self._ets = robot.ets(start=base, end=tip)
        self.dof = self._ets.n
        self.settings = f"tol {TOL:g} (residual), ilimit {ILIMIT}, slimit {SLIMIT}, joint_limits on"

    def solve(self, goal: np.ndarray, q_seed: np.ndarray) -> np.ndarray | None:
        sol = self._ets.ik_LM(goal, q0=q_seed, ilimit=ILIMIT, slimit=SLIMIT, tol=TOL)
        return np.asarray(sol.q, dtype=float) if sol.success else None

    def fk(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self._ets.eval(np.asarray(q, dtype=float)))


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    del budget_s  # ik_LM has an iteration and restart budget, no time budget
    return Solver(urdf_path, base, tip)
