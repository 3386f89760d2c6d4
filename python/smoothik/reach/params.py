"""The parameters of a reachability map: what defines its content.

Two runs with equal :class:`MapParams` write identical map files on the same
build of smoothik, whatever the engine, the thread count or the number of
restarts of an interrupted run. :meth:`MapParams.digest` (SHA-256 of the
canonical JSON, with the smoothik version) names that content: every shard
records it, and a shard with another digest is never reused.

Units: metres and radians; ``tol`` [m], ``tol_orientation`` [rad].
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import smoothik
from smoothik._core import Robot, Scene

#: Orientation schemes: uniform SO(3) (super-Fibonacci) or Zacharias' approach directions.
SAMPLINGS = ("so3", "approach")
#: Task of the probes: the full pose (planar arms: planar_pose) or the position only.
TASKS = ("pose", "position")
#: Bytes per voxel row held in memory while merging (ids, centre, counts, statistics).
VOXEL_BYTES = 96
#: Bytes per sample held while a shard is solved (goal, start, answer, flags; measured
#: about 4 MB for an 8192-sample Panda shard, numpy and Rust together).
SAMPLE_BYTES = 512
#: Bytes per orientation of the map's orientation set (a 3x3 float64 rotation).
ORIENTATION_BYTES = 72
#: ``auto``'s ranges of ``max_restarts`` and ``local_iter`` (the method's parameter
#: specification in the core; the README's guarantees).
MAX_RESTARTS = 1_000_000
MAX_LOCAL_ITER = 10_000


class ReachError(Exception):
    """A map that cannot be built or read as asked (a usage error: bad parameters,
    an output folder holding another map, an unreachable Ray address)."""


@dataclass(frozen=True)
class MapParams:
    """Everything that defines a map's content.

    ``robot``: a built-in name, or None with ``urdf`` (a path; its text is
    hashed) or ``mjcf`` (a path; the chain's kinematics, as its URDF export,
    is hashed, so that a change in an included file counts) and optional
    ``base``/``tip`` links (MJCF: a base body, a tip body or site). ``resolution`` [m]: voxel
    edge. ``orientations``: rotations per voxel (``approach``: directions,
    each with ``rolls`` rolls). ``radius`` [m]: the probed sphere's radius
    (None: from the model, :func:`smoothik.reach.grid.reach_sphere`).
    ``shard_voxels``: voxels per shard (None: about 8192 samples a shard).
    ``max_restarts``/``local_iter``: ``auto``'s budget per sample. ``precheck``:
    probe a voxel's orientations only when its centre's position is reached
    (:func:`smoothik.reach.compute.compute_shard`). ``scene``: a scene YAML file
    (MoveIt planning scene or cuRobo world, :meth:`smoothik.Scene.from_yaml`) or its
    text; a sample then counts as solved only when its answer is also collision-free
    (the robot's proxies against the scene and themselves), and the scene's content
    is part of :meth:`digest`.
    """

    robot: str | None = "panda"
    urdf: str | None = None
    mjcf: str | None = None
    base: str | None = None
    tip: str | None = None
    resolution: float = 0.05
    orientations: int = 64
    sampling: str = "so3"
    rolls: int = 1
    task: str = "pose"
    seed: int = 0
    radius: float | None = None
    shard_voxels: int | None = None
    keep_samples: bool = False
    tol: float = 1e-5
    tol_orientation: float = 1e-4
    max_restarts: int = 10
    local_iter: int = 30
    precheck: bool = True
    scene: str | None = None

    def validate(self) -> None:
        """Raise :class:`ReachError` naming the first bad field."""
        if sum(v is not None for v in (self.robot, self.urdf, self.mjcf)) != 1:
            raise ReachError("give exactly one of --robot NAME, --urdf FILE or --mjcf FILE")
        if self.robot is not None and self.robot not in smoothik.robots.names():
            names = ", ".join(smoothik.robots.names())
            raise ReachError(f"unknown robot {self.robot!r}; built-in robots: {names}")
        for name in ("resolution", "tol", "tol_orientation"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ReachError(f"{name} must be finite and > 0, got {v}")
        if self.radius is not None and not (np.isfinite(self.radius) and self.radius > 0):
            raise ReachError(f"radius must be finite and > 0, got {self.radius}")
        for name in ("orientations", "rolls", "local_iter"):
            if int(getattr(self, name)) < 1:
                raise ReachError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.shard_voxels is not None and self.shard_voxels < 1:
            raise ReachError(f"shard_voxels must be >= 1, got {self.shard_voxels}")
        if self.max_restarts < 0 or self.seed < 0:
            raise ReachError("max_restarts and seed must be >= 0")
        if self.max_restarts > MAX_RESTARTS:
            raise ReachError(
                f"max_restarts must be at most {MAX_RESTARTS}, got {self.max_restarts}"
            )
        if self.local_iter > MAX_LOCAL_ITER:
            raise ReachError(f"local_iter must be at most {MAX_LOCAL_ITER}, got {self.local_iter}")
        if self.sampling not in SAMPLINGS:
            raise ReachError(f"sampling must be one of {SAMPLINGS}, got {self.sampling!r}")
        if self.task not in TASKS:
            raise ReachError(f"task must be one of {TASKS}, got {self.task!r}")
        if self.scene is not None:
            self.load_scene()

    def load_scene(self) -> Scene | None:
        """The scene (None without one; :class:`ReachError` if it cannot be read)."""
        if self.scene is None:
            return None
        return _read_scene(self.scene)

    @property
    def per_voxel(self) -> int:
        """Samples per voxel (1 for a position map)."""
        if self.task == "position":
            return 1
        return self.orientations * (self.rolls if self.sampling == "approach" else 1)

    def load_robot(self) -> Robot:
        """The robot, built-in or from the URDF or MJCF file (:class:`ReachError` if
        it cannot be read)."""
        if self.robot is not None:
            return smoothik.robots.load(self.robot)
        if self.mjcf is not None:
            try:
                return Robot.from_mjcf(Path(self.mjcf), base=self.base, tip=self.tip)
            except (OSError, ValueError) as err:
                raise ReachError(f"cannot load --mjcf {self.mjcf}: {err}") from err
        # A Ray worker gets the URDF's text (the driver's path may not exist there).
        source = self.urdf if self.urdf.lstrip().startswith("<") else Path(self.urdf)
        try:
            return Robot.from_urdf(source, base_link=self.base, tip_link=self.tip)
        except (OSError, ValueError) as err:
            raise ReachError(f"cannot load --urdf {self.urdf}: {err}") from err

    def to_json(self) -> dict:
        """The fields as a JSON-ready dict."""
        return dataclasses.asdict(self)

    @staticmethod
    def from_json(data: dict) -> MapParams:
        """The inverse of :meth:`to_json` (unknown keys ignored)."""
        names = {f.name for f in dataclasses.fields(MapParams)}
        return MapParams(**{k: v for k, v in data.items() if k in names})

    def digest(self) -> str:
        """SHA-256 hex of the canonical parameters, the URDF's text (or the MJCF
        chain's), and the version."""
        data = self.to_json()
        if self.urdf is not None:
            data["urdf_sha256"] = hashlib.sha256(Path(self.urdf).read_bytes()).hexdigest()
            data["urdf"] = os.path.basename(self.urdf)
        if self.mjcf is not None:
            urdf = self.load_robot().to_urdf()
            data["mjcf_chain_sha256"] = hashlib.sha256(urdf.encode()).hexdigest()
            data["mjcf"] = os.path.basename(self.mjcf)
        scene = self.load_scene()
        if scene is not None:
            # The scene's content (objects, poses, allowed pairs), not its file's bytes.
            content = scene.to_yaml() + json.dumps(sorted(scene.allowed))
            data["scene_sha256"] = hashlib.sha256(content.encode()).hexdigest()
            data["scene"] = _scene_name(self.scene)
        data["smoothik"] = smoothik.__version__
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


def _read_scene(source: str) -> Scene:
    """The scene of a file or YAML text, read again at each call (a shard's
    parse costs far less than its solves, and an edited file is never taken
    for the old one)."""
    try:
        return Scene.from_yaml(source)
    except (OSError, ValueError) as err:
        raise ReachError(f"cannot read --scene {_scene_name(source)}: {err}") from err


def _scene_name(source: str) -> str:
    """A scene's file name, or "<text>" for YAML text."""
    return "<text>" if "\n" in source else os.path.basename(source)


def memory_estimate(voxels: int, per_voxel: int, shard_samples: int, dof: int, keep: bool) -> int:
    """Bytes a run holds at its peak: the orientation set, the merged voxel table,
    the kept samples, and one shard in flight per core (:data:`ORIENTATION_BYTES`,
    :data:`VOXEL_BYTES`, :data:`SAMPLE_BYTES`). Python integers: no overflow."""
    total = per_voxel * ORIENTATION_BYTES + voxels * (VOXEL_BYTES + (per_voxel + 7) // 8)
    if keep:
        total += voxels * per_voxel * (8 * (dof + 2) + 16)
    return total + shard_samples * SAMPLE_BYTES * (os.cpu_count() or 1)


def physical_memory() -> int:
    """Bytes of RAM of this machine (8 GiB when it cannot be read)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (OSError, ValueError, AttributeError):
        return 8 << 30
