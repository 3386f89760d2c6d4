"""ik_path in a scene (issue 29 item 3): collision-free nodes, certified edges.

Every certified step is sampled densely (401 points) and checked by coal on
the robot's proxies posed by FK against the scene's boxes (no smoothik
distance code), every continuous step must be certified, and an obstacle
on the way gives a break with reason ``collision``, never a hang.
"""

from __future__ import annotations

import numpy as np
import pytest

import smoothik as sik
from smoothik.collision import Box

pytest.importorskip("coal")
from test_solve_collision import pose, proxy_objects, world_distance

DENSE = 400


def line(robot: sik.Robot, q0: np.ndarray, n: int = 8, length: float = 0.08) -> np.ndarray:
    """`n` poses along a straight line of the tool from its pose at q0."""
    t0 = robot.fk(q0)
    out = np.repeat(t0[None], n, axis=0)
    out[:, 1, 3] += np.linspace(0.0, length, n)
    return out


def forearm_box(robot: sik.Robot, q: np.ndarray, half: float = 0.04):
    """A cube around the centre of the forearm's first proxy at q."""
    model = robot.collision
    link = next(name for name in model.links if "forearm" in name)
    index, offset = model.link_frame(link)
    _, a, b, _ = model.proxies(link)[0]
    to_world = robot.fk_frames(q)[index] @ offset
    centre = (to_world @ np.r_[0.5 * (np.asarray(a) + np.asarray(b)), 1.0])[:3]
    size = np.full(3, 2 * half)
    t = pose(*centre)
    scene = sik.Scene()
    scene.add("block", Box(size), t)
    return scene, [(size, t)]


def check_certificates(robot, res, q0, boxes, margin=0.0):
    """Every continuous step certified; every certified step free by coal at
    DENSE + 1 points of its chord (at least the margin from every box); every
    reached waypoint's row free."""
    assert res.certified is not None and len(res.certified) == len(res.q)
    unreached = {res.rows[k] for k in range(len(res.rows)) if not res.reached[k]}
    for row in range(len(res.q)):
        if res.continuous[row] and (row > 0 or q0 is not None):
            assert res.certified[row], f"row {row}: continuous but not certified"
        if row not in unreached:
            assert res.distance[row] >= margin
            assert world_distance(robot, res.q[row], boxes) > margin - 1e-9
        if not res.certified[row]:
            continue
        assert res.clearance[row] >= margin
        start = q0 if row == 0 else res.q[row - 1]
        if start is None:
            continue
        for t in np.linspace(0.0, 1.0, DENSE + 1):
            q = start + t * (res.q[row] - start)
            d = world_distance(robot, q, boxes)
            assert d >= min(res.clearance[row], margin) - 1e-9 and d > 0, (row, t, d)


@pytest.fixture(scope="module")
def ur5():
    robot = sik.robots.ur5()
    q0 = np.array([0.3, -1.2, 1.4, -1.6, -1.5, 0.2])
    assert not robot.in_collision(q0), "the UR5's refitted proxies self-collide at the start"
    return robot, q0


def test_free_space_is_certified_with_self_collision_on_by_default(ur5):
    robot, q0 = ur5
    # self_collision=None: on whenever the robot has a collision model, as in ik.
    res = robot.ik_path(line(robot, q0), q0=q0, time_budget=60.0)
    assert res.certified is not None and res.certified.all()
    assert not res.reconfigurations and res.reached.all()
    assert (res.certificate_samples >= 1).all()
    check_certificates(robot, res, q0, [])
    plain = robot.ik_path(line(robot, q0), q0=q0, self_collision=False)
    assert plain.certified is None


def test_an_obstacle_on_the_start_branch_forces_a_collision_break(ur5):
    robot, q0 = ur5
    scene, boxes = forearm_box(robot, q0)
    assert robot.in_collision(q0, scene)
    res = robot.ik_path(line(robot, q0), q0=q0, scene=scene, time_budget=60.0)
    assert res.reached.all(), "another branch of the UR5 is free"
    first = res.reconfigurations[0]
    assert first["row"] == 0 and first["reason"] == "collision"
    check_certificates(robot, res, q0, boxes)
    free = robot.ik_path(line(robot, q0), scene=scene, time_budget=60.0)
    assert free.reached.all() and not free.reconfigurations
    check_certificates(robot, free, None, boxes)


def test_certificates_hold_a_margin(ur5):
    robot, q0 = ur5
    scene, boxes = forearm_box(robot, q0)
    scene.move("block", pose(*(boxes[0][1][:3, 3] + [0.0, 0.0, 0.25])))
    boxes = [(boxes[0][0], pose(*(boxes[0][1][:3, 3] + [0.0, 0.0, 0.25])))]
    # The world only: a self pair may come within 2 cm anywhere.
    res = robot.ik_path(
        line(robot, q0), scene=scene, self_collision=False, margin=0.02, time_budget=60.0
    )
    assert res.certified.any()
    check_certificates(robot, res, None, boxes, margin=0.02)


def test_a_path_through_an_obstacle_ends_with_reason_collision(ur5):
    robot, q0 = ur5
    poses = line(robot, q0)
    tool = poses[4][:3, 3]
    scene = sik.Scene()
    scene.add("wall", Box([0.3, 0.02, 0.3]), pose(*tool))
    res = robot.ik_path(poses, q0=q0, scene=scene, time_budget=20.0)
    assert not res.reached[4]
    assert any(r["reason"] == "collision" for r in res.reconfigurations)
    check_certificates(robot, res, q0, [((0.3, 0.02, 0.3), pose(*tool))])


def test_bad_scenes_and_margins_are_typed_errors(ur5):
    robot, q0 = ur5
    scene = sik.Scene()
    with pytest.raises(sik.NonFiniteError):
        scene.add("nan", Box([0.1, np.nan, 0.1]), pose())
    with pytest.raises(ValueError):
        scene.add("nan", Box([0.1, 0.1, 0.1]), pose(np.nan, 0.0, 0.0))
    text = "cuboid:\n  table:\n    dims: [1.0, .nan, 0.1]\n    pose: [0, 0, 0, 1, 0, 0, 0]\n"
    with pytest.raises(sik.NonFiniteError):
        sik.Scene.from_yaml(text)
    with pytest.raises(sik.ParameterOutOfRangeError, match="margin"):
        robot.ik_path(line(robot, q0), scene=scene, margin=float("nan"))
    bare = robot.with_collision(None)
    with pytest.raises(sik.CollisionModelMismatchError):
        bare.ik_path(line(bare, q0), scene=scene)
    # Without a collision model and without a scene nothing is checked.
    assert bare.ik_path(line(bare, q0), q0=q0).certified is None


def test_proxy_objects_cover_every_link(ur5):
    robot, q0 = ur5
    assert len(proxy_objects(robot, q0)) >= len(robot.collision.links)
