"""The report.md text: settings and environment, Tables 1-4 beside the
thesis, the trajectory table, the claims and every figure."""

from __future__ import annotations

from pathlib import Path

from smoothik.bench import sensitivity, tables, trajectory
from smoothik.bench.figures import SCENARIOS


def _header(info: dict) -> list[str]:
    o, e = info["options"], info["environment"]
    lines = [
        "# smoothik bench: the thesis's experiments (section 6 and the figures of section 5)",
        "",
        f"- Robots {', '.join(o['robots'])}; {o['goals']} goals per table; seed {o['seed']}; "
        f"at most {o['max_iter']} iterations; default method parameters (step alpha = 1 "
        "except the SD-based methods and the transpose, eq. 17).",
        f"- **Solved** means an independent FK check of the returned q meets the tolerance: "
        f"position <= {o['tol_position_m']:g} m and, for the WAM's 6-D pose goals, "
        f"orientation <= {o['tol_orientation_rad']:g} rad. *Within limits*: solved and every "
        "joint within its limits. *Within mod 2π*: the same once each revolute joint outside "
        "its range is moved by whole turns into it where it can be (the same posture); the "
        "thesis's 4R numbers agree better with this count, its WAM numbers with the first.",
        "- Goals are FK of configurations drawn uniformly within the limits (all reachable); "
        "the q = 0 and random-start tables share the goals.",
        "- Where a method's numbers differ from the thesis's, its module documentation "
        "(`crates/smoothik/src/methods/<id>.rs`) says why and which settings were tried.",
        f"- Times: wall clock (`time.perf_counter_ns`) around one `Robot.ik` call, one solve at "
        f"a time on one thread, in **µs** (the thesis's Matlab times are in **ms**). Machine: "
        f"{e['platform']}, {e['processor']}, {e['cpu_count']} CPUs; Python {e['python']}, "
        f"numpy {e['numpy']}, matplotlib {e['matplotlib']}, smoothik {e['smoothik']} "
        f"(commit {e['git_commit']}). Whole run: {info['runtime_s']:.0f} s"
        + (" (`--quick`)." if o["quick"] else "."),
    ]
    if o["missing_auto"]:
        lines.append(
            "- Method `auto` is not registered in this build (or was not chosen): skipped."
        )
    return [*lines, ""]


def _tables(rows: dict, methods: dict) -> list[str]:
    out = [
        "## Tables 1-4",
        "",
        "Thesis numbers as printed, except Table 2: its printed rows are shifted down by "
        "one (the pseudoinverse row is empty), so each is shown beside the method one row "
        "above it, and `smooth` has none (see `smoothik.bench.thesis_data`). Table 4 is "
        "empty in the thesis. Methods that handle joint limits: "
        + ", ".join(f"`{m}`" for m, d in methods.items() if d["handles_limits"])
        + ".",
        "",
    ]
    for table_id, _, _, caption in tables.TABLES:
        if table_id in rows:
            out += [f"### {caption}", "", tables.markdown(table_id, list(rows[table_id].values()))]
    return out


def _trajectory(traj: dict | None, pngs: dict) -> list[str]:
    if traj is None:
        return []
    out = [
        "## WAM trajectory (section 6.2)",
        "",
        trajectory.__doc__.split("\n\n", 1)[1].strip(),
        "",
        trajectory.markdown(traj["rows"]),
        "",
    ]
    for fid in ["fig47", *[f"fig{48 + j}" for j in range(7)]]:
        if fid in pngs:
            out.append(f"![{fid}]({pngs[fid]})")
    return [*out, ""]


def _claims(checks) -> list[str]:
    out = [
        "## The thesis's claims, checked",
        "",
        "| claim | thesis | verdict | our numbers |",
        "|---|---|---|---|",
    ]
    verdict = {True: "**holds**", False: "**does not hold**", None: "not run"}
    for c in checks:
        out.append(f"| {c.claim} | {c.source} ({c.figure}) | {verdict[c.holds]} | {c.evidence} |")
    return [*out, ""]


def _figures(pngs: dict, cond_summary: dict) -> list[str]:
    out = ["## Inverse operators, filter, activation and criteria", ""]
    out += ["| operator | largest condition number | at the singularity |", "|---|--:|--:|"]
    out += [
        f"| {k} | {v['max_condition']:.3g} | {v['condition_at_singularity']:.3g} |"
        for k, v in cond_summary.items()
    ]
    out.append("")
    for fid in ("fig35", "fig36", "fig34", "fig30", "fig3", "fig2"):
        if fid in pngs:
            out.append(f"![{fid}]({pngs[fid]})")
    out += ["", "## The 4R scenarios of section 5.3 (four panels per method)", ""]
    for scenario, (q0, goal, where) in SCENARIOS.items():
        files = [(k.split("/")[1], v) for k, v in pngs.items() if k.startswith(scenario + "/")]
        if files:
            out += [f"### {scenario}: start {q0}, goal {goal} ({where})", ""]
            out += [f"![{m}]({f})" for m, f in files]
            out.append("")
    return out


def write_markdown(
    path: Path, info, rows, traj, checks, pngs, cond_summary, methods, sens=None
) -> None:
    """Writes report.md (``sens``: the sensitivity grid, or None)."""
    lines = (
        _header(info)
        + _claims(checks)
        + _tables(rows, methods)
        + (sensitivity.markdown(sens) if sens else [])
        + _trajectory(traj, pngs)
        + _figures(pngs, cond_summary)
    )
    path.write_text("\n".join(lines) + "\n")
