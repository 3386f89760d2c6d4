"""The engines that solve a map's shards: embedded (rayon threads, the default)
and Ray (a local Ray, or an existing cluster by address).

Both call :func:`smoothik.reach.compute.compute_shard` on the same plan and
hand each finished shard to ``on_done(shard, arrays)`` (which writes it), so
the files are the same whichever engine ran. Ray tasks are retried when their
worker dies (``max_retries``); a retried shard is recomputed from its seeds
and gives the same arrays.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from smoothik.reach.compute import Plan, compute_shard, make_plan
from smoothik.reach.params import MapParams, ReachError

#: Retries of a Ray task whose worker died.
RAY_MAX_RETRIES = 3
#: Seconds to wait for a TCP connection to a Ray address before giving up.
CONNECT_TIMEOUT = 5.0
#: Seconds a trial ``ray.init(address)`` (in a child process) may take: Ray itself
#: retries a listening port that is not a Ray cluster for minutes.
RAY_JOIN_TIMEOUT = 30.0

_JOIN_PROBE = (
    "import sys, ray\n"
    "ray.init(address=sys.argv[1], include_dashboard=False, log_to_driver=False)\n"
    "ray.shutdown()\n"
)

OnDone = Callable[[int, dict], None]


def run_embedded(
    plan: Plan, robot, pending: Sequence[int], on_done: OnDone, threads: int | None = None
) -> None:
    """Solve ``pending`` shards in order on this machine, ``threads`` rayon threads
    (None: one per core), calling ``on_done`` after each."""
    for shard in pending:
        on_done(shard, compute_shard(plan, shard, robot, threads=threads))


_WORKER_CACHE: dict[str, tuple[Plan, object]] = {}


def _worker_shard(params_json: dict, digest: str, shard: int, fail_marker: str | None) -> dict:
    """A Ray task: rebuild the plan (cached per worker process) and solve ``shard``
    on one thread. ``fail_marker`` (tests only): the first task to find that
    file missing creates it and kills its own worker process."""
    if fail_marker is not None and not os.path.exists(fail_marker):
        Path(fail_marker).write_text("killed once\n", encoding="utf-8")
        os._exit(1)
    if digest not in _WORKER_CACHE:
        params = MapParams.from_json(params_json)
        robot = params.load_robot()
        _WORKER_CACHE.clear()
        _WORKER_CACHE[digest] = (make_plan(params, robot), robot)
    plan, robot = _WORKER_CACHE[digest]
    return compute_shard(plan, shard, robot, threads=1)


def check_ray_address(address: str) -> None:
    """Refuse a ``host:port`` address that no TCP connection reaches within
    :data:`CONNECT_TIMEOUT` s (``auto`` and ``ray://`` addresses are left to Ray)."""
    if address == "auto":
        return
    hostport = address.split("://", 1)[-1]
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit() or not host:
        raise ReachError(f"--ray-address must be HOST:PORT or auto, got {address!r}")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT).close()
    except OSError as err:
        raise ReachError(f"cannot reach the Ray cluster at {address}: {err}") from err
    _probe_join(address)


def _probe_join(address: str) -> None:
    """Join ``address`` once in a child process, killed after :data:`RAY_JOIN_TIMEOUT` s:
    a port that answers but is no Ray cluster is refused instead of hanging."""
    cmd = [sys.executable, "-c", _JOIN_PROBE, address]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=RAY_JOIN_TIMEOUT)
    except subprocess.TimeoutExpired:
        raise ReachError(
            f"no Ray cluster answered at {address} within {RAY_JOIN_TIMEOUT:.0f} s"
        ) from None
    if proc.returncode != 0:
        lines = [ln for ln in proc.stderr.strip().splitlines() if ln.strip()]
        last = lines[-1] if lines else f"exit code {proc.returncode}"
        raise ReachError(f"cannot join the Ray cluster at {address}: {last}")


def import_ray():
    """The ``ray`` module, or :class:`ReachError` naming the extra to install."""
    try:
        import ray
    except ModuleNotFoundError as err:
        raise ReachError(
            "the Ray engine needs ray; install it with pip install 'smoothik[reach]'"
        ) from err
    return ray


def _init_ray(address: str | None, num_cpus: int | None):
    """Import and start (or join) Ray; returns (ray, whether we started it)."""
    ray = import_ray()
    if ray.is_initialized():
        return ray, False
    if address is not None:
        check_ray_address(address)
    try:
        ray.init(
            address=address,
            num_cpus=None if address is not None else num_cpus,
            include_dashboard=False,
            log_to_driver=False,
            configure_logging=False,
        )
    except (ConnectionError, RuntimeError, ValueError) as err:
        raise ReachError(f"cannot start or join Ray ({address or 'local'}): {err}") from err
    return ray, True


def run_ray(
    plan: Plan,
    pending: Sequence[int],
    on_done: OnDone,
    address: str | None = None,
    num_cpus: int | None = None,
    fail_marker: Path | None = None,
) -> dict:
    """Solve ``pending`` shards as Ray tasks (one CPU each, at most twice the
    cluster's CPUs in flight), calling ``on_done`` as each finishes, in any order.
    Uses the running Ray session if there is one, else starts a local one
    (``address`` None; ``num_cpus``) or joins ``address``. Returns the cluster's
    CPU count ``cpus`` and the seconds spent starting or joining Ray, ``start_s``."""
    t0 = time.perf_counter()
    ray, started = _init_ray(address, num_cpus)
    start_s = time.perf_counter() - t0
    try:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        task = ray.remote(num_cpus=1, max_retries=RAY_MAX_RETRIES)(_worker_shard)
        params_json, digest = plan.params.to_json(), plan.params.digest()
        if plan.params.urdf is not None:
            params_json["urdf"] = Path(plan.params.urdf).read_text(encoding="utf-8")
        if plan.params.scene is not None and "\n" not in plan.params.scene:
            params_json["scene"] = Path(plan.params.scene).read_text(encoding="utf-8")
        if plan.params.mjcf is not None:
            # An MJCF model may include other files: its chain travels as URDF text.
            params_json["urdf"] = plan.params.load_robot().to_urdf()
            params_json.update(mjcf=None, base=None, tip=None)
        marker = None if fail_marker is None else str(fail_marker)
        todo = list(pending)
        running: dict = {}
        while todo or running:
            while todo and len(running) < 2 * cpus:
                shard = todo.pop(0)
                running[task.remote(params_json, digest, shard, marker)] = shard
            ready, _ = ray.wait(list(running), num_returns=1)
            for ref in ready:
                shard = running.pop(ref)
                on_done(shard, ray.get(ref))
        return {"cpus": cpus, "start_s": start_s}
    finally:
        if started:
            ray.shutdown()
