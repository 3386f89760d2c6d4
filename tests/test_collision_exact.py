"""The exact narrow phase from Python: a URDF with collision meshes keeps them
as exact geometry (``robot.collision.has_exact``), ``without_exact()`` drops
it (the covers alone), and ``robot.in_collision`` then agrees with coal's
triangle meshes on random configurations, where the covers alone call more
of them colliding (never fewer)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

# name, joint origin along x in the parent (m), mesh origin along x (m),
# blob half-lengths (m)
LINKS = [
    ("base", 0.0, -0.1, (0.04, 0.04, 0.04)),
    ("l1", 0.0, 0.15, (0.13, 0.03, 0.03)),
    ("l2", 0.3, 0.06, (0.06, 0.03, 0.04)),
    ("l3", 0.12, 0.15, (0.14, 0.035, 0.03)),
]


def icosphere(levels: int) -> tuple[np.ndarray, np.ndarray]:
    t = (1 + 5**0.5) / 2
    v = [
        [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
        [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
    ]  # fmt: skip
    f = [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
        [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
        [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ]  # fmt: skip
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(levels):
        mid: dict[tuple[int, int], int] = {}
        out = []
        for a, b, c in f:
            ids = []
            for i, j in ((a, b), (b, c), (c, a)):
                key = (min(i, j), max(i, j))
                if key not in mid:
                    m = verts[i] + verts[j]
                    verts.append(m / np.linalg.norm(m))
                    mid[key] = len(verts) - 1
                ids.append(mid[key])
            ab, bc, ca = ids
            out += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        f = out
    return np.array(verts), np.array(f)


def blob(half: tuple[float, float, float], phase: float) -> tuple[np.ndarray, np.ndarray]:
    v, f = icosphere(1)
    wobble = 1 + 0.15 * np.sin(5 * v[:, 0] + 3 * v[:, 1] + phase)
    return v * np.array(half) * wobble[:, None], f


def write_stl(path: Path, v: np.ndarray, f: np.ndarray) -> None:
    data = bytearray(80) + struct.pack("<I", len(f))
    for tri in f:
        data += struct.pack("<3f", 0, 0, 0)
        for k in tri:
            data += struct.pack("<3f", *v[k])
        data += b"\0\0"
    path.write_bytes(bytes(data))


@pytest.fixture(scope="module")
def arm(tmp_path_factory) -> tuple[sik.Robot, dict[str, tuple[np.ndarray, np.ndarray]]]:
    d = tmp_path_factory.mktemp("exact")
    meshes = {}
    xml = '<robot name="exact3r">\n'
    for k, (name, _, at, half) in enumerate(LINKS):
        v, f = blob(half, float(k))
        meshes[name] = (v + np.array([at, 0, 0]), f)
        write_stl(d / f"{name}.stl", v, f)
        xml += (
            f'<link name="{name}"><collision><origin xyz="{at} 0 0"/><geometry>'
            f'<mesh filename="{d / (name + ".stl")}"/></geometry></collision></link>\n'
        )
    xml += '<link name="tool"/>\n'
    for k in range(1, len(LINKS)):
        xml += (
            f'<joint name="j{k}" type="revolute"><parent link="{LINKS[k - 1][0]}"/>'
            f'<child link="{LINKS[k][0]}"/><origin xyz="{LINKS[k][1]} 0 0"/>'
            '<axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>\n'
        )
    xml += (
        '<joint name="jt" type="fixed"><parent link="l3"/><child link="tool"/>'
        '<origin xyz="0.3 0 0"/></joint>\n</robot>'
    )
    (d / "arm.urdf").write_text(xml)
    robot = sik.Robot.from_urdf(
        str(d / "arm.urdf"), base_link="base", tip_link="tool", collision=True
    )
    return robot, meshes


def test_meshes_are_kept_and_can_be_dropped(arm):
    robot, _ = arm
    model = robot.collision
    assert model is not None and model.has_exact
    assert [name for name, _ in model.exact_links] == [n for n, *_ in LINKS]
    assert all(t == 80 for _, t in model.exact_links)
    assert "exact meshes" in repr(model)
    covers = model.without_exact()
    assert not covers.has_exact and covers.exact_links == []
    assert covers.n_proxies == model.n_proxies


def test_in_collision_agrees_with_coal(arm):
    coal = pytest.importorskip("coal")
    robot, meshes = arm
    model = robot.collision
    covers = robot.with_collision(model.without_exact())
    shapes = {}
    for name, (v, f) in meshes.items():
        m = coal.BVHModelOBBRSS()
        m.beginModel(len(f), len(v))
        m.addVertices(np.asarray(v, dtype=np.float64))
        m.addTriangles(np.asarray(f, dtype=np.int64))
        m.endModel()
        shapes[name] = m
    # The pairs smoothik checks: every pair but the adjacent ones.
    pairs = [("base", "l2"), ("base", "l3"), ("l1", "l3")]
    rng = np.random.default_rng(3)
    removed = hits = 0
    for _ in range(300):
        q = rng.uniform(-3, 3, 3)
        frames = robot.fk_frames(q)
        poses = {}
        for name, *_ in LINKS:
            frame, offset = model.link_frame(name)
            poses[name] = frames[frame] @ offset
        truth = False
        for a, b in pairs:
            ta, tb = poses[a], poses[b]
            result = coal.CollisionResult()
            coal.collide(
                shapes[a],
                coal.Transform3s(ta[:3, :3].copy(), ta[:3, 3].copy()),
                shapes[b],
                coal.Transform3s(tb[:3, :3].copy(), tb[:3, 3].copy()),
                coal.CollisionRequest(),
                result,
            )
            truth |= result.isCollision()
        hit = robot.in_collision(q)
        assert hit == truth, q
        loose = covers.in_collision(q)
        assert loose or not hit, q
        hits += hit
        removed += loose and not hit
    assert hits >= 5 and removed >= 5, (hits, removed)
