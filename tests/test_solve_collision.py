"""Collision-free IK from Python (issue 29 items 1-2): robot.ik, ik_batch,
ik_trajectory and analytic.solve with scene=, self_collision=, margin=.

Every converged answer is checked against scene boxes by coal (GJK on the
robot's proxies posed by FK, boxes as coal builds them: no smoothik distance
code), self-collision by the proxies' own query, the pose by FK.
"""

from __future__ import annotations

import numpy as np
import pytest

import smoothik as sik
from smoothik.collision import Box, HalfSpace

coal = pytest.importorskip("coal")


def pose(x=0.0, y=0.0, z=0.0):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def random_boxes(seed: int, n: int = 12) -> tuple[sik.Scene, list[tuple[np.ndarray, np.ndarray]]]:
    """`n` boxes 0.3-0.8 m from the base axis, 0.1-0.9 m high; (sizes, poses) for the oracle."""
    rng = np.random.default_rng(seed)
    scene = sik.Scene()
    boxes = []
    for i in range(n):
        r, a = rng.uniform(0.3, 0.8), rng.uniform(-np.pi, np.pi)
        size = rng.uniform(0.04, 0.2, 3)
        t = pose(r * np.cos(a), r * np.sin(a), rng.uniform(0.1, 0.9))
        scene.add(f"box{i}", Box(size), t)
        boxes.append((size, t))
    return scene, boxes


def coal_tf(t: np.ndarray):
    return coal.Transform3s(t[:3, :3].copy(), t[:3, 3].copy())


def proxy_objects(robot: sik.Robot, q: np.ndarray) -> list[tuple[object, np.ndarray]]:
    """Every proxy of the robot at q as a coal shape and its world pose."""
    frames = robot.fk_frames(q)
    model = robot.collision
    out = []
    for link in model.links:
        index, offset = model.link_frame(link)
        to_world = frames[index] @ offset
        for kind, a, b, radius in model.proxies(link):
            pa = to_world @ np.r_[a, 1.0]
            pb = to_world @ np.r_[b, 1.0]
            t = np.eye(4)
            t[:3, 3] = 0.5 * (pa[:3] + pb[:3])
            axis = pb[:3] - pa[:3]
            length = float(np.linalg.norm(axis))
            if kind == "sphere" or length < 1e-12:
                out.append((coal.Sphere(radius), t))
                continue
            z = axis / length
            x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
            x /= np.linalg.norm(x)
            t[:3, :3] = np.column_stack([x, np.cross(z, x), z])
            out.append((coal.Capsule(radius, length), t))
    return out


def world_distance(robot: sik.Robot, q: np.ndarray, boxes) -> float:
    """The least coal distance between any proxy and any box (< 0: overlapping)."""
    best = np.inf
    request = coal.DistanceRequest()
    for shape, t in proxy_objects(robot, q):
        for size, tb in boxes:
            result = coal.DistanceResult()
            d = coal.distance(shape, coal_tf(t), coal.Box(*size), coal_tf(tb), request, result)
            best = min(best, d)
    return best


def goals_of(robot: sik.Robot, seed: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    qs = rng.uniform(*robot.limits.T, size=(n, robot.dof))
    return qs, np.array([robot.fk(q) for q in qs])


def test_the_oracle_agrees_with_the_proxy_distance():
    """coal on the posed proxies gives the world distance the robot reports."""
    robot = sik.robots.panda()
    scene, boxes = random_boxes(3)
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = rng.uniform(*robot.limits.T)
        ours = robot.ik(robot.fk(q), q0=q, scene=scene, self_collision=False, max_iter=0)
        d = world_distance(robot, q, boxes)
        if ours.start_distance > 0.0:
            assert ours.start_distance == pytest.approx(d, abs=2e-5)
        else:  # overlapping: the depths are defined differently, the verdict is the same
            assert d <= 1e-9


# The UR5's fitted proxies overlap (base_link, upper_arm_link) in nearly every
# state by a pair its ACM keeps, so it is checked against the world alone.
SELF = {"panda": True, "ur5": False}


@pytest.mark.parametrize("seed", [11, 12, 13])
@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_converged_answers_are_collision_free_by_coal(name: str, seed: int):
    """On random box scenes, every converged answer meets the goal by FK, lies
    within the limits, is free of the boxes by coal and of itself by the proxies."""
    robot = getattr(sik.robots, name)()
    scene, boxes = random_boxes(seed)
    _, goals = goals_of(robot, seed, 12)
    converged = 0
    for goal in goals:
        res = robot.ik(goal, scene=scene, self_collision=SELF[name])
        assert res.distance is not None and res.start_distance is not None
        if res.converged:
            converged += 1
            assert res.distance >= 0.0
            assert res.within_limits
            assert np.abs(robot.fk(res.q)[:3, 3] - goal[:3, 3]).max() < 1e-5
            assert world_distance(robot, res.q, boxes) >= -1e-7
            assert not (SELF[name] and robot.in_collision(res.q))
        else:
            assert res.status in ("collision", "budget", "unreachable")
    assert converged >= 6, "the random goals must mostly be reachable free to mean anything"


def test_a_goal_inside_an_obstacle_ends_as_collision():
    robot = sik.robots.panda()
    goal = robot.fk(robot.middle())
    scene = sik.Scene()
    scene.add("block", Box([0.3, 0.3, 0.3]), pose(*goal[:3, 3]))
    res = robot.ik(goal, scene=scene)
    assert res.status == "collision" and not res.converged
    assert res.distance < 0.0
    assert res.position_error < 1e-5


def test_a_start_in_collision_is_reported_and_the_search_goes_on():
    robot = sik.robots.panda()
    q0 = robot.middle()
    elbow = robot.fk_frames(q0)[4][:3, 3]
    scene = sik.Scene()
    scene.add("post", Box([0.06, 0.06, 0.06]), pose(*elbow))
    goal = robot.fk(robot.middle() + 0.3)
    res = robot.ik(goal, q0=q0, scene=scene)
    assert res.start_distance < 0.0
    assert res.converged and res.distance >= 0.0


def test_analytic_solve_keeps_exactly_the_free_branches():
    """analytic.solve(scene=) keeps exactly the solutions coal calls free of the
    boxes, in their order, with their distances (the world alone, see SELF)."""
    robot = sik.robots.ur5()
    scene, boxes = random_boxes(21, n=20)
    _, goals = goals_of(robot, 22, 10)
    dropped = 0
    for goal in goals:
        every = sik.analytic.solve(robot, goal, self_collision=False)
        free = sik.analytic.solve(robot, goal, scene=scene, self_collision=False)
        assert all(s.distance is None for s in every)
        expected = [s for s in every if world_distance(robot, s.q, boxes) >= 0.0]
        assert len(free) == len(expected)
        for s, e in zip(free, expected, strict=False):
            np.testing.assert_allclose(s.q, e.q)
            assert s.distance >= 0.0
        dropped += len(every) - len(free)
    assert dropped > 0, "the scene must remove some branches to mean anything"


def test_batch_with_a_scene_and_bases_matches_single_solves_at_any_thread_count():
    robot = sik.robots.panda()
    scene, _ = random_boxes(31)
    _, goals = goals_of(robot, 32, 8)
    shifts = [pose(0.1 * i, -0.05 * i, 0.0) for i in range(len(goals))]
    world_goals = np.array([s @ g for s, g in zip(shifts, goals, strict=False)])
    one = robot.ik_batch(world_goals, scene=scene, bases=np.array(shifts), threads=1)
    two = robot.ik_batch(world_goals, scene=scene, bases=np.array(shifts), threads=2)
    np.testing.assert_array_equal(one.q, two.q)
    np.testing.assert_array_equal(one.distance, two.distance)
    for i, goal in enumerate(world_goals):
        single = robot.with_base(shifts[i]).ik(goal, scene=scene)
        assert single.status == one.status[i]
        np.testing.assert_allclose(one.q[i], single.q, atol=1e-9)
    plain = robot.ik_batch(goals, scene=None, self_collision=False)
    assert plain.distance is None


def test_trajectory_with_a_scene_reports_distances():
    robot = sik.robots.panda()
    scene, _ = random_boxes(41, n=6)
    q0 = robot.middle()
    poses = np.array([robot.fk(q0 + 0.02 * k) for k in range(5)])
    traj = robot.ik_trajectory(poses, q0=q0, scene=scene)
    assert traj.distances.shape == (5,)
    assert np.all(traj.distances[traj.converged] >= 0.0)


def test_bad_input_is_refused_with_typed_errors():
    robot = sik.robots.panda()
    goal = robot.fk(robot.middle())
    scene = sik.Scene()
    with pytest.raises(ValueError):
        scene.add("nan", Box([0.1, 0.1, 0.1]), pose(np.nan, 0.0, 0.0))
    with pytest.raises(ValueError):
        robot.ik(goal, scene=scene, margin=float("nan"))
    with pytest.raises(sik.CollisionModelMismatchError):
        robot.with_collision(None).ik(goal, scene=scene)
    with pytest.raises(ValueError):
        robot.ik_batch(goal[None], scene=scene, bases=np.eye(4)[None, :3])
    floor = sik.Scene()
    floor.add("floor", HalfSpace([0, 0, 1], 0.0))
    floor.allow("panda_link0", "floor")
    # The world alone: the Panda's fitted link5/link7 proxies are 4.6 mm apart
    # at this pose's middle-of-ranges answer.
    res = robot.ik(goal, scene=floor, self_collision=False, margin=0.01)
    assert res.converged and res.distance >= 0.0


def test_self_collision_is_on_whenever_the_robot_has_a_collision_model():
    """self_collision=None checks the robot itself whenever robot.collision is
    set (issue 29's rule), with or without a scene, in every solver;
    self_collision=False without a scene checks nothing (no distances), and a
    robot without a collision model is never checked."""
    robot = sik.robots.panda()
    scene, _ = random_boxes(51, n=3)
    goal = robot.fk(robot.middle() + 0.2)
    plain = robot.ik(goal)
    assert plain.converged and plain.distance is not None and plain.distance >= 0.0
    assert plain.distance == pytest.approx(robot.distance(plain.q).distance)
    assert not robot.in_collision(plain.q)
    assert plain.start_distance == pytest.approx(robot.distance(robot.middle()).distance)
    batch = robot.ik_batch(goal[None])
    assert batch.converged.all() and np.isfinite(batch.distance).all()
    traj = robot.ik_trajectory(goal[None])
    assert traj.converged.all()
    ur5 = sik.robots.ur5()
    pose_ur5 = ur5.fk([0.3, -1.1, 1.4, -0.6, 1.2, 0.4])
    every = sik.analytic.solve(ur5, pose_ur5, self_collision=False)
    checked = sik.analytic.solve(ur5, pose_ur5)
    assert all(s.distance is None for s in every)
    free = [s.q for s in every if not ur5.in_collision(s.q)]
    assert [s.q.tolist() for s in checked] == [q.tolist() for q in free]
    assert all(s.distance >= 0.0 for s in checked)
    assert robot.ik(goal, self_collision=False).distance is None
    with_scene = robot.ik(goal, scene=scene)
    assert with_scene.converged and not robot.in_collision(with_scene.q, scene)
    world_only = robot.ik(goal, scene=scene, self_collision=False)
    assert world_only.distance is not None
    assert robot.with_collision(None).ik(goal).distance is None


def test_distances_measured_on_read_equal_the_checkers_and_survive_pickling():
    import pickle

    robot = sik.robots.panda()
    scene, _ = random_boxes(41)
    _, goals = goals_of(robot, 42, 6)
    q0 = robot.middle()
    shifts = [pose(0.05 * i, 0.02 * i, 0.0) for i in range(len(goals))]
    world_goals = np.array([s @ g for s, g in zip(shifts, goals, strict=False)])
    batch = robot.ik_batch(world_goals, q0=q0, scene=scene, bases=np.array(shifts), margin=0.01)
    for i, goal in enumerate(goals):
        res = robot.ik(goal, q0=q0, scene=scene, margin=0.01)
        want = robot.distance(res.q, scene).distance - 0.01
        assert res.distance == pytest.approx(want, abs=1e-12)
        assert res.start_distance == pytest.approx(robot.distance(q0, scene).distance - 0.01)
        assert res.converged == (res.status == "converged")
        if res.converged:
            assert res.distance >= 0.0
        back = pickle.loads(pickle.dumps(res))
        assert (back.distance, back.start_distance) == (res.distance, res.start_distance)
        moved = robot.with_base(shifts[i])
        row = moved.distance(batch.q[i], scene).distance - 0.01
        assert batch.distance[i] == pytest.approx(row, abs=1e-12)
        assert batch[i].distance == batch.distance[i]
        start = moved.distance(q0, scene).distance - 0.01
        assert batch[i].start_distance == pytest.approx(start, abs=1e-12)
    again = pickle.loads(pickle.dumps(batch))
    np.testing.assert_array_equal(again.distance, batch.distance)


def test_analytic_distances_on_read_equal_the_checkers_and_survive_pickling():
    """analytic.solve decides each branch by the boolean check and measures
    its distance on first read: the value equals robot.distance less the
    margin, is >= 0 on every returned branch, and a pickled solution keeps it."""
    import pickle

    robot = sik.robots.ur5()
    scene, _ = random_boxes(61, n=12)
    _, goals = goals_of(robot, 62, 8)
    margin = 0.005
    for goal in goals:
        every = sik.analytic.solve(robot, goal, self_collision=False)
        free = sik.analytic.solve(robot, goal, scene=scene, margin=margin)
        expected = [s.q for s in every if robot.distance(s.q, scene).distance >= margin]
        assert [s.q.tolist() for s in free] == [q.tolist() for q in expected]
        for s in free:
            want = robot.distance(s.q, scene).distance - margin
            back = pickle.loads(pickle.dumps(s))  # before the first read: measured on pickling
            assert s.distance == pytest.approx(want, abs=1e-12) and s.distance >= 0.0
            assert back.distance == s.distance
