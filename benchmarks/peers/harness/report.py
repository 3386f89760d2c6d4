"""Summaries of checked answers and the Markdown report: machine, versions, settings, tables."""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass
from importlib import metadata

import numpy as np

from .goals import Verdict


@dataclass(frozen=True)
class Row:
    """One line of a robot's table: a solver under one seed mode."""

    solver: str
    mode: str
    solved: int
    goals: int
    valid: int
    reached: int
    answered_invalid: int
    out_of_limits: int
    times_us: np.ndarray
    batch_per_s: float | None
    batch_valid: int | None


def summarise(
    solver: str,
    mode: str,
    verdicts: list[Verdict],
    times_ns: np.ndarray,
    goals: int,
    batch_ns: int | None = None,
    batch_verdicts: list[Verdict] | None = None,
) -> Row:
    """Counts of the checked answers and the per-solve times [us] of one run."""
    return Row(
        solver=solver,
        mode=mode,
        solved=len(verdicts),
        goals=goals,
        valid=sum(v.valid for v in verdicts),
        reached=sum(v.answered and v.reached for v in verdicts),
        answered_invalid=sum(v.answered and not v.valid for v in verdicts),
        out_of_limits=sum(v.answered and v.reached and not v.within_limits for v in verdicts),
        times_us=np.asarray(times_ns, dtype=float) / 1e3,
        batch_per_s=(goals / (batch_ns / 1e9)) if batch_ns else None,
        batch_valid=sum(v.valid for v in batch_verdicts) if batch_verdicts is not None else None,
    )


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine_lines(start_load: str) -> list[str]:
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return [
        f"- CPU: {cpu_model()}, {os.cpu_count()} logical cores ({affinity} usable)",
        f"- OS: {platform.platform()}",
        f"- Python {platform.python_version()}, numpy {metadata.version('numpy')}",
        f"- load average (1, 5, 15 min) at the start: {start_load}; at the end: {load_average()}"
        " (other jobs share this machine: see the caveats in README.md)",
    ]


def load_average() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def _pct(k: int, n: int) -> str:
    return f"{100.0 * k / n:.1f}" if n else "-"


def _us(x: float) -> str:
    return f"{x:,.1f}" if x < 100 else f"{x:,.0f}"


def row_line(row: Row) -> str:
    t = row.times_us
    solved = f"{row.solved}" if row.solved == row.goals else f"{row.solved} of {row.goals} (cap)"
    timing = (
        [_us(np.median(t)), _us(np.mean(t)), _us(np.percentile(t, 99))] if t.size else ["-"] * 3
    )
    per_s = f"{1e6 / np.mean(t):,.0f}" if t.size else "-"
    if row.batch_per_s is None:
        batch = "-"
    else:
        batch = f"{row.batch_per_s:,.0f} ({_pct(row.batch_valid or 0, row.goals)}% valid)"
    cells = [
        row.solver,
        row.mode,
        solved,
        _pct(row.valid, row.solved),
        _pct(row.reached, row.solved),
        str(row.answered_invalid),
        str(row.out_of_limits),
        *timing,
        per_s,
        batch,
    ]
    return "| " + " | ".join(cells) + " |"


TABLE_HEAD = [
    "| solver | seed | goals | valid % | reached % | answered, invalid | reached, out of limits "
    "| median us | mean us | p99 us | solves/s (loop) | batch solves/s |",
    "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
]

LEGEND = [
    "valid: the harness's FK puts the tip within the tolerance of the goal AND every joint is "
    "within its URDF limits. reached: within the tolerance, limits aside (a solver that says it "
    "failed counts as not reached). answered, invalid: the solver returned an answer (it claimed "
    "success, or it has no failure flag) that fails the check. Times are per call, on one thread, "
    "over every goal of the run, failures included; solves/s (loop) = 1 / mean. batch solves/s: "
    "the solver's own batch API over the whole goal set, with its default threads.",
]
