"""ikpy (PyPI ``ikpy``): SciPy ``least_squares`` on the full pose, bounded by the joint limits.

A local optimiser from the seed, without restarts; its evaluation budget is the only cap.
"""

from __future__ import annotations

import warnings

import numpy as np

NAME = "ikpy"
PACKAGES = ("ikpy", "scipy")
TOL = 1e-12
BUDGET = 400  # function evaluations


class Solver:
    def __init__(self, urdf_path: str, base: str, tip: str):
        from ikpy.chain import Chain

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            probe = Chain.from_urdf_file(urdf_path, base_elements=[base], symbolic=False)
            mask = [link.joint_type != "fixed" for link in probe.links]
            self._chain = Chain.from_urdf_file(
                urdf_path, base_elements=[base], active_links_mask=mask, symbolic=False
            )
        del tip  # the kinematics-only URDF ends at the tip, and ikpy follows it to the end
        self._mask = np.array(mask)
        self._full = np.zeros(len(mask))
        self.dof = int(self._mask.sum())
        self.settings = f"least_squares, tol {TOL:g}, optimizer_budget {BUDGET}, orientation all"

    def _expand(self, q: np.ndarray) -> np.ndarray:
        full = self._full.copy()
        full[self._mask] = q
        return full

    def solve(self, goal: np.ndarray, q_seed: np.ndarray) -> np.ndarray | None:
        full = self._chain.inverse_kinematics(
            target_position=goal[:3, 3],
            target_orientation=goal[:3, :3],
            orientation_mode="all",
            initial_position=self._expand(q_seed),
            optimizer_budget=BUDGET,
            tol=TOL,
        )
        return np.asarray(full)[self._mask]  # ikpy has no failure flag: the check decides

    def fk(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self._chain.forward_kinematics(self._expand(np.asarray(q, dtype=float))))


def setup(urdf_path: str, base: str, tip: str, budget_s: float) -> Solver:
    del budget_s  # ikpy takes an evaluation budget, no time budget
    return Solver(urdf_path, base, tip)
