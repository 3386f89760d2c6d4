"""Reachability maps (Zacharias et al., 2007; ROS's reuleaux): which positions and
orientations an arm reaches, and how well.

A map probes every voxel of a grid over the workspace's bounding sphere with a
fixed, deterministic set of orientations (uniform on SO(3), or approach
directions), solves each by ``auto`` within limits, FK-checked, and stores per
voxel the reachability index (share solved) and manipulability statistics
(thesis section 3.3.1). Work is split into shards of voxels, each a
deterministic unit solved by the embedded engine (rayon threads) or by Ray;
both give identical files, and an interrupted run resumes.

Frames and units: the robot's world frame, metres and radians.

>>> from smoothik.reach import MapParams
>>> MapParams(robot="planar3r", resolution=0.1, orientations=8).per_voxel
8
"""

from smoothik.reach.params import MapParams, ReachError

__all__ = ["MapParams", "ReachError", "ReachMap", "build_map", "estimate", "load"]


def __getattr__(name: str):
    # pyarrow is imported only when a map is built or read.
    if name in ("build_map", "estimate"):
        from smoothik.reach import build

        return getattr(build, name)
    if name in ("ReachMap", "load"):
        from smoothik.reach import map as map_module

        return getattr(map_module, name)
    raise AttributeError(name)
