"""Playback state: a sequence of configurations and the frames worth marking.

A :class:`Playback` is built from a method's :class:`smoothik.Trace` (one frame
per iteration), a :class:`smoothik.TrajectoryResult` (one per waypoint, its
branch switches marked), a :class:`smoothik.PathResult` (one per row, its
reconfigurations marked) or a plain (K, dof) array. The viewer's time slider
sets :attr:`Playback.index`; nothing here needs viser.

:data:`SCENARIOS` are the 4R scenarios of thesis section 5.3 (the
``planar4r`` robot, task ``planar_position``; the same cases as
``tests/data/thesis_scenarios.json``) and :func:`scenario_playback` solves one
with ``trace=True``. :func:`swivel_family` samples the WAM's self-motion
(thesis section 4.4.3) for the ghost arms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import smoothik as sik


@dataclass(frozen=True)
class Scenario:
    """A 4R scenario: start ``q0`` (4,) [rad], planar goal ``goal`` (2,) [m]
    (x, y in the world frame) and the thesis figures it comes from."""

    q0: tuple[float, ...]
    goal: tuple[float, float]
    thesis: str


#: The section 5.3 scenarios (and Figure 45 of section 6.1) by name.
SCENARIOS: dict[str, Scenario] = {
    "vertical_singular_goal": Scenario((0.0, 0.0, 0.0, 0.0), (0.0, 1.0), "5.3.1 Fig. 14"),
    "joint_limit_forcing": Scenario((0.0, 0.0, 0.0, 0.0), (0.0, 0.1), "5.3.1 Fig. 15"),
    # The regression data also has a second goal (0.7, 0) for this start.
    "horizontal_from_singular_start": Scenario((0.0, 0.0, 0.0, 0.0), (0.5, 0.0), "5.3.1 Fig. 16"),
    "figure_45": Scenario((1.1211, 1.0413, -0.4748, 1.481), (0.243, -0.8709), "6.1 Fig. 45"),
}


@dataclass
class Playback:
    """Frames ``q`` (K, dof) to step through, a ``label``, ``markers`` (frame
    indices to mark: switches, reconfigurations) with a note each, and the
    current ``index`` (0..K-1)."""

    q: np.ndarray
    label: str = "playback"
    markers: dict[int, str] = field(default_factory=dict)
    index: int = 0

    def __post_init__(self) -> None:
        self.q = np.atleast_2d(np.asarray(self.q, dtype=float))
        if self.q.shape[0] == 0:
            raise ValueError("a playback needs at least one frame")
        if not np.all(np.isfinite(self.q)):
            raise ValueError("a playback frame has a non-finite joint value")
        self.set_index(self.index)

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def set_index(self, index: int) -> np.ndarray:
        """Move to frame ``index`` (clamped to 0..K-1); returns its q (dof,)."""
        self.index = int(min(max(int(index), 0), len(self) - 1))
        return self.current()

    def step(self, delta: int = 1) -> np.ndarray:
        """Move ``delta`` frames (clamped); returns the new frame's q."""
        return self.set_index(self.index + delta)

    def current(self) -> np.ndarray:
        """q (dof,) of the current frame."""
        return self.q[self.index].copy()

    def note(self) -> str:
        """One line for the status panel: frame k of K, and its marker note."""
        text = f"{self.label}: frame {self.index} of {len(self) - 1}"
        if self.index in self.markers:
            text += f" — **{self.markers[self.index]}**"
        return text

    @classmethod
    def from_trace(cls, trace: sik.Trace, label: str = "trace") -> Playback:
        """One frame per iteration of a solver trace (``trace.q``, (K, dof))."""
        return cls(np.asarray(trace.q), label)

    @classmethod
    def from_trajectory(cls, result: sik.TrajectoryResult, label: str = "trajectory") -> Playback:
        """One frame per waypoint; the branch switches are marked with their reason."""
        reasons = list(result.switch_reasons) + [""] * len(result.switches)
        markers = {
            int(k): f"switch ({reason or 'branch change'})"
            for k, reason in zip(result.switches, reasons, strict=False)
        }
        return cls(np.asarray(result.q), label, markers)

    @classmethod
    def from_path(cls, result: sik.PathResult, label: str = "path") -> Playback:
        """One frame per row of ``result.q``; reconfigurations (marked at their
        row) and unreachable waypoints are noted."""
        markers = {int(result.rows[k]): "unreachable" for k in result.unreachable}
        for r in result.reconfigurations:
            markers[int(r["row"])] = f"reconfiguration ({r['reason']}, {r['established']})"
        return cls(np.asarray(result.q), label, markers)

    @classmethod
    def from_any(cls, source, label: str | None = None) -> Playback:
        """A playback of a Trace, IkResult with a trace, TrajectoryResult,
        PathResult, Playback or (K, dof) array."""
        if isinstance(source, Playback):
            return source
        if isinstance(source, sik.PathResult):
            return cls.from_path(source, label or "path")
        if isinstance(source, sik.TrajectoryResult):
            return cls.from_trajectory(source, label or "trajectory")
        if isinstance(source, sik.IkResult):
            if source.trace is None:
                raise ValueError("the IkResult has no trace: solve with trace=True")
            return cls.from_trace(source.trace, label or f"trace of {source.method}")
        if isinstance(source, sik.Trace):
            return cls.from_trace(source, label or "trace")
        return cls(np.asarray(source, dtype=float), label or "configurations")


def scenario_playback(
    robot: sik.Robot, name: str, method: str = "smooth", params: dict | None = None
) -> Playback:
    """Solve the 4R scenario ``name`` (:data:`SCENARIOS`) with ``method`` (and
    its ``params``) and ``trace=True`` and play its iterations; the last frame
    notes whether it converged (position tolerance 0.01 m, as the regression
    data ``tests/data/thesis_scenarios.json``)."""
    scenario = SCENARIOS[name]
    result = robot.ik(
        np.array(scenario.goal),
        method=method,
        q0=np.array(scenario.q0),
        task="planar_position",
        tol=0.01,
        max_iter=1000,
        trace=True,
        params=params,
    )
    if result.trace is None:
        raise ValueError(f"method {method} gives no trace (a direct solver)")
    playback = Playback.from_trace(result.trace, f"{name} ({scenario.thesis}) by {method}")
    last = len(playback) - 1
    playback.markers[last] = f"{result.status}, error {result.position_error:.3g} m"
    return playback


@dataclass(frozen=True)
class Ghost:
    """One arm of the WAM's swivel family: swivel angle ``phi`` [rad], its
    configuration ``q`` (7,) and whether it is ``feasible`` (within limits)."""

    phi: float
    q: np.ndarray
    feasible: bool


def swivel_family(robot: sik.Robot, q, samples: int = 24) -> list[Ghost]:
    """The self-motion of the WAM's tool pose at ``q`` (thesis section 4.4.3)
    at ``samples`` swivel angles, on the branch (signs of the shoulder, elbow
    and wrist solutions) of the solution nearest ``q``: one arm per angle,
    sorted by angle. Raises :class:`smoothik.AnalyticNotApplicableError` on a
    robot that is not a WAM."""
    q = np.asarray(q, dtype=float)
    solutions = sik.analytic.wam_self_motion(robot, robot.fk(q), samples=samples, reference=q)
    if not solutions:
        return []
    nearest = min(solutions, key=lambda s: float(np.linalg.norm(np.asarray(s.q) - q)))
    family = [s for s in solutions if s.branch == nearest.branch]
    return sorted(
        (
            Ghost(float(np.nan if s.swivel is None else s.swivel), np.asarray(s.q), s.within_limits)
            for s in family
        ),
        key=lambda g: g.phi,
    )
