"""The WAM trajectory of thesis section 6.2 (Figures 47-54).

``x0 = f(0, 0, 0, 2.2, 0, 0, 0)``, ``x(t) = x0 + (-0.05 t, 0.2 t cos 4πt,
0.1 sin 4πt)`` for 50 equidistant ``t`` in [0, 1], the orientation held at
the start's. Each method starts at that configuration and is seeded at every
waypoint with its previous solution.

An *assembly-mode switch* between two waypoints is a step whose joint path
cannot be continuous. Where both configurations are within the joint limits
it is decided by the WAM's analytic continuity check
(``analytic.wam_continuous``: is the second configuration joined to the first
by a continuous within-limits path as the pose moves between theirs, on the
self-motion sampled at 1440 swivel angles and 100 sub-poses; a proof by
sampling), so a continuous zero crossing of q2 or q6 and a fast continuous
self-motion are not switches, whatever the jump; it examines the steps that
flip a sign or move a joint by more than :data:`CHECKED_JUMP`, smaller steps
count as continuous. Where either configuration
is outside the limits (the check is defined within them) the heuristic rule
applies: a sign change of the shoulder (q2), elbow (q4) or wrist (q6) joint
(each ignored within 1e-3 rad of 0), or any joint jumping by more than
:data:`JUMP_BOUND` rad. Both rules apply to every method alike. For ``auto``
the table also lists the switches that ``Robot.ik_trajectory`` reports and
how many of them the check proved unavoidable.

Path mode (``Robot.ik_path`` with ``prove_minimum=True``, row ``ik_path``)
solves the whole path at once and establishes, from the WAM's analytic
continuity check, the fewest reconfigurations any within-limits path from
the start needs (:mod:`smoothik` ``path::minimum``: one configuration per
connected piece of each waypoint's sampled solution set, every piece the
start reaches followed as far as it goes, 20 sub-poses a step and 360 swivel
samples, a break re-checked at 2 and 4 times that). A path counted there may
hold a pose while it moves along the self-motion; ``ik_path`` holds one only
where its ``self_motion`` search finds such a motion at a break, so it can
make more.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from smoothik import analytic
from smoothik._core import Robot
from smoothik.bench.run import Settings
from smoothik.progress import Progress

#: The start configuration of section 6.2 [rad].
Q_START = np.array([0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0])
#: Number of waypoints.
STEPS = 50
#: A joint change above this between waypoints counts as a mode switch [rad].
JUMP_BOUND = 0.5
#: Within limits, a step that moves a joint by more than this (or flips the sign
#: of q2, q4 or q6) is checked analytically; smaller steps count as continuous
#: (the same fraction of the bound as ``solve_trajectory``'s) [rad].
CHECKED_JUMP = 0.25
#: Joints whose sign defines the assembly mode (0-based: shoulder q2, elbow q4, wrist q6).
MODE_JOINTS = (1, 3, 5)


def waypoints(robot: Robot) -> tuple[np.ndarray, list[np.ndarray]]:
    """The times t (STEPS,) and the goal poses (4, 4) along the path."""
    T0 = robot.fk(Q_START)
    ts = np.linspace(0.0, 1.0, STEPS)
    goals = []
    for t in ts:
        T = T0.copy()
        T[:3, 3] += [-0.05 * t, 0.2 * t * np.cos(4 * np.pi * t), 0.1 * np.sin(4 * np.pi * t)]
        goals.append(T)
    return ts, goals


@dataclass(frozen=True)
class Summary:
    """The per-method table of section 6.2 (errors m / rad, joints rad)."""

    method: str
    max_position_error: float
    max_orientation_error: float
    reached: int
    limit_violations: int
    max_jump: float
    path_length: float
    mode_switches: int
    #: ``auto`` only: the waypoints ``ik_trajectory`` lists as switches, and
    #: how many of them its analytic check proved unavoidable (else None).
    reported_switches: list[int] | None = None
    proven_switches: int | None = None
    #: ``ik_path`` only: the fewest reconfigurations any within-limits path
    #: needs, from the analytic continuity check (else None).
    minimum: int | None = None


def follow(robot: Robot, method: str, goals: list[np.ndarray], settings: Settings) -> dict:
    """Joint values (STEPS, n), position and orientation errors (STEPS,) of ``method``.

    ``auto`` goes through ``Robot.ik_trajectory`` (the library's trajectory API,
    which keeps to one assembly mode where it can); the thesis's methods are
    seeded with their previous solution one waypoint at a time, as in section 6.2.
    """
    if method == "ik_path":
        return follow_path_mode(robot, goals, settings)
    if method == "auto":
        path = robot.ik_trajectory(
            np.array(goals),
            self_collision=False,
            q0=Q_START,
            method="auto",
            tol=settings.tol,
            tol_orientation=settings.tol_orientation,
        )
        qs = np.asarray(path.q, float)
        dist = [robot.goal_distance(T, q, "pose") for T, q in zip(goals, qs, strict=False)]
        return {
            "q": qs,
            "position_error": np.array([d[0] for d in dist]),
            "orientation_error": np.array([d[1] for d in dist]),
            "switches": np.array(path.switches, int),
            "switches_proven": np.array(path.switches_proven, bool),
        }
    q = Q_START.copy()
    qs, pos, ori = [], [], []
    for T in goals:
        result = robot.ik(
            T,
            self_collision=False,
            method=method,
            q0=q,
            task="pose",
            tol=settings.tol,
            tol_orientation=settings.tol_orientation,
            max_iter=settings.max_iter,
            stall_window=settings.stall_window,
        )
        if np.all(np.isfinite(result.q)):
            q = np.asarray(result.q, float)
        p, o = robot.goal_distance(T, q, "pose")
        qs.append(q.copy())
        pos.append(p)
        ori.append(o)
    return {"q": np.array(qs), "position_error": np.array(pos), "orientation_error": np.array(ori)}


def follow_path_mode(robot: Robot, goals: list[np.ndarray], settings: Settings) -> dict:
    """Path mode's joint values at the waypoints (inserted rows left out),
    errors, reconfigurations, which of them are established analytically, and
    the proven minimum."""
    # At ik_path's default tolerances (1e-5 m, 1e-4 rad), stricter than the
    # table's: at the table's, the inserted points' errors take more of the
    # 1 mm / 0.01 rad precision and path mode verifies one step fewer (2
    # reconfigurations, at 24 and 29, instead of 1).
    del settings
    path = robot.ik_path(np.array(goals), q0=Q_START, prove_minimum=True)
    rows = np.asarray(path.rows, int)
    return {
        "q": np.asarray(path.q, float)[rows],
        "position_error": np.asarray(path.position_errors, float),
        "orientation_error": np.asarray(path.orientation_errors, float),
        "switches": np.array([r["waypoint"] for r in path.reconfigurations], int),
        "switches_proven": np.array(
            [r["established"] == "analytic" for r in path.reconfigurations], bool
        ),
        "minimum": np.array(
            [-1 if path.minimum_reconfigurations is None else path.minimum_reconfigurations]
        ),
    }


def mode_switches(qs: np.ndarray, robot: Robot | None = None) -> int:
    """Assembly-mode switches along ``qs`` (see the module doc): with ``robot``
    (a WAM), steps within limits are decided by the analytic continuity check;
    without it, or for steps with an end outside the limits, by the sign and
    jump rule."""
    signs = np.sign(np.where(np.abs(qs[:, MODE_JOINTS]) < 1e-3, 0.0, qs[:, MODE_JOINTS]))
    count = 0
    last = signs[0].copy()
    for k in range(1, len(qs)):
        flipped = np.any((signs[k] != 0) & (last != 0) & (signs[k] != last))
        jump = np.max(np.abs(qs[k] - qs[k - 1]))
        if robot is not None and robot.within_limits(qs[k - 1]) and robot.within_limits(qs[k]):
            if flipped or jump > CHECKED_JUMP:
                count += int(not analytic.wam_continuous(robot, qs[k - 1], qs[k]))
        else:
            count += int(flipped or jump > JUMP_BOUND)
        last = np.where(signs[k] != 0, signs[k], last)
    return count


def summarise(robot: Robot, method: str, path: dict, settings: Settings) -> Summary:
    """The table row of one method's path."""
    qs = np.vstack([Q_START, path["q"]])
    steps = np.diff(qs, axis=0)
    reached = (path["position_error"] <= settings.tol) & (
        path["orientation_error"] <= settings.tol_orientation
    )
    return Summary(
        method=method,
        max_position_error=float(np.max(path["position_error"])),
        max_orientation_error=float(np.max(path["orientation_error"])),
        reached=int(reached.sum()),
        limit_violations=int(sum(not robot.within_limits(q) for q in path["q"])),
        max_jump=float(np.max(np.abs(steps))),
        path_length=float(np.sum(np.linalg.norm(steps, axis=1))),
        mode_switches=mode_switches(qs, robot),
        reported_switches=path["switches"].tolist() if "switches" in path else None,
        proven_switches=int(path["switches_proven"].sum()) if "switches" in path else None,
        minimum=int(path["minimum"][0]) if "minimum" in path and path["minimum"][0] >= 0 else None,
    )


def run_trajectory(robot: Robot, methods: list[str], settings: Settings, progress: bool) -> dict:
    """Every method along the path, the feasible bands and the table rows."""
    ts, goals = waypoints(robot)
    paths, rows = {}, []
    methods = [*methods, "ik_path"] if "ik_path" not in methods else list(methods)
    with Progress(len(methods), "trajectory (6.2)", progress, unit="methods") as bar:
        for method in methods:
            paths[method] = follow(robot, method, goals, settings)
            rows.append(summarise(robot, method, paths[method], settings))
            bar.step()
    bands = [analytic.wam_feasible_bands(robot, T) for T in goals]
    return {"t": ts, "paths": paths, "rows": rows, "bands": bands}


def markdown(rows: list[Summary]) -> str:
    """The per-method table of the trajectory."""
    head = (
        f"| method | max pos. error m | max orient. error rad | waypoints reached (of {STEPS}) "
        "| limit violations | largest joint jump rad | joint path length rad "
        "| mode switches | switches reported (proven unavoidable) |"
        "\n|---|--:|--:|--:|--:|--:|--:|--:|--|\n"
    )
    body = "\n".join(
        f"| `{r.method}` | {r.max_position_error:.2e} | {r.max_orientation_error:.2e} "
        f"| {r.reached} | {r.limit_violations} | {r.max_jump:.3f} | {r.path_length:.2f} "
        f"| {r.mode_switches} | {reported(r)} |"
        for r in rows
    )
    return head + body + "\n" + minimum_sentence(rows)


def minimum_sentence(rows: list[Summary]) -> str:
    """The proven minimum beside the greedy ``auto``'s switches, from the ``ik_path`` row."""
    path = next((r for r in rows if r.method == "ik_path"), None)
    if path is None or path.minimum is None:
        return ""
    greedy = next((r for r in rows if r.method == "auto"), None)
    greedy_part = (
        f"; the greedy `auto` (`ik_trajectory`) reports {len(greedy.reported_switches)} "
        f"at waypoints {greedy.reported_switches}"
        if greedy is not None and greedy.reported_switches is not None
        else ""
    )
    zero = (
        " A path with none exists: it holds some poses while the arm moves along "
        "their self-motion (the band `ik_path` follows vanishes between waypoints 23 "
        "and 24, another piece of the solution set reached earlier goes on), and "
        "each of its links is re-solved densely in the tests "
        "(`path_wam_minimum.rs`); `ik_path`'s self-motion search did not find it."
        if path.minimum == 0 and path.reported_switches
        else ""
    )
    return (
        f"\nThe fewest reconfigurations any within-limits path from the start needs, "
        f"from the WAM's analytic continuity check over every piece of the solution "
        f"set the start reaches (path mode's `prove_minimum`, on the sampled graph "
        f"of the check): **{path.minimum}**. `ik_path` makes "
        f"{len(path.reported_switches or [])}, at waypoints {path.reported_switches} "
        f"({path.proven_switches} established analytically){greedy_part}.{zero}\n"
    )


def reported(row: Summary) -> str:
    """The switches ``ik_trajectory`` reported, e.g. ``[37, 47] (2)``; ``-`` for other methods."""
    if row.reported_switches is None:
        return "-"
    return f"{row.reported_switches} ({row.proven_switches})"


def as_json(result: dict) -> dict:
    """The trajectory's rows and per-waypoint paths as plain lists."""
    return {
        "t": result["t"].tolist(),
        "rows": [asdict(r) for r in result["rows"]],
        "paths": {m: {k: v.tolist() for k, v in p.items()} for m, p in result["paths"].items()},
    }
