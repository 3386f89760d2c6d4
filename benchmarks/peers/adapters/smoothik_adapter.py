"""smoothik, this project: ``Robot.from_urdf`` then ``robot.ik(goal, q0=..., method="auto")``.

Skipped, with the reason, when the installed smoothik has no ``Robot.from_urdf`` or no
``Robot.ik``; then nothing else here needs to change once they exist. The batch API
``robot.ik_batch(goals, q0=seeds, method="auto")`` is timed as a whole when it exists.
"""

from __future__ import annotations

import numpy as np

from . import UnavailableError

NAME = "smoothik auto"
PACKAGES = ("smoothik",)


def _field(result, name: str):
    """`result.name`, or `result[name]` for a dict-like result; None if it has neither."""
    if hasattr(result, name):
        return getattr(result, name)
    try:
        return result[name]
    except (KeyError, TypeError, IndexError):
        return None


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str):
        try:
            import smoothik as sik
        except ImportError as err:
            raise UnavailableError(
                f"smoothik is not installed in this environment ({err})"
            ) from err
        if not hasattr(sik.Robot, "from_urdf"):
            raise UnavailableError("not available in this build: smoothik.Robot has no from_urdf")
        if not hasattr(sik.Robot, "ik"):
            raise UnavailableError("not available in this build: smoothik.Robot has no ik")
        try:
            self._robot = sik.Robot.from_urdf(urdf_path, base_link=base, tip_link=tip)
        except TypeError:  # an importer without the link keywords: the file is the chain already
            self._robot = sik.Robot.from_urdf(urdf_path)
        self.dof = self._robot.dof
        self.settings = 'method="auto", default tolerance and budget'
        if hasattr(self._robot, "ik_batch"):
            self.solve_batch = self._solve_batch

    def solve(self, goal: np.ndarray, q_seed: np.ndarray) -> np.ndarray | None:
        result = self._robot.ik(goal, q0=q_seed, method="auto")
        converged = _field(result, "converged")
        if converged is not None and not bool(converged):
            return None
        return np.asarray(_field(result, "q"), dtype=float)

    def _solve_batch(self, goals: np.ndarray, seeds: np.ndarray) -> np.ndarray:
        result = self._robot.ik_batch(goals, q0=seeds, method="auto")
        q = np.array(_field(result, "q"), dtype=float)
        converged = _field(result, "converged")
        if converged is not None:
            q[~np.asarray(converged, dtype=bool)] = np.nan
        return q

    def fk(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self._robot.fk(np.asarray(q, dtype=float)))


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    del budget_s  # smoothik's own default budget (5 ms) is used, as a user would
    return Solver(urdf_path, base, tip)
