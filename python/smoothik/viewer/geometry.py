"""Robot geometry from the kinematic model alone (no meshes needed).

Every robot, DH-built or from a URDF, is drawn as joint cylinders and link
capsules placed on its joint axes. The geometry is computed once, at a
reference configuration, and stored in the frame of the rigid body it belongs
to, so that drawing another configuration only moves the bodies:

- body 0 is the base, fixed in the world at ``robot.fk_frames(q)[0]``;
- body k (1..n) is the link moved by joints 1..k, whose world pose at ``q`` is
  ``robot.fk_frames(q)[k]`` (the frame of joint k after its motion).

Joint axes come from the geometric Jacobian (thesis section 3.1): for a
revolute joint the angular column ``w_i`` is the unit axis in world axes and
``p_tool + w_i x v_i`` is a point on it; for a prismatic joint the linear
column is the axis. Of the points on the axis, the one nearest the frame
origin of joint i before or after its motion is the joint's centre (for
standard DH that is the origin of frame i-1, for modified DH and URDF the
origin of frame i).

Units are metres; positions are (3,) arrays in the world frame unless a name
says ``local`` (then in the frame of the body that owns the shape).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

#: Smallest segment length drawn [m]; shorter link pieces are skipped.
MIN_SEGMENT = 1e-6


@dataclass(frozen=True)
class JointAxis:
    """One joint at a configuration: ``point`` (3,) its centre and ``axis``
    (3,) the unit direction of motion, both in the world frame [m];
    ``kind`` is ``"R"`` (revolute) or ``"P"`` (prismatic)."""

    point: np.ndarray
    axis: np.ndarray
    kind: str


@dataclass(frozen=True)
class Capsule:
    """A link piece: a capsule from ``start`` to ``end`` (3,) [m] in the frame
    of body ``body``, of radius ``radius`` [m]."""

    body: int
    start: np.ndarray
    end: np.ndarray
    radius: float


@dataclass(frozen=True)
class Cylinder:
    """A joint marker: a cylinder centred at ``centre`` (3,) along the unit
    ``axis`` (3,), both in the frame of body ``body``; ``length`` and
    ``radius`` in metres; ``joint`` is the 0-based joint index, ``kind`` as in
    :class:`JointAxis`."""

    body: int
    joint: int
    centre: np.ndarray
    axis: np.ndarray
    length: float
    radius: float
    kind: str


@dataclass(frozen=True)
class KinematicGeometry:
    """The whole stick-and-cylinder model of a robot: ``capsules`` and
    ``cylinders`` in body frames, ``tool_local`` (3,) the tool point in the
    frame of the last body, and ``scale`` [m] the characteristic size (sum of
    the link pieces' lengths, at least 0.1 m)."""

    capsules: tuple[Capsule, ...]
    cylinders: tuple[Cylinder, ...]
    tool_local: np.ndarray
    scale: float

    @property
    def bodies(self) -> int:
        """Number of bodies (dof + 1)."""
        return 1 + max([c.body for c in self.capsules + self.cylinders], default=0)


def _to_local(frame: np.ndarray, point: np.ndarray) -> np.ndarray:
    """World point (3,) into the frame ``frame`` (4, 4)."""
    return frame[:3, :3].T @ (point - frame[:3, 3])


def _axis_to_local(frame: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return frame[:3, :3].T @ axis


def _nearest_on_line(point: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return origin + axis * float(axis @ (point - origin))


def joint_axes(robot, q) -> list[JointAxis]:
    """Every joint's axis and centre at ``q`` (shape (dof,), rad or m), in the
    world frame, from the geometric Jacobian and ``fk_frames`` (module doc)."""
    q = np.asarray(q, dtype=float)
    frames = robot.fk_frames(q)
    jac = robot.jacobian(q)
    tool = robot.fk(q)[:3, 3]
    out = []
    for i, kind in enumerate(robot.joint_types):
        before, after = frames[i][:3, 3], frames[i + 1][:3, 3]
        if kind == "P":
            axis = jac[:3, i] / max(np.linalg.norm(jac[:3, i]), 1e-12)
            out.append(JointAxis(after.copy(), axis, "P"))
            continue
        w, v = jac[3:, i], jac[:3, i]
        axis = w / max(np.linalg.norm(w), 1e-12)
        on_axis = tool + np.cross(axis, v)
        candidates = [_nearest_on_line(p, on_axis, axis) for p in (before, after)]
        dists = [np.linalg.norm(c - p) for c, p in zip(candidates, (before, after), strict=False)]
        out.append(JointAxis(candidates[int(np.argmin(dists))], axis, "R"))
    return out


def _link_pieces(start: np.ndarray, axis: np.ndarray, end: np.ndarray) -> list[tuple]:
    """A link from a joint centre ``start`` on ``axis`` to ``end``: along the
    axis first, then straight to ``end`` (the DH offset d, then the length a)."""
    corner = _nearest_on_line(end, start, axis)
    points = [start, corner, end]
    return [(a, b) for a, b in itertools.pairwise(points) if np.linalg.norm(b - a) > MIN_SEGMENT]


def kinematic_geometry(robot, q=None, radius: float | None = None) -> KinematicGeometry:
    """The stick-and-cylinder model of ``robot`` built at ``q`` (default: the
    middle of the joint ranges). ``radius`` [m] of the link capsules defaults
    to 3 % of the robot's size; joint cylinders are 1.4 times as wide."""
    q = robot.middle() if q is None else np.asarray(q, dtype=float)
    frames = robot.fk_frames(q)
    axes = joint_axes(robot, q)
    tool = robot.fk(q)[:3, 3]
    base = frames[0][:3, 3]
    pieces: list[tuple[int, np.ndarray, np.ndarray]] = []
    pieces += [(0, a, b) for a, b in _link_pieces(base, frames[0][:3, 2], axes[0].point)]
    for k, joint in enumerate(axes):
        end = axes[k + 1].point if k + 1 < len(axes) else tool
        pieces += [(k + 1, a, b) for a, b in _link_pieces(joint.point, joint.axis, end)]
    scale = max(sum(float(np.linalg.norm(b - a)) for _, a, b in pieces), 0.1)
    r = 0.03 * scale if radius is None else float(radius)
    capsules = tuple(
        Capsule(body, _to_local(frames[body], a), _to_local(frames[body], b), r)
        for body, a, b in pieces
    )
    cylinders = tuple(
        Cylinder(
            body=i,
            joint=i,
            centre=_to_local(frames[i], j.point),
            axis=_axis_to_local(frames[i], j.axis),
            length=(4.0 if j.kind == "P" else 2.6) * r,
            radius=(0.9 if j.kind == "P" else 1.4) * r,
            kind=j.kind,
        )
        for i, j in enumerate(axes)
    )
    return KinematicGeometry(capsules, cylinders, _to_local(frames[-1], tool), scale)


def body_poses(robot, q) -> np.ndarray:
    """World poses (dof + 1, 4, 4) of the bodies at ``q``: ``fk_frames``."""
    return robot.fk_frames(np.asarray(q, dtype=float))


def world_points(geometry: KinematicGeometry, poses: np.ndarray) -> np.ndarray:
    """Every capsule's end points in the world at body poses ``poses``
    ((bodies, 4, 4)): shape (capsules, 2, 3) [m]."""
    out = np.empty((len(geometry.capsules), 2, 3))
    for i, c in enumerate(geometry.capsules):
        R, t = poses[c.body][:3, :3], poses[c.body][:3, 3]
        out[i, 0], out[i, 1] = R @ c.start + t, R @ c.end + t
    return out


def capsule_mesh(capsule: Capsule, sections: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Triangle mesh of a capsule in its body frame: vertices (V, 3) [m] and
    faces (F, 3) int32."""
    import trimesh

    length = float(np.linalg.norm(capsule.end - capsule.start))
    mesh = trimesh.creation.capsule(
        height=length, radius=capsule.radius, count=[sections, sections]
    )
    # trimesh centres the capsule (and the cylinder) at the origin along z.
    mesh.apply_translation([0.0, 0.0, 0.5 * length])
    mesh.apply_transform(_align_z(capsule.start, capsule.end - capsule.start))
    return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int32)


def cylinder_mesh(cylinder: Cylinder, sections: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """Triangle mesh of a joint cylinder in its body frame: vertices (V, 3)
    [m], faces (F, 3) int32."""
    import trimesh

    mesh = trimesh.creation.cylinder(
        radius=cylinder.radius, height=cylinder.length, sections=sections
    )
    # trimesh's cylinder is centred at the origin along z.
    start = cylinder.centre - 0.5 * cylinder.length * cylinder.axis
    mesh.apply_translation([0.0, 0.0, 0.5 * cylinder.length])
    mesh.apply_transform(_align_z(start, cylinder.axis))
    return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int32)


def _align_z(origin: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """(4, 4) transform taking +z to ``direction`` and the origin to ``origin``."""
    z = direction / max(np.linalg.norm(direction), 1e-12)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = origin
    return T
