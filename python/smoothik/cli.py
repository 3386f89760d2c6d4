"""The ``smoothik`` command line.

``smoothik bench`` reproduces the thesis's experiments (Tables 1-4, the
figures of sections 5 and 6.2, the claims) into a report folder; ``smoothik
demo`` prints FK and the Jacobian of every built-in robot at the middle of its
joint ranges; ``smoothik reach`` builds a reachability map
(:mod:`smoothik.reach`); ``smoothik view`` starts the interactive 3-D viewer
(:mod:`smoothik.viewer.cli`).

Bad option values are usage errors (exit code 2, one line on stderr, never a
traceback), checked before any work; so is an ``--out`` that the benchmark may
not write (:mod:`smoothik.bench.output`). A missing optional package ends the
command with one line that names the extra to install (:data:`EXTRAS`).
Progress goes to stderr (:mod:`smoothik.progress`); ``--no-progress`` (or
``--quiet``) turns it off.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from smoothik import robots
from smoothik.reach.command import add_reach

#: The extra (``pip install 'smoothik[EXTRA]'``) that provides each optional
#: top-level module the commands import.
EXTRAS = {
    "matplotlib": "plots",
    "pyarrow": "reach",
    "ray": "reach",
    "viser": "viewer",
    "yourdfpy": "viewer",
    "trimesh": "viewer",
}


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr,
    ``PROG: error: MESSAGE (see PROG --help)``, and exit code 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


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


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return value


#: The most goals per table of ``smoothik bench`` (the thesis's tables have 1000).
MAX_GOALS = 100_000


def _goal_count(text: str) -> int:
    value = _positive_int(text)
    if value > MAX_GOALS:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_GOALS}, got {value}")
    return value


def _seed(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {value}")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be finite and positive, got {text}")
    return value


def _names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]


def _bench(args: argparse.Namespace) -> int:
    from smoothik.bench.report import ROBOTS, BenchError, Options, run_bench
    from smoothik.bench.run import Settings

    opts = Options(
        robots=list(ROBOTS) if args.robots is None else args.robots,
        methods=args.methods,
        goals=args.goals,
        seed=args.seed,
        settings=Settings(tol=args.tol, tol_orientation=args.tol_orientation),
        out=Path(args.out),
        quick=args.quick,
        progress=not args.no_progress,
    )
    try:
        out = run_bench(opts)
    except BenchError as err:
        print(f"smoothik bench: error: {err}", file=sys.stderr)
        return 2
    print(f"report written to {out / 'report.md'}")
    return 0


def _add_bench(sub) -> None:
    bench = sub.add_parser("bench", help="the thesis benchmark: tables, figures, claims")
    bench.add_argument(
        "--robots",
        type=_names,
        default=None,
        help="comma-separated: planar4r (Tables 1-2), wam (Tables 3-4, trajectory)",
    )
    bench.add_argument(
        "--methods",
        type=_names,
        default=None,
        help="comma-separated method ids (default: every registered method)",
    )
    bench.add_argument(
        "--goals", type=_goal_count, default=1000, help=f"goals per table (1 to {MAX_GOALS})"
    )
    bench.add_argument("--seed", type=_seed, default=2024, help="seed of goals and starts (>= 0)")
    bench.add_argument("--tol", type=_positive_float, default=1e-4, help="position tolerance m")
    bench.add_argument(
        "--tol-orientation", type=_positive_float, default=1e-3, help="orientation tolerance rad"
    )
    bench.add_argument(
        "--out",
        default="report",
        help="report folder: new, empty, or an earlier report (only the files its manifest "
        "lists are replaced, at the end)",
    )
    bench.add_argument("--quick", action="store_true", help="50 goals per table")
    bench.add_argument(
        "--no-progress", "--quiet", dest="no_progress", action="store_true", help="no progress"
    )
    bench.set_defaults(run=_bench)


def _view(args: argparse.Namespace) -> int:
    from smoothik.viewer.cli import run_view

    return run_view(args)


def _add_view(sub) -> None:
    from smoothik.viewer.cli import add_view_arguments

    view = sub.add_parser("view", help="interactive 3-D viewer in the browser (live IK)")
    add_view_arguments(view)
    view.set_defaults(run=_view)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``smoothik`` command."""
    parser = OneLineParser(prog="smoothik", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="FK and Jacobian of every built-in robot")
    demo.add_argument("--no-jacobian", dest="jacobian", action="store_false")
    demo.set_defaults(run=_demo)
    _add_bench(sub)
    add_reach(sub)
    _add_view(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: parse ``argv`` and run the chosen command; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except ModuleNotFoundError as err:
        top = (err.name or "").split(".")[0]
        if top not in EXTRAS:
            raise
        print(
            f"smoothik {args.command}: error: this command needs {top}; install it with "
            f"pip install 'smoothik[{EXTRAS[top]}]'",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
