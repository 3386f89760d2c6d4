"""A built map, read back: lookups and inverse reachability.

Frames: the map is in the robot's world frame as loaded (its ``base``
transform included), in metres. A query point is assigned to the voxel whose
centre is nearest; a query orientation to the nearest rotation of the map's
set (geodesic angle). So answers are those of the sampled map, at its
resolution: :meth:`ReachMap.reachable` says whether the nearest sample was
solved (FK-confirmed when the map was built), not a fresh IK solve.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from smoothik.reach import samplers
from smoothik.reach.grid import Grid
from smoothik.reach.params import MapParams, ReachError


class ReachMap:
    """A map loaded by :func:`load`. ``params``: its :class:`MapParams`;
    ``grid``: its :class:`~smoothik.reach.grid.Grid`; ``voxels``: the voxel
    table as a dict of numpy arrays (columns of ``voxels.parquet``)."""

    def __init__(self, folder: Path):
        folder = Path(folder)
        try:
            meta = json.loads((folder / "params.json").read_text(encoding="utf-8"))
            table = pq.read_table(folder / "voxels.parquet")
        except (OSError, ValueError) as err:
            raise ReachError(f"{folder} holds no finished map: {err}") from err
        self.folder = folder
        self.params = MapParams.from_json(meta["params"])
        gm = meta["grid"]
        self.task = gm["task"]
        self.grid = Grid(
            tuple(gm["centre"]), gm["resolution"], gm["half"], gm["planar"], gm["radius"]
        )
        self.voxels = {
            name: table[name].to_numpy(zero_copy_only=False) for name in table.column_names
        }
        K = self.params.per_voxel
        self._bits = np.unpackbits(
            np.frombuffer(b"".join(self.voxels["bits"]), dtype=np.uint8).reshape(-1, (K + 7) // 8),
            axis=1,
        )[:, :K].astype(bool)
        self.rotations = self.angles = None
        if self.task == "pose":
            p = self.params
            self.rotations = (
                samplers.so3_uniform(p.orientations)
                if p.sampling == "so3"
                else samplers.approach_directions(p.orientations, p.rolls)
            )
        elif self.task == "planar_pose":
            self.angles = samplers.planar_angles(self.params.orientations)

    def _rows(self, positions) -> np.ndarray:
        """Table rows ``(N,)`` of the voxels nearest ``positions`` ``(N, 3)``; -1 if none."""
        ids = self.grid.locate(np.atleast_2d(np.asarray(positions, dtype=float)))
        table = self.voxels["voxel"]  # sorted
        if len(table) == 0:
            return np.full(len(ids), -1, dtype=np.int64)
        rows = np.minimum(np.searchsorted(table, ids), len(table) - 1)
        found = (ids >= 0) & (table[rows] == ids)
        return np.where(found, rows, -1)

    def index(self, position):
        """Reachability index in [0, 1] at ``position`` (3,) [m] (or ``(N, 3)`` -> ``(N,)``):
        the share of the voxel's orientations solved; 0 outside the probed sphere."""
        rows = self._rows(position)
        out = np.where(rows >= 0, self.voxels["index"][np.maximum(rows, 0)], 0.0)
        return float(out[0]) if np.ndim(position) == 1 else out

    def manipulability(self, position):
        """Mean Yoshikawa manipulability of the voxel's solutions at ``position`` (NaN if none)."""
        rows = self._rows(position)
        out = np.where(rows >= 0, self.voxels["w_mean"][np.maximum(rows, 0)], np.nan)
        return float(out[0]) if np.ndim(position) == 1 else out

    def _orientation_index(self, poses: np.ndarray) -> np.ndarray:
        if self.task == "pose":
            traces = np.einsum("kij,nij->nk", self.rotations, poses[:, :3, :3])
            return np.argmax(traces, axis=1)
        if self.task == "planar_pose":
            phi = np.arctan2(poses[:, 1, 0], poses[:, 0, 0])
            d = np.angle(np.exp(1j * (phi[:, None] - self.angles[None, :])))
            return np.argmin(np.abs(d), axis=1)
        return np.zeros(len(poses), dtype=np.int64)

    def reachable_many(self, poses) -> np.ndarray:
        """``(N,)`` bools for poses ``(N, 4, 4)`` in the world frame (see :meth:`reachable`)."""
        T = np.asarray(poses, dtype=float).reshape(-1, 4, 4)
        rows = self._rows(T[:, :3, 3])
        k = self._orientation_index(T)
        ok = rows >= 0
        hit = np.zeros(len(T), dtype=bool)
        hit[ok] = self._bits[rows[ok], k[ok]]
        return hit

    def reachable(self, pose) -> bool:
        """Whether the map's sample nearest ``pose`` ((4, 4) in the world frame) was
        solved: nearest voxel, nearest orientation of the set (position maps: the
        position only)."""
        return bool(self.reachable_many(pose)[0])

    def rank_bases(self, poses, xs, ys, yaws=(0.0,)) -> list[dict]:
        """Inverse reachability: base placements on a planar grid ranked by the share
        of the task ``poses`` ((N, 4, 4), world frame) the map says are reachable.

        A placement ``(x, y, yaw)`` [m, m, rad] moves the robot by the planar
        transform ``B`` (yaw about world z, then translation ``(x, y, 0)``); a task
        pose ``T`` is then looked up as ``B^-1 T``. Returns dicts ``x, y, yaw,
        share`` for every placement of ``xs x ys x yaws``, best first (ties: by
        ``x``, ``y``, ``yaw``).
        """
        T = np.asarray(poses, dtype=float).reshape(-1, 4, 4)
        ranked = []
        for x in np.asarray(xs, dtype=float):
            for y in np.asarray(ys, dtype=float):
                for yaw in np.asarray(yaws, dtype=float):
                    c, s = np.cos(yaw), np.sin(yaw)
                    B_inv = np.eye(4)
                    B_inv[:2, :2] = [[c, s], [-s, c]]
                    B_inv[:2, 3] = -B_inv[:2, :2] @ np.array([x, y])
                    share = float(self.reachable_many(B_inv @ T).mean())
                    ranked.append({"x": float(x), "y": float(y), "yaw": float(yaw), "share": share})
        ranked.sort(key=lambda r: (-r["share"], r["x"], r["y"], r["yaw"]))
        return ranked

    def __repr__(self) -> str:
        n = len(self.voxels["voxel"])
        return f"ReachMap({self.folder}, {n} voxels, resolution {self.grid.resolution} m)"


def load(folder) -> ReachMap:
    """Read the map in ``folder`` (written by ``smoothik reach`` or
    :func:`smoothik.reach.build_map`)."""
    return ReachMap(Path(folder))
