"""Goal sets, seeds and the one check that every answer of every solver goes through."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .urdf_chain import Chain, pose_error


@dataclass(frozen=True)
class Tolerance:
    """Position [m], orientation [rad] tolerances; `limit_slack` [rad or m] allowed past limits."""

    position: float = 1e-5
    orientation: float = 1e-4
    limit_slack: float = 1e-6


@dataclass(frozen=True)
class GoalSet:
    """`goals` (N, 4, 4) = FK of `q_goal` (N, n) drawn uniformly within the limits.

    `seeds` maps a seed mode to an (N, n) array of initial configurations: "mid" repeats the middle
    of the ranges, "random" holds uniform draws within the limits, independent of `q_goal`.
    """

    goals: np.ndarray
    q_goal: np.ndarray
    seeds: dict[str, np.ndarray]


def make_goal_set(chain: Chain, count: int, seed: int) -> GoalSet:
    """`count` goals and their seeds for `chain`, reproducible from the integer `seed`."""
    rng = np.random.default_rng(seed)
    lo, hi = chain.limits.T
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ValueError("every joint of the chain needs finite limits to draw goals")
    q_goal = rng.uniform(lo, hi, size=(count, chain.dof))
    goals = np.stack([chain.fk(q) for q in q_goal]) if count else np.zeros((0, 4, 4))
    mid = np.tile(0.5 * (lo + hi), (count, 1))
    random = rng.uniform(lo, hi, size=(count, chain.dof))
    return GoalSet(goals=goals, q_goal=q_goal, seeds={"mid": mid, "random": random})


@dataclass(frozen=True)
class Verdict:
    """The check of one answer: reached the goal within tolerance, within limits, both = valid."""

    answered: bool
    reached: bool
    within_limits: bool
    position_error: float
    orientation_error: float

    @property
    def valid(self) -> bool:
        return self.answered and self.reached and self.within_limits


def check_answer(chain: Chain, goal: np.ndarray, q: np.ndarray | None, tol: Tolerance) -> Verdict:
    """Check `q` (or None for 'no answer') against `goal` with the harness's own FK."""
    if q is None:
        return Verdict(False, False, False, np.inf, np.inf)
    q = np.asarray(q, dtype=float).reshape(-1)
    if q.shape[0] != chain.dof or not np.all(np.isfinite(q)):
        return Verdict(False, False, False, np.inf, np.inf)
    lo, hi = chain.limits.T
    within = bool(np.all(q >= lo - tol.limit_slack) and np.all(q <= hi + tol.limit_slack))
    dp, dr = pose_error(chain.fk(q), goal)
    reached = dp <= tol.position and dr <= tol.orientation
    return Verdict(True, reached, within, dp, dr)
