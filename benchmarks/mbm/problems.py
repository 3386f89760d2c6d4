"""MotionBenchMaker problems: where the data lies, and the scene and request files read.

Read with PyYAML and numpy only (no smoothik code), so that the scene smoothik
solves in can be checked against what the files say (:func:`scene_differences`).

A problem is a MoveIt ``scene####.yaml`` plus a ``request####.yaml``:

- the scene's ``world.collision_objects``: per object an ``id``, an optional
  ``pose`` and one or more ``primitives`` (``box`` dimensions ``x y z``,
  ``cylinder`` ``height radius`` along its ``z``, ``sphere`` ``radius``),
  each with a ``primitive_poses`` entry, composed with the object's pose.
  Positions are ``[x, y, z]`` lists (or ``{x, y, z}`` maps), orientations
  ``[x, y, z, w]``. Frames: the URDF's root link (the scenes' world).
- the scene's ``allowed_collision_matrix`` (``entry_names``, square
  ``entry_values``): a ``true`` allows that pair of names to touch.
- the request's ``start_state.joint_state`` (names, positions: the arm and
  the fingers) and ``goal_constraints[0].joint_constraints`` (the arm).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

SCENARIOS = (
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
)
ROBOTS = ("panda", "ur5")


def cache_dir() -> Path:
    """The data folder benchmarks/mbm/setup.sh fills: MBM_CACHE, else
    ``${XDG_CACHE_HOME:-~/.cache}/smoothik/mbm``."""
    if os.environ.get("MBM_CACHE"):
        return Path(os.environ["MBM_CACHE"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "smoothik" / "mbm"


def data_present(cache: Path | None = None) -> bool:
    """Whether setup.sh has extracted both robots into ``cache``."""
    cache = cache or cache_dir()
    return all((cache / robot / ".complete").is_file() for robot in ROBOTS)


def _loader():
    return getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path: str | Path) -> dict:
    with open(path, encoding="utf-8") as f:
        return yaml.load(f, Loader=_loader())


def _vector(node, keys: str, default: list[float]) -> list[float]:
    if node is None:
        return list(default)
    if isinstance(node, dict):
        return [float(node.get(k, d)) for k, d in zip(keys, default, strict=False)]
    values = [float(v) for v in node]
    if len(values) != len(keys):
        raise ValueError(f"expected {len(keys)} numbers ({keys}), got {values}")
    return values


def pose_matrix(node: dict | None) -> np.ndarray:
    """The (4, 4) transform of a MoveIt pose ``{position, orientation}``
    (orientation x y z w, normalised; a missing part is the identity)."""
    node = node or {}
    x, y, z = _vector(node.get("position"), "xyz", [0.0, 0.0, 0.0])
    qx, qy, qz, qw = _vector(node.get("orientation"), "xyzw", [0.0, 0.0, 0.0, 1.0])
    n = np.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if not n > 1e-9:
        raise ValueError(f"zero quaternion in {node}")
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    t = np.eye(4)
    t[:3, :3] = [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ]
    t[:3, 3] = [x, y, z]
    return t


@dataclass(frozen=True)
class Primitive:
    """One solid: ``kind`` box (``size`` x y z, full sides), cylinder (radius,
    length along z) or sphere (radius), at ``pose`` (4, 4) in the world."""

    kind: str
    size: tuple[float, ...]
    pose: np.ndarray = field(compare=False)


@dataclass
class SceneData:
    """A scene file's objects (name -> primitives) and its allowed pairs
    (frozensets of two names)."""

    path: Path
    objects: dict[str, list[Primitive]]
    allowed: set[frozenset[str]]


def _primitive(node: dict, pose: np.ndarray) -> Primitive:
    kind = str(node["type"]).lower()
    kind = {"1": "box", "2": "sphere", "3": "cylinder"}.get(kind, kind)
    dims = [float(v) for v in node["dimensions"]]
    if kind == "box" and len(dims) == 3:
        return Primitive("box", tuple(dims), pose)
    if kind == "cylinder" and len(dims) == 2:
        height, radius = dims
        return Primitive("cylinder", (radius, height), pose)
    if kind == "sphere" and len(dims) == 1:
        return Primitive("sphere", (dims[0],), pose)
    raise ValueError(f"unsupported primitive {node}")


def parse_scene(path: str | Path) -> SceneData:
    """The objects and the allowed pairs of a MoveIt planning-scene YAML."""
    doc = load_yaml(path)
    objects: dict[str, list[Primitive]] = {}
    for obj in (doc.get("world") or {}).get("collision_objects") or []:
        if obj.get("meshes") or obj.get("planes"):
            raise ValueError(f"{path}: object {obj['id']} has meshes or planes")
        base = pose_matrix(obj.get("pose"))
        prims, poses = obj.get("primitives") or [], obj.get("primitive_poses") or []
        if len(prims) != len(poses):
            raise ValueError(f"{path}: {obj['id']}: {len(prims)} primitives, {len(poses)} poses")
        objects[str(obj["id"])] = [
            _primitive(p, base @ pose_matrix(q)) for p, q in zip(prims, poses, strict=False)
        ]
    allowed: set[frozenset[str]] = set()
    acm = doc.get("allowed_collision_matrix") or {}
    names = [str(n) for n in acm.get("entry_names") or []]
    rows = acm.get("entry_values") or []
    if len(rows) != len(names):
        raise ValueError(f"{path}: {len(names)} entry_names, {len(rows)} rows")
    for i, row in enumerate(rows):
        if len(row) != len(names):
            raise ValueError(f"{path}: row {i} has {len(row)} values for {len(names)} names")
        for j, value in enumerate(row):
            if value is True and i != j:
                allowed.add(frozenset((names[i], names[j])))
    if any(v is True for v in acm.get("default_entry_values") or []):
        raise ValueError(f"{path}: default_entry_values that allow a name everything")
    return SceneData(Path(path), objects, allowed)


@dataclass
class Request:
    """A request file's start state (every joint it names, arm and fingers)
    and goal (the arm's joint constraints), by joint name, in radians / metres."""

    path: Path
    start: dict[str, float]
    goal: dict[str, float]


def parse_request(path: str | Path) -> Request:
    """The start state and the joint-space goal of a MoveIt motion-plan request."""
    doc = load_yaml(path)
    state = doc["start_state"]["joint_state"]
    names, positions = state["name"], state["position"]
    if len(names) != len(positions):
        raise ValueError(f"{path}: {len(names)} joint names, {len(positions)} positions")
    start = {str(n): float(p) for n, p in zip(names, positions, strict=False)}
    constraints = doc["goal_constraints"][0]["joint_constraints"]
    goal = {str(c["joint_name"]): float(c["position"]) for c in constraints}
    return Request(Path(path), start, goal)


@dataclass
class Problem:
    """One MBM problem: robot, scenario, index and its two files."""

    robot: str
    scenario: str
    index: int
    scene_path: Path
    request_path: Path

    @property
    def name(self) -> str:
        return f"{self.scenario}/{self.index:04d}"

    def scene(self) -> SceneData:
        return parse_scene(self.scene_path)

    def request(self) -> Request:
        return parse_request(self.request_path)


def find_problems(
    robot: str,
    scenarios: tuple[str, ...] = SCENARIOS,
    per_scenario: int | None = None,
    cache: Path | None = None,
) -> list[Problem]:
    """The problems of ``robot`` in ``scenarios`` (the first ``per_scenario``
    of each by index), sorted; FileNotFoundError when the data is missing."""
    root = (cache or cache_dir()) / robot / "problems"
    if not root.is_dir():
        raise FileNotFoundError(f"{root} missing: run bash benchmarks/mbm/setup.sh")
    out = []
    for scenario in scenarios:
        folder = root / f"{scenario}_{robot}"
        indices = sorted(
            int(m.group(1))
            for p in folder.glob("request*.yaml")
            if (m := re.fullmatch(r"request(\d+)\.yaml", p.name))
        )
        if not indices:
            raise FileNotFoundError(f"no requests in {folder}")
        for i in indices[:per_scenario]:
            out.append(
                Problem(
                    robot,
                    scenario,
                    i,
                    folder / f"scene{i:04d}.yaml",
                    folder / f"request{i:04d}.yaml",
                )
            )
    return out
