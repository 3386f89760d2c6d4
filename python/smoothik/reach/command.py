"""The ``smoothik reach`` subcommand: options, checks, and the run.

Bad option values and refused inputs (:class:`~smoothik.reach.params.ReachError`)
are usage errors: one line on stderr, exit code 2, before any work. Ctrl-C
stops after the shard in flight; finished shards are kept and the same
command resumes (exit code 130).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be finite and > 0, got {text}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {value}")
    return value


def _bytes(gib: float) -> int:
    """``gib`` GiB in bytes (exact for any finite float: no overflow to inf)."""
    return int(gib * 2**30) if gib < 2**900 else int(gib) << 30


def add_reach(sub) -> None:
    """Register ``reach`` on the ``smoothik`` command's subparsers."""
    p = sub.add_parser("reach", help="a reachability map (Parquet, summary JSON, figures)")
    who = p.add_argument_group("robot (one of --robot, --urdf, --mjcf)")
    who.add_argument("--robot", default=None, help="built-in robot name (default: panda)")
    who.add_argument("--urdf", default=None, help="URDF file of the robot")
    who.add_argument("--mjcf", default=None, help="MJCF (MuJoCo XML) file of the robot")
    who.add_argument("--base", default=None, help="URDF base link, or MJCF base body")
    who.add_argument("--tip", default=None, help="URDF tip link, or MJCF tip body or site")
    p.add_argument("--resolution", type=_positive_float, default=0.05, help="voxel edge [m]")
    p.add_argument(
        "--orientations",
        type=_positive_int,
        default=64,
        help="orientations per voxel (approach: directions)",
    )
    p.add_argument("--sampling", choices=("so3", "approach"), default="so3")
    p.add_argument("--rolls", type=_positive_int, default=1, help="rolls per approach direction")
    p.add_argument("--task", choices=("pose", "position"), default="pose")
    p.add_argument("--seed", type=_count, default=0, help="map seed (>= 0)")
    p.add_argument("--radius", type=_positive_float, default=None, help="probed sphere [m]")
    p.add_argument("--shard-voxels", type=_positive_int, default=None, help="voxels per shard")
    p.add_argument("--max-restarts", type=_count, default=10, help="auto's restarts per sample")
    p.add_argument("--local-iter", type=_positive_int, default=30, help="auto's iterations/seed")
    p.add_argument(
        "--no-precheck",
        action="store_true",
        help="probe every voxel's orientations, also where its position is not reached",
    )
    p.add_argument(
        "--scene", default=None, help="scene YAML (MoveIt or cuRobo): count collision-free only"
    )
    p.add_argument("--keep-samples", action="store_true", help="also write samples.parquet")
    p.add_argument("--out", required=True, help="map folder: new, empty, or the same map")
    p.add_argument("--force", action="store_true", help="replace a map with other parameters")
    p.add_argument("--threads", type=_positive_int, default=None, help="embedded engine threads")
    ray = p.add_mutually_exclusive_group()
    ray.add_argument("--ray", action="store_true", help="run on a local Ray")
    ray.add_argument("--ray-address", default=None, help="run on the Ray cluster at HOST:PORT")
    p.add_argument("--max-memory", type=_positive_float, default=None, help="GiB (default: RAM/2)")
    p.add_argument("--no-figures", action="store_true")
    p.add_argument("--no-progress", "--quiet", dest="no_progress", action="store_true")
    p.set_defaults(run=run_reach)


def run_reach(args: argparse.Namespace) -> int:
    """Run ``smoothik reach`` from parsed ``args``; returns the exit code."""
    from smoothik.reach.params import MapParams, ReachError

    try:
        import pyarrow  # noqa: F401
    except ModuleNotFoundError:
        print(
            "smoothik reach: error: this command needs pyarrow; install it with "
            "pip install 'smoothik[reach]'",
            file=sys.stderr,
        )
        return 1
    from smoothik.reach.build import build_map

    given = (args.robot, args.urdf, args.mjcf)
    robot = args.robot if any(g is not None for g in given) else "panda"
    params = MapParams(
        robot=robot,
        urdf=args.urdf,
        mjcf=args.mjcf,
        base=args.base,
        tip=args.tip,
        resolution=args.resolution,
        orientations=args.orientations,
        sampling=args.sampling,
        rolls=args.rolls,
        task=args.task,
        seed=args.seed,
        radius=args.radius,
        shard_voxels=args.shard_voxels,
        keep_samples=args.keep_samples,
        max_restarts=args.max_restarts,
        local_iter=args.local_iter,
        precheck=not args.no_precheck,
        scene=args.scene,
    )
    engine = "ray" if (args.ray or args.ray_address) else "embedded"
    try:
        for flag, path in (("--urdf", args.urdf), ("--mjcf", args.mjcf), ("--scene", args.scene)):
            if path is not None and not Path(path).is_file():
                raise ReachError(f"{flag} {path}: no such file")
        summary = build_map(
            params,
            Path(args.out),
            engine=engine,
            threads=args.threads,
            ray_address=args.ray_address,
            force=args.force,
            progress=not args.no_progress,
            figures=not args.no_figures,
            max_memory=None if args.max_memory is None else _bytes(args.max_memory),
        )
    except ReachError as err:
        print(f"smoothik reach: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "\nsmoothik reach: interrupted; finished shards are kept, run the same command "
            "to resume",
            file=sys.stderr,
        )
        return 130
    t = summary["totals"]
    print(
        f"map written to {args.out}: {t['voxels']} voxels, {t['samples']} samples, "
        f"{t['samples_solved']} solved, {summary['timings']['solve_s']:.1f} s"
    )
    return 0
