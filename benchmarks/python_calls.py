"""Per-call cost of the Python API (FK and Jacobian of the WAM and the Panda).

Run: ``.venv/bin/python benchmarks/python_calls.py``. Prints microseconds per
call measured with timeit on one thread, with the machine and versions, so the
binding overhead can be compared with the criterion numbers of
``cargo bench -p smoothik --bench kinematics`` in the same run.
"""

from __future__ import annotations

import platform
import timeit

import numpy as np

import smoothik as sik


def per_call_us(fn, repeat: int = 5, number: int = 20000) -> float:
    """Best-of-`repeat` time of one call, in microseconds."""
    return min(timeit.repeat(fn, repeat=repeat, number=number)) / number * 1e6


def main() -> None:
    """Print a Markdown table of per-call costs."""
    print(
        f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}"
    )
    print(f"smoothik {sik.__version__}, numpy {np.__version__}\n")
    print("| robot | call | µs per call |")
    print("|---|---|---|")
    for name in ["wam", "panda"]:
        robot = sik.robots.load(name)
        q = robot.middle() + 0.1
        for label, fn in [
            ("fk", lambda r=robot, q=q: r.fk(q)),
            ("jacobian", lambda r=robot, q=q: r.jacobian(q)),
            ("fk_frames", lambda r=robot, q=q: r.fk_frames(q)),
        ]:
            print(f"| {name} | {label} | {per_call_us(fn):.2f} |")


if __name__ == "__main__":
    main()
