"""The controller's CollisionLimit (issue 29, item 4) from Python.

A 1,000-tick stream pulls the Panda's tool to a target 25 cm behind a wall:
on every tick the arm's collision meshes (example-robot-data's Panda,
posed by the built-in's own FK, checked with coal) stay clear of the wall,
the proxies' least distance (self and world) stays >= the margin, and the
arm comes to rest at the wall without oscillating. A start with the hand
inside the wall moves out, its distance growing on every tick until free.
step_batch with the limit equals step; bad parameters are typed errors.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from smoothik.control import (
    AccelerationLimit,
    CollisionLimit,
    Controller,
    Frame,
    PositionLimit,
    Posture,
    VelocityLimit,
)

ROOT = Path(__file__).resolve().parents[1]
READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
DT = 0.01


def wall_ahead(
    robot: sik.Robot, gap: float, thick: float = 0.04
) -> tuple[sik.collision.Scene, np.ndarray]:
    """A wall ``thick`` m thick, its near face ``gap`` m ahead of the tool at
    READY, and its (4, 4) pose; the floor below the base."""
    tool = robot.fk(READY)[:3, 3]
    pose = np.eye(4)
    pose[:3, 3] = [tool[0] + gap + thick / 2, 0.0, 0.4]
    scene = sik.collision.Scene()
    scene.add("wall", sik.collision.Box([thick, 0.8, 0.8]), pose)
    scene.add("floor", sik.collision.HalfSpace([0.0, 0.0, 1.0], -0.1))
    return scene, pose


def stream(ctl: Controller, q: np.ndarray, ticks: int) -> tuple[np.ndarray, np.ndarray]:
    qs, dqs = [q.copy()], []
    for _ in range(ticks):
        dq = ctl.step(q, DT)
        q = q + dq * DT
        qs.append(q)
        dqs.append(dq)
    return np.array(qs), np.array(dqs)


def controller(robot, scene, target, margin=0.0, acceleration=None) -> Controller:
    limits = [PositionLimit(), VelocityLimit()]
    if acceleration is not None:
        limits.append(AccelerationLimit(acceleration))
    limits.append(CollisionLimit(scene, margin=margin))
    tasks = [[Frame("tool", target)], [Posture(READY)]]
    return Controller(robot, tasks, limits)


def proxy_distances(robot, scene, qs) -> np.ndarray:
    """The proxies' least distance over every pair (self and world) per row of ``qs``."""
    return np.array([robot.distance(q, scene).distance for q in qs])


def wall_distances(robot, scene, qs) -> np.ndarray:
    """The proxies' least distance to the wall per row of ``qs``."""
    return np.array(
        [
            min(c.distance for c in robot.contacts(q, scene, influence=10.0) if c.pair[1] == "wall")
            for q in qs
        ]
    )


@pytest.fixture(scope="module")
def panda_meshes():
    """The built-in Panda with the example-robot-data meshes its proxies were
    fitted to, posed by the built-in's FK (benchmarks/proxy_quality.py)."""
    pytest.importorskip("coal")
    pytest.importorskip("yaml")
    pytest.importorskip("pybullet_data")
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import proxy_quality
    from fit_builtin_proxies import sources

    try:
        src = next(s for s in sources() if s.robot == "panda")
    except FileNotFoundError as e:
        pytest.skip(str(e))
    robots = ROOT / "crates" / "smoothik" / "src" / "collision" / "robots"
    return proxy_quality.builtin_arm("panda", robots / "panda.yaml", src.urdf, src.tip)


def mesh_wall_distance(arm, wall_pose: np.ndarray, q: np.ndarray) -> float:
    """The least distance between the arm's collision meshes and the wall, by
    coal (<= 0 when they meet)."""
    import coal

    box = coal.Box(*arm.wall_size)
    tf_wall = coal.Transform3s(wall_pose[:3, :3].copy(), wall_pose[:3, 3].copy())
    world = arm.world_oracle if hasattr(arm, "world_oracle") else None
    if world is None:
        from collision_oracle import CoalWorld

        world = arm.world_oracle = CoalWorld(arm.doc, floor_z=None)
    poses = arm.link_poses(q)
    least = np.inf
    for link in arm.links:
        for shape, origin in world.shapes.get(link, []):
            t = poses[link] @ origin
            tf = coal.Transform3s(t[:3, :3].copy(), t[:3, 3].copy())
            hit = coal.CollisionResult()
            coal.collide(shape, tf, box, tf_wall, coal.CollisionRequest(), hit)
            if hit.isCollision():
                return 0.0
            res = coal.DistanceResult()
            coal.distance(shape, tf, box, tf_wall, coal.DistanceRequest(), res)
            least = min(least, res.min_distance)
    return float(least)


@pytest.mark.parametrize("margin, acceleration", [(0.0, None), (0.005, 5.0)])
def test_a_stream_behind_a_wall_never_touches_it(panda_meshes, margin, acceleration) -> None:
    robot = sik.robots.panda()
    scene, wall = wall_ahead(robot, 0.12)
    panda_meshes.wall_size = (0.04, 0.8, 0.8)
    target = robot.fk(READY)
    target[0, 3] += 0.25
    ctl = controller(robot, scene, target, margin, acceleration)
    qs, dqs = stream(ctl, READY.copy(), 1000)
    d_all = proxy_distances(robot, scene, qs)
    d = wall_distances(robot, scene, qs)
    assert d_all.min() >= 0.0, d_all.min()
    assert d.min() >= margin - 1e-6, d.min()
    assert d[-1] < margin + 0.01, "the arm stopped short of the wall"
    # At rest, without oscillating: the distance to the wall never grows by
    # more than 1 µm a tick, and the approach speed never changes sign.
    assert np.linalg.norm(dqs[-100:], axis=1).max() < 0.05
    steps = np.diff(d)
    assert steps.max() < 1e-6, steps.max()
    moving = steps[np.abs(steps) > 1e-6]
    assert np.all(moving[:-1] * moving[1:] >= 0.0)
    # The exact meshes never meet the wall (every tick; the meshes lie inside the proxies).
    mesh = np.array([mesh_wall_distance(panda_meshes, wall, q) for q in qs])
    assert mesh.min() > 0.0, mesh.min()
    assert ctl.info["collision_rows"] > 0
    assert ctl.info["distance"] == pytest.approx(d_all[-2], abs=1e-9)


def test_a_start_in_collision_moves_out(panda_meshes) -> None:
    robot = sik.robots.panda()
    scene, wall = wall_ahead(robot, -0.01, 0.3)
    panda_meshes.wall_size = (0.3, 0.8, 0.8)
    ctl = controller(robot, scene, robot.fk(READY))
    qs, _ = stream(ctl, READY.copy(), 300)
    d = wall_distances(robot, scene, qs)
    assert d[0] < -0.01
    free = int(np.argmax(d >= 0.0))
    assert d[free] >= 0.0, "never got free"
    assert np.all(np.diff(d[: free + 1]) > 0.0)
    assert d[free:].min() >= -1e-6
    assert mesh_wall_distance(panda_meshes, wall, qs[0]) == 0.0
    assert mesh_wall_distance(panda_meshes, wall, qs[-1]) > 0.0


def test_step_batch_equals_step() -> None:
    robot = sik.robots.panda()
    scene, _ = wall_ahead(robot, 0.05)
    target = robot.fk(READY)
    target[0, 3] += 0.25
    ctl = controller(robot, scene, target)
    rng = np.random.default_rng(29)
    Q = READY + 0.3 * (rng.random((40, 7)) - 0.5)
    batch = ctl.step_batch(Q, DT)
    rows = 0
    for q, row in zip(Q, batch, strict=False):
        one = controller(robot, scene, target)
        np.testing.assert_array_equal(one.step(q, DT), row)
        rows += one.info["collision_rows"] > 0
    assert rows > 0


@pytest.mark.parametrize(
    "kwargs",
    [
        {"margin": float("nan")},
        {"margin": -0.01},
        {"influence": -0.05},
        {"influence": float("inf")},
        {"margin": 0.05, "influence": 0.05},
        {"gain": 0.0},
        {"gain": float("nan")},
    ],
)
def test_bad_parameters_are_typed_errors(kwargs) -> None:
    robot = sik.robots.panda()
    with pytest.raises(sik.InvalidLimitError):
        Controller(robot, [], [CollisionLimit(**kwargs)])


def test_a_robot_without_a_collision_model_is_an_error() -> None:
    robot = sik.robots.panda().with_collision(None)
    with pytest.raises(sik.CollisionModelMismatchError):
        Controller(robot, [], [CollisionLimit()])


def test_the_arm_retreats_before_an_approaching_box(panda_meshes) -> None:
    """A 10 cm box comes at the hand at 5 cm/s for 4 s, moved every tick by
    ``move_object`` with its velocity: the arm retreats, and neither the
    proxies nor the exact meshes (coal) ever meet the box where it is."""
    robot = sik.robots.panda()
    hold = robot.fk(READY)
    pose = np.eye(4)
    pose[:3, 3] = hold[:3, 3] + [0.2, 0.0, 0.0]
    scene = sik.collision.Scene()
    scene.add("box", sik.collision.Box([0.1, 0.1, 0.1]), pose)
    panda_meshes.wall_size = (0.1, 0.1, 0.1)
    ctl = Controller(
        robot,
        [[Frame("tool", hold)], [Posture(READY)]],
        [PositionLimit(), VelocityLimit(), CollisionLimit(scene)],
    )
    velocity = np.array([-0.05, 0.0, 0.0, 0.0, 0.0, 0.0])
    q = READY.copy()
    for _ in range(400):
        ctl.move_object("box", pose, velocity)
        q = q + ctl.step(q, DT) * DT
        pose[:3, 3] += velocity[:3] * DT
        scene.move("box", pose)
        assert robot.distance(q, scene).distance >= -1e-9
        assert mesh_wall_distance(panda_meshes, pose, q) > 0.0
    assert robot.fk(q)[0, 3] < hold[0, 3] - 0.05, "the tool did not retreat"


def test_set_scene_replaces_the_obstacles() -> None:
    robot = sik.robots.panda()
    scene, _ = wall_ahead(robot, 0.12)
    target = robot.fk(READY)
    target[0, 3] += 0.25
    late = controller(robot, None, target)
    late.set_scene(scene)
    built = controller(robot, scene, target)
    q = READY.copy()
    for _ in range(200):
        dq = late.step(q, DT)
        np.testing.assert_array_equal(dq, built.step(q, DT))
        q = q + dq * DT
    with pytest.raises(sik.UnknownObjectError):
        late.move_object("nothing", np.eye(4))
    with pytest.raises(sik.NonFiniteError):
        late.move_object("wall", np.eye(4), [np.nan, 0, 0, 0, 0, 0])
    plain = Controller(robot, [[Posture(READY)]], [PositionLimit()])
    with pytest.raises(sik.InvalidLimitError):
        plain.set_scene(scene)
