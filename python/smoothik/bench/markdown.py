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


NOTES = """## Notes on reading the numbers

- `filtered` follows eq. (18) as printed: `lambda_max` bounds the damping *squared*
  (default 1e-3 = 5 lambda), so near a singularity it damps far more than `dls` with
  lambda = 2e-4; that is why its condition curve (Figure 35) is not the thesis's
  "identical to dls". Its WAM rate (Table 3: ours ~100 %, thesis 4.7 % / 0 % within) comes
  from elsewhere: at q = 0 the WAM has two zero singular values and eq. (18) damps only the
  smallest. We give the other gain 0 (as the pseudoinverse); the printed step inverts it
  (`small_sigma = "inverse"`): with our exact zeros no step is finite (0 %), and with the
  10^-16 to 10^-15 sigma_1 that rounding leaves in a floating-point SVD, 1 % to 7 % of 300
  goals are solved, none within limits. The 4R at q = 0 has one zero singular value, which
  eq. (18) damps (100 % either way, as Table 1). Other `epsilon` or `lambda_max` values
  leave the WAM at 64 % to 100 %. See `methods/filtered.rs`.
- `smooth_filter` from q = 0 (Tables 1, 3): at the exactly singular start the lifted
  singular value sigma0 = 0.005 gives the error along the stretched arm a gain of 200,
  so the first step leaps tens of radians; the answers are right but whole turns outside
  the limits (4R: 0 % within as returned, about 43 % modulo 2 pi; the thesis's 36.9 % is
  not reproduced; the WAM's 0.2 % is). See `methods/smooth_filter.rs`.
- `smooth` on the WAM (Table 3: ours ~52 %, thesis 62.1 %, below our `cont_tp_clamping`):
  the misses end about 0.12 m short with a joint in its activation band, at a fixed point
  (selectively damped goal step against the undamped joint-limit step of eq. (35)) or
  alternating between two configurations; gamma_max = pi/4 gives 55 %, and no setting the
  thesis names reaches its ordering, which needs `cont_tp_clamping` at 29.5 % (ours ~78 %).
  See `methods/smooth.rs`.
- `cont_tp_clamping`, `cont_tp_clamping_sf` on the WAM (Table 3: ours ~78 %, thesis
  29.5 % / 29.9 %): eqs. (31) and (34) are followed; the rate hangs on beta and lambda_jl,
  which section 6 does not state. With beta = 0.2 (Figure 29) and lambda_jl = 0.1 (the low
  end of its "0.1 to 0.5") 200 goals give 24.5 % / 25.5 %, and adding the printed f_beta
  and e1 = -lambda_jl theta 30.5 %, but the 4R then falls to 90.8 % (thesis 98.7 %); our
  defaults beta = 0.1, lambda_jl = 0.5 fit Table 1. See `methods/cont_tp_clamping.rs`.
- `clamping` lets a joint that has jumped over its limit move again (eq. (28) as printed:
  H = 1 beyond a limit); blocking it (`beyond = "blocked"`, the rule of the thesis's
  reference [17]) freezes all four 4R joints in most solves from q = 0 (32 % solved,
  thesis 95.0 %). The thesis's many answers solved outside the limits need the free reading.
- `tp_clamping` takes the joint-limit task's step as `J1^+ e1` (eq. (21)), not eq. (23)'s
  printed `J1 e1`: chaotic, many-step solves as in the thesis's times. As in the thesis,
  the benchmark's solves stop only on the tolerance or after 1000 iterations (the library's
  default also stops after 200 iterations without progress, which would cut these short).
- Our times are for compiled code, in µs; the thesis's are Matlab, in ms: compare the
  ranking, not the values.
- Table 2 of the thesis is printed with its rows shifted down by one; we compare each
  printed row with the method one row above it (its times match Table 1's: the row
  printed as "J. Weighting", 342 / 266 / 250 ms, is Table 1's TP clamping, 340 / 233 /
  212 ms).
- A claim that does not hold is reported as such: these are our measurements with the
  default parameters of each method, not a tuning to match the thesis.
"""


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
