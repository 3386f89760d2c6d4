"""The controller from Python: one ``step`` (p50 / p99, µs) on a 7-DOF arm
with a frame task, a posture task and position and velocity limits
(targets: p50 under 20 µs, p99 under 50 µs), the same into a reused
output array (``step(q, dt, out=buf)``) and with ``set_target`` every tick,
and ``step_batch`` throughput (robots per second) for growing batches; with
``--collision``, the Panda's ``step`` under a ``CollisionLimit`` in a scene of
N boxes (the hand resting on one of them, the others scattered around the
arm), with and without ``move_object`` every tick. Not run in CI; prints
markdown tables.

    python benchmarks/control_bench.py [--ticks 20000] [--collision]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import smoothik as sik
from smoothik.control import CollisionLimit, Frame, PositionLimit, Posture, VelocityLimit

READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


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


def box_scene(robot, n: int, seed: int = 0) -> sik.collision.Scene:
    """A 4 cm wall 12 cm ahead of the Panda's tool at READY (its first box),
    then ``n - 1`` boxes of 5-15 cm at random around the arm, none within
    10 cm of the ready pose's links (proxies)."""
    scene = sik.collision.Scene()
    if n == 0:
        return scene
    tool = robot.fk(READY)[:3, 3]
    pose = np.eye(4)
    pose[:3, 3] = [tool[0] + 0.14, 0.0, 0.4]
    scene.add("wall", sik.collision.Box([0.04, 0.8, 0.8]), pose)
    rng = np.random.default_rng(seed)
    while len(scene.names) < n:
        pose = np.eye(4)
        pose[:3, 3] = rng.uniform([-0.9, -0.9, 0.0], [0.9, 0.9, 1.2])
        box = sik.collision.Box(list(rng.uniform(0.05, 0.15, 3)))
        alone = sik.collision.Scene()
        alone.add("box", box, pose)
        near = robot.contacts(READY, alone, influence=0.1)
        if not any(c.pair[1] == "box" for c in near):
            scene.add(f"box{len(scene.names)}", box, pose)
    return scene


def bench_collision(robot, n: int, ticks: int, moving: bool) -> tuple[float, float, int]:
    """p50 / p99 of ``step`` (µs) over a stream pulling the tool 25 cm beyond
    the wall (the first 300 ticks left out: the hand is resting on the wall
    after them), and the collision rows of the last tick."""
    scene = box_scene(robot, n)
    target = robot.fk(READY)
    target[0, 3] += 0.25
    limits = [PositionLimit(), VelocityLimit(), CollisionLimit(scene)]
    ctl = sik.Controller(robot, [[Frame("tool", target)], [Posture(READY)]], limits)
    q = READY.copy()
    names = scene.names
    pose = np.eye(4)
    times = []
    for k in range(ticks):
        t0 = time.perf_counter()
        if moving and len(names) > 1:
            pose[:3, 3] = [0.5, 0.5, 1.0 + 0.1 * np.sin(k / 100)]
            ctl.move_object(names[-1], pose, [0.0, 0.0, 0.01 * np.cos(k / 100), 0.0, 0.0, 0.0])
        dq = ctl.step(q, 0.01)
        times.append(time.perf_counter() - t0)
        q = q + dq * 0.01
    p50, p99 = percentiles(times[300:])
    return p50, p99, int(ctl.info["collision_rows"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--no-batch", action="store_true", help="skip the step_batch table")
    parser.add_argument("--collision", action="store_true", help="only the CollisionLimit table")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}\n")
    if args.collision:
        panda = sik.robots.panda()
        print("| boxes | call | p50 (µs) | p99 (µs) | rows at rest |\n|--:|---|--:|--:|--:|")
        for n in (0, 1, 10, 100):
            for moving in (False, True):
                if moving and n < 2:
                    continue
                p50, p99, rows = bench_collision(panda, n, args.ticks, moving)
                call = "move_object + step" if moving else "step"
                print(f"| {n} | {call} | {p50:.1f} | {p99:.1f} | {rows} |")
        return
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
