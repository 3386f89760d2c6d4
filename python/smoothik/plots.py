"""Figures in the style of the thesis, drawn with matplotlib (Agg backend).

Every function returns a :class:`matplotlib.figure.Figure` and takes plain
arrays, so it can draw results of any solver: ``qs`` is a (k, n) array of
configurations (e.g. a solver trace), errors and steps are length-k arrays.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse

from smoothik._core import Robot


def arm_points(robot: Robot, q: np.ndarray) -> np.ndarray:
    """(n + 2, 3) points of the drawn arm: the base, each joint origin, the tool [m]."""
    frames = robot.fk_frames(q)
    return np.vstack([frames[:, :3, 3], robot.fk(q)[:3, 3]])


def draw_arm_path(ax, robot: Robot, qs: np.ndarray, goal: Sequence[float] | None = None) -> None:
    """Draw the planar arm at each configuration of ``qs`` (yellow to blue) and
    the tool's path (green), as in the thesis's Figure 14 (x-y plane)."""
    qs = np.atleast_2d(qs)
    cmap = plt.get_cmap("viridis_r")
    count = max(len(qs) - 1, 1)
    for i, q in enumerate(qs):
        pts = arm_points(robot, q)
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=cmap(i / count), lw=1, ms=2, alpha=0.7)
    tool = np.array([robot.fk(q)[:3, 3] for q in qs])
    ax.plot(tool[:, 0], tool[:, 1], "g-", lw=1.5, label="tool path")
    if goal is not None:
        ax.plot(goal[0], goal[1], "r*", ms=10, label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best", fontsize="small")


def draw_joint_trajectories(ax, robot: Robot, qs: np.ndarray) -> None:
    """Each joint against the iteration, with its limits as dashed lines."""
    qs = np.atleast_2d(qs)
    for j in range(qs.shape[1]):
        (line,) = ax.plot(qs[:, j], label=robot.joint_names[j])
        for limit in robot.limits[j]:
            if np.isfinite(limit):
                ax.axhline(limit, color=line.get_color(), ls="--", lw=0.8)
    ax.set_xlabel("iteration")
    ax.set_ylabel("joint value [rad]")
    ax.legend(loc="best", fontsize="x-small", ncol=2)


def scenario_figure(
    robot: Robot,
    qs: np.ndarray,
    errors: np.ndarray,
    steps: np.ndarray,
    title: str,
    goal: Sequence[float] | None = None,
    step_label: str = "step alpha",
) -> Figure:
    """The thesis's four panels for one solve (Figures 14-31): the arm from start
    to end with the tool's path, joint trajectories with their limits, the error
    norm per iteration (log scale), and the step per iteration (``steps`` may be
    (k,) or (k, m) for the per-direction gamma values of SD methods)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    draw_arm_path(axes[0, 0], robot, qs, goal)
    draw_joint_trajectories(axes[0, 1], robot, qs)
    axes[1, 0].semilogy(np.maximum(np.asarray(errors, float), 1e-16))
    axes[1, 0].set_xlabel("iteration")
    axes[1, 0].set_ylabel("error norm [m]")
    steps = np.asarray(steps, float)
    axes[1, 1].plot(steps if steps.ndim > 1 else steps[:, None])
    axes[1, 1].set_xlabel("iteration")
    axes[1, 1].set_ylabel(step_label)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def joint_limit_potential_figure(lower: float = -1.0, upper: float = 1.0) -> Figure:
    """The joint-limit potential of eq. (6) for one joint over its range (Figure 3),
    evaluated by the library on a one-joint robot."""
    robot = Robot.from_dh([[1.0, 0.0, 0.0, 0.0]], limits=[[lower, upper]], name="one_joint")
    span = upper - lower
    xs = np.linspace(lower + 1e-3 * span, upper - 1e-3 * span, 400)
    ys = [robot.joint_limit_potential([x]) for x in xs]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(xs, ys)
    ax.axvline(lower, color="k", ls="--")
    ax.axvline(upper, color="k", ls="--")
    ax.set_xlabel("q [rad]")
    ax.set_ylabel("w(q), eq. (6)")
    ax.set_title("Joint-limit potential (thesis Figure 3)")
    fig.tight_layout()
    return fig


def manipulability_ellipses_figure(robot: Robot, qs: np.ndarray, scale: float = 0.15) -> Figure:
    """Velocity manipulability ellipses of a planar arm at several configurations
    (Figure 2): axes along the eigenvectors of J J^T, half-widths the singular
    values of the (2, n) planar position Jacobian, scaled by ``scale``."""
    fig, ax = plt.subplots(figsize=(7, 6))
    draw_arm_path(ax, robot, qs)
    for q in np.atleast_2d(qs):
        J = robot.task_jacobian(q, "planar_position")
        u, s, _ = np.linalg.svd(J)
        centre = robot.fk(q)[:2, 3]
        angle = np.degrees(np.arctan2(u[1, 0], u[0, 0]))
        ax.add_patch(
            Ellipse(centre, 2 * scale * s[0], 2 * scale * s[1], angle=angle, fill=False, color="m")
        )
        ax.annotate(f"w={robot.manipulability(q):.3f}", centre, fontsize="x-small")
    ax.set_title("Manipulability ellipses (thesis Figure 2)")
    fig.tight_layout()
    return fig
