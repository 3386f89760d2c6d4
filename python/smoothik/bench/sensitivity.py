"""Parameter sensitivity of Table 3: ``smooth`` and ``cont_tp_clamping`` on the
WAM from q = 0 over the settings section 6 does not state: the activation band
width beta (eq. (28)), the joint-limit gain lambda_jl, ``smooth``'s gamma_max and
the form of the joint-limit task e1 (``joint_limit_error``: ``centred``, our
default, or ``printed``, e1 = -lambda_jl theta as the thesis writes it).

The goals are the first goals of Table 3 (same seed, so the same poses); each
cell is one batch of solves (``Robot.ik_batch``) under Table 3's protocol (the
bench's tolerances and iteration cap, no stall rule), every answer checked by
independent FK as in the tables. A cell *matches* a thesis number when it is
within :data:`SIGMAS` standard errors of it: the standard error of the
difference of two binomial shares, ours over the cell's goals and the
thesis's over its :data:`THESIS_GOALS` goals, at the thesis's share."""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import product

import numpy as np

import smoothik as sik
from smoothik import robots
from smoothik._core import Robot
from smoothik.bench.goals import Problem, make_problems, task_of
from smoothik.bench.run import Settings, fk_check
from smoothik.bench.thesis_data import TABLE3
from smoothik.progress import Progress

#: The two methods of the grid, and the thesis's (% solved, % within limits) of each.
METHODS = ("smooth", "cont_tp_clamping")
THESIS = {m: (TABLE3[m][0], TABLE3[m][1]) for m in METHODS}
#: Goals per thesis table (section 6.1: "1000 different goal positions").
THESIS_GOALS = 1000
#: Goals per cell in the full run (the first goals of Table 3), and under ``--quick``.
GRID_GOALS = 500
QUICK_GOALS = 50
#: A cell matches within this many standard errors.
SIGMAS = 2.0
#: The grid's values; gamma_max applies to ``smooth`` only.
FULL_GRID = {
    "beta": (0.05, 0.1, 0.2),
    "lambda_jl": (0.1, 0.3, 0.5),
    "gamma_max": (0.2, math.pi / 4),
    "joint_limit_error": ("centred", "printed"),
}
#: The reduced grid of ``--quick``.
QUICK_GRID = {
    "beta": (0.05, 0.2),
    "lambda_jl": (0.1, 0.5),
    "gamma_max": (math.pi / 4,),
    "joint_limit_error": ("centred", "printed"),
}
#: The values the thesis's text gives: beta of Figure 29, the low end of its
#: lambda_jl "0.1 to 0.5", Buss and Kim's gamma_max, e1 as printed.
TEXT_VALUES = {
    "beta": 0.2,
    "lambda_jl": 0.1,
    "gamma_max": math.pi / 4,
    "joint_limit_error": "printed",
}
#: The parameters a shared setting fixes for every method that takes them.
SHARED = ("beta", "lambda_jl", "joint_limit_error")


@dataclass(frozen=True)
class Cell:
    """One method at one setting: goal count and FK-checked counts."""

    method: str
    params: dict
    goals: int
    solved: int
    within: int

    @property
    def solved_pct(self) -> float:
        """% of the goals solved (independent FK)."""
        return 100.0 * self.solved / self.goals

    @property
    def within_pct(self) -> float:
        """% of the goals solved with every joint within its limits."""
        return 100.0 * self.within / self.goals


def sigma(thesis_pct: float, goals: int) -> float:
    """Standard error (percentage points) of our share minus the thesis's, at
    the thesis's share, with ``goals`` of ours and :data:`THESIS_GOALS` of theirs."""
    p = thesis_pct / 100.0
    return 100.0 * math.sqrt(p * (1.0 - p) * (1.0 / goals + 1.0 / THESIS_GOALS))


def matches(cell: Cell) -> tuple[bool, bool]:
    """Whether the cell's % solved and % within limits are within
    :data:`SIGMAS` standard errors of the thesis's numbers for its method."""
    ts, tw = THESIS[cell.method]
    return (
        abs(cell.solved_pct - ts) <= SIGMAS * sigma(ts, cell.goals),
        abs(cell.within_pct - tw) <= SIGMAS * sigma(tw, cell.goals),
    )


def settings_of(method: str, grid: dict) -> list[dict]:
    """Every setting of ``grid`` that ``method`` takes (gamma_max: smooth only)."""
    names = [k for k in grid if k != "gamma_max" or method == "smooth"]
    return [dict(zip(names, values, strict=False)) for values in product(*(grid[k] for k in names))]


def accepted(method: str, params: dict) -> dict:
    """The entries of ``params`` that ``method`` has as parameters."""
    own = next(m["params"] for m in sik.methods() if m["id"] == method)
    return {k: v for k, v in params.items() if k in own}


def solve_cell(
    robot: Robot, method: str, params: dict, problems: list[Problem], settings: Settings
) -> Cell:
    """Solves every problem with ``method`` at ``params`` in one batch and
    counts the answers that independent FK confirms (and that are within limits)."""
    result = robot.ik_batch(
        np.array([p.goal for p in problems]),
        self_collision=False,
        q0=np.array([p.q0 for p in problems]),
        method=method,
        task=task_of(robot),
        tol=settings.tol,
        tol_orientation=settings.tol_orientation,
        max_iter=settings.max_iter,
        stall_window=settings.stall_window,
        params=params,
    )
    solved = within = 0
    for problem, q in zip(problems, result.q, strict=False):
        ok = fk_check(robot, problem.goal, q, settings)[0]
        solved += ok
        within += ok and bool(robot.within_limits(q))
    return Cell(method, dict(params), len(problems), solved, within)


def _score(cells: tuple[Cell, ...]) -> float:
    """Sum of squared z-scores of the cells' % solved against the thesis."""
    return sum(
        ((c.solved_pct - THESIS[c.method][0]) / sigma(THESIS[c.method][0], c.goals)) ** 2
        for c in cells
    )


def best_pair(cells: list[Cell]) -> tuple[Cell, Cell]:
    """The (smooth, cont_tp_clamping) cells of one shared setting that together
    come closest to the thesis's two numbers."""
    ctpc = {tuple(c.params[k] for k in SHARED): c for c in cells if c.method == METHODS[1]}
    pairs = [(s, ctpc[tuple(s.params[k] for k in SHARED)]) for s in cells if s.method == METHODS[0]]
    return min(pairs, key=_score)


def for_bench(opts, methods: list[str]) -> dict | None:
    """The grid as ``smoothik bench`` runs it (``opts``: its Options), or None
    unless the WAM and both grid methods are run: the first
    ``min(goals, GRID_GOALS)`` goals of Table 3 (:data:`QUICK_GOALS` and
    :data:`QUICK_GRID` under ``--quick``); the methods re-run at the best
    setting are the other ``methods`` taking beta, lambda_jl or e1."""
    if "wam" not in opts.robots or not set(METHODS) <= set(methods):
        return None
    wam = robots.wam()
    count = QUICK_GOALS if opts.quick else min(opts.goals, GRID_GOALS)
    problems = make_problems(wam, count, opts.seed, "zero")
    refit = [m for m in methods if m not in METHODS and accepted(m, dict.fromkeys(SHARED))]
    return run_sensitivity(wam, problems, opts.settings, opts.quick, refit, opts.progress)


def run_sensitivity(
    robot: Robot,
    problems: list[Problem],
    settings: Settings,
    quick: bool,
    refit: list[str],
    progress: bool = True,
) -> dict:
    """The grid on ``problems`` (Table 3's first goals), then the methods in
    ``refit`` (other Table 3 methods taking beta, lambda_jl or e1) re-run at
    the best-fitting shared setting, for the claims."""
    grid = QUICK_GRID if quick else FULL_GRID
    work = [(m, s) for m in METHODS for s in settings_of(m, grid)]
    defaults = {m["id"]: m["params"] for m in sik.methods()}
    cells = []
    with Progress(len(work) + len(refit), "sensitivity (WAM)", progress, unit="cells") as bar:
        for method, params in work:
            cells.append(solve_cell(robot, method, params, problems, settings))
            bar.step()
        best = best_pair(cells)
        shared = {k: best[0].params[k] for k in SHARED}
        others = []
        for method in refit:
            others.append(solve_cell(robot, method, accepted(method, shared), problems, settings))
            bar.step()
    return {
        "grid": grid,
        "goals": len(problems),
        "cells": cells,
        "best": best,
        "refit": others,
        "defaults": {m: accepted(m, defaults[m]) for m in METHODS},
    }


def value_text(x) -> str:
    """A parameter value as the report prints it (π/4 by name)."""
    if isinstance(x, str):
        return x
    return "π/4" if abs(x - math.pi / 4) < 1e-12 else f"{x:g}"


def _setting(params: dict) -> str:
    return ", ".join(f"{k} = {value_text(v)}" for k, v in params.items())


def _is_default(cell: Cell, defaults: dict) -> bool:
    d = defaults[cell.method]
    return all(
        (v == d[k]) if isinstance(v, str) else abs(v - d[k]) < 1e-12 for k, v in cell.params.items()
    )


def _matching_values(cells: list[Cell], grid: dict) -> str:
    """The grid values the matching cells share, where they narrow the grid."""
    out = []
    for k, values in grid.items():
        if k not in cells[0].params:
            continue
        seen = [value_text(v) for v in values if any(c.params[k] == v for c in cells)]
        if len(seen) == 1:
            out.append(f"{k} = {seen[0]}")
        elif len(seen) < len(values):
            out.append(f"{k} in {{{', '.join(seen)}}}")
    return "all with " + ", ".join(out) if out else "across every value of each parameter"


def findings(result: dict) -> list[str]:
    """What the grid says about the thesis's settings, computed from the cells."""
    cells, grid, best = result["cells"], result["grid"], result["best"]
    out = []
    for method in METHODS:
        mine = [c for c in cells if c.method == method]
        hit = [c for c in mine if all(matches(c))]
        ts = THESIS[method][0]
        if hit:
            out.append(
                f"`{method}` comes within {SIGMAS:g} σ of the thesis's {ts} % in {len(hit)} "
                f"of {len(mine)} cells, {_matching_values(hit, grid)}."
            )
        else:
            near = min(mine, key=lambda c: abs(c.solved_pct - ts))
            out.append(
                f"`{method}` comes within {SIGMAS:g} σ of the thesis's {ts} % in none of its "
                f"{len(mine)} cells; the closest is {near.solved_pct:.1f} % "
                f"({_setting(near.params)})."
            )
        gap = _form_gap(mine)
        if gap:
            out.append(
                f"`{method}`, centred minus printed e1: {gap[0]:+.1f} points of % solved on "
                f"average over the paired cells ({gap[1]:+.1f} to {gap[2]:+.1f})."
            )
    both = all(matches(best[0])) and all(matches(best[1]))
    shared = _setting({k: best[0].params[k] for k in SHARED})
    fit = (
        f"{best[0].solved_pct:.1f} % and {best[1].solved_pct:.1f} % "
        f"(thesis {THESIS['smooth'][0]} % and {THESIS['cont_tp_clamping'][0]} %)"
    )
    if both:
        out.append(
            f"One shared setting fits both thesis numbers: {shared}, smooth gamma_max = "
            f"{value_text(best[0].params['gamma_max'])}, giving {fit}; the thesis's Table 3 is "
            "consistent with one setting of these parameters."
        )
    else:
        out.append(
            f"No shared setting of beta, lambda_jl and e1 in the grid fits both thesis numbers "
            f"within {SIGMAS:g} σ; the closest ({shared}, smooth gamma_max = "
            f"{value_text(best[0].params['gamma_max'])}) gives {fit}. So Table 3's two rows cannot "
            "both be reproduced with one setting from this grid: the thesis ran the two methods "
            "with different settings, with values outside the grid, or with something else its "
            "text does not state."
        )
    text = [c for c in cells if all(c.params.get(k, v) == v for k, v in TEXT_VALUES.items())]
    if len({c.method for c in text}) == 2:
        out.append(
            "At the values the text gives (beta = 0.2 of Figure 29, lambda_jl = 0.1, the low "
            "end of its 0.1 to 0.5, gamma_max = π/4 of Buss and Kim, e1 as printed): "
            + ", ".join(f"`{c.method}` {c.solved_pct:.1f} %" for c in text)
            + "."
        )
    return out


def _without_form(cell: Cell) -> tuple:
    return tuple((k, v) for k, v in cell.params.items() if k != "joint_limit_error")


def _form_gap(cells: list[Cell]) -> tuple[float, float, float] | None:
    """Mean, min and max of % solved centred minus printed over paired cells."""
    form = "joint_limit_error"
    printed = {_without_form(c): c for c in cells if c.params[form] == "printed"}
    gaps = [
        c.solved_pct - printed[_without_form(c)].solved_pct
        for c in cells
        if c.params[form] == "centred" and _without_form(c) in printed
    ]
    return (float(np.mean(gaps)), min(gaps), max(gaps)) if gaps else None


def markdown(result: dict) -> list[str]:
    """The report's "Parameter sensitivity" section."""
    n = result["goals"]
    s = {m: (sigma(THESIS[m][0], n), sigma(THESIS[m][1], n)) for m in METHODS}
    out = [
        "## Parameter sensitivity (Table 3: smooth and cont_tp_clamping)",
        "",
        "The settings section 6 does not state, on the WAM from q = 0 under Table 3's "
        "protocol: the first goals of Table 3, each cell one `Robot.ik_batch` of solves "
        "checked by independent FK (see `smoothik.bench.sensitivity`). e1 is `centred` "
        "(-lambda_jl (theta - theta_mid), our default) or `printed` (-lambda_jl theta, as the "
        f"thesis writes it). A number matches the thesis's when within {SIGMAS:g} σ, σ the "
        "standard error of the difference of two binomial shares (ours over the cell's goals, "
        f"the thesis's over its {THESIS_GOALS}) at the thesis's share.",
        "",
        f"{n} goals per cell; {SIGMAS:g} σ is "
        + "; ".join(f"{SIGMAS * s[m][0]:.1f} points at `{m}`'s {THESIS[m][0]} %" for m in METHODS)
        + ". ✓ marks a number within it; **bold** rows are the defaults.",
        "",
        "| method | beta | lambda_jl | gamma_max | e1 | % solved | % within limits "
        "| thesis % solved / % within | matches thesis |",
        "|---|--:|--:|--:|---|--:|--:|--:|---|",
    ]
    for c in result["cells"]:
        ms, mw = matches(c)
        b = "**" if _is_default(c, result["defaults"]) else ""
        v = {k: value_text(x) for k, x in c.params.items()}
        ts, tw = THESIS[c.method]
        out.append(
            f"| {b}`{c.method}`{b} | {v['beta']} | {v['lambda_jl']} | {v.get('gamma_max', '-')} "
            f"| {v['joint_limit_error']} | {c.solved_pct:.1f}{' ✓' if ms else ''} "
            f"| {c.within_pct:.1f}{' ✓' if mw else ''} | {ts} / {tw} "
            f"| {'yes' if ms and mw else 'no'} |"
        )
    out += ["", *[f"- {line}" for line in findings(result)], ""]
    return out


def as_json(result: dict) -> dict:
    """The grid for results.json."""

    def cell(c: Cell) -> dict:
        ms, mw = (None, None) if c.method not in THESIS else matches(c)
        return {
            "method": c.method,
            "params": c.params,
            "goals": c.goals,
            "solved": c.solved_pct,
            "within": c.within_pct,
            "thesis": THESIS.get(c.method),
            "matches_solved": ms,
            "matches_within": mw,
        }

    return {
        "goals": result["goals"],
        "sigmas": SIGMAS,
        "thesis_goals": THESIS_GOALS,
        "cells": [cell(c) for c in result["cells"]],
        "best": [cell(c) for c in result["best"]],
        "refit": [cell(c) for c in result["refit"]],
        "findings": findings(result),
    }
