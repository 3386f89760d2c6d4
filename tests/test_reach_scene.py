"""Reach maps among obstacles (issue 29 item 5): ``MapParams(scene=...)`` and
``smoothik reach --scene``. Only collision-free answers count, the scene's
content is in the map's digest, and the CLI flag works end to end."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

import smoothik as sik
from smoothik.cli import main
from smoothik.reach import MapParams, ReachError, build_map
from smoothik.reach.compute import make_plan

#: A cuRobo world: a block across the planar arm's workspace.
SCENE = "cuboid:\n  block:\n    dims: [0.12, 0.12, 0.5]\n    pose: [0.45, 0.1, 0.0, 1, 0, 0, 0]\n"
TINY = dict(robot="planar3r", resolution=0.1, orientations=8, keep_samples=True)


def _samples(out):
    s = pq.read_table(out / "samples.parquet").to_pydict()
    q = np.column_stack([s[f"q{j}"] for j in range(3)])
    return q, np.asarray(s["solved"])


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    root = tmp_path_factory.mktemp("reach_scene")
    (root / "scene.yaml").write_text(SCENE)
    plain = build_map(MapParams(**TINY), root / "plain", progress=False, figures=False)
    scene = MapParams(**TINY, scene=str(root / "scene.yaml"))
    blocked = build_map(scene, root / "blocked", progress=False, figures=False)
    return root, plain, blocked


def test_only_collision_free_answers_count(maps):
    root, _, _ = maps
    robot = sik.robots.planar3r()
    scene = sik.Scene.from_yaml(str(root / "scene.yaml"))
    q_plain, solved_plain = _samples(root / "plain")
    q, solved = _samples(root / "blocked")
    assert solved.any()
    hits = robot.in_collision_batch(q[solved], scene)
    assert not np.asarray(hits).any(), "a solved sample collides"
    # The block takes answers away: some plain answers collide, and the
    # scene's map solves fewer samples.
    assert np.asarray(robot.in_collision_batch(q_plain[solved_plain], scene)).any()
    assert solved.sum() < solved_plain.sum()


def test_the_scene_content_is_in_the_digest(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE)
    with_scene = MapParams(**TINY, scene=str(path))
    first = with_scene.digest()
    assert first != MapParams(**TINY).digest()
    path.write_text(SCENE.replace("0.45", "0.55"))
    assert with_scene.digest() != first, "an edited scene file kept the digest"
    path.write_text(SCENE)
    assert with_scene.digest() == first


def test_cli_scene_end_to_end(maps, tmp_path):
    root, _, _ = maps
    argv = ["reach", "--robot", "planar3r", "--resolution", "0.1", "--orientations", "8"]
    argv += ["--no-figures", "--no-progress", "--keep-samples"]
    out = tmp_path / "map"
    assert main([*argv, "--scene", str(root / "scene.yaml"), "--out", str(out)]) == 0
    params = json.loads((out / "params.json").read_text())["params"]
    assert params["scene"] == str(root / "scene.yaml")
    q, solved = _samples(out)
    q_ref, solved_ref = _samples(root / "blocked")
    assert np.array_equal(solved, solved_ref) and np.array_equal(q[solved], q_ref[solved])
    # Another scene is another map: the folder is not resumed without --force.
    other = tmp_path / "other.yaml"
    other.write_text(SCENE.replace("0.45", "0.55"))
    assert main([*argv, "--scene", str(other), "--out", str(out)]) == 2
    assert main([*argv, "--scene", str(other), "--out", str(out), "--force"]) == 0
    # A missing or bad scene file is refused before any work.
    assert main([*argv, "--scene", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "x")]) == 2
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENE.replace("0.12, 0.12", "0.12, .nan"))
    assert main([*argv, "--scene", str(bad), "--out", str(tmp_path / "y")]) == 2
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()


def test_a_scene_needs_a_collision_model():
    bare = sik.robots.planar3r().with_collision(None)
    with pytest.raises(ReachError, match="collision model"):
        make_plan(MapParams(**TINY, scene=SCENE), bare)
