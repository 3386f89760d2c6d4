"""TRAC-IK (PyPI ``pytracik``): KDL Newton plus SQP restarts within a time budget, Speed mode."""

from __future__ import annotations

import numpy as np

NAME = "TRAC-IK"
PACKAGES = ("pytracik",)
EPSILON = 5e-6  # per twist component; sqrt(3) * 5e-6 m < 1e-5 m, so its answers can pass the check


def quaternion_xyzw(R: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method, branch-safe)."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        return ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4)
    i = int(np.argmax([R[0, 0], R[1, 1], R[2, 2]]))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
    v = [0.0, 0.0, 0.0]
    v[i] = s / 4
    v[j] = (R[j, i] + R[i, j]) / s
    v[k] = (R[k, i] + R[i, k]) / s
    return (v[0], v[1], v[2], (R[k, j] - R[j, k]) / s)


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str, budget_s: float):
        import pytracik

        self._lib = pytracik
        with open(urdf_path, encoding="utf-8") as f:
            xml = f.read()
        self._ik = pytracik.TRAC_IK(base, tip, xml, budget_s, EPSILON, pytracik.SolveType.Speed)
        self.dof = pytracik.get_num_joints(self._ik)
        self.settings = f"Speed mode, timeout {budget_s * 1e3:g} ms, epsilon {EPSILON:g}"

    def prepare(self, goal: np.ndarray) -> tuple[float, ...]:
        x, y, z = goal[:3, 3]
        return (float(x), float(y), float(z), *quaternion_xyzw(goal[:3, :3]))

    def solve(self, goal: tuple[float, ...], q_seed: np.ndarray) -> np.ndarray | None:
        r = self._lib.ik(self._ik, q_seed, *goal)
        return np.asarray(r[1:]) if r[0] >= 0 else None

    def fk(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self._lib.fk(self._ik, np.asarray(q, dtype=float)))


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    return Solver(urdf_path, base, tip, budget_s)
