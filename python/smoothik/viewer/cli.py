"""``smoothik view``: the viewer from the command line.

``smoothik view --robot panda``, ``smoothik view --urdf PATH [--base L
--tip L] [--package-dir D ...]`` or ``smoothik view --mjcf PATH [--base BODY
--tip BODY_OR_SITE]`` starts the viewer on ``--host`` (default 127.0.0.1) and
``--port`` (default 8080 or the next free one; a ``--port`` given and in use is
refused), prints its URL and serves until Ctrl-C. ``--export scene.html``
writes the scene as a self-contained HTML file and exits instead; it never
writes through a link or over a file smoothik did not write, and replaces one
it wrote only with ``--force`` (:mod:`smoothik.viewer.export`). Bad input (an
unknown robot, an unreadable URDF or MJCF, a port in use, a refused export
path) ends with one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _port(text: str) -> int:
    value = int(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port number 0-65535, got {value}")
    return value


def add_view_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``smoothik view``."""
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--robot", help="a built-in robot (smoothik.robots.names())")
    source.add_argument("--urdf", help="a URDF file; its visual meshes are drawn when found")
    source.add_argument("--mjcf", help="an MJCF (MuJoCo XML) file; its chain is drawn as links")
    parser.add_argument("--base", default=None, help="base link (URDF) or body (MJCF)")
    parser.add_argument("--tip", default=None, help="tip link (URDF), or body or site (MJCF)")
    parser.add_argument(
        "--package-dir",
        action="append",
        default=[],
        help="folder to resolve package:// mesh paths in (repeatable)",
    )
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to listen on (default: localhost only)"
    )
    parser.add_argument(
        "--port",
        type=_port,
        default=None,
        help="port, refused when in use (default 8080 or the next free; 0: any)",
    )
    parser.add_argument("--method", default="auto", help="initial IK method id (default auto)")
    parser.add_argument("--export", default=None, help="write the scene to this HTML file and exit")
    parser.add_argument(
        "--force", action="store_true", help="with --export: replace a file smoothik wrote"
    )
    parser.add_argument(
        "--seconds", type=float, default=None, help=argparse.SUPPRESS
    )  # bounded serving, for tests


def _load_robot(args: argparse.Namespace):
    import smoothik as sik

    if args.robot is not None:
        return sik.robots.load(args.robot), None
    if args.mjcf is not None:
        return sik.Robot.from_mjcf(args.mjcf, base=args.base, tip=args.tip), None
    return sik.Robot.from_urdf(args.urdf, base_link=args.base, tip_link=args.tip), args.urdf


def run_view(args: argparse.Namespace) -> int:
    """Run ``smoothik view`` with parsed ``args``; returns the exit code."""
    import smoothik as sik

    try:
        robot, urdf = _load_robot(args)
        if args.method not in sik.viewer.method_ids():
            raise sik.UnknownMethodError(
                f"unknown method {args.method!r}; choose one of {sik.viewer.method_ids()}"
            )
    except (sik.SmoothikError, OSError) as err:
        print(f"smoothik view: error: {err}", file=sys.stderr)
        return 2
    from smoothik.viewer.export import check_target
    from smoothik.viewer.server import Viewer

    port = 0 if args.export is not None and args.port is None else args.port
    try:
        if args.force and args.export is None:
            raise ValueError("--force applies to --export only")
        if args.export is not None:
            check_target(Path(args.export), args.force)  # before the server starts
        viewer = Viewer(
            robot,
            port=port,
            host=args.host,
            urdf=urdf,
            package_dirs=[Path(d) for d in args.package_dir],
            method=args.method,
            strict_port=args.port is not None,
        )
        if args.export is not None:
            with viewer:
                out = viewer.export_html(args.export, force=args.force)
            print(f"scene written to {out}")
            return 0
    except ValueError as err:  # a host or port we cannot use, joints not in the URDF, export
        print(f"smoothik view: error: {err}", file=sys.stderr)
        return 2
    print(f"smoothik viewer: {viewer.url} (Ctrl-C to stop)", flush=True)
    viewer.wait(args.seconds)
    return 0
