"""Path mode's jump counts beside a TRAC-IK loop seeded by the previous answer.

Issue 14's test bed (circle, square, line, 150 deg rotation about the tool
axis, figure eight; ``benchmarks/path_bench.py``'s traces) on the Panda, iiwa
and UR5 loaded from the same URDFs the peers benchmark uses, and on the WAM
from smoothik's URDF export of its DH model, from random
mid-range starts. Per robot: steps whose largest joint change exceeds 0.25 rad
for

- ``ik_path`` (path mode) and its reported reconfigurations,
- ``ik_trajectory(method="auto")`` (greedy),
- a loop of ``ik(method="auto", q0=previous answer)``,
- a loop of TRAC-IK (``pytracik``, Speed mode, 5 ms) seeded by the previous answer,

and the waypoints each leaves unreached. Needs the peers venv
(``bash benchmarks/peers/setup.sh``); not run in CI:

    benchmarks/peers/.venv/bin/python benchmarks/peers/path_tracik.py --paths 4 --waypoints 200

writes ``benchmarks/peers/path_tracik_results.md``.
"""

from __future__ import annotations

import argparse
import platform
import sys
import tempfile
from importlib.metadata import version
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

from adapters import tracik  # noqa: E402
from harness.robots import resolve  # noqa: E402
from harness.urdf_chain import chain_copy  # noqa: E402
from path_bench import TRACES, trace  # noqa: E402

import smoothik as sik  # noqa: E402

BOUND = 0.25
BUDGET_S = 5e-3


def jumps(q0: np.ndarray, q: np.ndarray) -> int:
    """Steps (from q0) whose largest joint change exceeds BOUND."""
    return int((np.abs(np.diff(np.vstack([q0, q]), axis=0)).max(axis=1) > BOUND).sum())


def tracik_loop(solver, q0: np.ndarray, poses: np.ndarray) -> tuple[np.ndarray, int]:
    """TRAC-IK seeded by its previous answer; a failure keeps the previous answer."""
    prev, out, missed = q0.copy(), [], 0
    for pose in poses:
        q = solver.solve(solver.prepare(pose), prev)
        if q is None:
            missed += 1
        else:
            prev = q
        out.append(prev.copy())
    return np.asarray(out), missed


def start(robot, kind: str, n: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """A mid-range start whose trace the greedy trajectory reaches throughout."""
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    lo, hi = np.where(np.isfinite(lo), lo, -np.pi), np.where(np.isfinite(hi), hi, np.pi)
    for _ in range(200):
        q = 0.5 * (lo + hi) + rng.uniform(-0.25, 0.25, robot.dof) * (hi - lo)
        poses = trace(robot, q, kind, n)
        # ik_batch first: a trace leaving the workspace is rejected in
        # milliseconds, where the greedy trajectory's continuity checks take
        # seconds on the WAM.
        if not robot.ik_batch(poses).converged.all():
            continue
        if robot.ik_trajectory(poses, q0=q).converged.all():
            return q, poses
    raise RuntimeError(f"no reachable start for {kind}")


def chain(name: str, work: Path) -> tuple[Path, str, str]:
    """The URDF both solvers read, with its base and tip links.

    The WAM has no published URDF among the peers' packages: both read
    smoothik's own export of the built-in DH model (``world`` to ``tool``).
    Every other robot is the kinematics-only copy of the chain that run.py reads.
    """
    if name == "wam":
        urdf = work / "wam.urdf"
        urdf.write_text(sik.robots.wam().to_urdf(), encoding="utf-8")
        return urdf, "world", "tool"
    spec, source = resolve(name)
    return chain_copy(source, spec.base, spec.tip, work / f"{name}.urdf"), spec.base, spec.tip


def run(name: str, paths: int, n: int, work: Path) -> str:
    urdf, base, tip = chain(name, work)
    robot = sik.Robot.from_urdf(str(urdf), base_link=base, tip_link=tip)
    solver = tracik.setup(str(urdf), base, tip, BUDGET_S)
    rng = np.random.default_rng(0)
    counts = {"ik_path": 0, "ik_path reconfigurations": 0, "ik_trajectory": 0, "loop of ik": 0}
    counts["TRAC-IK loop"] = 0
    tracik_missed = 0
    for _ in range(paths):
        for kind in TRACES:
            q0, poses = start(robot, kind, n, rng)
            p = robot.ik_path(poses, q0=q0)
            counts["ik_path"] += jumps(q0, np.asarray(p.q)[p.rows])
            counts["ik_path reconfigurations"] += len(p.reconfigurations)
            counts["ik_trajectory"] += jumps(q0, robot.ik_trajectory(poses, q0=q0).q)
            prev, loop = q0, []
            for pose in poses:
                prev = robot.ik(pose, q0=prev).q
                loop.append(prev)
            counts["loop of ik"] += jumps(q0, np.asarray(loop))
            q, missed = tracik_loop(solver, q0, poses)
            counts["TRAC-IK loop"] += jumps(q0, q)
            tracik_missed += missed
    cells = " | ".join(str(v) for v in counts.values())
    return f"| {name} | {paths * len(TRACES)} | {cells} | {tracik_missed} |"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--paths", type=int, default=4)
    ap.add_argument("--waypoints", type=int, default=200)
    ap.add_argument("--out", type=Path, default=HERE / "path_tracik_results.md")
    ap.add_argument("--robots", nargs="+", default=["panda", "iiwa", "ur5", "wam"])
    args = ap.parse_args()
    head = (
        f"# Jumps above {BOUND} rad over the path test bed ({args.waypoints} waypoints a path)\n\n"
        "| robot | paths | ik_path | ik_path reconfigurations | ik_trajectory | loop of ik "
        "| TRAC-IK loop | TRAC-IK waypoints missed |\n|---|--:|--:|--:|--:|--:|--:|--:|\n"
    )
    with tempfile.TemporaryDirectory() as tmp:
        rows = [run(name, args.paths, args.waypoints, Path(tmp)) for name in args.robots]
    machine = (
        f"\nMeasured on {platform.machine()}, {platform.python_implementation()} "
        f"{platform.python_version()}, numpy {np.__version__}, pytracik {version('pytracik')}, "
        f"smoothik {sik.__version__}; each robot's URDF is the kinematics-only chain copy of "
        "run.py (the WAM's: smoothik's export of its DH model), read by both solvers; starts "
        "in the middle half of the ranges whose trace ik_batch and ik_trajectory reach, seed 0. "
        "TRAC-IK: Speed mode, 5 ms a solve; a miss keeps the previous answer.\n"
    )
    text = head + "\n".join(rows) + "\n" + machine
    args.out.write_text(text, encoding="utf-8")
    print(text)


if __name__ == "__main__":
    main()
