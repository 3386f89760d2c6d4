"""The harness's own forward kinematics, read straight from a URDF with xml.etree and numpy.

This is the one independent FK that checks every answer of every solver: it shares no code with any
peer nor with smoothik. A chain is the list of joints from `base` to `tip` (fixed joints included);
its variables are the movable (revolute, continuous, prismatic) joints in chain order.
Frames: world = the base link's frame; poses are 4x4 homogeneous matrices, metres and radians.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MOVABLE = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class Joint:
    """One URDF joint: fixed `origin` (4x4, parent link frame) then a motion along/about `axis`."""

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float


@dataclass(frozen=True)
class Chain:
    """The joints from `base` to `tip`; `limits` (n, 2) are the movable joints' in chain order."""

    base: str
    tip: str
    joints: tuple[Joint, ...]

    @property
    def movable(self) -> list[Joint]:
        return [j for j in self.joints if j.kind in MOVABLE]

    @property
    def dof(self) -> int:
        return len(self.movable)

    @property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.movable]

    @property
    def limits(self) -> np.ndarray:
        return np.array([[j.lower, j.upper] for j in self.movable], dtype=float)

    def fk(self, q: np.ndarray) -> np.ndarray:
        """Pose of `tip` in the `base` frame for the movable joint values `q` (length dof)."""
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.shape[0] != self.dof:
            raise ValueError(f"q has {q.shape[0]} values, the chain has {self.dof} joints")
        T = np.eye(4)
        k = 0
        for joint in self.joints:
            T = T @ joint.origin
            if joint.kind in MOVABLE:
                T = T @ joint_motion(joint, q[k])
                k += 1
        return T


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF rpy: fixed-axis X then Y then Z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' formula for a unit `axis`."""
    x, y, z = axis
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


def joint_motion(joint: Joint, value: float) -> np.ndarray:
    """4x4 motion of a movable joint: rotation about, or translation along, its unit axis."""
    M = np.eye(4)
    if joint.kind == "prismatic":
        M[:3, 3] = joint.axis * value
    else:
        M[:3, :3] = axis_angle_matrix(joint.axis, value)
    return M


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()], dtype=float)


def _parse_joint(element: ET.Element) -> Joint:
    kind = element.get("type", "")
    origin_el = element.find("origin")
    xyz = _floats(origin_el.get("xyz") if origin_el is not None else None, "0 0 0")
    rpy = _floats(origin_el.get("rpy") if origin_el is not None else None, "0 0 0")
    origin = np.eye(4)
    origin[:3, :3] = rpy_matrix(*rpy)
    origin[:3, 3] = xyz
    axis_el = element.find("axis")
    axis = _floats(axis_el.get("xyz") if axis_el is not None else None, "1 0 0")
    norm = np.linalg.norm(axis)
    if kind in MOVABLE and not norm > 0:
        raise ValueError(f"joint {element.get('name')!r} has a zero axis")
    axis = axis / norm if norm > 0 else axis  # a fixed joint's axis is never used
    limit_el = element.find("limit")
    lower, upper = -np.inf, np.inf
    if kind in ("revolute", "prismatic") and limit_el is not None:
        lower = float(limit_el.get("lower", "0"))
        upper = float(limit_el.get("upper", "0"))
    return Joint(
        name=element.get("name", ""),
        kind=kind,
        parent=element.find("parent").get("link"),
        child=element.find("child").get("link"),
        origin=origin,
        axis=axis,
        lower=lower,
        upper=upper,
    )


def load_chain(urdf_path: str | Path, base: str, tip: str) -> Chain:
    """Parse `urdf_path` and walk from `tip` up to `base` through each link's parent joint."""
    root = ET.parse(str(urdf_path)).getroot()
    by_child = {}
    for element in root.findall("joint"):
        joint = _parse_joint(element)
        if joint.child in by_child:
            raise ValueError(f"link {joint.child!r} has two parent joints")
        by_child[joint.child] = joint
    path: list[Joint] = []
    link = tip
    while link != base:
        if link not in by_child:
            raise ValueError(f"{base!r} is not an ancestor of {tip!r} in {urdf_path}")
        joint = by_child[link]
        if joint.kind not in (*MOVABLE, "fixed"):
            raise ValueError(f"joint {joint.name!r} has unsupported type {joint.kind!r}")
        path.append(joint)
        link = joint.parent
    return Chain(base=base, tip=tip, joints=tuple(reversed(path)))


def pose_error(T: np.ndarray, goal: np.ndarray) -> tuple[float, float]:
    """(position error [m], orientation error [rad]) between two 4x4 poses."""
    dp = float(np.linalg.norm(T[:3, 3] - goal[:3, 3]))
    R = goal[:3, :3].T @ T[:3, :3]
    # The angle from both the trace and the skew part: accurate near 0 and near pi alike.
    s = 0.5 * np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    c = 0.5 * (np.trace(R) - 1.0)
    return dp, float(np.arctan2(s, c))


def chain_copy(urdf_path: str | Path, base: str, tip: str, out_path: str | Path) -> Path:
    """Write the chain `base` -> `tip` of `urdf_path` as a URDF of its own, kinematics only.

    Only the links and joints on the path are kept, without visual, collision and
    safety_controller elements (soft limits), gazebo and transmission tags, and the root link's
    inertial (KDL warns about it). Every solver reads this copy, so all of them see the same chain,
    none needs the meshes, and the kinematics and hard limits are those of the original file.
    """
    chain = load_chain(urdf_path, base, tip)
    keep_joints = {j.name for j in chain.joints}
    keep_links = {base} | {j.child for j in chain.joints}
    tree = ET.parse(str(urdf_path))
    root = tree.getroot()
    for element in list(root):
        if element.tag == "joint" and element.get("name") in keep_joints:
            for sub in element.findall("safety_controller"):
                element.remove(sub)
        elif element.tag == "link" and element.get("name") in keep_links:
            drop = (
                ("visual", "collision", "inertial")
                if element.get("name") == base
                else (
                    "visual",
                    "collision",
                )
            )
            for tag in drop:
                for sub in element.findall(tag):
                    element.remove(sub)
        else:
            root.remove(element)
    out_path = Path(out_path)
    tree.write(str(out_path), encoding="utf-8", xml_declaration=True)
    return out_path
