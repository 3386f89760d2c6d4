"""One shard of a map: plan, goals, solves and per-voxel statistics.

A shard is a deterministic unit: the voxels ``probed[s * V:(s + 1) * V]``
(``V`` voxels a shard), the map's fixed orientation set, starts drawn by
``numpy.random.default_rng([seed, s])`` uniformly within the limits, and
``auto``'s restart seed ``seed * 1_000_003 + s``. Every sample is solved by
``auto`` within limits; it counts as solved only when the batch's
independent FK errors meet both tolerances and ``q`` is within limits.
Batches give the same answers whatever the thread count, so a shard computed
by any engine, on any number of threads, is the same arrays.

With a scene (``MapParams.scene``), a solved sample whose answer collides
(:meth:`smoothik.Robot.in_collision_batch`: the robot's proxies against the
scene and themselves) counts as unsolved: rejection after the solve, so a
voxel whose only free answers ``auto`` did not find counts them as missing.
The position pre-check ignores the scene (a position no configuration reaches
has no free answer either).

With ``precheck`` (the default), each voxel's centre is first solved for
its position alone (:func:`_positions_solved`); a voxel whose position is not
reached has all its samples unsolved without probing them (``q`` NaN).

Per voxel: ``samples``, ``solved``, ``index = solved / samples`` (the
reachability index of Zacharias et al.), the Yoshikawa manipulability
``w = sqrt(det(J J^T))`` of the task Jacobian at each solution (thesis section
3.3.1) as ``w_min``/``w_mean``/``w_max`` (NaN when none solved), and
``bits``: which of the voxel's samples were solved, packed (``numpy.packbits``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothik.reach import samplers
from smoothik.reach.grid import Grid, reach_sphere
from smoothik.reach.params import MAX_RESTARTS, MapParams, ReachError

#: Samples a shard aims at when ``shard_voxels`` is not given.
SHARD_SAMPLES = 8192
#: The most voxels from the sphere's centre to its edge (1e5: a grid of 8e15
#: voxels, far beyond any memory; the memory estimate refuses well before).
MAX_VOXELS_PER_RADIUS = 1e5
#: The position pre-check's restart budget, in multiples of the samples' budget.
PRECHECK_RESTARTS = 5


@dataclass
class Plan:
    """A map's fixed layout: the grid, the probed voxel ids (sorted), the
    orientation set ``rotations`` (K, 3, 3) (planar: ``angles`` (K,) [rad]),
    the task name and the shard size in voxels."""

    params: MapParams
    grid: Grid
    probed: np.ndarray
    rotations: np.ndarray | None
    angles: np.ndarray | None
    task: str
    shard_voxels: int
    dof: int

    @property
    def shards(self) -> int:
        """Number of shards."""
        return max(1, math.ceil(len(self.probed) / self.shard_voxels))

    def shard_ids(self, shard: int) -> np.ndarray:
        """Voxel ids of ``shard``."""
        return self.probed[shard * self.shard_voxels : (shard + 1) * self.shard_voxels]

    @property
    def samples(self) -> int:
        """Samples of the whole map."""
        return len(self.probed) * self.params.per_voxel


def make_plan(params: MapParams, robot=None, grid_only: bool = False) -> Plan:
    """The plan of ``params`` (``robot``: the loaded robot, else loaded here).
    ``grid_only`` skips listing the probed voxels and drawing the orientation
    set (for estimates before a run: nothing is allocated per voxel or sample)."""
    robot = robot if robot is not None else params.load_robot()
    if params.scene is not None and robot.collision is None:
        raise ReachError("--scene needs a robot with a collision model (robot.collision is None)")
    centre, radius = reach_sphere(robot)
    if params.radius is not None:
        radius = float(params.radius)
    planar = bool(robot.is_planar)
    if planar and params.sampling != "so3" and params.task == "pose":
        raise ReachError(
            "a planar arm is probed at evenly spaced angles about z: use --sampling so3"
        )
    ratio = radius / params.resolution
    if not ratio <= MAX_VOXELS_PER_RADIUS:
        raise ReachError(
            f"resolution {params.resolution} m is too fine for the sphere of radius "
            f"{radius:.4g} m: {ratio:.3g} voxels along its radius, more than "
            f"{MAX_VOXELS_PER_RADIUS:g}; use a coarser --resolution"
        )
    grid = Grid.around(centre, radius, params.resolution, planar)
    probed = np.zeros(0, dtype=np.int64) if grid_only else grid.probed()
    K = params.per_voxel
    rotations = angles = None
    if params.task == "position":
        task = "planar_position" if planar else "position"
    elif planar:
        task = "planar_pose"
        angles = None if grid_only else samplers.planar_angles(params.orientations)
    else:
        task = "pose"
        if grid_only:
            pass
        elif params.sampling == "so3":
            rotations = samplers.so3_uniform(params.orientations)
        else:
            rotations = samplers.approach_directions(params.orientations, params.rolls)
    V = params.shard_voxels or max(1, SHARD_SAMPLES // K)
    return Plan(params, grid, probed, rotations, angles, task, V, robot.dof)


def shard_goals(plan: Plan, ids: np.ndarray) -> np.ndarray:
    """Goals of the voxels ``ids``, sample ``v * K + k`` = voxel ``v``, orientation
    ``k``: ``(N, 4, 4)`` poses, ``(N, 3)`` ``[x, y, phi]`` or positions ``(N, 3)``/``(N, 2)``."""
    c = plan.grid.centres(ids)
    if plan.task == "position":
        return c
    if plan.task == "planar_position":
        return c[:, :2].copy()
    if plan.task == "planar_pose":
        K = len(plan.angles)
        xy = np.repeat(c[:, :2], K, axis=0)
        return np.column_stack([xy, np.tile(plan.angles, len(ids))])
    K = len(plan.rotations)
    T = np.zeros((len(ids) * K, 4, 4))
    T[:, :3, :3] = np.tile(plan.rotations, (len(ids), 1, 1))
    T[:, :3, 3] = np.repeat(c, K, axis=0)
    T[:, 3, 3] = 1.0
    return T


def shard_seed(seed: int, shard: int) -> int:
    """``auto``'s restart seed for ``shard`` of a map with ``seed`` (below 2**53)."""
    return (seed * 1_000_003 + shard) % (1 << 53)


def compute_shard(plan: Plan, shard: int, robot, threads: int | None = None) -> dict:
    """Solve ``shard`` of ``plan`` on ``threads`` threads (None: all cores).

    Returns numpy arrays: per voxel ``voxel`` (V,) int64, ``samples``,
    ``solved`` (V,) int32, ``index``, ``w_min``, ``w_mean``, ``w_max`` (V,)
    float64, ``bits`` (V, ceil(K/8)) uint8; per sample (only with
    ``keep_samples``) ``s_voxel`` (N,), ``s_k`` (N,) int32, ``s_solved`` (N,)
    bool, ``s_w`` (N,) float64, ``s_q`` (N, dof) float64 [rad or m].
    """
    p = plan.params
    ids = plan.shard_ids(shard)
    goals = shard_goals(plan, ids)
    K = p.per_voxel
    N = len(ids) * K
    limits = np.asarray(robot.limits, dtype=float)
    rng = np.random.default_rng([p.seed, shard])
    q0 = limits[:, 0] + (limits[:, 1] - limits[:, 0]) * rng.random((N, robot.dof))
    probe = np.ones(N, dtype=bool)
    if p.precheck and plan.task in ("pose", "planar_pose"):
        probe = np.repeat(_positions_solved(plan, ids, robot, shard, threads), K)
    q = np.full((N, robot.dof), np.nan)
    solved = np.zeros(N, dtype=bool)
    if probe.any():
        q[probe], solved[probe] = _solve(plan, goals[probe], q0[probe], robot, shard, threads)
    scene = p.load_scene()
    if scene is not None and solved.any():
        # Only collision-free answers count (self and scene, the robot's proxies).
        hits = robot.in_collision_batch(q[solved], scene)
        solved[np.flatnonzero(solved)[np.asarray(hits)]] = False
    w = np.full(N, np.nan)
    for i in np.flatnonzero(solved):
        w[i] = robot.manipulability(q[i], plan.task)
    return _aggregate(ids, K, solved, w, q, p.keep_samples)


def _solve(plan: Plan, goals, q0, robot, shard: int, threads, task=None, restarts=None):
    """``auto`` within limits on ``goals`` from ``q0``; returns ``(q (N, dof), solved (N,))``
    with solved = converged, within limits and both independent FK errors within tolerance."""
    p = plan.params
    # Kinematic reachability, as the maps have always measured: without the
    # solvers' default self-collision check (issue 29's scene-aware maps
    # choose their own checks).
    res = robot.ik_batch(
        goals,
        q0=q0,
        method="auto",
        self_collision=False,
        threads=threads,
        task=task or plan.task,
        tol=p.tol,
        tol_orientation=p.tol_orientation,
        params={
            "max_restarts": float(p.max_restarts if restarts is None else restarts),
            "local_iter": float(p.local_iter),
            "seed": float(shard_seed(p.seed, shard)),
        },
    )
    solved = (
        np.asarray(res.converged)
        & np.asarray(res.within_limits)
        & (np.asarray(res.position_error) <= p.tol)
        & (np.asarray(res.orientation_error) <= p.tol_orientation)
    )
    return np.asarray(res.q), solved


def _positions_solved(plan: Plan, ids, robot, shard: int, threads) -> np.ndarray:
    """The position pre-check: ``(V,)`` whether ``auto`` reaches each voxel's centre
    (task ``position``/``planar_position``, :data:`PRECHECK_RESTARTS` times the
    sample budget, at most ``auto``'s :data:`~smoothik.reach.params.MAX_RESTARTS`).
    No pose at a position that no configuration reaches is reachable, so the
    orientations of the other voxels are not probed."""
    p = plan.params
    c = plan.grid.centres(ids)
    planar = plan.task == "planar_pose"
    goals, task = (c[:, :2].copy(), "planar_position") if planar else (c, "position")
    limits = np.asarray(robot.limits, dtype=float)
    rng = np.random.default_rng([p.seed, shard, 1])
    q0 = limits[:, 0] + (limits[:, 1] - limits[:, 0]) * rng.random((len(ids), robot.dof))
    restarts = min(PRECHECK_RESTARTS * max(p.max_restarts, 1), MAX_RESTARTS)
    return _solve(plan, goals, q0, robot, shard, threads, task=task, restarts=restarts)[1]


def _aggregate(ids, K, solved, w, q, keep) -> dict:
    """Per-voxel statistics of one shard's samples (see :func:`compute_shard`)."""
    V = len(ids)
    s2 = solved.reshape(V, K)
    w2 = w.reshape(V, K)
    count = s2.sum(axis=1).astype(np.int32)
    any_ = count > 0
    safe = np.where(s2, w2, 0.0)
    out = {
        "voxel": ids.astype(np.int64),
        "samples": np.full(V, K, dtype=np.int32),
        "solved": count,
        "index": count / float(K),
        "w_min": np.where(any_, np.where(s2, w2, np.inf).min(axis=1), np.nan),
        "w_mean": np.where(any_, safe.sum(axis=1) / np.maximum(count, 1), np.nan),
        "w_max": np.where(any_, np.where(s2, w2, -np.inf).max(axis=1), np.nan),
        "bits": np.packbits(s2, axis=1),
    }
    if keep:
        out["s_voxel"] = np.repeat(ids.astype(np.int64), K)
        out["s_k"] = np.tile(np.arange(K, dtype=np.int32), V)
        out["s_solved"] = solved.copy()
        out["s_w"] = w
        out["s_q"] = q
    return out
