"""Timed solves: one solve at a time on one thread, ``time.perf_counter_ns``
around ``robot.ik`` only, then an independent FK check of the answer. A solve
counts as *solved* only when FK of the returned q is within the position
tolerance (m) and, for pose goals, the orientation tolerance (rad)."""

from __future__ import annotations

import time
from dataclasses import dataclass, fields

import numpy as np

from smoothik._core import Robot
from smoothik.bench.goals import Problem, task_of
from smoothik.progress import Progress


@dataclass(frozen=True)
class Settings:
    """Tolerances (m, rad), the iteration cap (thesis: 1000) and the stall
    window of every solve (0: none; the thesis stops only on tolerance or the cap)."""

    tol: float = 1e-4
    tol_orientation: float = 1e-3
    max_iter: int = 1000
    stall_window: int = 0


@dataclass(frozen=True)
class Record:
    """One solve: what was asked, what came back, and the FK check."""

    table: str
    robot: str
    method: str
    index: int
    time_us: float
    iterations: int
    status: str
    solved: bool
    within_limits: bool
    solved_within_limits: bool
    solved_within_turns: bool
    position_error: float
    orientation_error: float

    def as_dict(self) -> dict:
        """The record as a plain dict (JSON/CSV row). Every field is a scalar, so
        a shallow copy (``dataclasses.asdict`` deep-copies: 10x the time over the
        report's 60,000 rows)."""
        return {name: getattr(self, name) for name in _RECORD_FIELDS}


_RECORD_FIELDS = tuple(f.name for f in fields(Record))


def fk_check(robot: Robot, goal: np.ndarray, q: np.ndarray, settings: Settings) -> tuple:
    """Independent FK check of ``q``: (solved, position error m, orientation error rad)."""
    task = task_of(robot)
    pos, ori = robot.goal_distance(goal, q, task)
    ok = bool(np.all(np.isfinite(q))) and pos <= settings.tol
    if task == "pose":
        ok = ok and ori <= settings.tol_orientation
    return ok, float(pos), float(ori)


def within_turns(robot: Robot, q: np.ndarray) -> bool:
    """Whether ``q`` is within the limits once every revolute joint outside its
    range is moved by whole turns (2 pi rad) into it where it can be: the same
    posture, judged as a physical joint would be."""
    q = np.array(q, dtype=float)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    types = robot.joint_types
    if len(types) == robot.dof:
        for i, kind in enumerate(types):
            if kind == "R" and np.isfinite(lo[i]) and not lo[i] <= q[i] <= hi[i]:
                lifted = q[i] + 2 * np.pi * np.ceil((lo[i] - q[i]) / (2 * np.pi))
                q[i] = lifted if lifted <= hi[i] else q[i]
    return bool(robot.within_limits(q))


def solve_one(
    robot: Robot, method: str, problem: Problem, settings: Settings, table: str
) -> Record:
    """Solve ``problem`` with ``method`` (default parameters), timed alone.
    Kinematic, as in the thesis: no self-collision check (``self_collision=None``
    would check it on every robot with a collision model)."""
    task = task_of(robot)
    start = time.perf_counter_ns()
    result = robot.ik(
        problem.goal,
        self_collision=False,
        method=method,
        q0=problem.q0,
        task=task,
        tol=settings.tol,
        tol_orientation=settings.tol_orientation,
        max_iter=settings.max_iter,
        stall_window=settings.stall_window,
    )
    elapsed = time.perf_counter_ns() - start
    solved, pos, ori = fk_check(robot, problem.goal, result.q, settings)
    within = bool(robot.within_limits(result.q))
    return Record(
        table=table,
        robot=robot.name,
        method=method,
        index=problem.index,
        time_us=elapsed / 1e3,
        iterations=int(result.iterations),
        status=result.status,
        solved=solved,
        within_limits=within,
        solved_within_limits=solved and within,
        solved_within_turns=solved and within_turns(robot, result.q),
        position_error=pos,
        orientation_error=ori,
    )


def run_table(
    robot: Robot,
    methods: list[str],
    problems: list[Problem],
    settings: Settings,
    table: str,
    progress: bool = True,
) -> list[Record]:
    """Every method on every problem, method by method (a warm-up solve first)."""
    records: list[Record] = []
    with Progress(len(methods) * len(problems), table, progress, unit="solves") as bar:
        for method in methods:
            solve_one(robot, method, problems[0], settings, table)  # warm caches
            for problem in problems:
                records.append(solve_one(robot, method, problem, settings, table))
                bar.step()
    return records
