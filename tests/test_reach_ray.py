"""The Ray engine of smoothik.reach: the same files as the embedded engine, and a
killed worker's shard retried to the same result.

One local Ray session (``ray.init(num_cpus=2)``) serves every test of this file.
In CI (``CI=true``) a missing ray is a failure, never a skip.
"""

from __future__ import annotations

import os
import socket
import time

import numpy as np
import pytest

import smoothik as sik
from smoothik.reach import MapParams, build_map

try:
    import ray
except ModuleNotFoundError:  # pragma: no cover - depends on the environment
    ray = None
    if os.environ.get("CI", "").lower() == "true":
        raise RuntimeError(
            "CI=true but ray is not installed: .ci/run must install the reach extra"
        ) from None
    pytest.skip("ray is not installed (pip install 'smoothik[reach]')", allow_module_level=True)


@pytest.fixture(scope="module")
def ray_session():
    started = not ray.is_initialized()
    if started:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    if started:
        ray.shutdown()


def _maps(tmp_path, params: MapParams, **ray_kw) -> tuple:
    local, remote = tmp_path / "local", tmp_path / "ray"
    build_map(params, local, progress=False, figures=False)
    summary = build_map(params, remote, engine="ray", progress=False, figures=False, **ray_kw)
    return local, remote, summary


def test_reach_ray_gives_identical_files(ray_session, tmp_path):
    params = MapParams(
        robot="panda", resolution=0.3, orientations=6, shard_voxels=40, keep_samples=True
    )
    local, remote, summary = _maps(tmp_path, params)
    assert summary["timings"]["engine"] == "ray" and summary["timings"]["shards_computed"] > 2
    for name in ("voxels.parquet", "samples.parquet"):
        assert (local / name).read_bytes() == (remote / name).read_bytes(), name
    for shard in sorted((local / "shards").glob("shard-*")):
        assert shard.read_bytes() == (remote / "shards" / shard.name).read_bytes(), shard.name


def test_reach_ray_killed_worker_retried(ray_session, tmp_path):
    params = MapParams(robot="planar3r", resolution=0.05, orientations=8, shard_voxels=60)
    marker = tmp_path / "killed"
    local, remote, summary = _maps(tmp_path, params, fail_marker=marker)
    assert marker.exists(), "no worker was killed"
    assert summary["timings"]["shards_computed"] == summary["grid"]["shards"]
    assert (local / "voxels.parquet").read_bytes() == (remote / "voxels.parquet").read_bytes()


def test_reach_ray_urdf_robot_travels_as_text(ray_session, tmp_path):
    arm = sik.Robot.from_dh(
        [[0.5, 0, 0, 0], [0.3, 0, 0, 0]], limits=[[-np.pi, np.pi]] * 2, name="arm2r"
    )
    urdf = tmp_path / "arm2r.urdf"
    urdf.write_text(arm.to_urdf(), encoding="utf-8")
    params = MapParams(
        robot=None, urdf=str(urdf), resolution=0.05, task="position", shard_voxels=200
    )
    local, remote, summary = _maps(tmp_path, params)
    assert summary["timings"]["shards_computed"] > 1
    assert (local / "voxels.parquet").read_bytes() == (remote / "voxels.parquet").read_bytes()


def test_reach_ray_address_that_is_no_cluster_refused_in_bounded_time(
    tmp_path, capsys, monkeypatch
):
    from smoothik.cli import main
    from smoothik.reach import engines

    monkeypatch.setattr(engines, "RAY_JOIN_TIMEOUT", 8.0)
    with socket.socket() as listener:  # accepts TCP connections, speaks no Ray
        listener.bind(("127.0.0.1", 0))
        listener.listen(8)
        port = listener.getsockname()[1]
        t0 = time.monotonic()
        argv = ["reach", "--robot", "planar3r", "--resolution", "0.2", "--no-progress"]
        code = main([*argv, "--ray-address", f"127.0.0.1:{port}", "--out", str(tmp_path / "m")])
        elapsed = time.monotonic() - t0
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Ray cluster" in err and "Traceback" not in err
    assert elapsed < 60
    assert not (tmp_path / "m").exists()
