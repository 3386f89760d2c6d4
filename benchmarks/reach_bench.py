"""Throughput of ``smoothik reach``: samples per second for 1, 2 and the default
number of threads (embedded engine), the Ray engine on this machine against the
embedded one, and the time of a whole 1,000,000-sample Panda map.

Run: ``.venv/bin/python benchmarks/reach_bench.py`` (``--no-full`` skips the
1M-sample map, ``--no-ray`` the Ray run). Prints the machine, the versions and
one line per measurement; numbers are wall-clock and depend on the load.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

import smoothik
from smoothik.reach import MapParams, build_map
from smoothik.reach.compute import compute_shard, make_plan

#: Voxel edge [m] that gives about 1,000,000 samples for the Panda at 64 orientations.
FULL_RESOLUTION = 0.0635


def _versions() -> str:
    parts = [f"smoothik {smoothik.__version__}", f"python {platform.python_version()}"]
    for mod in ("pyarrow", "ray"):
        try:
            parts.append(f"{mod} {__import__(mod).__version__}")
        except ModuleNotFoundError:
            parts.append(f"{mod} missing")
    return ", ".join(parts)


def threads_rate(robot_name: str, orientations: int, shards: int) -> None:
    """Samples/s of ``compute_shard`` for the middle shards of a 0.1 m map."""
    params = MapParams(robot=robot_name, resolution=0.1, orientations=orientations)
    robot = params.load_robot()
    plan = make_plan(params, robot)
    mid = plan.shards // 2
    picks = list(range(max(0, mid - shards // 2), min(plan.shards, mid - shards // 2 + shards)))
    for threads in (1, 2, None):
        t0 = time.perf_counter()
        n = 0
        for s in picks:
            compute_shard(plan, s, robot, threads=threads)
            n += len(plan.shard_ids(s)) * params.per_voxel
        dt = time.perf_counter() - t0
        label = "default" if threads is None else str(threads)
        print(f"{robot_name} embedded threads={label:>7}: {n} samples {dt:6.2f} s {n / dt:9.0f}/s")


def engines_rate(resolution: float) -> None:
    """The same Panda map by the embedded engine and by a local Ray."""
    params = MapParams(robot="panda", resolution=resolution, orientations=32)
    with tempfile.TemporaryDirectory() as tmp:
        for engine in ("embedded", "ray"):
            t0 = time.perf_counter()
            s = build_map(params, Path(tmp) / engine, engine=engine, progress=False, figures=False)
            dt = time.perf_counter() - t0
            n = s["totals"]["samples"]
            print(
                f"panda {engine:>8} engine: {n} samples, solve {s['timings']['solve_s']:6.2f} s "
                f"({s['timings']['samples_per_s']:8.0f}/s), engine start "
                f"{s['timings']['engine_start_s']:5.2f} s, whole run {dt:6.2f} s"
            )
        same = (Path(tmp) / "embedded" / "voxels.parquet").read_bytes() == (
            Path(tmp) / "ray" / "voxels.parquet"
        ).read_bytes()
        print(f"identical voxels.parquet: {same}")


def full_map() -> None:
    """A 1,000,000-sample Panda map (64 orientations), embedded engine, all cores."""
    params = MapParams(robot="panda", resolution=FULL_RESOLUTION, orientations=64)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        s = build_map(params, Path(tmp) / "map", progress=True, figures=True)
        dt = time.perf_counter() - t0
        t = s["totals"]
        print(
            f"panda full map: {t['voxels']} voxels, {t['samples']} samples, "
            f"{t['samples_solved']} solved; solve {s['timings']['solve_s']:.1f} s, "
            f"whole run with merge and figures {dt:.1f} s"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-full", action="store_true", help="skip the 1M-sample map")
    ap.add_argument("--no-ray", action="store_true", help="skip the Ray engine")
    ap.add_argument("--shards", type=int, default=4, help="shards per thread-count measurement")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}")
    print(f"versions: {_versions()}")
    print(f"load average: {os.getloadavg()}")
    threads_rate("panda", 64, args.shards)
    threads_rate("ur5", 64, args.shards)
    if not args.no_ray:
        engines_rate(0.15)
    if not args.no_full:
        full_map()


if __name__ == "__main__":
    main()
