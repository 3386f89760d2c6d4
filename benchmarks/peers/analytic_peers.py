"""Analytic IK side by side: smoothik's closed forms against EAIK (PyPI ``EAIK``)
and ik-geo (PyPI ``ik-geo``), every solution of each goal, with solution counts.

Robots: the UR5 (6R, all solutions) and the iiwa and Panda with one joint
locked (q7 = 0.3: the 6R problem the peers solve; smoothik solves the Panda at
``free = q7`` and the iiwa at the swivel angle of the goal's own configuration,
so its iiwa counts are of a different slice and are reported as such). Goals are
FK of uniform random configurations within the limits (seeded). Every answer
is checked here with smoothik's FK (1e-8 m / rad); a solution counts only when
FK confirms it. Times are per call from Python, one thread, over ``--rounds``
passes: the median of every call and the median of each goal's fastest pass.
smoothik is timed twice: ``analytic.solve`` with every solution's ``q`` read
(a Python object per solution) and ``analytic.solve_array`` (one array of
every solution's ``q``, as the peers return theirs).

Not run in CI. Set up the venv as benchmarks/peers/setup.sh does, then add the
two peers (``pip install EAIK ik-geo`` inside benchmarks/peers/.venv) and run

    benchmarks/peers/.venv/bin/python benchmarks/peers/analytic_peers.py --goals 200

A peer that is not installed, or whose API differs from the one used here, is
reported as unavailable with the reason; nothing is guessed.
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import time
from pathlib import Path

import numpy as np

import smoothik as sik

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "urdf"
Q7 = 0.3


def robots():
    """(name, smoothik robot from the URDF, URDF path, locked joint or None):
    every solver sees the same URDF frames."""
    ur5 = DATA / "ur5" / "ur5_robot.urdf"
    iiwa = DATA / "iiwa" / "model.urdf"
    panda = DATA / "panda" / "panda.urdf"
    return [
        # EAIK ends the UR5 at wrist_3_link (tool0 is a fixed joint past it).
        ("ur5", sik.Robot.from_urdf(str(ur5), "base_link", "wrist_3_link"), ur5, None),
        ("iiwa", sik.Robot.from_urdf(str(iiwa)), iiwa, 6),
        ("panda", sik.Robot.from_urdf(str(panda), "panda_link0", "panda_link8"), panda, 6),
    ]


def goals(robot, n, seed, locked):
    rng = np.random.default_rng(seed)
    lo, hi = np.maximum(robot.limits[:, 0], -np.pi), np.minimum(robot.limits[:, 1], np.pi)
    qs = rng.uniform(lo, hi, size=(n, robot.dof))
    if locked is not None:
        qs[:, locked] = Q7
    return qs, [robot.fk(q) for q in qs]


def confirmed(robot, pose, q_list, locked):
    """How many of q_list reach pose by smoothik's FK (q of length dof, or
    dof - 1 with the locked joint inserted)."""
    count = 0
    for q in q_list:
        q = np.asarray(q, dtype=float)
        if locked is not None and q.shape[0] == robot.dof - 1:
            q = np.insert(q, locked, Q7)
        if q.shape[0] == robot.dof and np.allclose(robot.fk(q), pose, atol=1e-8):
            count += 1
    return count


def timed(fn, poses, rounds):
    """Per-call times of `fn` on every pose, `rounds` passes after an untimed
    one: the median over
    every call and the median of each pose's fastest pass (less disturbed by
    other jobs on a shared machine), in µs, and the answers of the last pass."""
    for pose in poses:  # one untimed pass: caches, lazy set-up, clock ramp
        fn(pose)
    best = [float("inf")] * len(poses)
    every, answers = [], []
    for _ in range(rounds):
        answers = []
        for i, pose in enumerate(poses):
            t0 = time.perf_counter()
            out = fn(pose)
            t = time.perf_counter() - t0
            every.append(t)
            best[i] = min(best[i], t)
            answers.append(out)
    return statistics.median(every) * 1e6, statistics.median(best) * 1e6, answers


def smoothik_solver(name, robot, qs, array=False):
    """smoothik's every solution at the goal's own free value (7R): a list
    of each solution's q from ``analytic.solve``, or (``array``) the rows of
    ``analytic.solve_array``'s one array."""
    free = {i: None for i in range(len(qs))}
    if robot.dof == 7:
        for i, q in enumerate(qs):
            free[i] = sik.analytic.free_value(robot, q)
    it = itertools.count()

    def solve(pose):
        i = next(it) % len(qs)
        return [s.q for s in sik.analytic.solve(robot, pose, free=free[i])]

    def solve_array(pose):
        i = next(it) % len(qs)
        return sik.analytic.solve_array(robot, pose, free=free[i])[0]

    # A 6R arm has no free value to look up (the peers' closures look up
    # nothing either).
    if robot.dof == 6:
        return (
            (lambda p: sik.analytic.solve_array(robot, p)[0])
            if array
            else (lambda p: [s.q for s in sik.analytic.solve(robot, p)])
        )
    return solve_array if array else solve


def eaik_solver(robot, urdf, locked):
    from eaik.IK_URDF import UrdfRobot

    fixed = [] if locked is None else [(locked, Q7)]
    if "panda" in str(urdf):
        fixed += [(7, 0.0), (8, 0.0)]  # the two finger joints
    bot = UrdfRobot(str(urdf), fixed)
    # EAIK's end frame may differ from the URDF tip's by a constant offset
    # (the UR5: x and z turned over); measured at q = 0.
    q_home = np.zeros(robot.dof)
    if locked is not None:
        q_home[locked] = Q7
        q6 = np.delete(q_home, locked)
    else:
        q6 = q_home
    try:
        offset = np.linalg.inv(robot.fk(q_home)) @ np.asarray(bot.fwdKin(q6))
    except RuntimeError:  # EAIK's FK refuses a model with locked joints
        offset = np.eye(4)

    def solve(pose):
        sol = bot.IK(pose @ offset)
        return [q for q, ls in zip(sol.Q, sol.is_LS, strict=False) if not ls]

    return solve


def poe(robot, q_home):
    """Product-of-exponentials data of `robot` at `q_home` from FK and the
    Jacobian: unit axes h (n, 3), points o on them (n, 3), the tool pose."""
    tool = robot.fk(q_home)
    jac = robot.jacobian(q_home)
    h = jac[3:].T.copy()
    v = jac[:3].T
    o = np.array([tool[:3, 3] + np.cross(hi, vi) for hi, vi in zip(h, v, strict=True)])
    return h, o, tool


def meet(o1, h1, o2, h2):
    """The midpoint of the common normal of two lines (intersecting axes)."""
    a = np.array([h1, -h2]).T
    t = np.linalg.lstsq(a, o2 - o1, rcond=None)[0]
    return 0.5 * (o1 + t[0] * h1 + o2 + t[1] * h2)


def ikgeo_solver(robot, locked):
    """ik-geo on the 6R problem: the UR5 directly (three parallel, two
    intersecting); a 7R arm with q7 locked reversed (its axes 5, 6 meet and
    1-3 meet: a spherical wrist with intersecting first two axes)."""
    from ik_geo import Robot as IkGeo

    q_home = np.zeros(robot.dof)
    if locked is not None:
        q_home[locked] = Q7
    h, o, tool = poe(robot, q_home)
    if locked is None:
        p = np.vstack([o[0], np.diff(o, axis=0), tool[:3, 3] - o[-1]])
        bot = IkGeo.three_parallel_two_intersecting(h.tolist(), p.tolist())

        def solve(pose):
            # ik-geo reads the rotation transposed (row-major as given).
            r = (pose[:3, :3] @ tool[:3, :3].T).T
            return [q for q, _, ls in bot.get_ik_sorted(r, pose[:3, 3]) if not ls]

        return solve
    # Reversed chain: T^-1 = E'(q6) ... E'(q1) A with A = T(q_home)^-1.
    # ik-geo wants the points of intersecting axes at their intersection.
    s_pt, p_pt = meet(o[0], h[0], o[1], h[1]), meet(o[4], h[4], o[5], h[5])
    o = o.copy()
    o[0:3] = s_pt
    o[4:6] = p_pt
    a = np.linalg.inv(tool)
    hr = np.array([-(a[:3, :3] @ h[5 - k]) for k in range(6)])
    orr = np.array([a[:3, :3] @ o[5 - k] + a[:3, 3] for k in range(6)])
    p = np.vstack([orr[0], np.diff(orr, axis=0), a[:3, 3] - orr[-1]])
    bot = IkGeo.spherical_two_intersecting(hr.tolist(), p.tolist())

    def solve(pose):
        inv = np.linalg.inv(pose)
        r = (inv[:3, :3] @ a[:3, :3].T).T
        out = []
        for q, _, ls in bot.get_ik_sorted(r, inv[:3, 3]):
            if not ls:
                out.append(list(q)[::-1])
        return out

    return solve


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=200)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--rounds", type=int, default=5, help="passes over the goals")
    args = ap.parse_args()
    print(f"load average at the start: {os.getloadavg()}\n")
    print(
        "| robot | solver | median per call [µs] | median of each goal's fastest pass [µs] "
        "| mean solutions (FK-confirmed) |"
    )
    print("|---|---|---|---|---|")
    for name, robot, urdf, locked in robots():
        qs, poses = goals(robot, args.goals, args.seed, locked)
        for label in ("smoothik", "smoothik solve_array", "EAIK", "ik-geo"):
            try:
                if label.startswith("smoothik"):
                    fn = smoothik_solver(name, robot, qs, array=label != "smoothik")
                elif label == "EAIK":
                    fn = eaik_solver(robot, urdf, locked)
                else:
                    fn = ikgeo_solver(robot, locked)
                med, fast, answers = timed(fn, poses, args.rounds)
            except Exception as exc:  # a peer's failure is reported, not fatal
                print(f"| {name} | {label} | unavailable: {type(exc).__name__}: {exc} | | |")
                continue
            counts = [confirmed(robot, p, a, locked) for p, a in zip(poses, answers, strict=True)]
            print(f"| {name} | {label} | {med:.2f} | {fast:.2f} | {np.mean(counts):.2f} |")
    print(f"\nload average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
