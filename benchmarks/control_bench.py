"""The controller from Python: one ``step`` (p50 / p99, µs) on a 7-DOF arm
with a frame task, a posture task and position and velocity limits
(targets: p50 under 20 µs, p99 under 50 µs), the same into a reused
output array (``step(q, dt, out=buf)``) and with ``set_target`` every tick,
and ``step_batch`` throughput (robots per second) for growing batches. Not
run in CI; prints a markdown table.

    python benchmarks/control_bench.py [--ticks 20000]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import smoothik as sik
from smoothik.control import Frame, PositionLimit, Posture, VelocityLimit


def controller(robot, q):
    task = Frame("tool", robot.fk(q + 0.1))
    ctl = sik.Controller(robot, [[task], [Posture(q)]], [PositionLimit(), VelocityLimit(2.0)])
    return ctl, task


def percentiles(times) -> tuple[float, float]:
    t = np.array(times) * 1e6
    return float(np.percentile(t, 50)), float(np.percentile(t, 99))


def start(robot) -> np.ndarray:
    """A configuration inside the robot's limits (the Panda's elbow is negative)."""
    if robot.name == "panda":
        return np.array([0.2, 0.5, -0.3, -1.4, 0.1, 1.4, -0.2])
    return np.array([0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2])


def bench_step(robot, ticks: int, call: str) -> tuple[float, float]:
    q = start(robot)
    ctl, task = controller(robot, q)
    poses = [robot.fk(q + 0.1 + 0.001 * np.sin(k / 50)) for k in range(100)]
    buf = np.zeros(robot.dof)
    times = []
    for k in range(ticks):
        t0 = time.perf_counter()
        if call == "set_target + step":
            task.set_target(poses[k % 100])
            ctl.step(q, 0.001)
        elif call == "step(out=)":
            ctl.step(q, 0.001, out=buf)
        else:
            ctl.step(q, 0.001)
        times.append(time.perf_counter() - t0)
    return percentiles(times[ticks // 10 :])


def bench_batch(robot, rows: int, repeats: int = 20) -> float:
    q = np.array([0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2])
    ctl, _ = controller(robot, q)
    Q = q + np.random.default_rng(0).uniform(-0.1, 0.1, (rows, 7))
    ctl.step_batch(Q, 0.001)
    t0 = time.perf_counter()
    for _ in range(repeats):
        ctl.step_batch(Q, 0.001)
    return rows * repeats / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--no-batch", action="store_true", help="skip the step_batch table")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}\n")
    print("| robot | call | p50 (µs) | p99 (µs) |\n|---|---|--:|--:|")
    for name in ("panda", "wam", "iiwa14"):
        robot = sik.robots.load(name)
        for call in ("step", "step(out=)", "set_target + step"):
            try:
                p50, p99 = bench_step(robot, args.ticks, call)
            except TypeError:  # a build without step(out=)
                continue
            print(f"| {name} | {call} | {p50:.1f} | {p99:.1f} |")
    if args.no_batch:
        return
    print("\n| robot | batch rows | robots per second |\n|---|--:|--:|")
    for rows in (1, 16, 256, 4096):
        print(f"| wam | {rows} | {bench_batch(sik.robots.wam(), rows):,.0f} |")


if __name__ == "__main__":
    main()
