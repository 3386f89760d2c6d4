"""The viewer: a viser server showing one robot, with live IK from a gizmo.

:class:`Viewer` owns a ``viser.ViserServer`` (localhost by default), draws the
robot (:mod:`smoothik.viewer.drawing`), places a transform gizmo at the tool
(the tool frame in the world frame, metres) and solves IK on every move of it
(:class:`~smoothik.viewer.session.Session`). The GUI (:mod:`.panels`) has the
method and task dropdowns, joint sliders, the status panel, playback and, on
the WAM, the swivel family as ghost arms.

The server stops on :meth:`Viewer.close`, at the end of a ``with`` block, when
the object is garbage collected, and on Ctrl-C in :meth:`Viewer.wait`.
"""

from __future__ import annotations

import socket
import threading
import time
import warnings
import weakref
from pathlib import Path

import numpy as np

from smoothik.viewer.drawing import KinematicDrawing, UrdfDrawing, set_pose
from smoothik.viewer.panels import Panels
from smoothik.viewer.playback import Playback, scenario_playback, swivel_family
from smoothik.viewer.session import Session, SolveStatus, wxyz_from_matrix

#: Default port; when taken, the next free one is used (and a warning says so).
DEFAULT_PORT = 8080
#: Ghost-arm colours (RGB): within limits, outside.
FEASIBLE = (60, 180, 90)
INFEASIBLE = (210, 60, 60)


def check_host(host: str) -> None:
    """Raise ValueError when this machine cannot listen on ``host`` (viser
    would retry port after port on it)."""
    try:
        infos = socket.getaddrinfo(host, 0, type=socket.SOCK_STREAM)
        with socket.socket(infos[0][0], socket.SOCK_STREAM) as probe:
            probe.bind(infos[0][4])
    except OSError as err:
        raise ValueError(f"cannot listen on host {host!r}: {err}") from None


def check_port_free(host: str, port: int) -> None:
    """Raise ValueError when ``port`` on ``host`` is taken (a listening server:
    the probe sets ``SO_REUSEADDR`` as servers do, so a closed port's
    ``TIME_WAIT`` does not count)."""
    infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    with socket.socket(infos[0][0], socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(infos[0][4])
        except OSError:
            raise ValueError(
                f"port {port} is in use; choose another --port, or leave it out to take "
                "the next free one"
            ) from None


class Viewer:
    """An interactive viewer of ``robot`` at ``q`` (dof,; default the middle
    of the ranges). ``path``: something to play back (a Trace, IkResult with
    a trace, TrajectoryResult, PathResult or (K, dof) array). ``urdf`` (path or
    XML of the file the robot came from) draws its visual meshes, with
    ``package_dirs`` for ``package://``. ``port`` None: :data:`DEFAULT_PORT` or
    the next free; 0: any free port; a number in use moves to the next free one
    with a warning, or with ``strict_port`` raises ``ValueError`` (the command's
    explicit ``--port``). ``host`` is loopback unless given.
    ``software_gl``: lighting that software WebGL renders fast (no environment
    map, no shadows), for headless browsers."""

    def __init__(
        self,
        robot,
        q=None,
        path=None,
        *,
        port: int | None = None,
        host: str = "127.0.0.1",
        urdf=None,
        package_dirs=(),
        method: str = "auto",
        verbose: bool = False,
        software_gl: bool = False,
        scene=None,
        strict_port: bool = False,
    ):
        import viser

        self.robot = robot
        self.collision_scene = scene
        self.collision_drawing = None
        self.session = Session(robot, q, method)
        self._lock = threading.RLock()
        self._pending_lock = threading.Lock()
        self._pending = None
        self._solving = False
        self._syncing = False
        self._closed = False
        self._stop_play = threading.Event()
        self.playback: Playback | None = None
        self.ghosts: list[KinematicDrawing] = []
        self._ghost_feasible: list[bool] = []
        self._path_nodes: list = []
        requested = DEFAULT_PORT if port is None else int(port)
        check_host(host)
        strict = strict_port and requested != 0
        if strict:
            check_port_free(host, requested)
        self.server = viser.ViserServer(host=host, port=requested, verbose=verbose)
        self.host = host
        self.port = self.server.get_port()
        if requested not in (0, self.port):
            if strict:  # taken between the check and the start
                self.close()
                raise ValueError(f"port {requested} is in use; choose another port")
            warnings.warn(
                f"port {requested} is in use; the viewer serves on port {self.port}", stacklevel=2
            )
        try:
            self.drawing = self._draw_robot(urdf, package_dirs)
            self.scale = self._scale()
            self._add_scene()
            if software_gl:
                self.server.scene.configure_environment_map(None)
                self.server.scene.configure_default_lights(True, cast_shadow=False)
            self.panels = Panels(self)
            if path is not None:
                self.play(path)
        except BaseException:
            self.close()  # no server left running behind a failed constructor
            raise

    # -- lifecycle ---------------------------------------------------------
    @property
    def url(self) -> str:
        """The page's address, ``http://HOST:PORT``."""
        return f"http://{self.host}:{self.port}"

    def close(self) -> None:
        """Stop the server (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._stop_play.set()
        self.server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        if getattr(self, "_closed", True) is False and hasattr(self, "server"):
            self.close()

    def wait(self, seconds: float | None = None) -> None:
        """Block until Ctrl-C (or ``seconds`` have passed), then close."""
        end = None if seconds is None else time.monotonic() + seconds
        try:
            while not self._closed and (end is None or time.monotonic() < end):
                time.sleep(0.1)
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    # -- scene -------------------------------------------------------------
    def _draw_robot(self, urdf, package_dirs):
        q = self.session.q
        if urdf is not None:
            from smoothik.viewer.meshes import has_visuals
            from smoothik.viewer.urdf_scene import UrdfModel

            if has_visuals(urdf):
                model = UrdfModel(self.robot, urdf, package_dirs)
                if not model.missing:
                    return UrdfDrawing(self.server, model, "/robot", q)
                warnings.warn(
                    "URDF meshes not found, drawing the kinematic model instead: "
                    + ", ".join(model.missing),
                    stacklevel=3,
                )
        return KinematicDrawing(self.server.scene, self.robot, "/robot", q)

    def _scale(self) -> float:
        geometry = getattr(self.drawing, "geometry", None)
        if geometry is not None:
            return geometry.scale
        from smoothik.viewer.geometry import kinematic_geometry

        return kinematic_geometry(self.robot, self.session.q).scale

    def _add_scene(self) -> None:
        scene = self.server.scene
        scene.set_up_direction("+z")
        size = float(np.ceil(4.0 * self.scale) / 2.0)  # 2 x the robot's size, to 0.5 m
        scene.add_grid("/grid", width=size, height=size, cell_size=0.1)
        T = self.session.tool_pose()
        self.gizmo = scene.add_transform_controls(
            "/target",
            scale=0.3 * self.scale,
            wxyz=wxyz_from_matrix(T[:3, :3]),
            position=T[:3, 3],
        )
        self.gizmo.on_update(_weak_gizmo_callback(self))
        centre = 0.5 * (T[:3, 3] + self.robot.base[:3, 3])
        self.server.initial_camera.look_at = tuple(centre)
        # Planar arms move in the world xy plane: look from above.
        offset = [0.2, -0.6, 1.2] if self.robot.is_planar else [0.9, -1.3, 0.6]
        self.server.initial_camera.position = tuple(centre + np.array(offset) * self.scale)

    # -- live IK -----------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """The current configuration (dof,)."""
        return self.session.q

    def apply_gizmo(self, wxyz, position) -> SolveStatus:
        """Solve IK to a gizmo reading (quaternion (4,), position (3,) [m]) from
        the current q and show the answer; never raises (a bad reading gives a
        rejected status, shown in the status panel)."""
        with self._lock:
            if self._closed:
                return SolveStatus(accepted=False, message="viewer closed")
            try:
                status = self.session.solve_gizmo(wxyz, position)
                self._show(self.session.q, move_gizmo=False)
            except Exception as err:  # a viewer bug must not take the server down
                status = SolveStatus(accepted=False, message=f"{type(err).__name__}: {err}")
            self.panels.status.content = status.markdown()
            return status

    def _queue_gizmo(self, wxyz, position) -> None:
        """Coalesce a burst of gizmo updates (a drag sends many; viser runs each
        callback on its thread pool): solve the latest pose, skip the stale ones."""
        with self._pending_lock:
            self._pending = (wxyz, position)
            if self._solving:
                return
            self._solving = True
        while True:
            with self._pending_lock:
                pose, self._pending = self._pending, None
                if pose is None:
                    self._solving = False
                    return
            self.apply_gizmo(*pose)

    def set_target(self, pose) -> SolveStatus:
        """Move the gizmo to the (4, 4) world ``pose`` and solve to it."""
        T = np.asarray(pose, dtype=float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            return self.apply_gizmo((np.nan,) * 4, (np.nan,) * 3)
        wxyz = wxyz_from_matrix(T[:3, :3])
        with self._lock:
            self.gizmo.wxyz, self.gizmo.position = wxyz, T[:3, 3]
        return self.apply_gizmo(wxyz, T[:3, 3])

    def set_q(self, q) -> None:
        """Show configuration ``q`` (dof,) and move the gizmo to its tool."""
        with self._lock:
            self.session.set_q(q)
            self._show(self.session.q, move_gizmo=True)

    def set_method(self, method: str) -> None:
        """Choose the IK method (an id of :func:`smoothik.methods`)."""
        self.session.method = method

    def set_task(self, task: str) -> None:
        """Choose the task (``default`` or a :func:`smoothik.task_names` entry)."""
        self.session.task = task

    def _on_slider(self, index: int) -> None:
        if self._syncing:
            return
        with self._lock:
            self.session.set_joint(index, self.panels.sliders[index].value)
            self._show(self.session.q, move_gizmo=True)

    def _show(self, q, move_gizmo: bool) -> None:
        with self.server.atomic():
            self.drawing.update(q)
            self._syncing = True
            try:
                self.panels.show_q(q)
            finally:
                self._syncing = False
            if move_gizmo:
                set_pose(self.gizmo, self.robot.fk(q))
        if self.ghosts or (self.panels.swivel is not None and self.panels.swivel.value):
            self.refresh_ghosts()
        self.refresh_collision()

    # -- collision proxies -------------------------------------------------
    def refresh_collision(self) -> None:
        """Draw (or hide) the collision proxies and the scene's objects,
        coloured by distance, as the "Collision" panel's toggle says."""
        box = self.panels.collision
        if box is None:
            return
        if not box.value:
            if self.collision_drawing is not None:
                self.collision_drawing.set_visible(False)
            return
        from smoothik.viewer.collision_scene import CollisionDrawing

        if self.collision_drawing is None:
            self.collision_drawing = CollisionDrawing(
                self.server.scene, self.robot, self.collision_scene
            )
        self.collision_drawing.set_visible(True)
        self.collision_drawing.update(self.session.q)
        self.panels.collision_note.content = self.collision_drawing.summary()

    # -- playback ----------------------------------------------------------
    def play(self, source, label: str | None = None) -> Playback:
        """Load ``source`` (see :meth:`Playback.from_any`) into the time slider
        and show its first frame; its tool path is drawn, markers in red."""
        playback = Playback.from_any(source, label)
        with self._lock:
            self.playback = playback
            self._syncing = True
            try:
                self.panels.show_playback(playback)
            finally:
                self._syncing = False
            self._draw_tool_path(playback)
            self.set_q(playback.current())
        return playback

    def play_scenario(self, name: str, method: str) -> Playback | None:
        """Solve a 4R scenario (:data:`~smoothik.viewer.playback.SCENARIOS`)
        with ``trace=True`` and play its iterations."""
        try:
            return self.play(scenario_playback(self.robot, name, method))
        except Exception as err:
            self.panels.status.content = f"**scenario failed**: {type(err).__name__}: {err}"
            return None

    def play_last_trace(self) -> Playback | None:
        """Play the iterations of the latest gizmo solve (its method, from its
        start, ``trace=True``); a direct solver or no solve yet is reported in
        the status panel."""
        try:
            result = self.session.trace_last()
            q0 = self.session.last_request[0]
            playback = Playback.from_trace(result.trace, f"trace of {result.method}")
            if not np.allclose(playback.q[0], q0):
                playback = Playback(np.vstack([q0, playback.q]), playback.label)
            playback.markers[len(playback) - 1] = result.status
            return self.play(playback)
        except Exception as err:
            self.panels.status.content = f"**no trace**: {type(err).__name__}: {err}"
            return None

    def show_frame(self, index: int) -> None:
        """Show frame ``index`` of the current playback."""
        if self.playback is None:
            return
        with self._lock:
            q = self.playback.set_index(index)
            self._syncing = True
            try:
                self.panels.frame.value = self.playback.index
            finally:
                self._syncing = False
            self.panels.playback_note.content = self.panels.playback_text(self.playback)
            self.set_q(q)

    def _on_frame(self, index: int) -> None:
        if not self._syncing:
            self.show_frame(index)

    def play_through(self, seconds: float = 3.0) -> None:
        """Step through every frame in about ``seconds`` (on a thread)."""
        if self.playback is None:
            return
        frames, self._stop_play = len(self.playback), threading.Event()
        stop = self._stop_play

        def run() -> None:
            for k in range(frames):
                if stop.is_set() or self._closed:
                    return
                self.show_frame(k)
                time.sleep(seconds / frames)

        threading.Thread(target=run, daemon=True).start()

    def _draw_tool_path(self, playback: Playback) -> None:
        for node in self._path_nodes:
            node.remove()
        points = np.array([self.robot.fk(q)[:3, 3] for q in playback.q])
        scene = self.server.scene
        nodes = []
        if len(points) > 1:
            segments = np.stack([points[:-1], points[1:]], axis=1)
            nodes.append(
                scene.add_line_segments(
                    "/playback/path",
                    segments,
                    colors=(40, 40, 40),
                    thickness=2.0,
                    thickness_units="screen",
                )
            )
        for k in playback.markers:
            nodes.append(
                scene.add_icosphere(
                    f"/playback/marker{k}",
                    radius=0.02 * self.scale,
                    color=(220, 30, 30),
                    position=tuple(points[k]),
                )
            )
        self._path_nodes = nodes

    # -- WAM swivel family ---------------------------------------------------
    def refresh_ghosts(self) -> None:
        """Redraw the swivel family of the current tool pose (WAM only) as ghost
        arms: green within limits, red outside; removed when unticked. Arms
        are moved, not rebuilt, while their number and colours stay."""
        with self._lock:
            box = self.panels.swivel
            family = []
            if box is not None and box.value:
                try:
                    family = swivel_family(
                        self.robot, self.q, int(self.panels.swivel_samples.value)
                    )
                except Exception as err:
                    self.panels.swivel_note.content = f"{type(err).__name__}: {err}"
            feasible = [g.feasible for g in family]
            if feasible == self._ghost_feasible:
                for drawing, ghost in zip(self.ghosts, family, strict=False):
                    drawing.update(ghost.q)
            else:
                self._rebuild_ghosts(family)
            if family:
                self.panels.swivel_note.content = (
                    f"{len(family)} arms, {sum(feasible)} within limits (green), "
                    f"{len(family) - sum(feasible)} outside (red)"
                )

    def _rebuild_ghosts(self, family) -> None:
        for drawing in self.ghosts:
            drawing.remove()
        geometry = getattr(self.drawing, "geometry", None)
        self.ghosts = [
            KinematicDrawing(
                self.server.scene,
                self.robot,
                f"/ghosts/g{j}",
                ghost.q,
                FEASIBLE if ghost.feasible else INFEASIBLE,
                0.25,
                geometry,
            )
            for j, ghost in enumerate(family)
        ]
        self._ghost_feasible = [g.feasible for g in family]

    # -- export --------------------------------------------------------------
    def export_html(self, path, force: bool = False) -> Path:
        """Write the current scene as a self-contained HTML file (no server
        needed; opens from ``file://``). Returns the path written. Refuses
        (:class:`~smoothik.viewer.export.ExportError`) a link, a folder, a
        missing folder and a file smoothik did not write; replaces a file it
        wrote only with ``force`` (:mod:`smoothik.viewer.export`)."""
        from smoothik.viewer.export import check_target, write_scene

        check_target(Path(path), force)  # before serialising a large scene
        return write_scene(path, self.server.get_scene_serializer().as_html(), force)


def _weak_gizmo_callback(viewer: Viewer):
    """The gizmo's update callback, holding the viewer weakly (see panels)."""
    ref = weakref.ref(viewer)

    def on_update(event) -> None:
        live = ref()
        if live is not None:
            live._queue_gizmo(event.target.wxyz, event.target.position)

    return on_update


def show(
    robot, q=None, path=None, port: int | None = None, host: str = "127.0.0.1", **kwargs
) -> Viewer:
    """Start a :class:`Viewer` of ``robot`` and print its URL; returns it (a
    context manager: ``with show(robot) as v: ...``; in a script,
    ``show(robot).wait()`` serves until Ctrl-C). Other keywords go to
    :class:`Viewer` (``urdf``, ``package_dirs``, ``method``, ``verbose``,
    ``scene``: a ``smoothik.Scene`` drawn with the collision proxies)."""
    viewer = Viewer(robot, q, path, port=port, host=host, **kwargs)
    print(f"smoothik viewer: {viewer.url}")
    return viewer
