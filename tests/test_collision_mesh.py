"""The mesh reader and the conservative fitter from Python, on real collision
meshes (example-robot-data's Panda and UR5, pybullet's KUKA iiwa).

- ``read_mesh`` returns the triangles trimesh reads from the same STL and OBJ files;
- every cover holds every vertex and a dense barycentric sample of every
  face, pushed out by the margin in 14 directions, with at most ``k`` pieces;
- ``scale`` is honoured; bad input is a typed error naming the field or file.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from smoothik import _core

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from collision_oracle import example_robot_data


def erd() -> Path:
    try:
        return example_robot_data()
    except FileNotFoundError as e:
        pytest.skip(str(e))


def panda_mesh(name: str) -> Path:
    return erd() / "panda_description" / "meshes" / "collision" / name


def kuka_mesh(name: str) -> Path:
    pybullet_data = pytest.importorskip("pybullet_data")
    return Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "meshes" / name


def surface_points(vertices: np.ndarray, faces: np.ndarray, per_edge: int) -> np.ndarray:
    """Vertices plus a barycentric grid of ``per_edge`` divisions on every face."""
    i, j = np.meshgrid(np.arange(per_edge + 1), np.arange(per_edge + 1))
    keep = i + j <= per_edge
    u, v = i[keep] / per_edge, j[keep] / per_edge
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    grid = a[:, None] + u[None, :, None] * (b - a)[:, None] + v[None, :, None] * (c - a)[:, None]
    return np.vstack([vertices, grid.reshape(-1, 3)])


DIRECTIONS = np.vstack(
    [
        np.zeros(3),
        np.eye(3),
        -np.eye(3),
        np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3) / np.sqrt(3),
    ]
)


def outside(cover: sik.collision.MeshCover, points: np.ndarray) -> np.ndarray:
    """The points (pushed by 0.999 margin along each direction) outside every piece."""
    pushed = (points[:, None, :] + 0.999 * cover.margin * DIRECTIONS[None]).reshape(-1, 3)
    inside = np.zeros(len(pushed), dtype=bool)
    for x, y, z, r in cover.spheres:
        inside |= np.linalg.norm(pushed - [x, y, z], axis=1) <= r
    for ax, ay, az, bx, by, bz, r in cover.capsules:
        a, b = np.array([ax, ay, az]), np.array([bx, by, bz])
        ab = b - a
        t = np.clip((pushed - a) @ ab / max(ab @ ab, 1e-300), 0.0, 1.0)
        inside |= np.linalg.norm(pushed - (a + t[:, None] * ab), axis=1) <= r
    return pushed[~inside]


@pytest.mark.parametrize("name", ["link0.stl", "link4.stl", "hand.stl", "finger.stl"])
@pytest.mark.parametrize("capsules", [False, True])
def test_real_meshes_are_covered_within_the_margin(name: str, capsules: bool) -> None:
    path = panda_mesh(name)
    vertices, faces = sik.collision.read_mesh(path)
    cover = sik.collision.fit_mesh(path, k=6, margin=0.01, capsules=capsules)
    assert 1 <= len(cover.spheres) + len(cover.capsules) <= 6
    assert cover.margin == 0.01
    missed = outside(cover, surface_points(vertices, faces, 12))
    assert len(missed) == 0, f"{len(missed)} points outside, e.g. {missed[:3]}"


def test_the_reader_agrees_with_trimesh_on_stl_and_obj() -> None:
    trimesh = pytest.importorskip("trimesh")
    for path in [panda_mesh("link3.stl"), kuka_mesh("link_2.stl"), kuka_mesh("link_2.obj")]:
        vertices, faces = sik.collision.read_mesh(path)
        theirs = trimesh.load(path, force="mesh", process=False)
        ours = np.sort(vertices[faces].reshape(-1, 3).round(6), axis=0)
        want = np.sort(
            np.asarray(theirs.vertices)[np.asarray(theirs.faces)].reshape(-1, 3).round(6), axis=0
        )
        assert ours.shape == want.shape, path
        np.testing.assert_allclose(ours, want, atol=2e-6)


def test_scale_is_honoured() -> None:
    path = kuka_mesh("link_5.stl")
    vertices, faces = sik.collision.read_mesh(path)
    scale = (2.0, 0.5, -1.0)
    scaled, _ = sik.collision.read_mesh(path, scale=scale)
    np.testing.assert_allclose(scaled, vertices * scale, rtol=1e-12)
    cover = sik.collision.fit_mesh(path, k=5, scale=scale)
    assert len(outside(cover, surface_points(scaled, faces, 8))) == 0


def test_more_spheres_cover_more_tightly() -> None:
    path = panda_mesh("link4.stl")
    radii = [sik.collision.fit_mesh(path, k=k).spheres[:, 3].max() for k in (1, 4, 12)]
    assert radii[0] > radii[1] > radii[2], radii


def test_fitting_is_deterministic() -> None:
    path = panda_mesh("link2.stl")
    a, b = sik.collision.fit_mesh(path, k=7), sik.collision.fit_mesh(path, k=7)
    np.testing.assert_array_equal(a.spheres, b.spheres)


def test_bad_input_is_a_typed_error(tmp_path: Path) -> None:
    with pytest.raises(sik.MeshError, match="not found"):
        sik.collision.fit_mesh(tmp_path / "missing.stl")
    (tmp_path / "mesh.ply").write_text("ply\n")
    with pytest.raises(sik.MeshError, match="unknown mesh format"):
        sik.collision.read_mesh(tmp_path / "mesh.ply")
    path = panda_mesh("link1.stl")
    with pytest.raises(sik.ParameterOutOfRangeError, match="count"):
        sik.collision.fit_mesh(path, k=0)
    with pytest.raises(sik.ParameterOutOfRangeError, match="margin"):
        sik.collision.fit_mesh(path, margin=-1.0)
    with pytest.raises(sik.MeshError, match="scale"):
        sik.collision.fit_mesh(path, scale=(1.0, 0.0, 1.0))
    assert issubclass(sik.MeshError, ValueError)
    assert _core.fit_mesh is sik.collision.fit_mesh


def test_from_urdf_fits_every_collision_mesh() -> None:
    """Robot.from_urdf (a str path, package:// found by walking up) fits each
    <mesh> with mesh_spheres spheres holding the mesh in its link frame."""
    import warnings as w

    from collision_oracle import read_urdf_collision

    urdf = erd() / "panda_description" / "urdf" / "panda.urdf"
    with w.catch_warnings(record=True) as caught:
        w.simplefilter("always")
        robot = sik.Robot.from_urdf(str(urdf), tip_link="panda_hand", mesh_spheres=5)
    assert not [c for c in caught if "not used" in str(c.message)], [str(c.message) for c in caught]
    model = robot.collision
    assert model is not None
    doc = read_urdf_collision(urdf)
    for link in ["panda_link0", "panda_link4", "panda_hand"]:
        proxies = model.proxies(link)
        assert 1 <= len(proxies) <= 5
        assert all(kind == "sphere" for kind, *_ in proxies), proxies
        centres = np.array([a for _, a, _, _ in proxies])
        radii = np.array([r for *_, r in proxies])
        for g in doc.geoms[link]:
            pts = g.vertices @ g.origin[:3, :3].T + g.origin[:3, 3]
            d = np.linalg.norm(pts[:, None] - centres[None], axis=2) - radii[None]
            assert d.min(axis=1).max() <= 1e-9, link
    with pytest.raises(sik.ParameterOutOfRangeError, match="mesh_spheres"):
        sik.Robot.from_urdf(str(urdf), tip_link="panda_hand", mesh_spheres=0)
