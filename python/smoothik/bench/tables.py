"""Tables 1-4: per-method rates and times from the solve records, beside the
thesis's own numbers (:mod:`smoothik.bench.thesis_data`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothik.bench.run import Record
from smoothik.bench.thesis_data import THESIS_NAMES, THESIS_TABLES

#: The four tables: (id, robot, start, caption).
TABLES = (
    ("table1", "planar4r", "zero", "Table 1: 4R planar, start q = 0"),
    ("table2", "planar4r", "random", "Table 2: 4R planar, random valid starts"),
    ("table3", "wam", "zero", "Table 3: WAM, start q = 0, 6-D pose goals"),
    ("table4", "wam", "random", "Table 4: WAM, random valid starts (empty in the thesis)"),
)


@dataclass(frozen=True)
class Row:
    """One method's row: rates in %, times in µs, mean iterations."""

    method: str
    count: int
    solved: float
    within: float
    within_turns: float
    mean_all: float
    mean_solved: float
    mean_within: float
    median: float
    p95: float
    iterations: float


def _mean(values: np.ndarray) -> float:
    return float(np.mean(values)) if len(values) else float("nan")


def summarise(records: list[Record], method: str) -> Row:
    """The row of ``method`` over its records."""
    mine = [r for r in records if r.method == method]
    t = np.array([r.time_us for r in mine])
    solved = np.array([r.solved for r in mine], bool)
    within = np.array([r.solved_within_limits for r in mine], bool)
    turns = np.array([r.solved_within_turns for r in mine], bool)
    return Row(
        method=method,
        count=len(mine),
        solved=100.0 * solved.mean(),
        within=100.0 * within.mean(),
        within_turns=100.0 * turns.mean(),
        mean_all=_mean(t),
        mean_solved=_mean(t[solved]),
        mean_within=_mean(t[within]),
        median=float(np.median(t)),
        p95=float(np.percentile(t, 95)),
        iterations=_mean(np.array([r.iterations for r in mine], float)),
    )


def rows_of(records: list[Record], methods: list[str]) -> list[Row]:
    """Rows of every method in ``methods`` that has records."""
    present = {r.method for r in records}
    return [summarise(records, m) for m in methods if m in present]


def _cell(x: float | None, digits: int = 1) -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "-"
    return f"{x:.{digits}f}"


def markdown(table_id: str, rows: list[Row]) -> str:
    """The table as markdown: ours, then the thesis's numbers (ms) in brackets."""
    thesis = THESIS_TABLES[table_id]
    head = (
        "| method | % solved | % solved within limits | % within mod 2π | mean µs (all) "
        "| mean µs (solved) | mean µs (within) | median µs | p95 µs | mean iter. "
        "| thesis: % sol. / % within / ms all / ms sol. / ms within |\n"
        "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|---|\n"
    )
    lines = []
    for r in rows:
        t = thesis.get(r.method)
        theirs = " / ".join(_cell(x) for x in t) if t else "-"
        name = f"`{r.method}` ({THESIS_NAMES.get(r.method, 'ours')})"
        lines.append(
            f"| {name} | {r.solved:.1f} | {r.within:.1f} | {r.within_turns:.1f} "
            f"| {_cell(r.mean_all)} "
            f"| {_cell(r.mean_solved)} | {_cell(r.mean_within)} | {_cell(r.median)} "
            f"| {_cell(r.p95)} | {_cell(r.iterations)} | {theirs} |"
        )
    return head + "\n".join(lines) + "\n"


def as_json(table_id: str, rows: list[Row]) -> list[dict]:
    """Rows as dicts with the thesis's numbers beside ours (None where absent)."""
    thesis = THESIS_TABLES[table_id]
    out = []
    for r in rows:
        d = {
            k: (None if isinstance(v, float) and not np.isfinite(v) else v)
            for k, v in r.__dict__.items()
        }
        t = thesis.get(r.method)
        keys = ("solved", "within", "mean_all_ms", "mean_solved_ms", "mean_within_ms")
        d["thesis"] = dict(zip(keys, t, strict=False)) if t else None
        out.append(d)
    return out
