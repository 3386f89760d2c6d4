"""The exact mesh oracle of the collision proxies (benchmarks and tests only).

Reads a URDF's link tree and ``<collision>`` elements with xml.etree (no
smoothik code), poses every link by its own forward kinematics (numpy), and
checks collisions on the meshes and primitives themselves with coal 3
(triangle BVHs: two links collide when their surfaces meet; the floor is a
half-space, which a mesh meets when any of its points lies below it).

Mesh paths are resolved by :func:`smoothik.viewer.meshes.resolve_mesh_path`
(the rules the Rust reader follows) and read with :func:`smoothik._core.read_mesh`
(the same reader and scale the fitter uses), so that oracle and proxies see
the same triangles.
"""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smoothik import _core
from smoothik.viewer.meshes import resolve_mesh_path


def example_robot_data() -> Path:
    """The ``robots`` folder of the installed example-robot-data (pip's cmeel
    layout); FileNotFoundError when it is not installed."""
    import sys

    for entry in sys.path:
        candidate = Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("example-robot-data is not installed (see scripts/setup-venv.sh)")


def rpy_matrix(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """The (4, 4) transform of a URDF ``<origin xyz rpy>`` (R = Rz Ry Rx)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    t = np.eye(4)
    t[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    t[:3, 3] = xyz
    return t


def _origin(element: ET.Element | None) -> np.ndarray:
    if element is None:
        return np.eye(4)
    o = element.find("origin")
    if o is None:
        return np.eye(4)
    xyz = [float(v) for v in o.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in o.get("rpy", "0 0 0").split()]
    return rpy_matrix(xyz, rpy)


def axis_motion(kind: str, axis: np.ndarray, value: float) -> np.ndarray:
    """The (4, 4) motion of a joint of ``kind`` about/along unit ``axis`` by ``value``."""
    t = np.eye(4)
    if kind in ("revolute", "continuous"):
        x, y, z = axis
        c, s = math.cos(value), math.sin(value)
        k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
        t[:3, :3] = np.eye(3) + s * k + (1 - c) * k @ k
    elif kind == "prismatic":
        t[:3, 3] = axis * value
    return t


@dataclass
class Joint:
    """One URDF joint."""

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    mimic: tuple[str, float, float] | None


@dataclass
class Geom:
    """One ``<collision>`` element: its link, its pose in the link frame, and
    its triangles (vertices (V, 3) in the geometry's frame, faces (F, 3)) or
    its primitive (``kind`` and ``size``)."""

    link: str
    origin: np.ndarray
    kind: str
    size: tuple[float, ...] = ()
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None
    path: Path | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)


@dataclass
class UrdfCollision:
    """A URDF's link tree and collision geometry."""

    path: Path
    root: str
    joints: list[Joint]
    geoms: dict[str, list[Geom]] = field(default_factory=dict)

    def link_poses(self, values: dict[str, float]) -> dict[str, np.ndarray]:
        """Every link's (4, 4) pose in the root link's frame for joint
        ``values`` (by joint name; mimic joints follow their leader, missing
        joints are at 0)."""
        poses = {self.root: np.eye(4)}
        pending = list(self.joints)
        while pending:
            rest = []
            for j in pending:
                if j.parent not in poses:
                    rest.append(j)
                    continue
                if j.mimic is not None:
                    leader, mult, off = j.mimic
                    v = mult * values.get(leader, 0.0) + off
                else:
                    v = values.get(j.name, 0.0)
                poses[j.child] = poses[j.parent] @ j.origin @ axis_motion(j.kind, j.axis, v)
            if len(rest) == len(pending):
                break
            pending = rest
        return poses


def read_urdf_collision(
    path: str | Path, package_dirs: Iterable[Path] = (), meshes: bool = True
) -> UrdfCollision:
    """The link tree and collision elements of the URDF file ``path``.
    Meshes are resolved and read (an unresolved mesh raises FileNotFoundError)."""
    path = Path(path)
    root_el = ET.parse(path).getroot()
    joints = []
    children = set()
    for j in root_el.findall("joint"):
        axis = np.array(
            [
                float(v)
                for v in (
                    j.find("axis").get("xyz") if j.find("axis") is not None else "1 0 0"
                ).split()
            ]
        )
        mimic_el = j.find("mimic")
        mimic = None
        if mimic_el is not None:
            mimic = (
                mimic_el.get("joint"),
                float(mimic_el.get("multiplier", "1")),
                float(mimic_el.get("offset", "0")),
            )
        child = j.find("child").get("link")
        children.add(child)
        joints.append(
            Joint(
                j.get("name"),
                j.get("type"),
                j.find("parent").get("link"),
                child,
                _origin(j),
                axis / np.linalg.norm(axis),
                mimic,
            )
        )
    links = [link.get("name") for link in root_el.findall("link")]
    root = next(name for name in links if name not in children)
    doc = UrdfCollision(path, root, joints)
    for link in root_el.findall("link"):
        name = link.get("name")
        for c in link.findall("collision"):
            geom = _geom(name, c, path.parent, list(package_dirs), meshes)
            if geom is not None:
                doc.geoms.setdefault(name, []).append(geom)
    return doc


def _geom(
    link: str, c: ET.Element, urdf_dir: Path, package_dirs: list[Path], meshes: bool
) -> Geom | None:
    g = c.find("geometry")
    if g is None or len(g) == 0:
        return None
    shape = g[0]
    origin = _origin(c)
    if shape.tag == "mesh":
        filename = shape.get("filename", "")
        scale = tuple(float(v) for v in shape.get("scale", "1 1 1").split())
        found = resolve_mesh_path(filename, urdf_dir, package_dirs)
        if found is None:
            raise FileNotFoundError(f"{link}: mesh {filename} not found")
        geom = Geom(link, origin, "mesh", path=found, scale=scale)  # type: ignore[arg-type]
        if meshes:
            geom.vertices, geom.faces = _core.read_mesh(found, scale=list(scale))
        return geom
    if shape.tag == "box":
        return Geom(link, origin, "box", tuple(float(v) for v in shape.get("size").split()))
    if shape.tag == "sphere":
        return Geom(link, origin, "sphere", (float(shape.get("radius")),))
    if shape.tag in ("cylinder", "capsule"):
        return Geom(
            link, origin, shape.tag, (float(shape.get("radius")), float(shape.get("length")))
        )
    return None


class CoalWorld:
    """coal objects for every collision geometry of a URDF, checked pairwise
    and against a floor ``z = floor_z`` in the root frame."""

    def __init__(self, doc: UrdfCollision, floor_z: float | None = 0.0):
        import coal

        self.coal = coal
        self.doc = doc
        self.shapes: dict[str, list[tuple[object, np.ndarray]]] = {}
        for link, geoms in doc.geoms.items():
            self.shapes[link] = [(self._shape(g), g.origin) for g in geoms]
        self.floor = None if floor_z is None else coal.Halfspace(np.array([0.0, 0.0, 1.0]), floor_z)
        self.request = coal.CollisionRequest()
        self.request.num_max_contacts = 1

    def _shape(self, g: Geom):
        coal = self.coal
        if g.kind == "mesh":
            m = coal.BVHModelOBBRSS()
            m.beginModel(len(g.faces), len(g.vertices))
            m.addVertices(np.asarray(g.vertices, dtype=np.float64))
            m.addTriangles(np.asarray(g.faces, dtype=np.int64))
            m.endModel()
            return m
        if g.kind == "box":
            return coal.Box(*g.size)
        if g.kind == "sphere":
            return coal.Sphere(g.size[0])
        if g.kind == "cylinder":
            return coal.Cylinder(g.size[0], g.size[1])
        return coal.Capsule(g.size[0], g.size[1])

    def _tf(self, t: np.ndarray):
        return self.coal.Transform3s(t[:3, :3].copy(), t[:3, 3].copy())

    def _hit(self, a, ta: np.ndarray, b, tb: np.ndarray) -> bool:
        result = self.coal.CollisionResult()
        self.coal.collide(a, self._tf(ta), b, self._tf(tb), self.request, result)
        return result.isCollision()

    def colliding_pairs(
        self,
        poses: dict[str, np.ndarray],
        pairs: Iterable[tuple[str, str]],
        floor_links: Iterable[str],
    ) -> set[tuple[str, str]]:
        """The link pairs (names as given) whose geometry meets at ``poses``,
        and ``(link, "floor")`` for the floor links that meet the floor."""
        hits = set()
        for a, b in pairs:
            if a not in self.shapes or b not in self.shapes:
                continue
            if any(
                self._hit(sa, poses[a] @ oa, sb, poses[b] @ ob)
                for (sa, oa), (sb, ob) in itertools.product(self.shapes[a], self.shapes[b])
            ):
                hits.add((a, b))
        if self.floor is not None:
            for a in floor_links:
                if any(
                    self._hit(s, poses[a] @ o, self.floor, np.eye(4))
                    for s, o in self.shapes.get(a, [])
                ):
                    hits.add((a, "floor"))
        return hits
