"""The viewer's GUI panels: method and task, joints, status, playback, swivel.

Every callback goes back to the :class:`~smoothik.viewer.server.Viewer`, which
holds the state; GUI values set from Python (``handle.value = ...`` calls the
callbacks at once in viser) are told apart by ``viewer._syncing``. The panels
hold the viewer weakly, so dropping the viewer stops its server.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from smoothik.viewer.session import READY, limit_colour, method_ids, task_ids

#: Slider range used for a joint whose limits are infinite or huge [rad or m].
UNBOUNDED = 2.0 * math.pi


def slider_range(lower: float, upper: float) -> tuple[float, float]:
    """A finite slider range for joint limits ``[lower, upper]``."""
    lo = lower if math.isfinite(lower) and lower > -1e3 else -UNBOUNDED
    hi = upper if math.isfinite(upper) and upper < 1e3 else UNBOUNDED
    return float(lo), float(hi)


class Panels:
    """Builds the GUI of ``viewer`` and keeps its handles."""

    def __init__(self, viewer):
        # Weak: viser's handles keep these callbacks alive for as long as its
        # threads run, and they must not keep the Viewer alive (its __del__
        # stops the server).
        self.viewer = viewer = weakref.proxy(viewer)
        gui = viewer.server.gui
        robot = viewer.robot
        with gui.add_folder("IK"):
            self.method = gui.add_dropdown(
                "method", method_ids(), initial_value=viewer.session.method
            )
            self.task = gui.add_dropdown("task", task_ids(), initial_value=viewer.session.task)
            self.status = gui.add_markdown(READY)
        self.method.on_update(lambda _: viewer.set_method(self.method.value))
        self.task.on_update(lambda _: viewer.set_task(self.task.value))
        self.sliders = []
        self.meters = []
        q = viewer.session.q
        with gui.add_folder("Joints"):
            for i, (name, (lo, hi)) in enumerate(
                zip(robot.joint_names, robot.limits, strict=False)
            ):
                a, b = slider_range(lo, hi)
                slider = gui.add_slider(name, a, b, (b - a) / 1000.0, float(np.clip(q[i], a, b)))
                slider.on_update(lambda _, i=i: viewer._on_slider(i))
                meter = gui.add_progress_bar(0.0, animated=False)
                self.sliders.append(slider)
                self.meters.append(meter)
        self.playback_folder = gui.add_folder("Playback")
        with self.playback_folder:
            self.playback_note = gui.add_markdown("no playback")
            self.frame = gui.add_slider("frame", 0, 1, 1, 0, disabled=True)
            self.play = gui.add_button("play", disabled=True)
            self.trace = gui.add_button("trace the last solve")
        self.frame.on_update(lambda _: viewer._on_frame(int(self.frame.value)))
        self.play.on_click(lambda _: viewer.play_through())
        self.trace.on_click(lambda _: viewer.play_last_trace())
        self.scenario = None
        if robot.name == "planar4r":
            self._add_scenarios()
        self.swivel = None
        if robot.name.startswith("wam"):
            self._add_swivel()
        self.collision = None
        if robot.collision is not None:
            self._add_collision()
        self.show_q(q)

    def _add_collision(self) -> None:
        gui = self.viewer.server.gui
        viewer = self.viewer
        with gui.add_folder("Collision"):
            self.collision = gui.add_checkbox("show proxies and scene", False)
            self.collision_note = gui.add_markdown("")
        self.collision.on_update(lambda _: viewer.refresh_collision())

    def _add_scenarios(self) -> None:
        from smoothik.viewer.playback import SCENARIOS

        gui = self.viewer.server.gui
        iterative = [m for m in method_ids() if m not in ("auto",) and "analytic" not in m]
        with gui.add_folder("Thesis 5.3 scenarios"):
            self.scenario = gui.add_dropdown("scenario", list(SCENARIOS))
            self.scenario_method = gui.add_dropdown("trace of", iterative, initial_value="smooth")
            button = gui.add_button("solve and play")
        button.on_click(
            lambda _: self.viewer.play_scenario(self.scenario.value, self.scenario_method.value)
        )

    def _add_swivel(self) -> None:
        gui = self.viewer.server.gui
        with gui.add_folder("WAM swivel family"):
            self.swivel = gui.add_checkbox("show ghost arms", False)
            self.swivel_samples = gui.add_slider("samples", 4, 72, 1, 24)
            self.swivel_note = gui.add_markdown("")
        self.swivel.on_update(lambda _: self.viewer.refresh_ghosts())
        self.swivel_samples.on_update(lambda _: self.viewer.refresh_ghosts())

    def show_q(self, q) -> None:
        """Sliders and limit meters to ``q`` (dof,): meter = position in the
        range (percent), coloured by :func:`limit_colour`."""
        for slider, meter, value, (lo, hi) in zip(
            self.sliders, self.meters, q, self.viewer.robot.limits, strict=False
        ):
            a, b = slider_range(lo, hi)
            slider.value = float(np.clip(value, a, b))
            meter.value = float(np.clip(100.0 * (value - a) / max(b - a, 1e-12), 0.0, 100.0))
            meter.color = limit_colour(float(value), float(lo), float(hi))

    def show_playback(self, playback) -> None:
        """Enable the frame slider for ``playback`` and show its note."""
        self.frame.max = max(len(playback) - 1, 1)
        self.frame.value = playback.index
        self.frame.disabled = len(playback) < 2
        self.play.disabled = len(playback) < 2
        self.playback_note.content = self.playback_text(playback)

    @staticmethod
    def playback_text(playback) -> str:
        """The playback panel's text: the current frame and every marker."""
        lines = [playback.note()]
        if playback.markers:
            lines.append(
                "marked: " + ", ".join(f"{k} ({v})" for k, v in sorted(playback.markers.items()))
            )
        return "  \n".join(lines)
