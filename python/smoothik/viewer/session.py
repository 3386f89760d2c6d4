"""Live IK without a browser: gizmo poses in, validated solves out.

:class:`Session` holds the robot, its current configuration ``q`` (shape
(dof,), rad or m) and the chosen method and task. :meth:`Session.solve_gizmo`
is what the viewer calls on every gizmo move: the pose arrives as viser sends
it (a quaternion ``wxyz`` and a ``position`` [m], the tool frame in the world
frame), is checked (:func:`pose_from_gizmo`), and solved from the current
``q``. A bad pose or a method that does not apply to the robot never raises:
the returned :class:`SolveStatus` says what happened and ``q`` is kept.
"""

from __future__ import annotations

import math
import threading
import time
import warnings
from dataclasses import dataclass

import numpy as np

import smoothik as sik

#: The status panel's text before the first solve.
READY = "ready: drag the gizmo at the tool, or a joint slider"

#: The task dropdown's first entry: let ``Robot.ik`` choose (task=None).
DEFAULT_TASK = "default"


def method_ids() -> list[str]:
    """Every registered method id (``auto`` and the analytic solvers included)."""
    ids = [m["id"] for m in sik.methods()]
    return ids if "auto" in ids else ["auto", *ids]


def task_ids() -> list[str]:
    """The task dropdown: :data:`DEFAULT_TASK` then every task name."""
    return [DEFAULT_TASK, *sik.task_names()]


@dataclass(frozen=True)
class SolveStatus:
    """The outcome of one gizmo move. ``accepted``: the pose was valid and the
    solver ran; ``converged`` by independent FK within the tolerances;
    ``position_error`` [m] and ``orientation_error`` [rad] of the answer;
    ``iterations``; ``seconds`` of wall time of the solve; ``method`` the id
    that solved (``auto``'s choice) or asked; ``message`` a one-line reason
    when not accepted or not converged."""

    accepted: bool
    converged: bool = False
    position_error: float = math.nan
    orientation_error: float = math.nan
    iterations: int = 0
    seconds: float = 0.0
    method: str = ""
    message: str = ""

    def markdown(self) -> str:
        """The status panel's text (see also :data:`READY`)."""
        if not self.accepted:
            return f"**rejected**: {self.message}"
        lines = [
            f"**{'converged' if self.converged else 'not converged'}** ({self.method})",
            f"position error: {self.position_error:.3g} m",
            f"orientation error: {self.orientation_error:.3g} rad",
            f"iterations: {self.iterations}, time: {1e3 * self.seconds:.2f} ms",
        ]
        if self.message:
            lines.append(self.message)
        return "  \n".join(lines)


def pose_from_gizmo(wxyz, position) -> np.ndarray:
    """The (4, 4) world pose of a gizmo reading: ``wxyz`` a quaternion (4,)
    (normalised here), ``position`` (3,) [m]. Raises ValueError for wrong
    lengths, non-finite numbers, a (near) zero quaternion or a position beyond
    1 km."""
    try:
        quat = np.asarray(wxyz, dtype=float).reshape(-1)
        pos = np.asarray(position, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise ValueError(f"gizmo pose is not numeric: {err}") from None
    if quat.shape != (4,) or pos.shape != (3,):
        raise ValueError(f"gizmo pose has shapes {quat.shape} and {pos.shape}, not (4,) and (3,)")
    if not (np.all(np.isfinite(quat)) and np.all(np.isfinite(pos))):
        raise ValueError("gizmo pose has a non-finite number")
    norm = float(np.linalg.norm(quat))
    if norm < 1e-9:
        raise ValueError("gizmo quaternion is zero")
    if float(np.max(np.abs(pos))) > 1e3:
        raise ValueError("gizmo position is more than 1 km away")
    w, x, y, z = quat / norm
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    T[:3, 3] = pos
    return T


def wxyz_from_matrix(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (4,) ``w, x, y, z`` of a rotation matrix (3, 3)."""
    m = np.asarray(R, dtype=float)
    t = np.trace(m)
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + m[i, i] - m[j, j] - m[k, k], 1e-300))
        q = [0.0] * 4
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    out = np.asarray(q)
    return out / np.linalg.norm(out)


def limit_colour(value: float, lower: float, upper: float, margin: float = 0.1) -> tuple:
    """RGB (0-255) of a joint slider: grey inside, amber within ``margin``
    (fraction of the range) of a limit, red at or beyond it."""
    span = max(upper - lower, 1e-12)
    distance = min(value - lower, upper - value) / span
    if distance <= 1e-9:
        return (220, 40, 40)
    if distance < margin:
        return (240, 160, 30)
    return (120, 120, 120)


class Session:
    """Current state of a live-IK session (thread-safe: viser runs callbacks on
    a thread pool). ``q`` (dof,) starts at ``q`` or the middle of the ranges."""

    def __init__(self, robot: sik.Robot, q=None, method: str = "auto", task: str = DEFAULT_TASK):
        self.robot = robot
        self._lock = threading.Lock()
        self._q = robot.middle() if q is None else np.array(q, dtype=float).reshape(-1)
        robot.fk(self._q)  # raises WrongLengthError / NonFiniteError early
        self.method = method
        self.task = task
        self.last: SolveStatus | None = None
        #: (q0, goal) of the latest solve, for :meth:`trace_last`.
        self.last_request: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def q(self) -> np.ndarray:
        """A copy of the current configuration (dof,)."""
        with self._lock:
            return self._q.copy()

    def set_q(self, q) -> None:
        """Replace the configuration (checked by FK; raises on bad input)."""
        q = np.array(q, dtype=float).reshape(-1)
        self.robot.fk(q)
        with self._lock:
            self._q = q

    def set_joint(self, index: int, value: float) -> None:
        """Set one joint (0-based ``index``) to ``value`` (rad or m)."""
        with self._lock:
            q = self._q.copy()
        q[index] = float(value)
        self.set_q(q)

    def tool_pose(self) -> np.ndarray:
        """(4, 4) world pose of the tool at the current ``q``."""
        return self.robot.fk(self.q)

    def solve(self, goal: np.ndarray) -> SolveStatus:
        """Solve IK to the (4, 4) ``goal`` from the current ``q`` with the
        chosen method and task; on success (any finite answer) ``q`` becomes
        the answer. Errors of the library come back as a rejected status."""
        task = None if self.task == DEFAULT_TASK else self.task
        q0 = self.q
        self.last_request = (q0, np.array(goal, dtype=float))
        start = time.perf_counter()
        try:
            result = self.robot.ik(goal, method=self.method, q0=q0, task=task, max_iter=500)
        except (sik.SmoothikError, ValueError) as err:
            status = SolveStatus(accepted=False, method=self.method, message=_one_line(err))
            self.last = status
            return status
        seconds = time.perf_counter() - start
        if np.all(np.isfinite(result.q)):
            self.set_q(result.q)
        status = SolveStatus(
            accepted=True,
            converged=bool(result.converged),
            position_error=float(result.position_error),
            orientation_error=float(result.orientation_error),
            iterations=int(result.iterations),
            seconds=seconds,
            method=str(result.method),
            message="" if result.converged else f"status: {result.status}",
        )
        self.last = status
        return status

    def trace_last(self):
        """Re-solve the latest request with ``trace=True`` (same method, task,
        start and goal) and return the IkResult; raises ValueError when there
        was none or the method gives no trace (a direct solver)."""
        if self.last_request is None:
            raise ValueError("nothing solved yet: move the gizmo first")
        q0, goal = self.last_request
        task = None if self.task == DEFAULT_TASK else self.task
        with warnings.catch_warnings():  # "records no trace": reported below instead
            warnings.simplefilter("ignore", RuntimeWarning)
            result = self.robot.ik(
                goal, method=self.method, q0=q0, task=task, max_iter=500, trace=True
            )
        if result.trace is None or len(result.trace) == 0:
            raise ValueError(f"method {result.method} gives no trace (a direct solver)")
        return result

    def solve_gizmo(self, wxyz, position) -> SolveStatus:
        """Validate a gizmo reading (:func:`pose_from_gizmo`) and solve to it."""
        try:
            goal = pose_from_gizmo(wxyz, position)
        except ValueError as err:
            status = SolveStatus(accepted=False, method=self.method, message=str(err))
            self.last = status
            return status
        return self.solve(goal)


def _one_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return f"{type(err).__name__}: {text[0] if text else ''}"
