"""Rows, tables and the run's header (machine, load, versions) of the MBM report."""

from __future__ import annotations

import platform
import subprocess
import sys
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import numpy as np
from cases import Verdict

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "peers"))

from harness.report import cpu_model, load_average  # noqa: E402

PACKAGES = ("numpy", "pyyaml", "coal", "pytracik", "pin", "pin-pink", "daqp", "qpsolvers")


@dataclass
class Row:
    """One solver on one robot's scenario."""

    robot: str
    scenario: str
    solver: str
    names: list[str] = field(default_factory=list)
    verdicts: list[Verdict] = field(default_factory=list)
    times_ns: list[int] = field(default_factory=list)
    calls: list[int] = field(default_factory=list)
    rejected: list[int] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)
    batch_per_s: float | None = None
    batch_success: int | None = None
    rust_ns: list[int] | None = None

    def add(self, name: str, verdict: Verdict, ns: int, answer) -> None:
        """One problem's judged ``answer`` (solvers.Answer) and its time."""
        self.names.append(name)
        self.verdicts.append(verdict)
        self.times_ns.append(ns)
        self.calls.append(answer.calls)
        self.rejected.append(answer.rejected)
        self.reasons.append(answer.reason)

    @property
    def n(self) -> int:
        return len(self.verdicts)

    @property
    def success(self) -> int:
        return sum(v.success for v in self.verdicts)

    @property
    def false_negatives(self) -> int:
        return sum(v.proxy_false_negative for v in self.verdicts)

    def to_json(self, problems: bool = True) -> dict:
        """The row's figures (times in µs) and, with ``problems``, each problem's."""
        med, p99 = _quantiles_us(self.times_ns)
        rmed, rp99 = _quantiles_us(self.rust_ns)
        out = {
            "robot": self.robot,
            "scenario": self.scenario,
            "solver": self.solver,
            "problems": self.n,
            "success": self.success,
            "failures": self.failures(),
            "median_us_python": med,
            "p99_us_python": p99,
            "median_us_rust": rmed,
            "p99_us_rust": rp99,
            "calls_per_problem": float(np.mean(self.calls)) if self.calls else None,
            "batch_solves_per_s": self.batch_per_s,
            "batch_success": self.batch_success,
            "proxy_false_negatives": self.false_negatives,
        }
        if problems:
            out["per_problem"] = [
                {
                    "problem": name,
                    "success": v.success,
                    "answered": v.answered,
                    "position_error": _finite(v.position_error),
                    "orientation_error": _finite(v.orientation_error),
                    "within_limits": v.within_limits,
                    "proxy_free": v.proxy_free,
                    "exact_free": v.exact_free,
                    "exact_hits": [list(h) for h in v.exact_hits],
                    "us": ns / 1e3,
                    "calls": calls,
                    "rejected": rejected,
                    "reason": reason,
                }
                for name, v, ns, calls, rejected, reason in zip(
                    self.names,
                    self.verdicts,
                    self.times_ns,
                    self.calls,
                    self.rejected,
                    self.reasons,
                    strict=False,
                )
            ]
        return out

    def failures(self) -> str:
        """Why the failures failed: no answer, pose, limits, proxies, mesh."""
        parts = {
            "no answer": sum(not v.answered for v in self.verdicts),
            "pose": sum(v.answered and not v.reached for v in self.verdicts),
            "limits": sum(v.answered and not v.within_limits for v in self.verdicts),
            "proxies": sum(v.answered and not v.proxy_free for v in self.verdicts),
            "mesh": sum(v.answered and not v.exact_free for v in self.verdicts),
        }
        return ", ".join(f"{k} {c}" for k, c in parts.items() if c) or "-"


def us(ns: float) -> str:
    x = ns / 1e3
    return f"{x:,.1f}" if x < 100 else f"{x:,.0f}"


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _quantiles_us(ns: list[int] | None) -> tuple[float | None, float | None]:
    if not ns:
        return None, None
    a = np.asarray(ns, dtype=float) / 1e3
    return float(np.median(a)), float(np.percentile(a, 99))


def quantiles(ns: list[int] | None) -> tuple[str, str]:
    if not ns:
        return "-", "-"
    a = np.asarray(ns, dtype=float)
    return us(float(np.median(a))), us(float(np.percentile(a, 99)))


HEAD = (
    "| robot | scenario | solver | success | failures (no answer, pose, limits, proxies, mesh) "
    "| median µs (Python) | p99 µs (Python) | median µs (Rust) | p99 µs (Rust) "
    "| calls / problem | batch solves/s (2 threads) | proxy false negatives |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|"
)


def row_line(row: Row) -> str:
    med, p99 = quantiles(row.times_ns)
    rmed, rp99 = quantiles(row.rust_ns)
    batch = "-"
    if row.batch_per_s is not None:
        batch = f"{row.batch_per_s:,.0f} ({row.batch_success}/{row.n})"
    cells = [
        row.robot,
        row.scenario,
        row.solver,
        f"{row.success}/{row.n} ({100 * row.success / max(row.n, 1):.1f} %)",
        row.failures(),
        med,
        p99,
        rmed,
        rp99,
        f"{np.mean(row.calls):.2f}" if row.calls else "-",
        batch,
        str(row.false_negatives),
    ]
    return "| " + " | ".join(cells) + " |"


def merged(rows: list[Row], robot: str, solver: str) -> Row:
    """All scenarios of one robot and solver as one row (times pooled)."""
    out = Row(robot, "all", solver)
    rust: list[int] = []
    batch_t, batch_ok = 0.0, 0
    for r in rows:
        if r.robot != robot or r.solver != solver:
            continue
        out.names += r.names
        out.verdicts += r.verdicts
        out.times_ns += r.times_ns
        out.calls += r.calls
        out.rejected += r.rejected
        out.reasons += r.reasons
        rust += r.rust_ns or []
        if r.batch_per_s:
            batch_t += r.n / r.batch_per_s
            batch_ok += r.batch_success or 0
    out.rust_ns = rust or None
    if batch_t:
        out.batch_per_s, out.batch_success = out.n / batch_t, batch_ok
    return out


def version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


def git_commit(root: Path) -> str:
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
        ).stdout.strip()
        return out + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def header_lines(root: Path, start_load: str, argv: list[str]) -> list[str]:
    import os

    import smoothik

    so = Path(smoothik._core.__file__).name
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return [
        f"- command: `{' '.join(argv)}`",
        f"- CPU: {cpu_model()}, {os.cpu_count()} logical cores ({affinity} usable); "
        f"{platform.platform()}",
        f"- load average (1, 5, 15 min) at the start: {start_load}; at the end: {load_average()} "
        "(a machine shared with other jobs: idle figures would be lower; compare rows of one run)",
        f"- smoothik {version('smoothik')} at commit {git_commit(root)} ({so}); Python "
        f"{platform.python_version()}; " + ", ".join(f"{p} {version(p)}" for p in PACKAGES),
        "- data: vamp-planner 0.6.4 sdist (Apache-2.0), resources/{panda,ur5}: MotionBenchMaker",
    ]
