"""Per-call cost of the Python API: FK and Jacobian of the WAM and the Panda,
the binding overhead (a property read, a no-op-ish call), the analytic solver
on the UR5 (``analytic.solve``, with every ``s.q`` read, and
``analytic.solve_array``) and `auto` on the Panda, iiwa and UR5 (with the
default self-collision check and with ``self_collision=False``), and, when
``eaik`` imports (the temporary venv of benchmarks/peers/, see
benchmarks/python_calls_results.md), EAIK's ``IK`` on the same UR5 goals from
the same URDF (tests/data/urdf/ur5, ended at wrist_3_link as EAIK ends it).

Run: ``.venv/bin/python benchmarks/python_calls.py``. Prints microseconds per
call with the machine, versions and load average, so the binding overhead can
be compared with the criterion numbers of ``cargo bench -p smoothik --bench
kinematics`` (and ``analytic``, ``auto``) in the same run. FK and friends:
the fastest of 3 x 400 timeit blocks of 200 calls (one thread; three rounds
over the rows in alternating order). Analytic and auto: the
median over 256 goals (FK of seeded uniform random configurations within the
limits, from the middle of the ranges), one call per goal, every answer checked
(``auto``: the percentage valid, converged within limits by FK).
"""

from __future__ import annotations

import os
import platform
import statistics
import time
import timeit
from pathlib import Path

import numpy as np

import smoothik as sik

UR5_URDF = (
    Path(__file__).resolve().parents[1] / "tests" / "data" / "urdf" / "ur5" / "ur5_robot.urdf"
)


def per_call_us(fn, repeat: int = 1000, number: int = 200) -> float:
    """The fastest of `repeat` blocks of `number` calls, per call, in
    microseconds: a block of 200 sub-microsecond calls lasts about 0.1 ms, so
    on a shared machine some blocks run undisturbed, and the fastest is the
    call's own cost (long blocks of 20,000 each held a preemption or two)."""
    return min(timeit.repeat(fn, repeat=repeat, number=number)) / number * 1e6


def median_us(fn, args, rounds: int = 5) -> tuple[float, float, list]:
    """Per-call times of `fn(a)` for each `a` in `args`, `rounds` passes:
    the median over every call, the median of each goal's fastest pass (less
    disturbed by other jobs on a shared machine), and the answers."""
    best = [float("inf")] * len(args)
    every = []
    answers = [None] * len(args)
    for _ in range(rounds):
        for i, a in enumerate(args):
            t0 = time.perf_counter()
            answers[i] = fn(a)
            t = time.perf_counter() - t0
            every.append(t)
            best[i] = min(best[i], t)
    return statistics.median(every) * 1e6, statistics.median(best) * 1e6, answers


def goals(robot, n: int = 256, seed: int = 1) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    lo = np.maximum(robot.limits[:, 0], -np.pi)
    hi = np.minimum(robot.limits[:, 1], np.pi)
    return [robot.fk(q) for q in rng.uniform(lo, hi, size=(n, robot.dof))]


def main() -> None:
    """Print a Markdown table of per-call costs."""
    print(
        f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}"
    )
    print(f"smoothik {sik.__version__}, numpy {np.__version__}")
    print(f"load average at the start: {os.getloadavg()}\n")
    print("| robot | call | µs per call (median of all calls; of each goal's fastest pass) |")
    print("|---|---|---|")
    rows = []
    for name in ["wam", "panda"]:
        robot = sik.robots.load(name)
        q = robot.middle() + 0.1
        rows += [
            (name, "dof (property read)", lambda r=robot: r.dof),
            (name, "fk", lambda r=robot, q=q: r.fk(q)),
            (name, "jacobian", lambda r=robot, q=q: r.jacobian(q)),
            (name, "fk_frames", lambda r=robot, q=q: r.fk_frames(q)),
        ]
    # Rounds in alternating order, the fastest of each row kept: the first
    # rows of a process ran slower than the same calls later (the WAM's fk,
    # measured first, read 0.56 us against the Panda's 0.45 for the same
    # instruction count, and the same time when the two alternate).
    best = [float("inf")] * len(rows)
    for round_ in range(3):
        order = range(len(rows)) if round_ % 2 == 0 else reversed(range(len(rows)))
        for i in order:
            best[i] = min(best[i], per_call_us(rows[i][2], repeat=400))
    for (name, label, _), t in zip(rows, best, strict=False):
        print(f"| {name} | {label} | {t:.2f} |")
    ur5 = sik.robots.ur5()
    poses = goals(ur5)
    for label, kw in [("", {}), (", self_collision=False", {"self_collision": False})]:
        med, fast, answers = median_us(lambda p, kw=kw: sik.analytic.solve(ur5, p, **kw), poses)
        count = np.mean([len(a) for a in answers])
        print(f"| ur5 | analytic.solve{label} ({count:.2f} solutions) | {med:.2f}; {fast:.2f} |")
    med, fast, _ = median_us(lambda p: [s.q for s in sik.analytic.solve(ur5, p)], poses)
    print(f"| ur5 | analytic.solve and every s.q | {med:.2f}; {fast:.2f} |")
    med, fast, _ = median_us(lambda p: sik.analytic.solve_array(ur5, p), poses)
    print(f"| ur5 | analytic.solve_array (every q, one array) | {med:.2f}; {fast:.2f} |")
    for name in ["panda", "iiwa14", "ur5"]:
        robot = sik.robots.load(name)
        poses = goals(robot)
        # The default checks self-collision (every built-in has a collision
        # model); self_collision=False is the kinematic solve alone.
        for label, kw in [("", {}), (", self_collision=False", {"self_collision": False})]:
            med, fast, answers = median_us(lambda p, r=robot, kw=kw: r.ik(p, **kw), poses)
            valid = 100.0 * np.mean([r.converged and r.within_limits for r in answers])
            print(f"| {name} | ik (auto{label}, {valid:.1f} % valid) | {med:.2f}; {fast:.2f} |")
    eaik_rows()


def eaik_rows() -> None:
    """smoothik and EAIK on the UR5 URDF's goals, every solution of each."""
    try:
        from eaik.IK_URDF import UrdfRobot
    except ImportError as exc:
        print(f"| ur5 URDF | EAIK | unavailable: {exc} |")
        return
    ur5 = sik.Robot.from_urdf(str(UR5_URDF), "base_link", "wrist_3_link")
    bot = UrdfRobot(str(UR5_URDF), [])
    # EAIK's end frame differs from the URDF tip's by a constant offset (x and
    # z turned over), measured at q = 0, as benchmarks/peers/analytic_peers.py does.
    offset = np.linalg.inv(ur5.fk(np.zeros(6))) @ np.asarray(bot.fwdKin(np.zeros(6)))
    poses = goals(ur5)
    med, fast, _ = median_us(lambda p: sik.analytic.solve_array(ur5, p), poses)
    print(f"| ur5 URDF | analytic.solve_array | {med:.2f}; {fast:.2f} |")
    med, fast, _ = median_us(ur5.ik, poses)
    print(f"| ur5 URDF | ik (auto) | {med:.2f}; {fast:.2f} |")
    med, fast, sols = median_us(lambda p: bot.IK(p @ offset), poses)
    count = np.mean([len(s.Q) for s in sols])
    print(f"| ur5 URDF | EAIK IK ({count:.2f} solutions) | {med:.2f}; {fast:.2f} |")
    print(f"\nload average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
