"""The viewer's server without a browser: lifecycle (close, drop, port in
use), live IK through viser's message dispatch (good and glitchy gizmo poses),
GUI callbacks, URDF meshes vs the kinematic fallback, and the HTML export."""

from __future__ import annotations

import gc
import re
import socket
import warnings
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

pytest.importorskip("viser")

from browser.client import http_ok, send_gizmo, wait_for
from smoothik.viewer.drawing import KinematicDrawing, UrdfDrawing
from smoothik.viewer.server import Viewer

PANDA_URDF = Path(__file__).parent / "data" / "urdf" / "panda" / "panda.urdf"


@pytest.fixture
def wam_viewer():
    with Viewer(sik.robots.wam(), port=0) as viewer:
        yield viewer


def test_serves_on_loopback_and_stops_on_close():
    viewer = Viewer(sik.robots.planar4r(), port=0)
    assert viewer.url == f"http://127.0.0.1:{viewer.port}"
    assert http_ok(viewer.url)
    viewer.close()
    viewer.close()  # idempotent
    assert wait_for(lambda: not http_ok(viewer.url, timeout=1.0), timeout=10)


def test_dropping_the_viewer_stops_the_server():
    viewer = Viewer(sik.robots.planar4r(), port=0)
    url = viewer.url
    assert http_ok(url)
    del viewer
    gc.collect()
    assert wait_for(lambda: not http_ok(url, timeout=1.0), timeout=10)


def test_a_port_in_use_gives_the_next_free_one_with_a_warning():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.warns(UserWarning, match=f"port {port} is in use"):
            viewer = Viewer(sik.robots.planar4r(), port=port)
        with viewer:
            assert viewer.port != port and http_ok(viewer.url)


def test_a_strict_port_in_use_is_refused():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(ValueError, match=f"port {port} is in use"):
            Viewer(sik.robots.planar4r(), port=port, strict_port=True)
    with Viewer(sik.robots.planar4r(), port=0, strict_port=True) as viewer:  # 0: any
        assert http_ok(viewer.url)


def test_gizmo_messages_solve_ik_and_glitchy_ones_are_rejected(wam_viewer):
    robot = wam_viewer.robot
    start = wam_viewer.q
    for wxyz, position in [((np.nan, 0, 0, 0), (0.3, 0, 0.6)), ((0, 0, 0, 0), (0.3, 0, 0.6))]:
        send_gizmo(wam_viewer, wxyz, position)
        assert wait_for(lambda: "rejected" in wam_viewer.panels.status.content)
        np.testing.assert_array_equal(wam_viewer.q, start)
        wam_viewer.panels.status.content = ""
    goal = robot.fk(robot.middle() + 0.2)
    from smoothik.viewer.session import wxyz_from_matrix

    send_gizmo(wam_viewer, wxyz_from_matrix(goal[:3, :3]), goal[:3, 3])
    assert wait_for(lambda: "**converged**" in wam_viewer.panels.status.content)
    assert robot.goal_distance(goal, wam_viewer.q)[0] <= 1e-5
    assert http_ok(wam_viewer.url)  # the server survived the glitches


def test_sliders_method_and_task_drive_the_session(wam_viewer):
    robot = wam_viewer.robot
    wam_viewer.panels.sliders[1].value = 0.7
    assert wam_viewer.q[1] == pytest.approx(0.7)
    np.testing.assert_allclose(wam_viewer.gizmo.position, robot.fk(wam_viewer.q)[:3, 3])
    wam_viewer.panels.method.value = "dls"
    wam_viewer.panels.task.value = "position"
    assert (wam_viewer.session.method, wam_viewer.session.task) == ("dls", "position")
    goal = robot.fk(robot.middle() + 0.1)
    status = wam_viewer.set_target(goal)
    assert status.accepted and status.method == "dls"
    assert robot.goal_distance(goal, wam_viewer.q)[0] <= 1e-5
    assert not wam_viewer.set_target(np.full((4, 4), np.nan)).accepted


def test_limit_meters_turn_red_at_a_limit(wam_viewer):
    lo = wam_viewer.robot.limits[0, 0]
    wam_viewer.set_q(np.r_[lo, wam_viewer.q[1:]])
    assert wam_viewer.panels.meters[0].color == (220, 40, 40)
    assert wam_viewer.panels.meters[1].color == (120, 120, 120)


def test_swivel_ghosts_follow_the_checkbox(wam_viewer):
    wam_viewer.panels.swivel_samples.value = 8
    wam_viewer.panels.swivel.value = True
    assert len(wam_viewer.ghosts) == 8
    assert "within limits" in wam_viewer.panels.swivel_note.content
    wam_viewer.panels.swivel.value = False
    assert wam_viewer.ghosts == []


def test_scenario_playback_through_the_gui():
    with Viewer(sik.robots.planar4r(), port=0) as viewer:
        playback = viewer.play_scenario("joint_limit_forcing", "smooth")
        assert playback is not None and len(playback) > 2
        assert viewer.panels.frame.max == len(playback) - 1
        viewer.panels.frame.value = 2
        np.testing.assert_allclose(viewer.q, playback.q[2])
        assert "frame 2" in viewer.panels.playback_note.content
        assert viewer.play_scenario("joint_limit_forcing", "nope") is None
        assert "scenario failed" in viewer.panels.status.content


def test_trajectory_playback_from_show():
    robot = sik.robots.wam()
    poses = np.array([robot.fk(robot.middle() + 0.03 * k) for k in range(6)])
    result = robot.ik_trajectory(poses, q0=robot.middle())
    with sik.viewer.show(robot, path=result, port=0) as viewer:
        assert len(viewer.playback) == 6
        viewer.show_frame(4)
        np.testing.assert_allclose(viewer.q, result.q[4])


def _box_urdf(tmp_path: Path) -> Path:
    import trimesh

    meshes = tmp_path / "share" / "box_description" / "meshes"
    meshes.mkdir(parents=True)
    trimesh.creation.box((0.1, 0.1, 0.3)).export(meshes / "box.stl")
    urdf = tmp_path / "box.urdf"
    urdf.write_text(
        """<robot name="box">
  <link name="base"/>
  <link name="arm"><visual><origin xyz="0 0 0.15"/>
    <geometry><mesh filename="package://box_description/meshes/box.stl"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""",
        encoding="utf-8",
    )
    return urdf


def test_urdf_meshes_are_drawn_when_found_else_the_kinematic_model(tmp_path):
    urdf = _box_urdf(tmp_path)
    robot = sik.Robot.from_urdf(urdf)
    with Viewer(robot, port=0, urdf=urdf, package_dirs=[tmp_path / "share"]) as viewer:
        assert isinstance(viewer.drawing, UrdfDrawing)
        viewer.set_q([0.5])
    with pytest.warns(UserWarning, match="box_description/meshes/box.stl"):
        viewer = Viewer(robot, port=0, urdf=urdf)
    with viewer:
        assert isinstance(viewer.drawing, KinematicDrawing)
    panda = sik.Robot.from_urdf(PANDA_URDF, tip_link="panda_hand_tcp")
    with pytest.warns(UserWarning, match="link0.dae"):
        viewer = Viewer(panda, port=0, urdf=PANDA_URDF)
    with viewer:
        assert isinstance(viewer.drawing, KinematicDrawing)


def test_export_is_one_self_contained_html_file(tmp_path):
    with Viewer(sik.robots.planar4r(), port=0) as viewer:
        out = viewer.export_html(tmp_path / "scene.html")
    text = out.read_text(encoding="utf-8")
    assert "__VISER_EMBED_DATA__" in text
    assert not re.search(r"<script[^>]*\ssrc=", text)
    assert not re.search(r"<link[^>]*href=[\"']https?:", text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert len(text) > 10_000


@pytest.mark.parametrize("name", sik.robots.names())
def test_every_builtin_robot_is_drawn_and_follows_the_gizmo(name):
    """DH robots (WAM, 4R, the laparoscopic arm's prismatic joint...) are drawn
    from the kinematic model: one scene frame per body, posed by fk_frames."""
    robot = sik.robots.load(name)
    with Viewer(robot, port=0) as viewer:
        assert isinstance(viewer.drawing, KinematicDrawing)
        assert len(viewer.drawing.frames) == robot.dof + 1
        q = robot.middle() + 0.1 * (robot.limits[:, 1] - robot.limits[:, 0]) / 4
        status = viewer.set_target(robot.fk(q))
        assert status.accepted, status
        frames = robot.fk_frames(viewer.q)
        for frame, T in zip(viewer.drawing.frames, frames, strict=False):
            np.testing.assert_allclose(frame.position, T[:3, 3], atol=1e-9)


def test_path_playback_marks_reconfigurations_in_the_scene():
    robot = sik.robots.planar3r()
    q0 = np.array([0.3, 0.4, 0.2])
    poses = np.array([robot.fk(q0 + np.array([0.05 * k, 0.0, 0.0])) for k in range(4)])
    result = robot.ik_path(poses, q0=q0)
    with Viewer(robot, port=0, path=result) as viewer:
        assert len(viewer.playback) == len(result.q)
        assert len(viewer._path_nodes) == 1 + len(viewer.playback.markers)
        viewer.play(np.array([q0, q0 + 0.1]))  # a new playback replaces the old path
        assert len(viewer._path_nodes) == 1 and len(viewer.playback) == 2


def test_ghosts_are_moved_not_rebuilt_while_their_colours_stay(wam_viewer):
    wam_viewer.panels.swivel_samples.value = 6
    wam_viewer.panels.swivel.value = True
    first = list(wam_viewer.ghosts)
    q = wam_viewer.q
    wam_viewer.set_q(q + 1e-4)
    if [g.feasible for g in sik.viewer.swivel_family(wam_viewer.robot, wam_viewer.q, 6)] == [
        g.feasible for g in sik.viewer.swivel_family(wam_viewer.robot, q, 6)
    ]:
        assert wam_viewer.ghosts == first
    family = sik.viewer.swivel_family(wam_viewer.robot, wam_viewer.q, 6)
    for drawing, ghost in zip(wam_viewer.ghosts, family, strict=False):
        T = wam_viewer.robot.fk_frames(ghost.q)[-1]
        np.testing.assert_allclose(drawing.frames[-1].position, T[:3, 3], atol=1e-9)


def test_a_burst_of_gizmo_updates_ends_at_the_last_pose(wam_viewer):
    """A drag's many updates may be coalesced, but the last pose is solved."""
    from smoothik.viewer.session import wxyz_from_matrix

    robot = wam_viewer.robot
    goals = [robot.fk(robot.middle() + 0.02 * k) for k in range(20)]
    for goal in goals:
        send_gizmo(wam_viewer, wxyz_from_matrix(goal[:3, :3]), goal[:3, 3])
    assert wait_for(lambda: robot.goal_distance(goals[-1], wam_viewer.q)[0] <= 1e-5)
    assert wait_for(lambda: not wam_viewer._solving)


def test_the_last_solve_plays_back_iteration_by_iteration(wam_viewer):
    robot = wam_viewer.robot
    assert wam_viewer.play_last_trace() is None
    assert "nothing solved yet" in wam_viewer.panels.status.content
    start = wam_viewer.q
    goal = robot.fk(robot.middle() + 0.3)
    wam_viewer.set_method("dls")
    assert wam_viewer.set_target(goal).converged
    playback = wam_viewer.play_last_trace()
    assert playback is not None and len(playback) > 2
    np.testing.assert_allclose(playback.q[0], start)
    assert robot.goal_distance(goal, playback.q[-1])[0] <= 1e-5
    assert "converged" in playback.markers[len(playback) - 1]
    wam_viewer.set_method("wam_analytic")
    assert wam_viewer.set_target(robot.fk(robot.middle())).accepted
    assert wam_viewer.play_last_trace() is None
    assert "no trace" in wam_viewer.panels.status.content
