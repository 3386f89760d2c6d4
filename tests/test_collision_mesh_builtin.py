"""The built-in robots' fitted proxies against the public meshes they were
fitted to (benchmarks/fit_builtin_proxies.py).

- The built-in and the URDF are the same arm: every URDF link rides on one
  DH frame with a constant offset, and the tools agree up to a constant
  transform, over random configurations (benchmarks/builtin_frames.py).
- The proxy files place each link where FK comparison puts it.
- At random configurations, every vertex and a dense sample of every face
  of every mesh, posed by the URDF's own FK, lies inside the proxies posed
  by the built-in's FK.
- Over a few hundred random configurations with a floor and self-collision,
  the proxies miss no collision the exact mesh check (coal) finds; the
  100,000-configuration figure is benchmarks/proxy_quality.py's.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

yaml = pytest.importorskip("yaml")
pytest.importorskip("pybullet_data")
pytest.importorskip("coal")

import builtin_frames  # noqa: E402
import proxy_quality  # noqa: E402
from collision_oracle import read_urdf_collision  # noqa: E402
from fit_builtin_proxies import sources  # noqa: E402

ROBOTS = ROOT / "crates" / "smoothik" / "src" / "collision" / "robots"


def source(name: str):
    try:
        return next(s for s in sources() if s.robot == name)
    except FileNotFoundError as e:
        pytest.skip(str(e))


def transform(offset: list[float]) -> np.ndarray:
    x, y, z, qx, qy, qz, qw = offset
    t = np.eye(4)
    t[:3, :3] = [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ]
    t[:3, 3] = [x, y, z]
    return t


def face_points(vertices: np.ndarray, faces: np.ndarray, n: int = 6) -> np.ndarray:
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    keep = i + j <= n
    u, v = i[keep] / n, j[keep] / n
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    grid = a[:, None] + u[None, :, None] * (b - a)[:, None] + v[None, :, None] * (c - a)[:, None]
    return np.vstack([vertices, grid.reshape(-1, 3)])


@pytest.mark.parametrize("name", ["panda", "ur5", "iiwa14"])
def test_the_proxy_file_places_links_where_fk_comparison_puts_them(name: str) -> None:
    src = source(name)
    robot = sik.robots.load(name)
    doc = read_urdf_collision(src.urdf, meshes=False)
    world, placements = builtin_frames.link_offsets(robot, doc, src.tip, src.links)
    data = yaml.safe_load((ROBOTS / f"{name}.yaml").read_text())
    by_name = {entry["name"]: entry for entry in data["links"]}
    for p in placements:
        entry = by_name[p.name]
        assert entry["frame"] == p.frame
        assert entry.get("parent") == p.parent
        offset = transform(entry["offset"]) if "offset" in entry else np.eye(4)
        np.testing.assert_allclose(offset, p.offset, atol=1e-9)
    # The tools agree up to one constant transform.
    rng = np.random.default_rng(3)
    moving = [j for j in builtin_frames.chain_joints(doc, src.tip) if j.kind != "fixed"]
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    relative = []
    for _ in range(10):
        q = rng.uniform(np.maximum(lo, -3), np.minimum(hi, 3))
        tip = doc.link_poses({j.name: v for j, v in zip(moving, q, strict=True)})[src.tip]
        relative.append(np.linalg.inv(robot.fk(q)) @ world @ tip)
    assert max(np.abs(r - relative[0]).max() for r in relative) < 1e-9


@pytest.mark.parametrize("name", ["panda", "ur5", "iiwa14"])
def test_proxies_on_the_builtin_hold_the_urdf_meshes_in_world_space(name: str) -> None:
    src = source(name)
    robot = sik.robots.load(name)
    doc = read_urdf_collision(src.urdf)
    world, _ = builtin_frames.link_offsets(robot, doc, src.tip, src.links)
    data = yaml.safe_load((ROBOTS / f"{name}.yaml").read_text())
    entries = {e["name"]: e for e in data["links"]}
    moving = [j for j in builtin_frames.chain_joints(doc, src.tip) if j.kind != "fixed"]
    rng = np.random.default_rng(11)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    for _ in range(2):
        q = rng.uniform(lo, hi)
        frames = robot.fk_frames(q)
        urdf_poses = doc.link_poses({j.name: v for j, v in zip(moving, q, strict=True)})
        for link in src.links:
            e = entries[link]
            pose = frames[e["frame"]] @ (transform(e["offset"]) if "offset" in e else np.eye(4))
            listed = data["collision_spheres"][link]
            spheres = np.array([[*s["center"], s["radius"]] for s in listed])
            centres = spheres[:, :3] @ pose[:3, :3].T + pose[:3, 3]
            for g in doc.geoms[link]:
                t = world @ urdf_poses[link] @ g.origin
                pts = face_points(g.vertices, g.faces, 3) @ t[:3, :3].T + t[:3, 3]
                d = np.linalg.norm(pts[:, None] - centres[None], axis=2) - spheres[None, :, 3]
                worst = d.min(axis=1).max()
                assert worst <= 1e-9, f"{name} {link}: a mesh point {worst:.2e} m outside"


@pytest.mark.parametrize("name", ["panda", "ur5", "iiwa14"])
def test_no_false_negative_against_the_exact_mesh_check(name: str) -> None:
    src = source(name)
    arm = proxy_quality.builtin_arm(name, ROBOTS / f"{name}.yaml", src.urdf, src.tip)
    result = proxy_quality.measure(arm, configs=200, seed=5)
    assert result["mesh_collisions"] > 0, "the sample must contain collisions to mean anything"
    assert result["false_negatives"] == 0, result["fn_examples"]
