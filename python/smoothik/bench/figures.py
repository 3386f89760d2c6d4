"""The figures of the report: the 4R scenarios of section 5.3 (four panels per
method), the inverse operators near a singularity (Figures 35-36), h(sigma)
(34), the activation of eq. (28) (30), the joint-limit potential (3), the
manipulability ellipses (2) and the WAM trajectory (47-54). Each function
saves PNGs under ``out`` and returns ``{figure id: file name}``."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from smoothik import methods as method_list
from smoothik import plots, robots
from smoothik._core import activation, operator_gains, smooth_filter
from smoothik.bench.trajectory import STEPS

DPI = 72
#: The 4R scenarios of section 5.3: start, goal (x, y) m, thesis figures.
SCENARIOS = {
    "vertical_singular_goal": ((0.0, 0.0, 0.0, 0.0), (0.0, 1.0), "Figs. 14, 20, 37, 42"),
    "joint_limit_forcing": ((0.0, 0.0, 0.0, 0.0), (0.0, 0.1), "Figs. 15, 33, 43"),
    "horizontal_from_singular_start": ((0.0, 0.0, 0.0, 0.0), (0.5, 0.0), "Figs. 16, 38, 44"),
}
#: Tolerance of the scenario figures [m] (as the thesis's illustrations).
SCENARIO_TOL = 1e-2
LAMBDA = 2e-4
SIGMA0S = (0.001, 0.0025, 0.005, 0.01, 0.02)


#: Whether each registered method is iterative (records a trace).
ITERATIVE = {m["id"]: bool(m["iterative"]) for m in method_list()}


def solve_scenario(q0, goal, method: str, trace: bool = False):
    """``method`` on the planar 4R from ``q0`` to the position ``goal`` as in
    the scenarios (tolerance :data:`SCENARIO_TOL`, 1000 iterations)."""
    return robots.planar4r().ik(
        goal,
        self_collision=False,
        method=method,
        q0=q0,
        task="planar_position",
        tol=SCENARIO_TOL,
        max_iter=1000,
        trace=trace,
    )


def _save(fig, out: Path, name: str) -> str:
    fig.savefig(out / name, dpi=DPI)
    plt.close(fig)
    return name


def scenario_figures(out: Path, methods: list[str]) -> dict[str, str]:
    """Four panels (arm path, joints, error, step) per scenario and method."""
    robot = robots.planar4r()
    saved = {}
    for scenario, (q0, goal, where) in SCENARIOS.items():
        for method in methods:
            if not ITERATIVE.get(method, False):
                continue  # a direct solver (e.g. auto) records no iterations
            res = solve_scenario(q0, goal, method, trace=True)
            tr = res.trace
            steps = tr.step if tr.step.size else np.zeros((max(len(tr.error) - 1, 1), 1))
            title = (
                f"{scenario} ({where}): {method}, {res.status} in {res.iterations} "
                f"iterations, error {res.position_error:.2e} m"
            )
            fig = plots.scenario_figure(
                robot,
                tr.q,
                tr.error,
                steps,
                title,
                goal,
                step_label="step (alpha, or gamma_i per direction)",
            )
            saved[f"{scenario}/{method}"] = _save(fig, out, f"scenario_{scenario}_{method}.png")
    return saved


def approach_singularity(count: int = 300) -> list[np.ndarray]:
    """4R planar position Jacobians (2, 4) as the arm straightens:
    q = (0.3, s, s, s) with s from 1 down to 1e-7 rad."""
    robot = robots.planar4r()
    ss = np.concatenate([np.logspace(0, -7, count), [0.0]])
    return [robot.task_jacobian([0.3, s, s, s], "planar_position") for s in ss]


def condition_curves(jacobians: list[np.ndarray]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Condition number of each inverse operator against sigma_min of J."""
    ops = {
        "pinv": ("pinv", {}),
        f"dls (lambda = {LAMBDA:g})": ("dls", {"lam": LAMBDA}),
        f"filtered (lambda_max = 5 lambda = {5 * LAMBDA:g})": (
            "filtered",
            {"lambda_max": 5 * LAMBDA},
        ),
    }
    for s0 in SIGMA0S:
        ops[f"smooth filter (sigma0 = {s0:g})"] = ("smooth_filter", {"sigma0": s0})
    curves = {}
    for label, (op, kw) in ops.items():
        pts = [operator_gains(J, op, **kw) for J in jacobians]
        curves[label] = (np.array([p[0][-1] for p in pts]), np.array([p[2] for p in pts]))
    return curves


def condition_figures(out: Path) -> tuple[dict[str, str], dict]:
    """Figures 35 (all operators) and 36 (smooth filter, several sigma0)."""
    curves = condition_curves(approach_singularity())
    saved = {}
    for fid, keep, title in (
        ("fig35", lambda k: "smooth" not in k or "0.005" in k, "Figure 35"),
        ("fig36", lambda k: "smooth" in k, "Figure 36"),
    ):
        fig, ax = plt.subplots(figsize=(7, 5))
        for label, (s, c) in curves.items():
            if keep(label):
                ok = s > 0
                ax.loglog(s[ok], c[ok], label=label)
        ax.set_xlabel("smallest singular value of J")
        ax.set_ylabel("condition number of the inverse operator")
        ax.set_title(f"{title}: 4R approaching a singularity")
        ax.legend(fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        saved[fid] = _save(fig, out, f"{fid}_condition.png")
    summary = {
        label: {"max_condition": float(np.nanmax(c)), "condition_at_singularity": float(c[-1])}
        for label, (s, c) in curves.items()
    }
    return saved, summary


def filter_figure(out: Path) -> dict[str, str]:
    """Figure 34: h(sigma) for nu = 10 and several sigma0, with y = sigma."""
    sig = np.linspace(0.0, 0.1, 400)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(sig, sig, "k--", label="y = sigma")
    for s0 in SIGMA0S:
        ax.plot(sig, [smooth_filter(s, 10.0, s0) for s in sig], label=f"h, sigma0 = {s0:g}")
    ax.set_xlabel("sigma")
    ax.set_ylabel("h(sigma)")
    ax.set_title("Figure 34: eigenvalue distortion h (nu = 10)")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig34": _save(fig, out, "fig34_smooth_filter.png")}


def activation_figure(out: Path) -> dict[str, str]:
    """Figure 30: the activation of eq. (28) over a range [-1, 1]."""
    qs = np.linspace(-1.2, 1.2, 600)
    fig, ax = plt.subplots(figsize=(6, 4))
    for beta in (0.05, 0.1, 0.2):
        ax.plot(qs, [activation(q, -1.0, 1.0, beta) for q in qs], label=f"beta = {beta}")
    for lim in (-1.0, 1.0):
        ax.axvline(lim, color="k", ls="--", lw=0.8)
    ax.set_xlabel("q [rad] (limits -1, 1)")
    ax.set_ylabel("activation h")
    ax.set_title("Figure 30: activation of eq. (28)")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig30": _save(fig, out, "fig30_activation.png")}


def criteria_figures(out: Path) -> dict[str, str]:
    """Figure 3 (joint-limit potential) and Figure 2 (manipulability ellipses)."""
    saved = {"fig3": _save(plots.joint_limit_potential_figure(), out, "fig3_potential.png")}
    qs = np.array(
        [[0.3, 0.0, 0.0, 0.0], [0.3, 0.6, 0.6, 0.6], [0.3, 1.2, 1.0, 0.8], [1.2, -1.0, -1.2, 1.0]]
    )
    fig = plots.manipulability_ellipses_figure(robots.planar4r(), qs)
    saved["fig2"] = _save(fig, out, "fig2_manipulability.png")
    return saved


def trajectory_figures(out: Path, result: dict, joint_methods: list[str]) -> dict[str, str]:
    """Figure 47 (error per waypoint, every method) and 48-54 (each joint of
    ``joint_methods`` with its limits and the analytic feasible bands)."""
    robot = robots.wam()
    k = np.arange(STEPS)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.set_prop_cycle(color=plt.get_cmap("tab20").colors)
    for method, path in result["paths"].items():
        ax.semilogy(k, np.maximum(path["position_error"], 1e-12), label=method)
    ax.set_xlabel("waypoint")
    ax.set_ylabel("position error [m]")
    ax.set_title("Figure 47: WAM trajectory, error per waypoint")
    ax.legend(fontsize="x-small", ncol=2)
    fig.tight_layout()
    saved = {"fig47": _save(fig, out, "fig47_trajectory_error.png")}
    for j in range(robot.dof):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for i, bands in enumerate(result["bands"]):
            for lo, hi in bands[j]:
                ax.plot(
                    [i, i],
                    [lo, hi] if hi > lo else [lo - 0.04, hi + 0.04],
                    color="tab:blue",
                    alpha=0.25,
                    lw=5,
                    solid_capstyle="butt",
                )
        for method in dict.fromkeys([*joint_methods, "auto", "ik_path"]):
            if method in result["paths"]:
                ax.plot(k, result["paths"][method]["q"][:, j], "-o", ms=2, label=method)
        for lim in robot.limits[j]:
            ax.axhline(lim, color="k", ls="--", lw=0.8)
        lo, hi = robot.limits[j]
        ax.set_ylim(lo - 1.0, hi + 1.0)  # a diverging method leaves the plot
        ax.set_xlabel("waypoint (blue: analytic feasible values; limits dashed)")
        ax.set_ylabel(f"q{j + 1} [rad]")
        ax.set_title(f"Figure {48 + j}: joint {j + 1} along the trajectory")
        ax.legend(fontsize="x-small")
        fig.tight_layout()
        saved[f"fig{48 + j}"] = _save(fig, out, f"fig{48 + j}_trajectory_joint{j + 1}.png")
    return saved
