"""Reachability maps (smoothik.reach) on the embedded engine: samples FK-confirmed,
empty outside the reach sphere, the planar arms' analytic workspaces, map queries,
inverse reachability, and the orientation sets."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq  # in the test extra: installed by scripts/test.sh, never skipped
import pytest

import smoothik as sik
from smoothik.reach import MapParams, build_map, load, samplers, store
from smoothik.reach.compute import compute_shard, make_plan, shard_goals
from smoothik.reach.grid import reach_sphere

#: planar3r: links 0.4, 0.3, 0.2 m, full turns; wrist annulus [0.1, 0.7] m.
L1, L2, L3 = 0.4, 0.3, 0.2


def _build(tmp_path_factory, name: str, **kw) -> tuple:
    out = tmp_path_factory.mktemp(name) / "map"
    summary = build_map(MapParams(**kw), out, progress=False, figures=False)
    return out, summary


@pytest.fixture(scope="module")
def planar(tmp_path_factory):
    """planar3r, 8 angles a voxel, probed out to 1.2 m (past its 0.9 m reach)."""
    return _build(
        tmp_path_factory,
        "planar",
        robot="planar3r",
        resolution=0.06,
        orientations=8,
        radius=1.2,
        keep_samples=True,
    )


@pytest.fixture(scope="module")
def panda(tmp_path_factory):
    """A coarse Panda map: a few thousand pose samples, kept."""
    return _build(
        tmp_path_factory, "panda", robot="panda", resolution=0.25, orientations=8, keep_samples=True
    )


def _samples(out):
    return pq.read_table(out / "samples.parquet").to_pydict()


def test_reach_samples_fk_confirmed(panda):
    out, summary = panda
    robot = sik.robots.panda()
    mp = load(out)
    plan = make_plan(mp.params, robot)
    s = _samples(out)
    q = np.column_stack([s[f"q{j}"] for j in range(robot.dof)])
    solved = np.asarray(s["solved"])
    assert 1000 <= len(solved) <= 10000
    assert 0 < solved.sum() < len(solved)
    goals = shard_goals(plan, plan.probed)
    assert len(goals) == len(solved)
    lim = robot.limits
    for i in np.flatnonzero(solved):
        T = robot.fk(q[i])
        assert np.linalg.norm(T[:3, 3] - goals[i][:3, 3]) <= 1e-5
        R_err = goals[i][:3, :3].T @ T[:3, :3]
        angle = np.arccos(np.clip((np.trace(R_err) - 1) / 2, -1, 1))
        assert angle <= 1e-4 + 1e-9
        assert np.all(q[i] >= lim[:, 0]) and np.all(q[i] <= lim[:, 1])
        assert s["w"][i] == pytest.approx(robot.manipulability(q[i], "pose"), rel=1e-12)
    assert summary["totals"]["samples_solved"] == int(solved.sum())
    assert np.array_equal(mp.reachable_many(goals), solved)


def test_reach_approach_map_fk_confirmed(tmp_path_factory):
    out, _ = _build(
        tmp_path_factory,
        "ur5",
        robot="ur5",
        resolution=0.4,
        orientations=6,
        sampling="approach",
        rolls=2,
        keep_samples=True,
    )
    robot = sik.robots.ur5()
    mp = load(out)
    plan = make_plan(mp.params, robot)
    goals = shard_goals(plan, plan.probed)
    s = _samples(out)
    q = np.column_stack([s[f"q{j}"] for j in range(robot.dof)])
    solved = np.flatnonzero(s["solved"])
    assert len(solved) > 10 and len(goals) == len(s["solved"]) == 12 * len(plan.probed)
    for i in solved:
        d_pos, d_rot = robot.goal_distance(goals[i], q[i])
        assert d_pos <= 1e-5 and d_rot <= 1e-4 + 1e-9


def test_reach_voxel_stats_match_samples(panda):
    out, _ = panda
    v = pq.read_table(out / "voxels.parquet").to_pydict()
    s = _samples(out)
    solved = np.asarray(s["solved"]).reshape(-1, 8)
    w = np.asarray(s["w"]).reshape(-1, 8)
    assert np.array_equal(np.asarray(v["solved"]), solved.sum(axis=1))
    assert np.allclose(v["index"], solved.mean(axis=1))
    has = solved.any(axis=1)
    assert np.allclose(np.asarray(v["w_max"])[has], np.nanmax(w[has], axis=1))
    assert np.all(np.isnan(np.asarray(v["w_mean"])[~has]))
    assert list(v["voxel"]) == sorted(v["voxel"])


def test_reach_outside_reach_sphere_empty(planar):
    out, _ = planar
    mp = load(out)
    v = mp.voxels
    r = np.hypot(v["x"] - mp.grid.centre[0], v["y"] - mp.grid.centre[1])
    outside = r > L1 + L2 + L3 + 1e-9
    assert outside.sum() > 50 and (~outside).sum() > 50
    assert np.all(v["solved"][outside] == 0)
    assert np.all(v["index"][r < 0.6] > 0)


def _planar3r_reachable(xy: np.ndarray, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Analytic reachability of (x, y, phi) for planar3r with full turns: the wrist
    point p - L3 (cos phi, sin phi) in the annulus [|L1 - L2|, L1 + L2]; and the
    distance to the annulus' boundary (to skip ties)."""
    wrist = xy - L3 * np.column_stack([np.cos(phi), np.sin(phi)])
    d = np.linalg.norm(wrist, axis=1)
    lo, hi = abs(L1 - L2), L1 + L2
    return (d >= lo) & (d <= hi), np.minimum(np.abs(d - lo), np.abs(d - hi))


def test_reach_planar3r_matches_analytic_workspace(planar):
    out, _ = planar
    mp = load(out)
    plan = make_plan(mp.params)
    goals = shard_goals(plan, plan.probed)
    truth, margin = _planar3r_reachable(goals[:, :2], goals[:, 2])
    solved = np.asarray(_samples(out)["solved"])
    clear = margin > 1e-4  # boundary ties: FK tolerance 1e-5 m
    assert not np.any(solved & ~truth & clear)
    missed = (truth & ~solved & clear).sum()
    assert truth.sum() > 500
    assert missed <= 0.01 * truth.sum()


def test_reach_planar2r_position_map_is_its_annulus(tmp_path_factory, tmp_path):
    arm = sik.Robot.from_dh(
        [[0.5, 0, 0, 0], [0.3, 0, 0, 0]], limits=[[-np.pi, np.pi]] * 2, name="arm2r"
    )
    urdf = tmp_path / "arm2r.urdf"
    urdf.write_text(arm.to_urdf(), encoding="utf-8")
    out, _ = _build(
        tmp_path_factory, "arm2r", robot=None, urdf=str(urdf), resolution=0.04, task="position"
    )
    mp = load(out)
    assert mp.grid.planar and mp.grid.radius == pytest.approx(0.8)
    v = mp.voxels
    r = np.hypot(v["x"], v["y"])
    inside = (r > 0.2 + 1e-6) & (r < 0.8 - 1e-6)
    outside = (r < 0.2 - 1e-6) | (r > 0.8 + 1e-6)
    assert inside.sum() > 200 and outside.sum() > 5
    assert np.all(v["index"][inside] == 1.0)
    assert np.all(v["index"][outside] == 0.0)


def test_reach_map_queries(planar):
    out, _ = planar
    mp = load(out)
    plan = make_plan(mp.params)
    goals = shard_goals(plan, plan.probed)
    solved = np.asarray(_samples(out)["solved"])
    poses = np.zeros((len(goals), 4, 4))
    c, s = np.cos(goals[:, 2]), np.sin(goals[:, 2])
    poses[:, 0, 0], poses[:, 0, 1], poses[:, 1, 0], poses[:, 1, 1] = c, -s, s, c
    poses[:, 2, 2] = poses[:, 3, 3] = 1.0
    poses[:, :2, 3] = goals[:, :2]
    assert np.array_equal(mp.reachable_many(poses), solved)
    i = int(np.flatnonzero(solved)[0])
    assert mp.reachable(poses[i])
    v = mp.voxels
    assert mp.index([v["x"][10], v["y"][10], 0.0]) == v["index"][10]
    far = np.eye(4)
    far[0, 3] = 5.0
    assert mp.index(far[:3, 3]) == 0.0 and not mp.reachable(far)


def test_reach_rank_bases(planar):
    out, _ = planar
    mp = load(out)
    poses = np.tile(np.eye(4), (5, 1, 1))
    poses[:, 0, 3] = 1.5
    poses[:, 1, 3] = np.linspace(-0.1, 0.1, 5)
    ranked = mp.rank_bases(poses, xs=[0.0, 1.0, 2.0], ys=[0.0])
    assert ranked[0]["x"] == 1.0
    assert ranked[0]["share"] > 0.5
    assert {r["x"]: r["share"] for r in ranked}[0.0] == 0.0


def test_reach_so3_set_is_uniform():
    R = samplers.so3_uniform(1024)
    assert np.allclose(R @ R.transpose(0, 2, 1), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)
    # Haar measure: E[R] = 0; and the z axes cover the sphere evenly.
    assert np.abs(R.mean(axis=0)).max() < 0.02
    z = R[:, :, 2]
    assert np.abs(z.mean(axis=0)).max() < 0.02
    assert np.array_equal(samplers.so3_uniform(16), samplers.so3_uniform(16))


def test_reach_approach_set_points_inward():
    R = samplers.approach_directions(20, rolls=3)
    d = samplers.fibonacci_sphere(20)
    assert np.allclose(R[::3, :, 2], -d)
    assert np.allclose(R[0::3, :, 2], R[1::3, :, 2])
    assert np.allclose(np.linalg.det(R), 1.0)


def test_reach_shard_digest_checked(planar):
    out, _ = planar
    folder = out / "shards"
    digest = load(out).params.digest()
    assert store.shard_done(folder, 0, digest, samples=True)
    assert not store.shard_done(folder, 0, "0" * 64, samples=True)
    assert MapParams(robot="planar3r", seed=1).digest() != MapParams(robot="planar3r").digest()


def test_reach_position_precheck_loses_no_solved_sample(panda):
    out, _ = panda
    mp = load(out)
    params = MapParams(**{**mp.params.to_json(), "precheck": False, "keep_samples": True})
    assert params.digest() != mp.params.digest()
    robot = sik.robots.panda()
    plan = make_plan(params, robot)
    full = np.concatenate([compute_shard(plan, s, robot)["s_solved"] for s in range(plan.shards)])
    with_precheck = np.asarray(_samples(out)["solved"])
    assert not np.any(with_precheck & ~full)
    assert with_precheck.sum() >= 0.995 * full.sum()
    assert (np.asarray(mp.voxels["solved"]) == 0).sum() > 20


def test_reach_model_sphere_bounds_the_panda(tmp_path_factory):
    robot = sik.robots.panda()
    centre, radius = reach_sphere(robot)
    out, _ = _build(
        tmp_path_factory, "pandapos", robot="panda", resolution=0.15, task="position", radius=1.3
    )
    v = load(out).voxels
    d = np.linalg.norm(np.column_stack([v["x"], v["y"], v["z"]]) - centre, axis=1)
    assert (d > radius).sum() > 500
    assert np.all(v["solved"][d > radius] == 0)
    assert v["solved"][d < 0.6].mean() > 0.5
