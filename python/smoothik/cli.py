"""The ``smoothik`` command line.

``smoothik demo`` prints FK and the Jacobian of every built-in robot at the
middle of its joint ranges (the main job until the thesis benchmark lands).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from smoothik import robots


def _demo(args: argparse.Namespace) -> int:
    np.set_printoptions(precision=4, suppress=True, linewidth=120)
    for name in robots.names():
        robot = robots.load(name)
        q = robot.middle()
        T = robot.fk(q)
        J = robot.jacobian(q)
        print(f"== {name}: dof {robot.dof}, joint types {robot.joint_types}")
        print(f"q (mid-range) = {q}")
        print(f"tool position = {T[:3, 3]} m")
        print(f"manipulability (pose rows or planar) = {robot.manipulability(q):.6g}")
        if args.jacobian:
            print(f"J =\n{J}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``smoothik`` command."""
    parser = argparse.ArgumentParser(prog="smoothik", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="FK and Jacobian of every built-in robot")
    demo.add_argument("--no-jacobian", dest="jacobian", action="store_false")
    demo.set_defaults(run=_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: parse ``argv`` and run the chosen command; returns the exit code."""
    args = build_parser().parse_args(argv)
    return int(args.run(args))


if __name__ == "__main__":
    sys.exit(main())
