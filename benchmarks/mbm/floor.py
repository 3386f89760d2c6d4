"""cuRobo's IK protocol: the Franka above a 4 x 4 x 0.2 m floor box, goals the FK of
sampled collision-free configurations, batches of 100.

The robot is MBM's Panda (smoothik with each proxy variant of run.py's
``--proxies``, the peers judged by the spherized URDF's spheres; its mesh URDF
for the exact check); the floor is a box centred 0.1 m below the base (its
top at z = 0), ``panda_link0`` allowed to touch it (it stands on it). Goals:
uniform configurations within the limits, kept when the exact check finds
them free of self-collision and of the floor (so a free answer exists).
Every solver starts from the middle of the joint ranges.
"""

from __future__ import annotations

import time

import numpy as np
from cases import Case, judge, smoothik_scene
from exact import ExactChecker
from problems import Primitive, Problem, SceneData
from report import Row, quantiles, row_line
from robots import build_robots, robot_data
from solvers import Smoothik, make_solvers, run_case

FLOOR = (4.0, 4.0, 0.2)


def floor_scene() -> SceneData:
    pose = np.eye(4)
    pose[2, 3] = -FLOOR[2] / 2
    return SceneData(
        None, {"floor": [Primitive("box", FLOOR, pose)]}, {frozenset(("panda_link0", "floor"))}
    )


def floor_cases(data, checker: ExactChecker, count: int, seed: int) -> tuple[list[Case], int]:
    """``count`` cases and the number of samples drawn to find them."""
    scene_data = floor_scene()
    scene = smoothik_scene(scene_data)
    checker.set_scene(scene_data)
    rng = np.random.default_rng(seed)
    lo, hi = data.chain.limits.T
    start = 0.5 * (lo + hi)
    cases, drawn = [], 0
    while len(cases) < count:
        q = rng.uniform(lo, hi)
        drawn += 1
        if not checker.free(data.arm_values(q)):
            continue
        problem = Problem("panda", "floor", len(cases), None, None)  # type: ignore[arg-type]
        cases.append(Case(problem, scene_data, None, scene, start, q, data.goal_pose(q), {}))  # type: ignore[arg-type]
    return cases, drawn


def _batch(robot, goals, starts, scene, threads: int, collision: bool, bases=None):
    if collision:
        if bases is not None:
            return robot.ik_batch(goals, q0=starts, scene=scene, bases=bases, threads=threads)
        return robot.ik_batch(goals, q0=starts, scene=scene, threads=threads)
    return robot.ik_batch(goals, q0=starts, threads=threads)


def _batch_answers(robot, res, scene, collision: bool) -> list[np.ndarray | None]:
    q = np.asarray(res.q)
    ok = np.asarray(res.converged)
    if not collision:  # rejection: one answer per goal, rejected when the proxies collide
        ok = ok & ~np.asarray(robot.in_collision_batch(q, scene))
    return [q[i] if ok[i] else None for i in range(len(q))]


def moved_bases(count: int, seed: int) -> np.ndarray:
    """``count`` base transforms on the floor: yaw in [-pi, pi), x and y in
    [-1, 1] m, z 0. The 4 x 4 m floor stays under every placement (the
    Panda's reach is under 1 m), so a goal moved with its base keeps its
    free answer."""
    rng = np.random.default_rng([seed, 7])
    out = np.repeat(np.eye(4)[None], count, axis=0)
    yaw = rng.uniform(-np.pi, np.pi, count)
    out[:, 0, 0], out[:, 0, 1] = np.cos(yaw), -np.sin(yaw)
    out[:, 1, 0], out[:, 1, 1] = np.sin(yaw), np.cos(yaw)
    out[:, :2, 3] = rng.uniform(-1.0, 1.0, (count, 2))
    return out


def run(args, skipped: list[str]) -> tuple[list[str], list[Row], dict]:
    """The floor protocol: its markdown lines, its rows and its batch figures."""
    data = robot_data("panda", args.cache)
    robots = build_robots(data, args.proxies)
    checker = ExactChecker(data.mesh_doc, data.srdf)
    n, batches = args.floor_goals, args.floor_batches
    cases, drawn = floor_cases(data, checker, n * batches, args.seed)
    solvers = make_solvers(args, data, robots, checker, skipped)
    rows = []
    for solver in solvers:
        row = Row("panda", "floor", solver.name)
        chosen = cases[: args.pink_problems] if solver.name.startswith("pink") else cases
        for case in chosen[:3]:
            checker.set_scene(case.scene_data)
            solver.prepare(case)
            solver.solve(case)
        for case in chosen:
            run_case(solver, case, data, checker, row)
        rows.append(row)
        print(row_line(row), flush=True)
    lines = [
        "## cuRobo's protocol: the Franka above a 4 x 4 x 0.2 m floor box",
        "",
        f"{n * batches} goals ({batches} batches of {n}), the FK of configurations drawn "
        f"uniformly within the limits and kept when free by the meshes (self and floor; "
        f"{n * batches} of {drawn} drawn); every solver from the middle of the ranges "
        f"(pink on the first {args.pink_problems} only).",
        "",
    ]
    summary: dict = {}
    for smoothik, row in zip(solvers, rows, strict=False):
        if not isinstance(smoothik, Smoothik):
            continue
        batch_lines, summary[smoothik.proxies] = _batch_lines(
            smoothik, cases, n, batches, data, checker, row, args.threads, args.seed
        )
        lines += [*batch_lines, ""]
    from report import HEAD

    return lines + ["", HEAD] + [row_line(r) for r in rows] + [""], rows, summary


def _timed_batches(robot, cases, n, batches, threads, collision, data, checker, bases=None):
    """Per-solve ns of each batch of ``n`` and the successes over all of them."""
    goals = np.array([c.goal for c in cases])
    starts = np.array([c.start for c in cases])
    if bases is not None:
        goals = bases @ goals
    scene = cases[0].scene
    _batch(
        robot,
        goals[:n],
        starts[:n],
        scene,
        threads,
        collision,
        bases[:n] if bases is not None else None,
    )
    per_solve, ok = [], 0
    for b in range(batches):
        sl = slice(b * n, (b + 1) * n)
        rows_bases = bases[sl] if bases is not None else None
        t0 = time.perf_counter_ns()
        res = _batch(robot, goals[sl], starts[sl], scene, threads, collision, rows_bases)
        per_solve.append((time.perf_counter_ns() - t0) / n)
        # judged in the robot's own frame: base and scene moved together leave it unchanged
        for case, q in zip(cases[sl], _batch_answers(robot, res, scene, collision), strict=False):
            ok += judge(case, q, data, robot, checker).success
    return per_solve, ok


def _batch_lines(smoothik, cases, n, batches, data, checker, row, threads, seed):
    """ik_batch on the floor: one thread (the Rust loop, no Python call per
    goal), ``threads`` threads, per-row bases, and batches of one."""
    collision = smoothik.collision_batch
    robot = smoothik.robot
    checker.set_scene(cases[0].scene_data)
    t1, ok1 = _timed_batches(robot, cases, n, batches, 1, collision, data, checker)
    tn, okn = _timed_batches(robot, cases, n, batches, threads, collision, data, checker)
    scene = cases[0].scene
    single = []
    for case in cases[:n]:
        t0 = time.perf_counter_ns()
        _batch(robot, case.goal[None], case.start[None], scene, 1, collision)
        single.append(time.perf_counter_ns() - t0)
    med1, p99_1 = quantiles(single)
    label = (
        "ik_batch(goals, q0=starts, scene=floor, threads=...)"
        if collision
        else "ik_batch without the scene (this build has no ik_batch(scene=)), answers the "
        "proxies find in collision rejected, no reseed"
    )
    per_solve_1 = float(np.median(t1))
    per_s = 1e9 / float(np.median(tn))
    lines = [
        f"{smoothik.name}, `{label}`:" if collision else f"{smoothik.name}, {label}:",
        "",
        "| measure | value | target |",
        "|---|---|---|",
        f"| success, ik_batch 1 thread | {ok1}/{len(cases)} | 100 % |",
        f"| time per solve inside one ik_batch of {n}, 1 thread (Rust loop; median over "
        f"{batches} batches of the batch mean) | {per_solve_1 / 1e3:,.1f} µs | <= 20 µs |",
        f"| batch of {n}, {threads} threads | {per_s:,.0f} solves/s ({okn}/{len(cases)} "
        "succeed) | >= 36,600 solves/s |",
        f"| batch of 1 (ik_batch of one goal, from Python) | median {med1} µs, p99 {p99_1} µs "
        "| <= 1 ms |",
        f"| single solve from Python (the robot.ik row below) | median "
        f"{quantiles(row.times_ns)[0]} µs, p99 {quantiles(row.times_ns)[1]} µs | <= 40 µs |",
    ]
    summary = {
        "collision_batch": collision,
        "success_1_thread": ok1,
        "goals": len(cases),
        "rust_us_per_solve_1_thread": per_solve_1 / 1e3,
        "solves_per_s_threads": per_s,
        "threads": threads,
        "success_threads": okn,
        "batch_of_1_median_us": float(np.median(single)) / 1e3,
        "batch_of_1_p99_us": float(np.percentile(single, 99)) / 1e3,
    }
    if smoothik.batch_bases:
        bases = moved_bases(len(cases), seed)
        tb, okb = _timed_batches(robot, cases, n, batches, threads, True, data, checker, bases)
        per_s_b = 1e9 / float(np.median(tb))
        lines.append(
            f"| batch of {n}, {threads} threads, a different base per row (bases=, "
            f"goals moved with them) | {per_s_b:,.0f} solves/s ({okb}/{len(cases)} succeed) "
            "| (cuRobo: one base per batch) |"
        )
        summary.update(bases_solves_per_s=per_s_b, bases_success=okb)
    return lines, summary
