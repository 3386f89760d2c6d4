"""Pinocchio (PyPI ``pin``): the closed-loop IK of Pinocchio's documentation, in Python.

Loop: FK, error e = log6(oMtip^-1 oMgoal) in the tip frame, frame Jacobian mapped through
Jlog6, damped least-squares step v = -J^T (J J^T + lambda I)^-1 e, integrate, clamp to the
limits. One start from the seed, no restarts; stops at |e| < EPS, after ITERATIONS steps or
when the time budget is spent. The documentation's example steps 0.1 of the way; this loop takes
the full Gauss-Newton step, which converges in far fewer iterations from the same seed.
"""

from __future__ import annotations

import time

import numpy as np

NAME = "Pinocchio CLIK"
PACKAGES = ("pin",)
EPS = 1e-7
ITERATIONS = 300
DAMPING = 1e-8
STEP = 1.0


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str, budget_s: float):
        import pinocchio as pin

        self._pin = pin
        self._model = pin.buildModelFromUrdf(urdf_path)
        self._data = self._model.createData()
        self._frame = self._model.getFrameId(tip)
        self._base = self._model.getFrameId(base)
        if self._frame >= self._model.nframes or self._base >= self._model.nframes:
            raise RuntimeError(f"Pinocchio has no frame {tip!r} or {base!r}")
        pin.framesForwardKinematics(self._model, self._data, pin.neutral(self._model))
        self._world_base = self._data.oMf[self._base].copy()  # constant: the base is the root
        self._lo = self._model.lowerPositionLimit.copy()
        self._hi = self._model.upperPositionLimit.copy()
        self._budget_ns = int(budget_s * 1e9)
        self.dof = self._model.nq
        self.settings = (
            f"step {STEP:g}, damping {DAMPING:g}, eps {EPS:g}, {ITERATIONS} iterations max, "
            f"budget {budget_s * 1e3:g} ms, clamped to limits"
        )

    def prepare(self, goal: np.ndarray):
        return self._world_base * self._pin.SE3(goal[:3, :3].copy(), goal[:3, 3].copy())

    def solve(self, goal, q_seed: np.ndarray) -> np.ndarray | None:
        pin, model, data = self._pin, self._model, self._data
        deadline = time.perf_counter_ns() + self._budget_ns
        q = np.array(q_seed, dtype=float)
        eye = DAMPING * np.eye(6)
        for _ in range(ITERATIONS):
            pin.framesForwardKinematics(model, data, q)
            tip_to_goal = data.oMf[self._frame].actInv(goal)
            err = pin.log6(tip_to_goal).vector
            if np.linalg.norm(err) < EPS:
                return q
            if time.perf_counter_ns() > deadline:
                return None
            J = pin.computeFrameJacobian(model, data, q, self._frame, pin.LOCAL)
            J = -pin.Jlog6(tip_to_goal.inverse()) @ J
            v = -J.T @ np.linalg.solve(J @ J.T + eye, err)
            q = np.clip(pin.integrate(model, q, STEP * v), self._lo, self._hi)
        return None

    def fk(self, q: np.ndarray) -> np.ndarray:
        pin = self._pin
        pin.framesForwardKinematics(self._model, self._data, np.asarray(q, dtype=float))
        return (self._data.oMf[self._base].inverse() * self._data.oMf[self._frame]).homogeneous


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    return Solver(urdf_path, base, tip, budget_s)
