"""How a URDF's links sit on a built-in robot's DH frames, found by FK comparison.

For a built-in robot and the URDF of the same arm (same joint order and joint
zero), every URDF link ``L`` rides on one DH frame ``f`` (the frame after the
last moving joint above it) with a fixed offset::

    F_f(q) @ O_L = W @ T_L(q)      for every q,

where ``F_f`` is the built-in's frame (``Robot.fk_frames``), ``T_L`` the
link's pose in the URDF's root frame (``collision_oracle.UrdfCollision``) and
``W`` the URDF root's pose in the built-in's world. ``W`` is found by aligning
the joint axes (directions by Kabsch over random configurations, then the
translation by least squares onto the built-in's axis lines); each ``O_L`` is
then read at one configuration and checked at others. :func:`link_offsets`
raises when anything fails to be constant to ``1e-9``: the models would not
be the same arm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from collision_oracle import UrdfCollision

import smoothik as sik

TOLERANCE = 1e-9


@dataclass
class LinkPlacement:
    """A URDF link on the built-in: its DH ``frame``, its ``offset`` (4, 4)
    in that frame, and its ``parent`` link (None for the root)."""

    name: str
    frame: int
    offset: np.ndarray
    parent: str | None


def chain_joints(doc: UrdfCollision, tip: str) -> list:
    """The joints from the URDF root down to link ``tip``, in order."""
    by_child = {j.child: j for j in doc.joints}
    out = []
    link = tip
    while link in by_child:
        out.append(by_child[link])
        link = by_child[link].parent
    return out[::-1]


def _values(robot: sik.Robot, moving: list, q: np.ndarray) -> dict[str, float]:
    return {j.name: float(v) for j, v in zip(moving, q, strict=True)}


def _axes(
    doc: UrdfCollision, moving: list, values: dict[str, float]
) -> list[tuple[np.ndarray, np.ndarray]]:
    poses = doc.link_poses(values)
    out = []
    for j in moving:
        t = poses[j.parent] @ j.origin
        out.append((t[:3, 3], t[:3, :3] @ j.axis))
    return out


def _builtin_axes(robot: sik.Robot, q: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each built-in joint's axis line (a point and the unit direction) in the world frame."""
    frames = robot.fk_frames(q)
    doc = _builtin_doc(robot)
    names = robot.joint_names
    values = dict(zip(names, q, strict=True))
    poses = doc.link_poses(values)
    by_name = {j.name: j for j in doc.joints}
    out = []
    for name in names:
        j = by_name[name]
        t = poses[j.parent] @ j.origin
        out.append((t[:3, 3], t[:3, :3] @ j.axis))
    assert np.allclose(poses[by_name[names[-1]].child], frames[-1], atol=1e-12)
    return out


_BUILTIN_DOCS: dict[str, UrdfCollision] = {}


def _builtin_doc(robot: sik.Robot) -> UrdfCollision:
    """The built-in's own URDF export, read by the oracle's parser (its link
    poses are the DH frames)."""
    import tempfile
    from pathlib import Path

    from collision_oracle import read_urdf_collision

    if robot.name not in _BUILTIN_DOCS:
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "builtin.urdf"
            path.write_text(robot.to_urdf())
            _BUILTIN_DOCS[robot.name] = read_urdf_collision(path, meshes=False)
    return _BUILTIN_DOCS[robot.name]


def world_alignment(
    robot: sik.Robot, doc: UrdfCollision, moving: list, rng: np.random.Generator
) -> np.ndarray:
    """``W``: the URDF root's pose in the built-in's world (see the module doc)."""
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    pairs = []
    for _ in range(6):
        q = rng.uniform(np.maximum(lo, -3), np.minimum(hi, 3))
        pairs += list(
            zip(_builtin_axes(robot, q), _axes(doc, moving, _values(robot, moving, q)), strict=True)
        )
    a = np.array([b[1] for b, _ in pairs])  # built-in directions
    u = np.array([x[1] for _, x in pairs])  # URDF directions
    h = u.T @ a
    s, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ s.T))
    rot = vt.T @ np.diag([1.0, 1.0, d]) @ s.T
    # Translation: R p_u + t lies on the built-in's axis line (point p_b, direction n).
    rows, rhs = [], []
    for (pb, n), (pu, _) in pairs:
        proj = np.eye(3) - np.outer(n, n)
        rows.append(proj)
        rhs.append(proj @ (pb - rot @ pu))
    t, *_ = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)
    w = np.eye(4)
    w[:3, :3], w[:3, 3] = rot, t
    return w


def link_offsets(
    robot: sik.Robot,
    doc: UrdfCollision,
    tip: str,
    links: list[str],
    seed: int = 7,
    checks: int = 20,
) -> tuple[np.ndarray, list[LinkPlacement]]:
    """``W`` and each of ``links`` placed on the built-in's frames, checked
    constant over ``checks`` random configurations (ValueError otherwise)."""
    rng = np.random.default_rng(seed)
    chain = chain_joints(doc, tip)
    moving = [j for j in chain if j.kind in ("revolute", "continuous", "prismatic")]
    if len(moving) != robot.dof:
        raise ValueError(
            f"{tip}: {len(moving)} moving joints on the chain, the built-in has {robot.dof}"
        )
    w = world_alignment(robot, doc, moving, rng)
    by_child = {j.child: j for j in doc.joints}
    placements = []
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    qs = [rng.uniform(np.maximum(lo, -3), np.minimum(hi, 3)) for _ in range(checks)]
    frames = [robot.fk_frames(q) for q in qs]
    poses = [doc.link_poses(_values(robot, moving, q)) for q in qs]
    moving_names = [j.name for j in moving]
    for name in links:
        frame = 0
        link = name
        while link in by_child:
            j = by_child[link]
            if j.name in moving_names:
                frame = max(frame, moving_names.index(j.name) + 1)
                break
            link = j.parent
        offsets = [
            np.linalg.inv(f[frame]) @ w @ p[name] for f, p in zip(frames, poses, strict=True)
        ]
        spread = max(np.abs(o - offsets[0]).max() for o in offsets)
        if spread > TOLERANCE:
            raise ValueError(
                f"link {name}: its offset on frame {frame} varies by {spread:.2e} over q"
            )
        parent = by_child[name].parent if name in by_child else None
        while parent is not None and parent not in links:
            parent = by_child[parent].parent if parent in by_child else None
        placements.append(LinkPlacement(name, frame, offsets[0], parent))
    return w, placements
