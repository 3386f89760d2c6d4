"""Building a map: checks before any work, the engine run, the merge and the summary.

:func:`build_map` refuses before any work (:class:`ReachError`): bad
parameters, a map whose memory estimate (grid, orientations, shards) exceeds
``max_memory`` (the estimate is in the message; nothing is allocated per voxel
or sample before it passes), and an ``out`` that the folder rules of
:mod:`smoothik.reach.folder` refuse (a map's manifest lists its files;
``force`` replaces a map with other parameters by removing only those). An
``out`` holding the same map resumes it: finished shards (checked by digest
and checksum) are kept, the others are computed.
"""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path

import numpy as np

import smoothik
from smoothik.progress import Progress
from smoothik.reach import engines, folder, store
from smoothik.reach.compute import make_plan
from smoothik.reach.params import MapParams, ReachError, memory_estimate, physical_memory

#: The most threads a batch accepts (``smoothik::solve::batch::MAX_THREADS``).
MAX_THREADS = 1024


def estimate(params: MapParams, robot=None) -> dict:
    """Voxels, samples and peak bytes of ``params`` without probing anything."""
    plan = make_plan(params, robot, grid_only=True)
    voxels = plan.grid.probed_count()
    K = params.per_voxel
    shard = min(plan.shard_voxels, max(voxels, 1)) * K  # a shard holds the voxels there are
    mem = memory_estimate(voxels, K, shard, plan.dof, params.keep_samples)
    return {"voxels": voxels, "samples": voxels * K, "bytes": mem, "plan": plan}


def build_map(
    params: MapParams,
    out: Path,
    engine: str = "embedded",
    threads: int | None = None,
    ray_address: str | None = None,
    ray_cpus: int | None = None,
    force: bool = False,
    progress: bool = True,
    figures: bool = True,
    max_memory: int | None = None,
    fail_marker: Path | None = None,
) -> dict:
    """Build (or resume) the map of ``params`` in ``out``; returns the summary.

    ``engine``: ``"embedded"`` (``threads`` rayon threads, None: one per core) or
    ``"ray"`` (``ray_address`` None: a local Ray with ``ray_cpus`` CPUs; else an
    existing cluster). ``max_memory`` [bytes] (None: half of this machine's RAM).
    ``fail_marker``: tests only (see :func:`smoothik.reach.engines.run_ray`).
    """
    params.validate()
    if engine not in ("embedded", "ray"):
        raise ReachError(f"engine must be embedded or ray, got {engine!r}")
    if threads is not None and not 1 <= threads <= MAX_THREADS:
        raise ReachError(f"threads must be in [1, {MAX_THREADS}], got {threads}")
    robot = params.load_robot()
    est = estimate(params, robot)
    limit = physical_memory() // 2 if max_memory is None else max_memory
    if est["bytes"] > limit:
        raise ReachError(
            f"this map needs about {_gib(est['bytes'])} ({est['voxels']} voxels of "
            f"{params.resolution} m, {params.per_voxel} orientations each: {est['samples']} "
            f"samples), over the limit of {_gib(limit)}; use a coarser --resolution, fewer "
            "--orientations or --rolls, or raise --max-memory"
        )
    if engine == "ray":
        engines.import_ray()
        if ray_address is not None:
            engines.check_ray_address(ray_address)
    out = Path(out)
    digest = params.digest()
    t0 = time.perf_counter()
    plan = make_plan(params, robot)
    files, dirs = folder.planned(plan.shards, params.keep_samples, _figures(plan, figures))
    folder.prepare(out, digest, files, dirs, force)
    shards_dir = out / "shards"
    folder.remove_stale_tmp(out)
    g = plan.grid
    grid = {
        "centre": list(g.centre),
        "resolution": g.resolution,
        "half": g.half,
        "planar": g.planar,
        "radius": g.radius,
        "task": plan.task,
        "shards": plan.shards,
        "shard_voxels": plan.shard_voxels,
    }
    meta = {"params": params.to_json(), "digest": digest, "grid": grid}
    store.write_json(out / "params.json", meta)
    K = params.per_voxel
    keep = params.keep_samples
    pending = [s for s in range(plan.shards) if not store.shard_done(shards_dir, s, digest, keep)]
    reused = plan.shards - len(pending)
    todo = set(pending)
    initial = sum(len(plan.shard_ids(s)) * K for s in range(plan.shards) if s not in todo)
    bar = Progress(plan.samples, "reach", enabled=progress, unit="samples", initial=initial)

    def on_done(shard: int, arrays: dict) -> None:
        ids = arrays["voxel"]
        vox = store.voxel_table(arrays, g.centres(ids), g.indices(ids))
        samp = store.sample_table(arrays) if keep else None
        store.write_shard(shards_dir, shard, digest, vox, samp)
        bar.step(len(ids) * K)

    t_solve = time.perf_counter()
    info = {"cpus": os.cpu_count(), "start_s": 0.0}
    try:
        if engine == "embedded":
            engines.run_embedded(plan, robot, pending, on_done, threads=threads)
        else:
            info = engines.run_ray(plan, pending, on_done, ray_address, ray_cpus, fail_marker)
    finally:
        bar.close()
    solve_s = time.perf_counter() - t_solve - info["start_s"]
    store.merge(shards_dir, out, plan.shards, keep)
    summary = _summary(params, digest, robot, plan, out, grid)
    summary["timings"] = {
        "engine": engine,
        "threads": threads,
        "cpus": info["cpus"],
        "engine_start_s": info["start_s"],
        "shards_computed": len(pending),
        "shards_reused": reused,
        "solve_s": solve_s,
        "samples_per_s": (plan.samples - initial) / solve_s if solve_s > 0 else None,
    }
    if figures:
        from smoothik.reach.figures import draw_figures

        summary["figures"] = draw_figures(out)
    summary["timings"]["total_s"] = time.perf_counter() - t0
    store.write_json(out / "summary.json", summary)
    return summary


def _gib(n: int) -> str:
    """``n`` bytes in GiB, compactly (a huge estimate in powers of ten)."""
    gib = n / 2**30
    return f"{gib:.1f} GiB" if gib < 1e6 else f"{gib:.2g} GiB"


def _figures(plan, figures: bool) -> list[str]:
    if not figures:
        return []
    from smoothik.reach.figures import figure_files

    return figure_files(plan.grid.planar)


def _summary(params, digest, robot, plan, out: Path, grid: dict) -> dict:
    """Parameters, robot, version, totals (timings are added by the caller)."""
    import pyarrow.parquet as pq

    vox = pq.read_table(out / "voxels.parquet", columns=["solved", "index", "w_mean"])
    solved = np.asarray(vox["solved"])
    index = np.asarray(vox["index"])
    return {
        "tool": "smoothik reach",
        "smoothik": smoothik.__version__,
        "digest": digest,
        "params": params.to_json(),
        "grid": grid,
        "robot": {
            "name": robot.name,
            "dof": robot.dof,
            "joint_names": list(robot.joint_names),
            "limits": np.asarray(robot.limits).tolist(),
            "base": np.asarray(robot.base).tolist(),
        },
        "totals": {
            "voxels": len(index),
            "voxels_reachable": int((solved > 0).sum()),
            "samples": int(plan.samples),
            "samples_solved": int(solved.sum()),
            "mean_index": float(index.mean()) if len(index) else 0.0,
        },
        "platform": {
            "python": platform.python_version(),
            "machine": platform.machine(),
            "cores": os.cpu_count(),
        },
    }
