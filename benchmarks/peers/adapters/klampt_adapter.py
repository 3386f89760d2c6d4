"""Klamp't (PyPI ``klampt``): ``klampt.model.ik.solve_global``, Newton-Raphson with random restarts.

The robot loads from the kinematics-only URDF; Klamp't gives its root a floating base, which
stays at the identity because only the chain's revolute and prismatic links are active DOFs.
"""

from __future__ import annotations

import numpy as np

NAME = "Klamp't solve_global"
PACKAGES = ("klampt",)
ITERS = 100
TOL = 1e-7
RESTARTS = 100


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str):
        import klampt
        from klampt.math import se3, so3
        from klampt.model import ik

        self._ik, self._so3, self._se3 = ik, so3, se3
        self._world = klampt.WorldModel()  # the robot lives as long as its world
        if self._world.loadElement(urdf_path) < 0:
            raise RuntimeError(f"Klamp't could not load {urdf_path}")
        self._robot = self._world.robot(0)
        self._base = self._robot.link(base)
        self._tip = self._robot.link(tip)
        floating = {"floating", "weld"}
        n_links = self._robot.numLinks()
        self._active = [
            i
            for i in range(n_links)
            if self._robot.getJointType(i) not in floating and i > self._base.getIndex()
        ]
        self._config = [0.0] * n_links
        self.dof = len(self._active)
        self.settings = f"iters {ITERS}, tol {TOL:g}, numRestarts {RESTARTS}"

    def _set(self, q: np.ndarray) -> None:
        config = list(self._config)
        for i, v in zip(self._active, q, strict=False):
            config[i] = float(v)
        self._robot.setConfig(config)

    def prepare(self, goal: np.ndarray):
        return self._ik.objective(
            self._tip, R=self._so3.from_matrix(goal[:3, :3]), t=[float(v) for v in goal[:3, 3]]
        )

    def solve(self, objective, q_seed: np.ndarray) -> np.ndarray | None:
        self._set(q_seed)
        ok = self._ik.solve_global(
            objective, iters=ITERS, tol=TOL, activeDofs=self._active, numRestarts=RESTARTS
        )
        if not ok:
            return None
        config = self._robot.getConfig()
        return np.array([config[i] for i in self._active])

    def fk(self, q: np.ndarray) -> np.ndarray:
        self._set(q)
        T_base = np.array(self._se3.homogeneous(self._base.getTransform()))
        T_tip = np.array(self._se3.homogeneous(self._tip.getTransform()))
        return np.linalg.solve(T_base, T_tip)


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    del budget_s  # solve_global has an iteration and restart budget, no time budget
    return Solver(urdf_path, base, tip)
