"""Instructions per Python call of smoothik's small calls, counted by callgrind:
a measure of the binding overhead that does not move with the machine's load
(the µs of ``benchmarks/python_calls.py`` do).

Each call runs ``--calls`` times in a child Python process under
``valgrind --tool=callgrind``, as ``deque(map(f, *args), maxlen=0)``, with
collection switched on only inside CPython's ``map_next`` (``--collect-atstart=no
--toggle-collect=map_next``): the count is the call itself (argument
conversion, the Rust work, the result object, freeing it) plus the few
instructions of ``map_next``, shown by the ``map(len)`` row. One warm-up call
first (per-thread caches, family detection). Instructions are the ``Ir`` of
callgrind (user space, all of the process's code in that window).

Run: ``.venv/bin/python benchmarks/call_instructions.py`` (valgrind on PATH; a
few minutes). ``--only fk,ik`` picks rows by substring; EAIK's rows appear when
``eaik`` imports (the temporary venv of benchmarks/peers/, see
benchmarks/python_calls_results.md). ``PYTHONPATH`` chooses which smoothik is
counted, so that a build of another commit can be counted in the same run.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

URDF = Path(__file__).resolve().parents[1] / "tests" / "data" / "urdf" / "ur5" / "ur5_robot.urdf"

SETUP = textwrap.dedent(
    """
    import collections, functools, itertools, sys
    import numpy as np
    import smoothik as sik

    calls = int(sys.argv[1])
    URDF = sys.argv[2]
    ur5, panda, wam, iiwa = (sik.robots.load(n) for n in ("ur5", "panda", "wam", "iiwa14"))
    rng = np.random.default_rng(3)

    def poses(robot, n=64):
        lo = np.maximum(robot.limits[:, 0], -np.pi)
        hi = np.minimum(robot.limits[:, 1], np.pi)
        return [robot.fk(q) for q in rng.uniform(lo, hi, size=(n, robot.dof))]

    def cycled(items):
        return itertools.islice(itertools.cycle(items), calls)

    def rep(x):
        return itertools.repeat(x, calls)
    """
)

# label -> (extra setup, the iterables after the function, the function)
ROWS: dict[str, tuple[str, str, str]] = {
    "map(len) (the loop alone)": ("", "rep([1.0])", "len"),
    "wam.fk(q), q a float64 array": ("q = wam.middle() + 0.1", "rep(q)", "wam.fk"),
    "panda.fk(q), q a float64 array": ("q = panda.middle() + 0.1", "rep(q)", "panda.fk"),
    "panda.fk(q), q a list": ("q = list(panda.middle() + 0.1)", "rep(q)", "panda.fk"),
    "panda.jacobian(q)": ("q = panda.middle() + 0.1", "rep(q)", "panda.jacobian"),
    "ur5: analytic.solve_array(ur5, pose)": (
        "P = poses(ur5)",
        "rep(ur5), cycled(P)",
        "sik.analytic.solve_array",
    ),
    "panda: analytic.solve_array(panda, pose, free)": (
        "P = poses(panda); F = [float(rng.uniform(-2.8, 2.8)) for _ in P]",
        "rep(panda), cycled(P), cycled(F)",
        "sik.analytic.solve_array",
    ),
    "iiwa14: analytic.solve_array(iiwa14, pose, free)": (
        "P = poses(iiwa); F = [float(rng.uniform(-3.1, 3.1)) for _ in P]",
        "rep(iiwa), cycled(P), cycled(F)",
        "sik.analytic.solve_array",
    ),
    "ur5: analytic.solve(ur5, pose)": (
        "P = poses(ur5)",
        "rep(ur5), cycled(P)",
        "sik.analytic.solve",
    ),
    "ur5.ik(pose) (auto, closed form, self-checked default)": (
        "P = poses(ur5)",
        "cycled(P)",
        "ur5.ik",
    ),
    "ur5.ik(pose, self_collision=False) (the kinematic closed form)": (
        "P = poses(ur5); ik = functools.partial(ur5.ik, self_collision=False)",
        "cycled(P)",
        "ik",
    ),
    "panda.ik(pose) (auto)": ("P = poses(panda)", "cycled(P)", "panda.ik"),
    "iiwa14.ik(pose) (auto)": ("P = poses(iiwa)", "cycled(P)", "iiwa.ik"),
    "EAIK: UR5 URDF bot.IK(pose)": (
        textwrap.dedent(
            """
            from eaik.IK_URDF import UrdfRobot
            bot = UrdfRobot(URDF, [])
            P = poses(ur5)
            """
        ),
        "cycled(P)",
        "bot.IK",
    ),
}


def count(setup: str, iters: str, fn: str, calls: int) -> float | None:
    """Instructions per call, or None when the row's set-up fails (a peer not installed)."""
    check = subprocess.run(
        [sys.executable, "-c", SETUP + setup + f"\n{fn}\n", "1", str(URDF)],
        capture_output=True,
        text=True,
    )
    if check.returncode != 0:
        return None
    code = (
        SETUP
        + setup
        + f"\nf = {fn}\n"
        + (
            # the warm-up call, outside map_next (zip's loop)
            f"for args in zip({iters}):\n    f(*args)\n    break\n"
            f"collections.deque(map(f, {iters}), maxlen=0)\n"
        )
    )
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        proc = subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                "--collect-atstart=no",
                "--toggle-collect=map_next",
                f"--callgrind-out-file={out}",
                sys.executable,
                "-c",
                code,
                str(calls),
                str(URDF),
            ],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": "0"},
        )
        found = re.search(r"Collected : (\d+)", proc.stderr)
        if proc.returncode != 0 or not found:
            raise RuntimeError(f"callgrind failed for {fn}: {proc.stderr[-2000:]}")
    return int(found.group(1)) / calls


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--only", default="", help="comma-separated substrings of row labels")
    args = ap.parse_args()
    picks = [s for s in args.only.split(",") if s]
    import smoothik

    print(f"smoothik from {os.path.dirname(smoothik.__file__)}, python {sys.version.split()[0]}")
    print(f"load average at the start: {os.getloadavg()}\n")
    print("| call | instructions per call |")
    print("|---|--:|")
    for label, (setup, iters, fn) in ROWS.items():
        if picks and not any(p in label for p in picks):
            continue
        n = count(setup, iters, fn, args.calls)
        shown = "unavailable (does not import here)" if n is None else f"{n:,.0f}"
        print(f"| {label} | {shown} |", flush=True)
    print(f"\nload average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
