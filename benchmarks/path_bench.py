"""Path mode against the greedy options on the test bed (Panda, iiwa14, UR5, WAM).

For each robot, `--paths` random mid-range starts, each with a circle,
square, line, 150 deg rotation about the tool axis and figure eight of
`--waypoints` poses: jumps above 0.25 rad and wall time of

- ``ik_path`` (path mode),
- ``ik_trajectory(method="auto")`` (greedy, with sub-goal tracking),
- a plain loop of ``ik(method="auto", q0=previous answer)``.

Also reproduces the issue-14 finding (ik_trajectory jumps more than the
loop on the Panda): ``--why`` prints, per extra jump, whether the two
answers differ already at the previous waypoint.

    python benchmarks/path_bench.py --waypoints 200 --paths 5
    python benchmarks/path_bench.py --robots wam --paths 1
    python benchmarks/path_bench.py --issue25

``--issue25`` times the WAM paths of issue 25 item 5 (a large step, a
waypoint out of reach, a circle 60 % reachable, 3 of 13 waypoints 5 m
away) against the sum of their waypoints' single ``ik`` calls, all in one
run, the shortest of ``--repeat`` runs each (the least disturbed on a
loaded machine), and prints the ratios.

On the WAM a trace with a waypoint that has no within-limits analytic
solution is skipped before the greedy trajectory runs (its analytic
continuity check on every unreachable waypoint would dominate the run).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import smoothik as sik

TRACES = ["circle", "square", "line", "rotation", "eight"]


def trace(robot, q, kind, n):
    p0 = robot.fk(q)
    out = []
    for i in range(n):
        s = i / (n - 1)
        p = p0.copy()
        a = 2 * np.pi * s
        if kind == "circle":
            p[:3, 3] += [0.05 * (np.cos(a) - 1), 0.05 * np.sin(a), 0]
        elif kind == "square":
            e = min(int(4 * s), 3)
            f = 4 * s - e
            c = [(0, 0), (0.08, 0), (0.08, 0.08), (0, 0.08), (0, 0)]
            (x0, z0), (x1, z1) = c[e], c[e + 1]
            p[:3, 3] += [x0 + f * (x1 - x0), 0, z0 + f * (z1 - z0)]
        elif kind == "line":
            p[:3, 3] += [0, 0.15 * s, -0.06 * s]
        elif kind == "rotation":
            t = np.radians(150) * s
            rz = np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])
            p[:3, :3] = p0[:3, :3] @ rz
        else:
            p[:3, 3] += [0, 0.05 * np.sin(a), 0.025 * np.sin(2 * a)]
        out.append(p)
    return np.asarray(out)


def jumps(q0, q):
    return int((np.abs(np.diff(np.vstack([q0, q]), axis=0)).max(axis=1) > 0.25).sum())


def reachable_start(robot, kind, n, rng):
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    for _ in range(200):
        q = 0.5 * (lo + hi) + rng.uniform(-0.25, 0.25, robot.dof) * (hi - lo)
        poses = trace(robot, q, kind, n)
        if robot.analytic_family == "wam" and not all(
            any(s.within_limits for s in sik.analytic.wam(robot, p)) for p in poses
        ):
            continue
        if robot.ik_trajectory(poses, q0=q).converged.all():
            return q, poses
    raise RuntimeError("no reachable start")


ISSUE_Q0 = [0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081]


def issue_paths(robot):
    """The paths of issue 25 item 5 (and issue 26 E6) from ISSUE_Q0."""
    t0 = robot.fk(ISSUE_Q0)

    def moved(d):
        p = t0.copy()
        p[:3, 3] += d
        return p

    def circle(n):
        a = 2 * np.pi * np.arange(n) / n
        return np.array([moved([0, 0.12 * (np.cos(t) - 1), 0.12 * np.sin(t)]) for t in a])

    far = [3, 7, 10]
    e6 = [moved([5.0 if k in far else 0.0, 0.01 * k, -0.01 * k]) for k in range(13)]
    return {
        "step -0.24 m": np.array([t0, moved([0, 0, -0.24])]),
        "far +3 m": np.array([t0, moved([3.0, 0, 0])]),
        "circle 40": circle(40),
        "3 of 13 far": np.array(e6),
        "circle 400": circle(400),
    }


def shortest(f, repeat):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def issue25(repeat: int, cases: str) -> None:
    wam = sik.robots.wam()
    print(f"WAM, issue 25 item 5 paths, shortest of {repeat} runs, threads=1 for ik_path")
    for name, poses in issue_paths(wam).items():
        if cases and name not in cases.split(","):
            continue
        reached = sum(wam.ik(p).converged for p in poses)
        singles = shortest(lambda poses=poses: [wam.ik(p) for p in poses], repeat)
        traj = shortest(lambda poses=poses: wam.ik_trajectory(poses, q0=ISSUE_Q0), repeat)
        path = shortest(lambda poses=poses: wam.ik_path(poses, q0=ISSUE_Q0, threads=1), repeat)
        print(
            f"  {name:13s} {len(poses):4d} waypoints, {reached:4d} reachable: "
            f"singles {1e3 * singles:8.3f} ms, ik_trajectory {1e3 * traj:8.3f} ms "
            f"({traj / singles:6.1f}x), ik_path {1e3 * path:8.3f} ms ({path / singles:6.1f}x)",
            flush=True,
        )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--waypoints", type=int, default=200)
    ap.add_argument("--paths", type=int, default=4)
    ap.add_argument("--why", action="store_true")
    ap.add_argument("--robots", default="panda,iiwa14,ur5,wam")
    ap.add_argument("--issue25", action="store_true")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--cases", default="", help="with --issue25: names of cases, comma-separated")
    args = ap.parse_args()
    if args.issue25:
        issue25(args.repeat, args.cases)
        return
    for name in args.robots.split(","):
        robot = getattr(sik.robots, name)()
        rng = np.random.default_rng(0)
        tot = {"path": [0, 0.0], "trajectory": [0, 0.0], "loop": [0, 0.0]}
        for _ in range(args.paths):
            for kind in TRACES:
                q0, poses = reachable_start(robot, kind, args.waypoints, rng)
                t = time.perf_counter()
                p = robot.ik_path(poses, q0=q0)
                tot["path"][1] += time.perf_counter() - t
                tot["path"][0] += jumps(q0, p.q)
                t = time.perf_counter()
                g = robot.ik_trajectory(poses, q0=q0, method="auto")
                tot["trajectory"][1] += time.perf_counter() - t
                tot["trajectory"][0] += jumps(q0, g.q)
                t = time.perf_counter()
                prev, loop = q0, []
                for pose in poses:
                    prev = robot.ik(pose, q0=prev, method="auto").q
                    loop.append(prev)
                tot["loop"][1] += time.perf_counter() - t
                tot["loop"][0] += jumps(q0, np.asarray(loop))
                if args.why:
                    explain(q0, g.q, np.asarray(loop), name, kind)
        count = args.paths * len(TRACES)
        print(
            f"{name}: jumps > 0.25 rad over {count} paths of {args.waypoints}: "
            + ", ".join(f"{k} {v[0]} ({1e3 * v[1] / count:.1f} ms/path)" for k, v in tot.items())
        )


def explain(q0, traj, loop, name, kind):
    """Per step where only the trajectory jumps: has it already left the loop's branch?"""
    qt = np.vstack([q0, traj])
    ql = np.vstack([q0, loop])
    jt = np.abs(np.diff(qt, axis=0)).max(axis=1) > 0.25
    jl = np.abs(np.diff(ql, axis=0)).max(axis=1) > 0.25
    for k in np.flatnonzero(jt & ~jl):
        apart = float(np.abs(qt[k] - ql[k]).max())
        print(
            f"  {name} {kind} step {k}: trajectory jumps, loop does not; "
            f"before it they differ by {apart:.3f} rad"
        )


if __name__ == "__main__":
    main()
