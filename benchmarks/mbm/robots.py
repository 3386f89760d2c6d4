"""The MBM robots: their files, chains and allowed-collision matrices.

Each robot has two URDFs in the data (benchmarks/mbm/setup.sh): a spherized one
(one ``<sphere>`` per ``<collision>``: the proxies smoothik and pink use) and
one with the collision meshes (the exact check's), with the same kinematics
(checked by :func:`kinematics_agree`), and an SRDF whose
``<disable_collisions>`` every checker honours, together with each scene's
``allowed_collision_matrix``.

- Panda: ``panda_link0 -> panda_hand``, 7 joints; the fingers are fixed joints
  in both URDFs, at 0.065 m each, the value every request's start state names
  (checked per problem by :func:`fixed_joint_mismatches`).
- UR5 (with a Robotiq FT 300 and 2F-85): ``offset_link -> tool0``, 6 joints.
  The root ``offset_link`` sits 0.9144 m below ``base_link`` (the pedestal's
  height, rotated 1.57 rad about z); the scenes are in the root's frame. On
  the spherized URDF the spheres of ``fts_robotside`` and ``wrist_2_link``
  overlap by 12.5 mm in every configuration, and neither the SRDF nor the
  scenes disable the pair: smoothik's proxies (these spheres, or the covers
  it fits to the meshes, which overlap there by about 9 mm) take a sampled
  ACM's "always" rule on top (:func:`smoothik_robot`); the exact check needs
  none (the meshes do not meet).
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent), str(HERE.parent / "peers")]

from collision_oracle import UrdfCollision, read_urdf_collision  # noqa: E402
from harness.urdf_chain import Chain, load_chain  # noqa: E402


@dataclass(frozen=True)
class RobotSpec:
    """One MBM robot's files (names inside ``<cache>/<name>/``) and chain."""

    name: str
    spheres: str
    meshes: str
    srdf: str
    base: str
    tip: str
    arm: tuple[str, ...]
    sampled_always: bool  # the proxies need a sampled ACM's always-colliding pairs


SPECS = {
    "panda": RobotSpec(
        "panda",
        "panda_spherized.urdf",
        "panda.urdf",
        "panda.srdf",
        "panda_link0",
        "panda_hand",
        tuple(f"panda_joint{i}" for i in range(1, 8)),
        sampled_always=False,
    ),
    "ur5": RobotSpec(
        "ur5",
        "ur5_spherized.urdf",
        "ur5.urdf",
        "ur5.srdf",
        "offset_link",
        "tool0",
        (
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
        ),
        sampled_always=True,
    ),
}


def srdf_disabled(path: str | Path) -> set[frozenset[str]]:
    """The link pairs of an SRDF's ``<disable_collisions>`` (any reason)."""
    root = ET.parse(path).getroot()
    return {frozenset((d.get("link1"), d.get("link2"))) for d in root.iter("disable_collisions")}


def fixed_joint_mismatches(doc: UrdfCollision, state: dict[str, float]) -> list[str]:
    """The joints a request's state names that the URDF fixes elsewhere: a
    fixed joint with a displacement ``origin . axis`` different from the
    state's value (1e-9), or a named joint the URDF lacks. Empty when the
    fixed fingers sit where the request says."""
    joints = {j.name: j for j in doc.joints}
    out = []
    for name, value in state.items():
        j = joints.get(name)
        if j is None:
            out.append(f"{name}: not in the URDF")
        elif j.kind == "fixed":
            offset = float(j.origin[:3, 3] @ j.axis)
            if not np.isfinite(offset):
                out.append(f"{name}: fixed, without an axis to read its value along")
            elif abs(offset - value) > 1e-9:
                out.append(f"{name}: fixed at {offset:g}, request {value:g}")
    return out


@dataclass
class RobotData:
    """A robot's spec and parsed files in the data cache."""

    spec: RobotSpec
    folder: Path

    @property
    def spheres_path(self) -> Path:
        return self.folder / self.spec.spheres

    @property
    def meshes_path(self) -> Path:
        return self.folder / self.spec.meshes

    @property
    def srdf_path(self) -> Path:
        return self.folder / self.spec.srdf

    @cached_property
    def srdf(self) -> set[frozenset[str]]:
        return srdf_disabled(self.srdf_path)

    @cached_property
    def chain(self) -> Chain:
        """The arm from the mesh URDF (the pose check's FK and the limits)."""
        return load_chain(self.meshes_path, self.spec.base, self.spec.tip)

    @cached_property
    def mesh_doc(self) -> UrdfCollision:
        return read_urdf_collision(self.meshes_path)

    @cached_property
    def sphere_doc(self) -> UrdfCollision:
        return read_urdf_collision(self.spheres_path, meshes=False)

    def arm_vector(self, values: dict[str, float]) -> np.ndarray:
        return np.array([values[j] for j in self.spec.arm])

    def arm_values(self, q: np.ndarray) -> dict[str, float]:
        return dict(zip(self.spec.arm, map(float, q), strict=False))

    def goal_pose(self, q: np.ndarray) -> np.ndarray:
        return self.chain.fk(np.asarray(q, dtype=float))


def robot_data(name: str, cache: Path) -> RobotData:
    data = RobotData(SPECS[name], cache / name)
    if [j.name for j in data.chain.movable] != list(data.spec.arm):
        raise ValueError(f"{name}: chain joints {data.chain.joint_names} != {data.spec.arm}")
    return data


def kinematics_agree(data: RobotData, samples: int = 20, seed: int = 0) -> float:
    """The largest difference (m, over every link origin) between the two
    URDFs' link poses at random configurations within the limits."""
    rng = np.random.default_rng(seed)
    lo, hi = data.chain.limits.T
    worst = 0.0
    for _ in range(samples):
        values = data.arm_values(rng.uniform(lo, hi))
        a, b = data.mesh_doc.link_poses(values), data.sphere_doc.link_poses(values)
        for link in a.keys() & b.keys():
            worst = max(worst, float(np.abs(a[link] - b[link]).max()))
    return worst


PROXIES = {
    "spheres": "VAMP spheres",  # the spherized URDF's spheres, read as they are
    # smoothik's sphere covers fitted to the mesh URDF's meshes, with the meshes
    # kept as the exact narrow phase (the covers' hits decided on the meshes)
    "meshes": "covers + exact meshes",
    "covers": "fitted covers alone",  # the same covers, without the exact meshes
}


def smoothik_robot(data: RobotData, proxies: str = "spheres", samples: int = 10_000):
    """smoothik's robot, the chain base -> tip, with ``proxies`` (a key of
    :data:`PROXIES`): ``spheres``, the spherized URDF's spheres; ``meshes``,
    the covers smoothik's mesh fitter builds from the mesh URDF's collision
    meshes (conservative by construction, docs/collision.md), with the meshes
    themselves as the exact narrow phase; ``covers``, the covers alone
    (``CollisionModel.without_exact``). Either with the
    SRDF's disabled pairs and, where the spec says so (the UR5), the pairs a
    sampled ACM finds in collision in every one of ``samples`` configurations
    (its "always" rule only: no "default", no "never"). Returns (robot, the
    sampled pairs added)."""
    import smoothik as sik

    path = data.spheres_path if proxies == "spheres" else data.meshes_path
    if proxies not in PROXIES:
        raise ValueError(f"proxies {proxies!r}: one of {sorted(PROXIES)}")
    robot = sik.Robot.from_urdf(
        str(path), base_link=data.spec.base, tip_link=data.spec.tip, collision=True
    )
    model = robot.collision.with_acm(str(data.srdf_path))
    if proxies == "covers":
        model = model.without_exact()
    robot = robot.with_collision(model)
    added: list[tuple[str, str]] = []
    if data.spec.sampled_always:
        before = {frozenset(p[:2]) for p in model.acm}
        model = model.sample_acm(robot, samples=samples, seed=0, default=False)
        added = sorted(tuple(sorted(p[:2])) for p in model.acm if frozenset(p[:2]) not in before)
        robot = robot.with_collision(model)
    return robot, added


def build_robots(data, proxies: list[str]) -> dict:
    """variant -> (smoothik robot, sampled pairs added), "spheres" always
    included (the peers' judge)."""
    return {v: smoothik_robot(data, v) for v in dict.fromkeys(["spheres", *proxies])}
