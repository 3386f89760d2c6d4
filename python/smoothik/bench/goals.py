"""Seeded goals and starts of Tables 1-4: the same seed gives the same
problems. Goals are FK of configurations drawn uniformly within the limits
(so every goal is reachable); starts are q = 0 or drawn within the limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothik._core import Robot

#: Start kinds of the tables: all joints 0, or a random valid configuration.
STARTS = ("zero", "random")


@dataclass(frozen=True)
class Problem:
    """One IK problem: the goal in the robot's task (planar position (2,) for a
    planar arm, a (4, 4) pose otherwise), the start q0 (n,) and the
    configuration the goal was made from (n,)."""

    index: int
    goal: np.ndarray
    q0: np.ndarray
    q_goal: np.ndarray


def task_of(robot: Robot) -> str:
    """The task of the tables: x-y position for a planar arm (thesis 6.1),
    the full 6-D pose otherwise (6.2)."""
    return "planar_position" if robot.is_planar else "pose"


def goal_of(robot: Robot, q: np.ndarray) -> np.ndarray:
    """The goal that configuration ``q`` reaches in :func:`task_of` (robot)."""
    T = robot.fk(q)
    return T[:2, 3].copy() if robot.is_planar else T


def _stream(seed: int, robot: Robot, purpose: int) -> np.random.Generator:
    key = [int(seed), purpose, *robot.name.encode()]
    return np.random.default_rng(key)


def random_configs(robot: Robot, count: int, rng: np.random.Generator) -> np.ndarray:
    """(count, n) configurations drawn uniformly within the joint limits."""
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    return rng.uniform(lo, hi, size=(count, robot.dof))


def make_problems(robot: Robot, count: int, seed: int, start: str) -> list[Problem]:
    """``count`` problems for ``robot``: the goals depend only on (seed, robot),
    so the q = 0 and random-start tables share them; random starts come from
    their own stream."""
    if count <= 0:
        raise ValueError(f"the goal count must be positive, got {count}")
    if start not in STARTS:
        raise ValueError(f"unknown start {start!r}; valid: {', '.join(STARTS)}")
    q_goals = random_configs(robot, count, _stream(seed, robot, 0))
    if start == "zero":
        q0s = np.zeros((count, robot.dof))
    else:
        q0s = random_configs(robot, count, _stream(seed, robot, 1))
    return [
        Problem(i, goal_of(robot, qg), q0, qg)
        for i, (qg, q0) in enumerate(zip(q_goals, q0s, strict=False))
    ]
