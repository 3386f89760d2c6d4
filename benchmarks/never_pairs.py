"""Link pairs two joints apart whose meshes provably never meet.

The pose of link ``b`` relative to link ``a`` two joints above it depends on
those two joint values only. On a grid of step ``h`` over both joints' ranges
(one turn for a joint with more), coal gives the exact distance ``d`` between
the two links' meshes at every node. Any configuration lies within ``h / 2``
of a node in each joint, and moving joint ``i`` by ``t`` moves no point of
``b`` by more than ``R_i t`` (``R_i`` the largest distance of ``b``'s
vertices from a point on joint ``i``'s axis), so the meshes are apart
everywhere when ``min d > (R_1 + R_2) h / 2``. Such pairs are written to the
built-ins' proxy files as ``self_collision_ignore`` (MoveIt's *Never*, here
proven rather than sampled): conservative spheres of the two links overlap
in much of the range without the meshes ever meeting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from collision_oracle import CoalWorld, UrdfCollision

STEP = math.radians(3.0)


@dataclass
class NeverPair:
    """A certified pair: the least mesh distance on the grid and the bound it beat [m]."""

    a: str
    b: str
    min_distance: float
    bound: float


def _range(lo: float, hi: float) -> np.ndarray:
    if hi - lo >= 2 * math.pi:
        lo, hi = -math.pi, math.pi
    n = max(2, math.ceil((hi - lo) / STEP) + 1)
    return np.linspace(lo, hi, n)


def certify_never(
    doc: UrdfCollision,
    links: list[str],
    parents: dict[str, str | None],
    limits: dict[str, tuple[float, float]],
) -> list[NeverPair]:
    """The pairs ``(a, b)`` of ``links`` with ``b`` two joints below ``a``
    whose meshes never meet over the joints' ``limits`` (by joint name)."""
    import coal

    world = CoalWorld(doc, floor_z=None)
    by_child = {j.child: j for j in doc.joints}
    out = []
    for b in links:
        mid = parents.get(b)
        a = parents.get(mid) if mid is not None else None
        if a is None or b not in world.shapes or a not in world.shapes:
            continue
        j2, j1 = _moving_above(by_child, b, mid), _moving_above(by_child, mid, a)
        if j1 is None or j2 is None:
            continue
        g1, g2 = _range(*limits[j1.name]), _range(*limits[j2.name])
        step = max(np.diff(g1).max(), np.diff(g2).max())
        d_min = math.inf
        request = coal.DistanceRequest()
        radius = _lever_arms(doc, b, j1, j2)
        for v1 in g1:
            for v2 in g2:
                poses = doc.link_poses({j1.name: v1, j2.name: v2})
                for sa, oa in world.shapes[a]:
                    for sb, ob in world.shapes[b]:
                        result = coal.DistanceResult()
                        d = coal.distance(
                            sa,
                            world._tf(poses[a] @ oa),
                            sb,
                            world._tf(poses[b] @ ob),
                            request,
                            result,
                        )
                        d_min = min(d_min, d)
        bound = (radius[0] + radius[1]) * step / 2
        if d_min > bound:
            out.append(NeverPair(a, b, d_min, bound))
    return out


def _moving_above(by_child: dict, link: str, above: str):
    """The moving joint between ``link`` and the link ``above`` it (None when there is none)."""
    while link in by_child and link != above:
        j = by_child[link]
        if j.kind in ("revolute", "continuous", "prismatic"):
            return j
        link = j.parent
    return None


def _lever_arms(doc: UrdfCollision, b: str, j1, j2) -> tuple[float, float]:
    """``R_1, R_2``: bounds on how far a point of ``b`` is from a point on
    each joint's axis, at any configuration. ``R_2 = max |v - p_2|`` is
    constant (``b`` turns about ``p_2``'s axis); ``R_1 <= R_2 + |p_2 - p_1|``
    (``p_2`` turns about ``p_1``'s axis, so that distance is constant too)."""
    poses = doc.link_poses({})
    p1 = (poses[j1.parent] @ j1.origin)[:3, 3]
    p2 = (poses[j2.parent] @ j2.origin)[:3, 3]
    v = _vertices(doc, b) @ poses[b][:3, :3].T + poses[b][:3, 3]
    r2 = float(np.linalg.norm(v - p2, axis=1).max())
    return r2 + float(np.linalg.norm(p2 - p1)), r2


def _vertices(doc: UrdfCollision, link: str) -> np.ndarray:
    return np.vstack([g.vertices @ g.origin[:3, :3].T + g.origin[:3, 3] for g in doc.geoms[link]])
