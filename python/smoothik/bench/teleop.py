"""The teleoperation scenario and the secondary-task comparison of the report.

Teleop: on the WAM, a 100 Hz target stream (FK along a joint path that
crosses the wrist singularity ``q6 = 0``, then a segment pushed 60 % beyond
the reach and back) followed by three differential-IK controllers, each
integrating its own command ``q += dq * dt``:

- ``pinv``: ``dq = J^+ K e`` (no limits);
- ``dls``: ``dq = J^T (J J^T + lambda^2 I)^-1 K e``, lambda = 0.05 (no limits);
- ``controller``: :class:`smoothik.Controller` with the frame task, a damping
  level, and position and velocity limits (the thesis's smooth operator).

Measures per controller: tracking error (position, by FK), largest joint
speed and jerk, ticks outside the joint limits, ticks where the command
stopped (|dq| < 1e-6 rad/s with the target 1 mm away or more) or saturated
(beyond the speed limit for the baselines; scaled or clamped for the
controller), and wall time per step. The manipulability along the stream
and the joint speeds over time are the figures.

Secondary: ``smooth`` against ``smooth`` with ``secondary = manipulability``
on 4R and WAM goals, the mean manipulability of the FK-confirmed answers.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from smoothik import robots
from smoothik.control import Controller, Damping, Frame, PositionLimit, VelocityLimit

DT = 0.01
GAIN = 5.0
SPEED = 2.0
DLS_LAMBDA = 0.05
#: Start and end of the joint path of the stream: joint 6 goes from +0.7 to -0.7 rad.
QA = np.array([0.2, 0.6, 0.1, 1.6, 0.3, 0.7, 0.2])
QB = np.array([-0.3, 0.9, -0.2, 1.2, -0.4, -0.7, -0.3])
SECONDARY_MU = 1.0


def stream(ticks: int) -> np.ndarray:
    """The (ticks, 4, 4) target poses: half through the wrist singularity,
    then out of reach and back."""
    wam = robots.wam()
    half = ticks // 2
    path = [wam.fk(QA + (QB - QA) * s) for s in np.linspace(0, 1, half)]
    end = path[-1]
    out = []
    for s in np.linspace(0, 1, ticks - half):
        p = end.copy()
        p[:3, 3] = end[:3, 3] * (1.0 + 0.6 * np.sin(np.pi * s))
        out.append(p)
    return np.array(path + out)


def _error(pose: np.ndarray, target: np.ndarray) -> np.ndarray:
    """[position; orientation] error of eqs. (3) and (2) in world axes."""
    ep = target[:3, 3] - pose[:3, 3]
    eo = 0.5 * sum(np.cross(pose[:3, c], target[:3, c]) for c in range(3))
    return np.concatenate([ep, eo])


def _baseline(kind: str):
    wam = robots.wam()

    def step(q, target, _dt):
        j = wam.jacobian(q)
        e = GAIN * _error(wam.fk(q), target)
        if kind == "pinv":
            return np.linalg.pinv(j) @ e
        return j.T @ np.linalg.solve(j @ j.T + DLS_LAMBDA**2 * np.eye(6), e)

    return step, None


def _controller():
    wam = robots.wam()
    task = Frame("tool", wam.fk(QA), gain=GAIN)
    ctl = Controller(wam, [[task], [Damping()]], [PositionLimit(), VelocityLimit(SPEED)])

    def step(q, target, dt):
        task.set_target(target)
        return ctl.step(q, dt)

    return step, ctl


def run_one(name: str, targets: np.ndarray) -> dict:
    """One controller along the stream: its series and measures."""
    wam = robots.wam()
    step, ctl = _controller() if name == "controller" else _baseline(name)
    lim = wam.limits
    q = QA.copy()
    qs, dqs, errs, times, saturated = [], [], [], [], 0
    for target in targets:
        t0 = time.perf_counter()
        dq = step(q, target, DT)
        times.append(time.perf_counter() - t0)
        if ctl is not None:
            info = ctl.info
            saturated += info["velocity_scale"] < 1.0 or info["clamped"] > 0
        else:
            saturated += bool(np.abs(dq).max() > SPEED)
        errs.append(np.linalg.norm(target[:3, 3] - wam.fk(q)[:3, 3]))
        q = q + dq * DT
        qs.append(q)
        dqs.append(dq)
    qs, dqs, errs = np.array(qs), np.array(dqs), np.array(errs)
    jerk = np.abs(np.diff(dqs, n=2, axis=0)).max() / DT**2 if len(dqs) > 2 else 0.0
    outside = np.any((qs < lim[:, 0] - 1e-9) | (qs > lim[:, 1] + 1e-9), axis=1)
    stopped = (np.abs(dqs).max(axis=1) < 1e-6) & (errs > 1e-3)
    half = len(targets) // 2
    return {
        "name": name,
        "dq": dqs,
        "manipulability": np.array([wam.manipulability(x) for x in qs]),
        "error_reachable_mean_m": float(errs[:half].mean()),
        "error_reachable_max_m": float(errs[:half].max()),
        "error_mean_m": float(errs.mean()),
        "max_speed": float(np.abs(dqs).max()),
        "max_jerk": float(jerk),
        "limit_violations": int(outside.sum()),
        "stopped": int(stopped.sum()),
        "saturated": int(saturated),
        "step_us": float(np.median(times) * 1e6),
    }


def secondary_rows(goals: int, seed: int) -> list[dict]:
    """Mean manipulability of the FK-confirmed answers of ``smooth`` with and
    without the manipulability secondary task, on the 4R and the WAM."""
    rows = []
    for name, task in (("planar4r", "planar_position"), ("wam", "pose")):
        robot = robots.load(name)
        lim = robot.limits
        rng = np.random.default_rng(seed)
        mid = lim.mean(axis=1)
        qs = mid + rng.uniform(-0.3, 0.3, (goals, robot.dof)) * (lim[:, 1] - lim[:, 0])
        poses = np.array([robot.fk(q) for q in qs])
        for label, params in (
            ("smooth", None),
            ("smooth + manipulability", {"secondary": "manipulability", "mu": SECONDARY_MU}),
        ):
            r = robot.ik_batch(
                poses,
                q0=mid,
                method="smooth",
                task=task,
                params=params,
                max_iter=3000,
                self_collision=False,
            )
            ok = np.asarray(r.converged)
            w = [robot.manipulability(x, task) for x in np.asarray(r.q)[ok]]
            rows.append(
                {
                    "robot": name,
                    "method": label,
                    "solved": int(ok.sum()),
                    "goals": goals,
                    "mean_manipulability": float(np.mean(w)) if w else float("nan"),
                }
            )
    return rows


def run(out: Path, quick: bool, seed: int = 2024) -> dict:
    """The scenario, its figures (written into ``out``) and the secondary rows."""
    targets = stream(200 if quick else 600)
    runs = [run_one(n, targets) for n in ("pinv", "dls", "controller")]
    t = np.arange(len(targets)) * DT
    fig, axes = plt.subplots(len(runs), 1, figsize=(8, 7), sharex=True)
    for ax, r in zip(axes, runs, strict=False):
        ax.plot(t, r["dq"])
        ax.axhline(SPEED, color="k", lw=0.5, ls="--")
        ax.axhline(-SPEED, color="k", lw=0.5, ls="--")
        ax.set_ylabel(f"{r['name']}\ndq [rad/s]")
        ax.set_ylim(-4 * SPEED, 4 * SPEED)
    axes[-1].set_xlabel("time [s] (wrist singularity mid first half; out of reach in the second)")
    fig.tight_layout()
    fig.savefig(out / "teleop_joint_velocities.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for r in runs:
        ax.plot(t, r["manipulability"], label=r["name"])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("w(q) (pose)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "teleop_manipulability.png", dpi=110)
    plt.close(fig)
    return {
        "ticks": len(targets),
        "rows": [{k: v for k, v in r.items() if k not in ("dq", "manipulability")} for r in runs],
        "secondary": secondary_rows(8 if quick else 50, seed),
        "figures": {
            "teleop_velocities": "teleop_joint_velocities.png",
            "teleop_manipulability": "teleop_manipulability.png",
        },
    }


def markdown(result: dict) -> list[str]:
    """The report's "Online control" and "Secondary task" sections."""
    out = [
        "## Online control: a teleoperation stream (WAM, 100 Hz)",
        "",
        f"{result['ticks']} ticks of {DT} s: the first half follows FK of a joint path through "
        "the wrist singularity (q6 = 0), the second pushes the target up to 60 % beyond "
        f"the reach and back. Gain {GAIN} 1/s; speed limit {SPEED} rad/s (enforced by the "
        "controller only). Errors by FK; see `smoothik.bench.teleop`.",
        "",
        "| controller | mean / max error, reachable half (m) | mean error, all (m) "
        "| max speed (rad/s) | max jerk (rad/s³) | ticks outside limits | stopped | saturated "
        "| step (µs, median) |",
        "|---|--:|--:|--:|--:|--:|--:|--:|--:|",
    ]
    for r in result["rows"]:
        out.append(
            f"| `{r['name']}` "
            f"| {r['error_reachable_mean_m']:.2e} / {r['error_reachable_max_m']:.2e} "
            f"| {r['error_mean_m']:.3f} | {r['max_speed']:.3g} | {r['max_jerk']:.3g} "
            f"| {r['limit_violations']} | {r['stopped']} | {r['saturated']} | {r['step_us']:.0f} |"
        )
    f = result["figures"]
    out += ["", f"![joint velocities]({f['teleop_velocities']})", ""]
    out += [f"![manipulability]({f['teleop_manipulability']})", ""]
    out += [
        "## Secondary task in `smooth`: manipulability reached (section 7's future work)",
        "",
        f"`params={{'secondary': 'manipulability', 'mu': {SECONDARY_MU}}}` against the plain "
        "method, from mid-range to random reachable goals; mean Yoshikawa w(q) of the "
        "answers confirmed by FK.",
        "",
        "| robot | method | solved | mean manipulability |",
        "|---|---|--:|--:|",
    ]
    for r in result["secondary"]:
        out.append(
            f"| {r['robot']} | `{r['method']}` | {r['solved']} / {r['goals']} "
            f"| {r['mean_manipulability']:.4g} |"
        )
    return [*out, ""]


def attach(stage: Path, result: dict) -> None:
    """Appends the sections to report.md and the numbers to results.json in ``stage``."""
    md = stage / "report.md"
    md.write_text(md.read_text() + "\n".join(markdown(result)) + "\n")
    path = stage / "results.json"
    data = json.loads(path.read_text())
    data["teleop"] = result
    data.setdefault("figures", {}).update(result["figures"])
    path.write_text(json.dumps(data, indent=1))
