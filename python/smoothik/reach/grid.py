"""The voxel grid of a reachability map, over the workspace's bounding sphere.

Frames and units: everything is in the robot's world frame (the frame its
``base`` transform is given in), in metres. The grid is cubic with edge
``resolution``; voxel ``(ix, iy, iz)`` has its centre at
``centre + resolution * ((ix, iy, iz) - half)``, so the sphere's centre is
itself a voxel centre. A planar robot gets a one-layer grid in its plane
(``iz = 0``, ``z`` the centre's). Voxel ids are ``ix + nx * (iy + ny * iz)``
(row order of the map's tables). Only voxels whose centre lies inside the
sphere (distance ``<= radius``) are probed: the others are empty by
construction.

The sphere (:func:`reach_sphere`) comes from the model: its centre is the
origin of the last joint frame that no joint moves (the shoulder), and its
radius bounds the tool's distance from it by the triangle inequality, the sum
of the largest distances between consecutive frame origins (joint frames,
then the tool) over configurations that include every joint's limits (a
prismatic joint's stroke counts at its extremes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _probe_configurations(limits: np.ndarray, count: int = 64) -> np.ndarray:
    """Configurations ``(count + 2, n)``: all lower, all upper, then each joint
    drawn from {lower, upper, uniform} by a fixed generator."""
    lo, hi = limits[:, 0], limits[:, 1]
    rng = np.random.default_rng(20261217)
    pick = rng.integers(0, 3, size=(count, len(lo)))
    uni = lo + (hi - lo) * rng.random((count, len(lo)))
    q = np.where(pick == 0, lo, np.where(pick == 1, hi, uni))
    return np.vstack([lo, hi, q])


def reach_sphere(robot) -> tuple[np.ndarray, float]:
    """``(centre (3,), radius)`` [m] in the world frame: a sphere that holds every
    tool position the robot reaches within its limits (see the module doc)."""
    limits = np.asarray(robot.limits, dtype=float)
    qs = _probe_configurations(limits)
    origins = []
    for q in qs:
        frames = np.asarray(robot.fk_frames(q))
        tool = np.asarray(robot.fk(q))
        origins.append(np.vstack([frames[:, :3, 3], tool[None, :3, 3]]))
    pts = np.stack(origins)  # (S, n_frames + 1, 3)
    spread = np.ptp(pts, axis=0).max(axis=1)  # (n_frames + 1,)
    fixed = 0
    while fixed + 1 < pts.shape[1] and spread[fixed + 1] < 1e-12:
        fixed += 1
    centre = pts[0, fixed].copy()
    links = np.linalg.norm(np.diff(pts[:, fixed:], axis=1), axis=2)  # (S, m)
    radius = float(links.max(axis=0).sum())
    return centre, radius


@dataclass(frozen=True)
class Grid:
    """A cubic voxel grid: ``centre`` (3,) [m], ``resolution`` [m], ``half``
    (voxels from the centre to the edge), ``planar`` (one layer), ``radius``
    [m] of the probed sphere."""

    centre: tuple[float, float, float]
    resolution: float
    half: int
    planar: bool
    radius: float

    @staticmethod
    def around(centre: np.ndarray, radius: float, resolution: float, planar: bool) -> Grid:
        """The grid covering the sphere ``(centre, radius)`` at ``resolution``."""
        half = math.ceil(radius / resolution - 1e-9)
        c = tuple(float(v) for v in centre)
        return Grid(centre=c, resolution=float(resolution), half=half, planar=planar, radius=radius)

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(nx, ny, nz)`` voxels."""
        n = 2 * self.half + 1
        return (n, n, 1 if self.planar else n)

    @property
    def total(self) -> int:
        """Voxels in the whole box."""
        nx, ny, nz = self.shape
        return nx * ny * nz

    def indices(self, ids: np.ndarray) -> np.ndarray:
        """Voxel ids ``(N,)`` to ``(N, 3)`` integer indices ``(ix, iy, iz)``."""
        nx, ny, _ = self.shape
        ids = np.asarray(ids, dtype=np.int64)
        return np.stack([ids % nx, (ids // nx) % ny, ids // (nx * ny)], axis=1)

    def centres(self, ids: np.ndarray) -> np.ndarray:
        """Voxel ids ``(N,)`` to centres ``(N, 3)`` [m] in the world frame."""
        ijk = self.indices(ids).astype(float)
        off = ijk - np.array([self.half, self.half, 0 if self.planar else self.half])
        return np.asarray(self.centre) + self.resolution * off

    def locate(self, points: np.ndarray) -> np.ndarray:
        """Ids ``(N,)`` of the voxels holding ``points`` ``(N, 3)`` [m] (nearest centre);
        -1 outside the box (and, for a planar grid, off its layer by more than half
        a voxel)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        rel = (p - np.asarray(self.centre)) / self.resolution
        ijk = np.rint(rel).astype(np.int64)
        ijk[:, 0] += self.half
        ijk[:, 1] += self.half
        if not self.planar:
            ijk[:, 2] += self.half
        nx, ny, nz = self.shape
        ok = (ijk >= 0).all(axis=1) & (ijk[:, 0] < nx) & (ijk[:, 1] < ny) & (ijk[:, 2] < nz)
        ids = ijk[:, 0] + nx * (ijk[:, 1] + ny * ijk[:, 2])
        return np.where(ok, ids, -1)

    def probed(self) -> np.ndarray:
        """Sorted ids ``(M,)`` of the voxels whose centre is inside the sphere
        (built one z layer at a time: memory of one layer, not of the box)."""
        nx, ny, nz = self.shape
        layer = np.arange(nx * ny, dtype=np.int64)
        out = []
        for iz in range(nz):
            ids = layer + iz * nx * ny
            d = np.linalg.norm(self.centres(ids) - np.asarray(self.centre), axis=1)
            out.append(ids[d <= self.radius + 1e-12])
        return np.concatenate(out)

    def probed_count(self) -> int:
        """How many voxels :meth:`probed` returns, without building the list (an estimate
        within a few percent for large grids: the sphere's volume over a voxel's)."""
        if self.total <= 2_000_000:
            return len(self.probed())
        vol = (
            math.pi * self.radius**2 * self.resolution
            if self.planar
            else 4.0 / 3.0 * math.pi * self.radius**3
        )
        return int(vol / self.resolution**3)
