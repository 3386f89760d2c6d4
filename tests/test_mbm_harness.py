"""The MBM benchmark's harness (benchmarks/mbm/): its readers of MoveIt scenes and
requests, the scene smoothik solves in, the fixed-finger check and the exact
check's pairs, on MBM-like files written here; and, where
benchmarks/mbm/setup.sh has filled the data cache, on a few real problems
(skipped otherwise: nothing is downloaded in CI)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [
    str(ROOT / "benchmarks" / "mbm"),
    str(ROOT / "benchmarks"),
    str(ROOT / "benchmarks" / "peers"),
]

pytest.importorskip("yaml")

from cases import judge, scene_differences, smoothik_scene  # noqa: E402
from problems import data_present, find_problems, parse_request, parse_scene, pose_matrix  # noqa: E402

import smoothik as sik  # noqa: E402

Q_YAW = [0, 0, 0.3826834323650898, 0.9238795325112867]  # 45 degrees about z, x y z w

# MotionBenchMaker's layout: lists for positions and orientations (x y z w), an
# object with its own pose composed with its primitive's, a cylinder's
# dimensions as (height, radius), and an ACM with link-link and link-object pairs.
SCENE = f"""robot_state:
  joint_state:
    name: [j1, j2, finger1]
    position: [0, 0, 0]
robot_model_name: toy
allowed_collision_matrix:
  entry_names: [link0, link1, Can1]
  entry_values:
    - [false, true, false]
    - [true, false, true]
    - [false, true, false]
world:
  collision_objects:
    - id: Can1
      primitive_poses:
        - position: [0.5, 0.25, 0.125]
          orientation: {Q_YAW}
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
    - id: shelf
      pose:
        position: [1.0, 0.0, 0.5]
        orientation: {Q_YAW}
      primitive_poses:
        - position: [0.2, 0.0, 0.0]
          orientation: [0, 0, 0, 1]
      primitives:
        - type: box
          dimensions: [0.4, 0.2, 0.02]
"""

REQUEST = """group_name: arm
goal_constraints:
  - joint_constraints:
      - joint_name: j1
        position: 0.25
      - position: 1.7628
        joint_name: j2
start_state:
  joint_state:
    name: [j1, j2, finger1, finger2]
    position: [0, -0.785, 0.065, 0.065]
"""


@pytest.fixture
def files(tmp_path):
    scene, request = tmp_path / "scene0001.yaml", tmp_path / "request0001.yaml"
    scene.write_text(SCENE)
    request.write_text(REQUEST)
    return scene, request


def yaw(angle: float) -> np.ndarray:
    t = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    t[:2, :2] = [[c, -s], [s, c]]
    return t


def test_poses_in_lists_and_maps_agree():
    a = pose_matrix({"position": [1, 2, 3], "orientation": [0, 0, 2 * Q_YAW[2], 2 * Q_YAW[3]]})
    b = pose_matrix(
        {
            "position": {"x": 1, "y": 2, "z": 3},
            "orientation": dict(zip("xyzw", Q_YAW, strict=False)),
        }
    )
    want = yaw(np.pi / 4)
    want[:3, 3] = [1, 2, 3]
    assert np.allclose(a, want) and np.allclose(b, want)  # the quaternion is normalised
    with pytest.raises(ValueError):
        pose_matrix({"orientation": [0, 0, 0, 0]})


def test_scene_objects_compose_poses_and_read_cylinders(files):
    scene = parse_scene(files[0])
    can, shelf = scene.objects["Can1"][0], scene.objects["shelf"][0]
    assert can.kind == "cylinder" and can.size == (0.03, 0.14)  # (radius, length) from (h, r)
    assert np.allclose(can.pose[:3, 3], [0.5, 0.25, 0.125])
    assert np.allclose(can.pose[:3, :3], yaw(np.pi / 4)[:3, :3])
    # the shelf: its object pose (yaw 45 degrees at (1, 0, 0.5)) times (0.2, 0, 0)
    r = 0.2 / np.sqrt(2)
    assert shelf.kind == "box" and shelf.size == (0.4, 0.2, 0.02)
    assert np.allclose(shelf.pose[:3, 3], [1.0 + r, r, 0.5])
    assert scene.allowed == {frozenset(("link0", "link1")), frozenset(("link1", "Can1"))}


def test_acm_refuses_ragged_rows_and_allow_all_defaults(tmp_path):
    ragged = SCENE.replace("- [false, true, false]\n    - [true", "- [false, true]\n    - [true", 1)
    (tmp_path / "a.yaml").write_text(ragged)
    with pytest.raises(ValueError, match="row 0"):
        parse_scene(tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text(
        SCENE.replace(
            "allowed_collision_matrix:\n",
            "allowed_collision_matrix:\n  default_entry_values: [true]\n",
        )
    )
    with pytest.raises(ValueError, match="default_entry_values"):
        parse_scene(tmp_path / "b.yaml")


def test_requests_keep_the_fingers_and_the_goal_on_its_limit(files):
    request = parse_request(files[1])
    assert request.start == {"j1": 0.0, "j2": -0.785, "finger1": 0.065, "finger2": 0.065}
    assert request.goal == {"j1": 0.25, "j2": 1.7628}


def test_smoothiks_scene_matches_the_parsed_one(files):
    parsed = parse_scene(files[0])
    scene = smoothik_scene(parsed)
    assert scene_differences(scene, parsed) == []
    assert sorted(scene.names) == ["Can1", "shelf"]
    # a moved object is reported
    scene.move("shelf", np.eye(4))
    assert any(d.startswith("shelf: pose") for d in scene_differences(scene, parsed))


def test_scene_from_yaml_reads_motionbenchmakers_lists(files):
    parsed = parse_scene(files[0])
    assert scene_differences(sik.Scene.from_yaml(files[0]), parsed) == []


FINGER_URDF = """<robot name="toy">
  <link name="link0"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <link name="link1"><collision><origin xyz="0 0 0.2"/>
    <geometry><box size="0.1 0.1 0.6"/></geometry></collision></link>
  <link name="finger"><collision>
    <geometry><box size="0.02 0.02 0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="finger1" type="fixed"><parent link="link1"/><child link="finger"/>
    <origin xyz="0 0.065 0.8"/><axis xyz="0 1 0"/></joint>
</robot>
"""


def test_fixed_fingers_are_checked_against_the_request(tmp_path):
    from collision_oracle import read_urdf_collision
    from robots import fixed_joint_mismatches

    (tmp_path / "toy.urdf").write_text(FINGER_URDF)
    doc = read_urdf_collision(tmp_path / "toy.urdf")
    assert fixed_joint_mismatches(doc, {"finger1": 0.065}) == []
    assert fixed_joint_mismatches(doc, {"finger1": 0.04}) == [
        "finger1: fixed at 0.065, request 0.04"
    ]
    assert fixed_joint_mismatches(doc, {"nope": 0.0}) == ["nope: not in the URDF"]


def test_exact_check_honours_the_scenes_allowed_pairs(tmp_path, files):
    pytest.importorskip("coal")
    from collision_oracle import read_urdf_collision
    from exact import ExactChecker
    from problems import Primitive, SceneData

    (tmp_path / "toy.urdf").write_text(FINGER_URDF)
    doc = read_urdf_collision(tmp_path / "toy.urdf")
    checker = ExactChecker(doc, srdf={frozenset(("link0", "link1"))})
    post = np.eye(4)
    # link1's box spans |x|, |y| <= 0.05, z 0..0.6; the finger's y 0.055..0.075, z 0.875..0.925
    post[:3, 3] = [0.0, 0.2, 0.625]  # y 0.14..0.26, z 0.25..1.0: apart from all three
    scene = SceneData(None, {"post": [Primitive("box", (0.1, 0.12, 0.75), post)]}, set())
    checker.set_scene(scene)
    assert checker.collisions({"j1": 0.0}) == []
    post[:3, 3] = [0.0, 0.1, 0.625]  # y 0.04..0.16: meets link1 and the finger, not link0
    scene = SceneData(None, {"post": [Primitive("box", (0.1, 0.12, 0.75), post)]}, set())
    checker.set_scene(scene)
    assert checker.collisions({"j1": 0.0}) == [("finger", "post"), ("link1", "post")]
    assert not checker.free({"j1": 0.0})
    scene.allowed = {frozenset(("link1", "post")), frozenset(("finger", "post"))}
    checker.set_scene(scene)
    assert checker.free({"j1": 0.0})
    # link0 and link1 overlap (z 0..0.1) but the SRDF disables them
    checker.set_scene(None)
    assert checker.free({"j1": 1.0})
    checker.srdf = set()
    checker.set_scene(None)
    assert checker.collisions({"j1": 1.0}) == [("link0", "link1")]


needs_data = pytest.mark.skipif(
    not data_present(), reason="no MBM data (bash benchmarks/mbm/setup.sh)"
)


@needs_data
@pytest.mark.parametrize("robot", ["panda", "ur5"])
def test_real_problems_parse_and_their_goals_are_free(robot):
    pytest.importorskip("coal")
    from cases import make_case
    from exact import ExactChecker
    from problems import cache_dir
    from robots import robot_data, smoothik_robot

    data = robot_data(robot, cache_dir())
    sik_robot, _ = smoothik_robot(data, samples=2_000)
    checker = ExactChecker(data.mesh_doc, data.srdf)
    problems = find_problems(robot, per_scenario=1)
    assert [p.scenario for p in problems] == [
        "box", "cage", "table_pick", "table_under_pick",
        "bookshelf_small", "bookshelf_tall", "bookshelf_thin",
    ]  # fmt: skip
    for problem in problems:
        case = make_case(problem, data, compare_reader=False)
        assert not case.notes  # the fixed fingers sit where the request says
        assert case.scene_data.objects and case.scene_data.allowed
        if robot == "panda":
            assert case.extra == {"panda_finger_joint1": 0.065, "panda_finger_joint2": 0.065}
        assert scene_differences(case.scene, case.scene_data) == []
        checker.set_scene(case.scene_data)
        verdict = judge(case, case.goal_q, data, sik_robot, checker)
        assert verdict.reached and verdict.within_limits and verdict.exact_free, problem.name


# A one-joint arm of spheres (the spherized and the mesh URDF alike): link1's
# sphere circles the z axis at 0.3 m, the tool's at 0.5 m, 0.1 m up.
SPHERE_ARM = """<robot name="toy">
  <link name="link0"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link1"><collision><origin xyz="0.3 0 0"/>
    <geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tool"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-4" upper="4" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="link1"/><child link="tool"/>
    <origin xyz="0.5 0 0"/></joint>
</robot>
"""
SRDF = """<robot name="toy"><disable_collisions link1="link0" link2="tool" reason="Never"/></robot>
"""


@pytest.fixture
def toy(tmp_path):
    """The sphere arm's RobotData, smoothik robot and exact checker, and a
    case whose scene holds a cube around link1's sphere at q = 0; the goal is
    the tool's pose at q = pi/2 (free), from the start q = 0 (in collision)."""
    pytest.importorskip("coal")
    from cases import Case
    from exact import ExactChecker
    from problems import Primitive, Problem, Request, SceneData
    from robots import RobotData, RobotSpec, smoothik_robot

    (tmp_path / "toy.urdf").write_text(SPHERE_ARM)
    (tmp_path / "toy.srdf").write_text(SRDF)
    spec = RobotSpec("toy", "toy.urdf", "toy.urdf", "toy.srdf", "link0", "tool", ("j1",), False)
    data = RobotData(spec, tmp_path)
    robot, added = smoothik_robot(data)
    assert added == []
    checker = ExactChecker(data.mesh_doc, data.srdf)
    cube = np.eye(4)
    cube[:3, 3] = [0.3, 0.0, 0.1]
    scene_data = SceneData(None, {"cube": [Primitive("box", (0.1, 0.1, 0.1), cube)]}, set())
    checker.set_scene(scene_data)
    goal_q = np.array([np.pi / 2])
    problem = Problem("toy", "box", 1, tmp_path, tmp_path)
    request = Request(tmp_path, {"j1": 0.0}, {"j1": np.pi / 2})
    case = Case(
        problem,
        scene_data,
        request,
        smoothik_scene(scene_data),
        np.zeros(1),
        goal_q,
        data.goal_pose(goal_q),
        {},
    )
    return data, robot, checker, case


def test_srdf_pairs_reach_smoothiks_acm(toy):
    data, robot, _, _ = toy
    assert data.srdf == {frozenset(("link0", "tool"))}
    assert frozenset(("link0", "tool")) in {frozenset(p[:2]) for p in robot.collision.acm}


def test_success_needs_pose_limits_proxies_and_meshes(toy):
    data, robot, checker, case = toy
    good = judge(case, case.goal_q, data, robot, checker)
    assert good.success and good.position_error < 1e-12 and not good.proxy_false_negative
    # the same pose one turn away: reached, outside the limits [-4, 4]
    turned = judge(case, case.goal_q - 2 * np.pi, data, robot, checker)
    assert turned.reached and not turned.within_limits and not turned.success
    # 1e-4 rad off: 5e-5 m off at the tool (0.5 m out), more than 1e-5 m
    off = judge(case, case.goal_q + 1e-4, data, robot, checker)
    assert not off.reached and off.within_limits and off.exact_free and not off.success
    # the start: link1's sphere inside the cube, by both checks
    start = judge(case, case.start, data, robot, checker)
    assert not start.proxy_free and not start.exact_free and start.exact_hits == [("link1", "cube")]
    none = judge(case, None, data, robot, checker)
    assert not none.answered and not none.success and not none.proxy_false_negative


def test_the_scenes_allowed_pairs_reach_both_checks(toy):
    data, robot, checker, case = toy
    case.scene_data.allowed = {frozenset(("link1", "cube"))}
    case.scene = smoothik_scene(case.scene_data)
    checker.set_scene(case.scene_data)
    assert case.scene.allowed == [("cube", "link1")]
    verdict = judge(case, case.start, data, robot, checker)
    assert verdict.proxy_free and verdict.exact_free


class _Result:
    def __init__(self, q, converged=True, status="converged"):
        self.q, self.converged, self.status, self.distance = q, converged, status, 0.01


class _PlainRobot:
    """A robot whose ik and ik_batch take no scene (a build without issue 29's
    collision IK); it records the calls it gets."""

    limits = np.array([[-1.0, 1.0]])

    def __init__(self):
        self.calls: list[dict] = []

    def middle(self):
        return np.zeros(1)

    def fk(self, q):
        return np.eye(4)

    def ik(self, goal, q0=None, max_iter=1000):
        self.calls.append({"q0": q0})
        return _Result(np.array([0.5]))

    def ik_batch(self, goals, q0=None, max_iter=1000, threads=None):
        return [_Result(np.array([0.5]))]

    def in_collision(self, q, scene=None):
        return float(q[0]) > 0.4  # every answer this robot gives collides


class _SceneRobot(_PlainRobot):
    """The signatures of branch collision-ik: ik(goal, scene=, self_collision=,
    margin=) and ik_batch(goals, scene=, bases=)."""

    def ik(self, goal, q0=None, max_iter=1000, scene=None, self_collision=None, margin=0.0):
        self.calls.append({"q0": q0, "scene": scene, "self_collision": self_collision})
        return _Result(np.array([0.5]), converged=scene is not None, status="collision")

    def ik_batch(self, goals, q0=None, max_iter=1000, threads=None, scene=None, bases=None):
        return [_Result(np.array([0.5]))]


def _fake_case():
    from cases import Case
    from problems import Problem, Request, SceneData

    problem = Problem("toy", "box", 1, Path("s"), Path("r"))
    return Case(
        problem,
        SceneData(None, {}, set()),
        Request(Path("r"), {}, {}),
        sik.Scene(),
        np.zeros(1),
        np.zeros(1),
        np.eye(4),
        {},
    )


def test_the_collision_ik_signatures_are_found_by_trying():
    from solvers import Smoothik, collision_support

    assert collision_support(_PlainRobot()) == (False, False, False)
    assert collision_support(_SceneRobot()) == (True, True, True)
    # this build's robot: the probe runs without raising, whatever it finds
    assert all(isinstance(x, bool) for x in collision_support(sik.Robot.builtin("panda")))
    case = _fake_case()
    scene_robot = _SceneRobot()
    solver = Smoothik(scene_robot, data=None)
    assert solver.name == "smoothik, VAMP spheres" and solver.collision_ik
    solver.prepare(case)
    answer = solver.solve(case)
    assert scene_robot.calls[-1]["scene"] is case.scene and answer.q is not None
    assert answer.distance is None  # measured on read, after the timing
    solver.read_distance(answer)
    assert answer.distance == 0.01 and answer.calls == 1


def test_rejection_reseeds_until_the_budget_when_every_answer_collides():
    from solvers import Smoothik

    robot = _PlainRobot()
    solver = Smoothik(robot, data=None, budget_s=0.005, proxies="meshes")
    assert solver.name == "smoothik (rejection), covers + exact meshes" and not solver.collision_ik
    case = _fake_case()
    solver.prepare(case)
    answer = solver.solve(case)
    assert answer.q is None and answer.reason == "budget"
    assert answer.rejected == answer.calls >= 2  # each call's answer rejected by in_collision
    assert np.array_equal(robot.calls[0]["q0"], case.start)  # the first from the start
    assert all(-1.0 <= c["q0"][0] <= 1.0 for c in robot.calls[1:])  # reseeds within limits
