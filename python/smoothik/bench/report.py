"""Runs the whole benchmark and writes the report folder: report.md,
results.json, results.csv (one row per solve) and the PNGs.

Everything is written into a hidden sibling folder first and moved to the
output folder only at the end, so an interrupted run never leaves a report
that looks complete; what may be replaced there is decided by
:mod:`smoothik.bench.output` (only what an earlier run's manifest lists)."""

from __future__ import annotations

import csv
import json
import os
import platform
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib
import numpy as np

import smoothik as sik
from smoothik import robots
from smoothik.bench import claims, figures, output, sensitivity, tables, teleop, trajectory
from smoothik.bench.goals import make_problems
from smoothik.bench.markdown import write_markdown
from smoothik.bench.run import Settings, run_table

ROBOTS = ("planar4r", "wam")
#: Methods whose joints Figures 48-54 draw (the thesis plots the limit-handling ones).
JOINT_FIGURE_METHODS = (
    "weighting",
    "clamping",
    "cont_tp_clamping",
    "cont_tp_clamping_sf",
    "smooth",
    "auto",
)


class BenchError(Exception):
    """A bad option (unknown robot or method, bad count, unwritable folder)."""


@dataclass
class Options:
    """What ``smoothik bench`` runs."""

    robots: list[str] = field(default_factory=lambda: list(ROBOTS))
    methods: list[str] | None = None
    goals: int = 1000
    seed: int = 2024
    settings: Settings = field(default_factory=Settings)
    out: Path = Path("report")
    quick: bool = False
    progress: bool = True


def known_methods() -> dict[str, dict]:
    """The registered methods by id."""
    return {m["id"]: m for m in sik.methods()}


def validate(opts: Options) -> list[str]:
    """Checks the options; returns the methods to run (all by default)."""
    bad = [r for r in opts.robots if r not in ROBOTS]
    if bad or not opts.robots:
        raise BenchError(
            f"unknown robot(s) {', '.join(bad) or '(none)'}; valid: " + ", ".join(ROBOTS)
        )
    known = known_methods()
    methods = list(known) if opts.methods is None else list(opts.methods)
    bad = [m for m in methods if m not in known]
    if bad or not methods:
        raise BenchError(
            f"unknown method(s) {', '.join(bad) or '(none)'}; valid: " + ", ".join(known)
        )
    if opts.goals <= 0:
        raise BenchError(f"the goal count must be positive, got {opts.goals}")
    return methods


#: The 6R closed forms (issue 15) and the families each applies to.
SIX_R_METHODS = {
    "analytic": ("ur", "spherical_wrist", "srs", "panda"),
    "ur_analytic": ("ur",),
    "spherical_wrist_analytic": ("spherical_wrist",),
    "srs_analytic": ("srs",),
    "panda_analytic": ("panda",),
}


def methods_for(robot_name: str, methods: list[str]) -> list[str]:
    """The methods that apply to a robot (the WAM's analytic ones only to the
    WAM, the 6R closed forms only to a robot of their family)."""
    family = (
        sik.robots.load(robot_name).analytic_family if robot_name in sik.robots.names() else None
    )
    return [
        m
        for m in methods
        if (robot_name == "wam" or not m.startswith("wam_"))
        and (m not in SIX_R_METHODS or family in SIX_R_METHODS[m])
    ]


def environment() -> dict:
    """Machine and versions, for the report."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        ).stdout.strip()
    except OSError:
        commit = ""
    return {
        "machine": platform.machine(),
        "processor": platform.processor() or "unknown",
        "platform": platform.platform(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "matplotlib": matplotlib.__version__,
        "smoothik": sik.__version__,
        "git_commit": commit or "unknown",
    }


def _stage(out: Path) -> Path:
    """Checks ``out`` before the run and makes the folder the report goes to first."""
    try:
        return output.stage(out)
    except output.OutputError as err:
        raise BenchError(str(err)) from err


def _publish(stage: Path, out: Path) -> None:
    try:
        output.publish(stage, out)
    except output.OutputError as err:
        raise BenchError(str(err)) from err


def run_tables(opts: Options, methods: list[str]) -> tuple[dict, list]:
    """Tables 1-4 for the chosen robots: rows by table and method, all records."""
    goals = 50 if opts.quick else opts.goals
    rows, records = {}, []
    for table_id, robot_name, start, _ in tables.TABLES:
        if robot_name not in opts.robots:
            continue
        robot = robots.load(robot_name)
        problems = make_problems(robot, goals, opts.seed, start)
        ms = methods_for(robot_name, methods)
        recs = run_table(robot, ms, problems, opts.settings, table_id, opts.progress)
        records += recs
        rows[table_id] = {r.method: r for r in tables.rows_of(recs, ms)}
    return rows, records


def run_bench(opts: Options) -> Path:
    """Runs everything in ``opts`` and writes the report folder; returns it."""
    methods = validate(opts)
    stage = _stage(opts.out)
    try:
        started = time.perf_counter()
        rows, records = run_tables(opts, methods)
        sens = sensitivity.for_bench(opts, methods)
        pngs: dict[str, str] = {}
        traj = None
        if "planar4r" in opts.robots:
            pngs.update(figures.scenario_figures(stage, methods_for("planar4r", methods)))
        if "wam" in opts.robots:
            traj = trajectory.run_trajectory(
                robots.wam(), methods_for("wam", methods), opts.settings, opts.progress
            )
            pngs.update(figures.trajectory_figures(stage, traj, list(JOINT_FIGURE_METHODS)))
        cond, cond_summary = figures.condition_figures(stage)
        pngs.update(cond)
        for draw in (figures.filter_figure, figures.activation_figure, figures.criteria_figures):
            pngs.update(draw(stage))
        checks = claims.table_claims(rows, sens)
        if "planar4r" in opts.robots and {"transpose", "pinv"} <= set(methods):
            checks.append(claims.chatter_claim())
        if "planar4r" in opts.robots and {"smooth", "cont_tp_clamping_sf"} <= set(methods):
            checks.append(claims.figure45_claim())
        if traj is not None:
            checks += claims.trajectory_claims({r.method: r for r in traj["rows"]})
        info = {
            "options": _options_json(opts, methods),
            "environment": environment(),
            "runtime_s": time.perf_counter() - started,
        }
        write_markdown(
            stage / "report.md", info, rows, traj, checks, pngs, cond_summary, known_methods(), sens
        )
        _write_json(stage / "results.json", info, rows, traj, checks, pngs, cond_summary, sens)
        _write_csv(stage / "results.csv", records)
        if "wam" in opts.robots:
            teleop.attach(stage, teleop.run(stage, opts.quick, opts.seed))
        _publish(stage, opts.out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    return opts.out


def _options_json(opts: Options, methods: list[str]) -> dict:
    s = opts.settings
    return {
        "robots": opts.robots,
        "methods": methods,
        "goals": 50 if opts.quick else opts.goals,
        "seed": opts.seed,
        "tol_position_m": s.tol,
        "tol_orientation_rad": s.tol_orientation,
        "max_iter": s.max_iter,
        "quick": opts.quick,
        "missing_auto": "auto" not in methods,
    }


def _write_json(path, info, rows, traj, checks, pngs, cond_summary, sens=None) -> None:
    data = {
        **info,
        "tables": {t: tables.as_json(t, list(r.values())) for t, r in rows.items()},
        "trajectory": trajectory.as_json(traj) if traj else None,
        "claims": [c.as_dict() for c in checks],
        "figures": pngs,
        "condition_numbers": cond_summary,
        "sensitivity": sensitivity.as_json(sens) if sens else None,
    }
    path.write_text(json.dumps(_clean(data), indent=1, allow_nan=False))


def _clean(x):
    """JSON-safe copy: numpy scalars to Python, non-finite floats to None."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        x = x.item()
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def _write_csv(path, records) -> None:
    with open(path, "w", newline="") as f:
        fields = list(records[0].as_dict()) if records else ["table"]
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in records:
            w.writerow(r.as_dict())
