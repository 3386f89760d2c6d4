"""The viewer's scene model without a browser or a server: link geometry from
the kinematic model (DH and URDF robots) and from URDF visuals, mesh path
resolution, live-IK validation and playback state."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import smoothik as sik
from conftest import random_config
from smoothik.viewer.geometry import (
    capsule_mesh,
    cylinder_mesh,
    joint_axes,
    kinematic_geometry,
    world_points,
)
from smoothik.viewer.meshes import has_visuals, mesh_refs, missing_meshes, resolve_mesh_path
from smoothik.viewer.playback import SCENARIOS, Playback, scenario_playback, swivel_family
from smoothik.viewer.session import (
    Session,
    limit_colour,
    method_ids,
    pose_from_gizmo,
    wxyz_from_matrix,
)

DATA = Path(__file__).parent / "data" / "urdf"
PANDA_URDF = DATA / "panda" / "panda.urdf"


def _apply(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    return T[:3, :3] @ p + T[:3, 3]


# -- geometry from the kinematic model --------------------------------------


def test_joint_axes_lie_on_the_jacobian_axes(robot, rng):
    """Each revolute joint's centre and axis reproduce its Jacobian column:
    v_i = w_i x (p_tool - c_i); a prismatic axis is the linear column."""
    for _ in range(5):
        q = random_config(robot, rng)
        jac, tool = robot.jacobian(q), robot.fk(q)[:3, 3]
        for i, joint in enumerate(joint_axes(robot, q)):
            assert np.isclose(np.linalg.norm(joint.axis), 1.0)
            if joint.kind == "R":
                np.testing.assert_allclose(joint.axis, jac[3:, i], atol=1e-9)
                v = np.cross(joint.axis, tool - joint.point)
                np.testing.assert_allclose(v, jac[:3, i], atol=1e-9)
            else:
                np.testing.assert_allclose(joint.axis, jac[:3, i], atol=1e-9)


def test_kinematic_geometry_moves_rigidly_with_fk(robot, rng):
    """Geometry built at one q, posed by fk_frames at another, puts every joint
    cylinder on that q's joint axis and the tool point at FK's tool."""
    geometry = kinematic_geometry(robot, random_config(robot, rng))
    for _ in range(5):
        q = random_config(robot, rng)
        frames = robot.fk_frames(q)
        np.testing.assert_allclose(
            _apply(frames[-1], geometry.tool_local), robot.fk(q)[:3, 3], atol=1e-9
        )
        for cylinder, joint in zip(geometry.cylinders, joint_axes(robot, q), strict=False):
            centre = _apply(frames[cylinder.body], cylinder.centre)
            axis = frames[cylinder.body][:3, :3] @ cylinder.axis
            if joint.kind == "R":
                assert np.linalg.norm(np.cross(axis, joint.axis)) < 1e-9
                assert np.linalg.norm(np.cross(joint.axis, centre - joint.point)) < 1e-9


def test_link_capsules_form_one_chain_from_base_to_tool(robot, rng):
    """The capsules, in world coordinates, join end to start from the base
    origin to the tool point, and their lengths sum to the geometry's scale."""
    q = random_config(robot, rng)
    geometry = kinematic_geometry(robot, q)
    points = world_points(geometry, robot.fk_frames(q))
    np.testing.assert_allclose(points[0, 0], robot.base[:3, 3], atol=1e-9)
    np.testing.assert_allclose(points[-1, 1], robot.fk(q)[:3, 3], atol=1e-9)
    np.testing.assert_allclose(points[1:, 0], points[:-1, 1], atol=1e-9)
    lengths = np.linalg.norm(points[:, 1] - points[:, 0], axis=1)
    assert np.isclose(max(lengths.sum(), 0.1), geometry.scale)


def _segment_distance(points, a, b):
    t = np.clip((points - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * (b - a)), axis=1), t


def test_meshes_cover_their_capsules_and_cylinders(robot):
    """Each capsule mesh lies within its radius of its segment and reaches
    both ends; each cylinder mesh is centred on its joint, along its axis."""
    pytest.importorskip("trimesh")
    geometry = kinematic_geometry(robot)
    for capsule in geometry.capsules:
        vertices, faces = capsule_mesh(capsule)
        assert faces.max() < len(vertices)
        distance, t = _segment_distance(vertices, capsule.start, capsule.end)
        assert distance.max() <= capsule.radius * (1 + 1e-9)
        assert t.min() == 0.0 and t.max() == 1.0
        assert np.isclose(distance.max(), capsule.radius, rtol=1e-6)
    for cylinder in geometry.cylinders:
        vertices, _ = cylinder_mesh(cylinder)
        np.testing.assert_allclose(vertices.mean(axis=0), cylinder.centre, atol=1e-9)
        along = (vertices - cylinder.centre) @ cylinder.axis
        assert np.isclose(np.abs(along).max(), cylinder.length / 2)


def test_planar4r_links_have_the_thesis_lengths():
    """The 4R of section 5.3 is drawn as four links of 0.4, 0.3, 0.2, 0.1 m."""
    robot = sik.robots.planar4r()
    geometry = kinematic_geometry(robot, [0.3, -0.2, 0.5, 0.1])
    lengths = [np.linalg.norm(c.end - c.start) for c in geometry.capsules]
    np.testing.assert_allclose(lengths, [0.4, 0.3, 0.2, 0.1], atol=1e-12)
    assert [c.body for c in geometry.capsules] == [1, 2, 3, 4]


# -- URDF visuals and mesh paths --------------------------------------------


def _write_mesh_urdf(root: Path, filename: str) -> Path:
    """A two-link URDF whose link1 visual is the mesh ``filename``."""
    urdf = root / "robot" / "urdf" / "arm.urdf"
    urdf.parent.mkdir(parents=True, exist_ok=True)
    urdf.write_text(
        f"""<robot name="arm">
  <link name="base"/>
  <link name="link1"><visual><geometry><mesh filename="{filename}"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
</robot>""",
        encoding="utf-8",
    )
    return urdf


def test_package_paths_resolve_in_a_package_dir(tmp_path):
    mesh = tmp_path / "share" / "arm_description" / "meshes" / "link1.stl"
    mesh.parent.mkdir(parents=True)
    mesh.write_bytes(b"solid x\nendsolid x\n")
    urdf = _write_mesh_urdf(tmp_path, "package://arm_description/meshes/link1.stl")
    assert resolve_mesh_path("package://arm_description/meshes/link1.stl", urdf.parent) is None
    found = resolve_mesh_path(
        "package://arm_description/meshes/link1.stl", urdf.parent, [tmp_path / "share"]
    )
    assert found == mesh.resolve()
    refs = mesh_refs(urdf, [tmp_path / "share"])
    assert [(r.link, r.path) for r in refs] == [("link1", mesh.resolve())]
    assert missing_meshes(refs) == []


def test_package_paths_resolve_relative_to_the_file(tmp_path):
    """package://PKG/REST is found by walking up from the URDF to a folder
    named PKG; plain relative paths are relative to the URDF's folder."""
    urdf = _write_mesh_urdf(tmp_path, "package://robot/meshes/a.stl")
    (tmp_path / "robot" / "meshes").mkdir()
    (tmp_path / "robot" / "meshes" / "a.stl").write_text("solid\nendsolid\n")
    assert resolve_mesh_path("package://robot/meshes/a.stl", urdf.parent) == (
        tmp_path / "robot" / "meshes" / "a.stl"
    )
    (urdf.parent / "b.stl").write_text("solid\nendsolid\n")
    assert resolve_mesh_path("b.stl", urdf.parent) == urdf.parent / "b.stl"
    absolute = (urdf.parent / "b.stl").resolve()
    assert resolve_mesh_path(f"file://{absolute}", tmp_path) == absolute
    assert resolve_mesh_path("package://robot/meshes/none.stl", urdf.parent) is None


def test_missing_meshes_of_the_panda_urdf_are_named():
    """The committed panda.urdf names meshes that are not in the repository."""
    refs = mesh_refs(PANDA_URDF)
    missing = missing_meshes(refs)
    assert has_visuals(PANDA_URDF)
    assert len(missing) == len({r.filename for r in refs}) > 0
    assert any(name.endswith("link0.dae") for name in missing)


def test_urdf_visual_links_follow_smoothik_fk(rng):
    """yourdfpy's link poses of the URDF, placed by the viewer's root pose,
    equal smoothik's joint frames at random configurations."""
    pytest.importorskip("yourdfpy")
    from smoothik.viewer.urdf_scene import UrdfModel

    robot = sik.Robot.from_urdf(PANDA_URDF, tip_link="panda_hand_tcp")
    model = UrdfModel(robot, PANDA_URDF)
    assert model.missing
    for _ in range(5):
        q = random_config(robot, rng)
        poses = model.link_poses(q)
        frames = robot.fk_frames(q)
        for k, link in enumerate(model.chain_links()):
            np.testing.assert_allclose(poses[link], frames[k + 1], atol=1e-9)
        np.testing.assert_allclose(poses["panda_hand_tcp"], robot.fk(q), atol=1e-9)


# -- live IK ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("wxyz", "position"),
    [
        ((np.nan, 0, 0, 0), (0, 0, 0)),
        ((1, 0, 0, 0), (0, np.inf, 0)),
        ((0, 0, 0, 0), (0, 0, 0)),
        ((1, 0, 0), (0, 0, 0)),
        ((1, 0, 0, 0), (0, 0)),
        ((1, 0, 0, 0), (0, 0, 5e3)),
        (("a", 0, 0, 0), (0, 0, 0)),
        (None, (0, 0, 0)),
    ],
)
def test_glitchy_gizmo_poses_are_rejected_and_keep_q(wxyz, position):
    with pytest.raises(ValueError):
        pose_from_gizmo(wxyz, position)
    session = Session(sik.robots.panda())
    before = session.q
    status = session.solve_gizmo(wxyz, position)
    assert not status.accepted and status.message
    assert "rejected" in status.markdown()
    np.testing.assert_array_equal(session.q, before)


def test_gizmo_quaternions_round_trip(rng):
    for _ in range(50):
        quat = rng.normal(size=4)
        T = pose_from_gizmo(quat * 3.0, rng.normal(size=3))
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
        assert np.isclose(np.linalg.det(T[:3, :3]), 1.0)
        back = pose_from_gizmo(wxyz_from_matrix(T[:3, :3]), T[:3, 3])
        np.testing.assert_allclose(back, T, atol=1e-12)


def test_every_method_solves_or_is_reported_not_applicable():
    """Every registry id (auto and the analytic ones included): converged
    answers are confirmed by FK; an id that does not apply to the robot is a
    rejected status with the library's reason, and q stays."""
    robot = sik.robots.panda()
    goal = robot.fk(robot.middle() + 0.15)
    ids = method_ids()
    assert "auto" in ids and "analytic" in ids and "wam_analytic" in ids
    for method in ids:
        session = Session(robot, method=method)
        before = session.q
        status = session.solve(goal)
        if status.accepted and status.converged:
            T = robot.fk(session.q)
            assert np.linalg.norm(T[:3, 3] - goal[:3, 3]) <= 1e-5 + 1e-12
        elif not status.accepted:
            assert status.message
            np.testing.assert_array_equal(session.q, before)
    wam = Session(robot, method="wam_analytic").solve(goal)
    assert not wam.accepted and "AnalyticNotApplicable" in wam.message


def test_auto_follows_a_dragged_gizmo_on_the_wam():
    robot = sik.robots.wam()
    session = Session(robot)
    for k in range(5):
        goal = robot.fk(robot.middle() + 0.05 * k)
        status = session.solve_gizmo(wxyz_from_matrix(goal[:3, :3]), goal[:3, 3])
        assert status.accepted and status.converged, status
        assert sik.Robot.goal_distance(robot, goal, session.q)[0] <= 1e-5
        assert "converged" in status.markdown()


def test_limit_colours():
    grey, amber, red = limit_colour(0.0, -1, 1), limit_colour(0.85, -1, 1), limit_colour(1, -1, 1)
    assert len({grey, amber, red}) == 3
    assert limit_colour(-0.95, -1, 1) == amber and limit_colour(1.5, -1, 1) == red


# -- playback -----------------------------------------------------------------


def test_playback_index_is_clamped_and_notes_markers():
    q = np.arange(12.0).reshape(4, 3)
    playback = Playback(q, "test", {2: "switch"})
    assert len(playback) == 4
    np.testing.assert_array_equal(playback.set_index(10), q[3])
    np.testing.assert_array_equal(playback.step(-1), q[2])
    assert playback.index == 2 and "switch" in playback.note()
    assert playback.set_index(-3) is not None and playback.index == 0
    with pytest.raises(ValueError):
        Playback(np.empty((0, 3)))
    with pytest.raises(ValueError):
        Playback([[0.0, np.nan]])


def test_trajectory_playback_marks_the_switches():
    robot = sik.robots.wam()
    poses = np.array([robot.fk(robot.middle() + 0.02 * k) for k in range(8)])
    result = robot.ik_trajectory(poses, q0=robot.middle())
    playback = Playback.from_any(result)
    np.testing.assert_array_equal(playback.q, result.q)
    assert sorted(playback.markers) == sorted(result.switches)


def test_path_playback_marks_reconfigurations():
    robot = sik.robots.planar3r()
    q0 = np.array([0.3, 0.4, 0.2])
    poses = np.array([robot.fk(q0 + np.array([0.05 * k, 0.0, 0.0])) for k in range(4)])
    result = robot.ik_path(poses, q0=q0)
    playback = Playback.from_path(result)
    np.testing.assert_array_equal(playback.q, result.q)
    expected = {r["row"] for r in result.reconfigurations} | {
        result.rows[k] for k in result.unreachable
    }
    assert set(playback.markers) == expected


def test_ik_result_without_trace_cannot_be_played():
    robot = sik.robots.planar4r()
    result = robot.ik([0.5, 0.2], task="planar_position")
    with pytest.raises(ValueError, match="trace=True"):
        Playback.from_any(result)
    traced = robot.ik([0.5, 0.2], task="planar_position", method="dls", trace=True)
    assert len(Playback.from_any(traced)) == len(traced.trace)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_scenario_playback_runs_from_q0_to_the_answer(name):
    """Each section 5.3 scenario plays the smooth method's iterations: frame 0
    is the scenario's q0, and the last frame's FK error is the one reported."""
    robot = sik.robots.planar4r()
    playback = scenario_playback(robot, name, "smooth")
    scenario = SCENARIOS[name]
    np.testing.assert_allclose(playback.q[0], scenario.q0)
    last = playback.q[-1]
    error = np.linalg.norm(robot.fk(last)[:2, 3] - np.array(scenario.goal))
    assert f"{error:.3g}" in playback.markers[len(playback) - 1]
    if name == "vertical_singular_goal":  # Figure 14: pinv converges (tests/data)
        pinv = scenario_playback(robot, name, "pinv").q[-1]
        assert np.linalg.norm(robot.fk(pinv)[:2, 3] - np.array(scenario.goal)) <= 0.01


def test_swivel_family_keeps_the_tool_pose():
    """Every ghost arm has the current tool pose (the WAM's self-motion) and is
    feasible exactly when within the limits."""
    robot = sik.robots.wam()
    q = robot.middle() + 0.2
    family = swivel_family(robot, q, samples=12)
    assert len(family) == 12
    assert all(np.diff([g.phi for g in family]) > 0)
    for ghost in family:
        np.testing.assert_allclose(robot.fk(ghost.q), robot.fk(q), atol=1e-9)
        assert ghost.feasible == robot.within_limits(ghost.q)
    assert any(g.feasible for g in family)
    with pytest.raises(sik.AnalyticNotApplicableError):
        swivel_family(sik.robots.panda(), sik.robots.panda().middle())


def test_figure_45_playback_shows_the_thesis_outcomes():
    """Section 6.1, Figure 45: smooth stalls at a limit far from the goal; the
    continuous clamping with smooth filtering (alpha = 1) converges (the
    expectations of tests/data/thesis_scenarios.json)."""
    robot = sik.robots.planar4r()
    goal = np.array(SCENARIOS["figure_45"].goal)
    stuck = scenario_playback(robot, "figure_45", "smooth").q[-1]
    assert np.linalg.norm(robot.fk(stuck)[:2, 3] - goal) >= 0.5
    assert robot.within_limits(stuck)
    done = scenario_playback(robot, "figure_45", "cont_tp_clamping_sf", {"alpha": 1.0})
    assert np.linalg.norm(robot.fk(done.q[-1])[:2, 3] - goal) <= 0.01
