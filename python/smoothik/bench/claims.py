"""The thesis's conclusions (sections 6 and 7) as checks on our numbers.

Each check returns a :class:`Claim` whose ``holds`` is True / False, or None
when the data it needs was not run (a robot or method left out)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from smoothik.bench.figures import SCENARIO_TOL, SCENARIOS, solve_scenario
from smoothik.bench.sensitivity import value_text
from smoothik.bench.tables import Row

#: Control-based methods that ignore joint limits (thesis Tables 1 and 3, top).
UNLIMITED = ("pinv", "transpose", "dls", "filtered", "sdls", "gradient_projection", "smooth_filter")
#: Control-based methods that handle joint limits (bottom of the tables).
LIMITED = (
    "tp_clamping",
    "weighting",
    "clamping",
    "cont_tp_clamping",
    "cont_tp_clamping_sf",
    "smooth",
)
ANALYTIC = ("wam_analytic", "wam_analytic_theta3")


@dataclass(frozen=True)
class Claim:
    """One conclusion: its text, where the thesis says it, the verdict and our numbers."""

    claim: str
    source: str
    figure: str
    holds: bool | None
    evidence: str

    def as_dict(self) -> dict:
        """The claim as a plain dict."""
        return asdict(self)


Tables = dict[str, dict[str, Row]]


def _need(tables: Tables, table: str, methods) -> dict[str, Row] | None:
    rows = tables.get(table, {})
    return rows if all(m in rows for m in methods) else None


def _check(text, source, figure, tables, table, methods, test: Callable, show: Callable) -> Claim:
    rows = _need(tables, table, methods)
    if rows is None:
        return Claim(text, source, figure, None, "not run")
    return Claim(text, source, figure, bool(test(rows)), show(rows))


def _smooth_best_within(text, source, figure, tables, table, methods) -> Claim:
    """The claim that smooth has the highest share within limits among
    ``methods`` in ``table``; the evidence names the best and every share."""

    def best(r) -> str:
        return max(methods, key=lambda m: r[m].within)

    return _check(
        text,
        source,
        figure,
        tables,
        table,
        ("smooth",),
        lambda r: best(r) == "smooth",
        lambda r: f"best {best(r)}; " + ", ".join(f"{m} {r[m].within:.1f}" for m in methods),
    )


def _smooth_best_within_refit(text, tables: Tables, sens: dict | None, methods) -> Claim:
    """The same claim at the sensitivity grid's best-fitting shared setting:
    smooth, cont_tp_clamping and every other method taking beta, lambda_jl or
    e1 as re-run there (on the grid's goals), the rest at their defaults."""
    rows = _need(tables, "table3", ("smooth",))
    if rows is None or sens is None:
        return Claim(text, "6.2, Table 3", "Table 3, sensitivity", None, "not run")
    within = {m: rows[m].within for m in methods}
    refit = [c for c in [*sens["best"], *sens["refit"]] if c.method in within]
    within.update({c.method: c.within_pct for c in refit})
    best = max(methods, key=within.get)
    s = {k: value_text(v) for k, v in sens["best"][0].params.items()}
    setting = ", ".join(f"{k} = {s[k]}" for k in ("beta", "lambda_jl", "joint_limit_error"))
    return Claim(
        text,
        "6.2, Table 3",
        "Table 3, sensitivity",
        best == "smooth",
        f"setting {setting}, smooth gamma_max = {s['gamma_max']} (the grid's closest to "
        f"both thesis numbers); best {best}; re-run there on {sens['goals']} goals: "
        + ", ".join(f"{c.method} {c.within_pct:.1f}" for c in refit)
        + "; at the defaults (Table 3): "
        + ", ".join(f"{m} {within[m]:.1f}" for m in methods if m not in {c.method for c in refit}),
    )


def reversal_fraction(method: str) -> tuple[float, int]:
    """Fraction of successive joint steps that reverse direction (chattering),
    and the iterations, for ``method`` on the vertical singular goal (Fig. 17)."""
    q0, goal, _ = SCENARIOS["vertical_singular_goal"]
    res = solve_scenario(q0, goal, method, trace=True)
    d = np.diff(res.trace.q, axis=0)
    if len(d) < 2:
        return 0.0, int(res.iterations)
    dots = np.sum(d[1:] * d[:-1], axis=1)
    return float(np.mean(dots < 0)), int(res.iterations)


def table_claims(t: Tables, sensitivity: dict | None = None) -> list[Claim]:
    """Claims about Tables 1-4; ``sensitivity`` (the grid of
    :mod:`smoothik.bench.sensitivity`, or None) adds the Table 3 verdict at
    its best-fitting setting."""

    def pct(rows, m, key="solved"):
        return f"{m} {getattr(rows[m], key):.1f} %"

    unl = [m for m in UNLIMITED if m in t.get("table3", {})]
    ctl = [m for m in UNLIMITED + LIMITED if m in t.get("table3", {})]
    ctl4 = [m for m in UNLIMITED + LIMITED if m in t.get("table4", {})]
    return [
        _check(
            "4R from q = 0: every method that ignores joint limits solves 100 %",
            "6.1, Table 1",
            "Table 1",
            t,
            "table1",
            UNLIMITED,
            lambda r: all(r[m].solved == 100.0 for m in UNLIMITED),
            lambda r: ", ".join(pct(r, m) for m in UNLIMITED),
        ),
        _check(
            "4R from q = 0: smooth_filter is faster than transpose and filtered",
            "6.1, Table 1",
            "Table 1",
            t,
            "table1",
            ("smooth_filter", "transpose", "filtered"),
            lambda r: (
                r["smooth_filter"].mean_all < min(r["transpose"].mean_all, r["filtered"].mean_all)
            ),
            lambda r: ", ".join(
                f"{m} {r[m].mean_all:.1f} µs" for m in ("smooth_filter", "transpose", "filtered")
            ),
        ),
        _check(
            "4R: transpose and sdls respect the limits from q = 0 (>= 95 % within limits) "
            "but not from random starts",
            "6.1, Tables 1-2",
            "Tables 1-2",
            {
                **t,
                "both": {
                    **{f"1{k}": v for k, v in t.get("table1", {}).items()},
                    **{f"2{k}": v for k, v in t.get("table2", {}).items()},
                },
            },
            "both",
            ("1transpose", "1sdls", "2transpose", "2sdls"),
            lambda r: (
                min(r["1transpose"].within, r["1sdls"].within) >= 95.0
                and max(r["2transpose"].within, r["2sdls"].within) < 95.0
            ),
            lambda r: ", ".join(
                f"{k[1:]} table {k[0]}: {r[k].within:.1f} % within"
                for k in ("1transpose", "1sdls", "2transpose", "2sdls")
            ),
        ),
        _check(
            "4R from q = 0: smooth (cont. TP clamping + SF + SD) solves almost all goals "
            "(>= 99 %), within limits",
            "6.1, Table 1",
            "Table 1",
            t,
            "table1",
            ("smooth",),
            lambda r: r["smooth"].within >= 99.0,
            lambda r: (
                f"smooth {r['smooth'].solved:.1f} % solved, {r['smooth'].within:.1f} % within"
            ),
        ),
        _check(
            "WAM from q = 0: smooth_filter solves 100 % and is the fastest of the methods "
            "that ignore limits",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            UNLIMITED,
            lambda r: (
                r["smooth_filter"].solved == 100.0
                and min(unl, key=lambda m: r[m].mean_all) == "smooth_filter"
            ),
            lambda r: (
                f"smooth_filter {r['smooth_filter'].solved:.1f} %; fastest "
                f"{min(unl, key=lambda m: r[m].mean_all)}; mean µs: "
                + ", ".join(f"{m} {r[m].mean_all:.0f}" for m in unl)
            ),
        ),
        _check(
            "WAM from q = 0: transpose fails on a large share (thesis: 39 %)",
            "6.2, Table 3",
            "Table 3, Fig. 17",
            t,
            "table3",
            ("transpose",),
            lambda r: r["transpose"].solved <= 80.0,
            lambda r: pct(r, "transpose"),
        ),
        _check(
            "WAM from q = 0: filtered finds almost no solutions (thesis: 4.7 %)",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ("filtered",),
            lambda r: r["filtered"].solved < 20.0,
            lambda r: pct(r, "filtered"),
        ),
        _check(
            "WAM from q = 0: tp_clamping is unable to find solutions (thesis: 0.3 %)",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ("tp_clamping",),
            lambda r: r["tp_clamping"].solved < 5.0,
            lambda r: pct(r, "tp_clamping"),
        ),
        _check(
            "WAM from q = 0: sdls keeps a high share within limits (thesis: 61 %), above pinv's",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ("sdls", "pinv"),
            lambda r: r["sdls"].within > 2 * r["pinv"].within,
            lambda r: f"sdls {r['sdls'].within:.1f} %, pinv {r['pinv'].within:.1f} % within",
        ),
        _check(
            "WAM from q = 0: adding selective damping (smooth) solves more than "
            "cont_tp_clamping and cont_tp_clamping_sf",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ("smooth", "cont_tp_clamping", "cont_tp_clamping_sf"),
            lambda r: (
                r["smooth"].solved
                > max(r["cont_tp_clamping"].solved, r["cont_tp_clamping_sf"].solved)
            ),
            lambda r: ", ".join(
                pct(r, m) for m in ("smooth", "cont_tp_clamping", "cont_tp_clamping_sf")
            ),
        ),
        _smooth_best_within(
            "WAM from q = 0: smooth has the highest share within limits among the "
            "control-based methods (at the defaults)",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ctl,
        ),
        _smooth_best_within_refit(
            "WAM from q = 0: smooth has the highest share within limits among the "
            "control-based methods (at the sensitivity grid's best-fitting setting)",
            t,
            sensitivity,
            ctl,
        ),
        _smooth_best_within(
            "WAM, random starts: smooth is still the best control-based method within limits",
            "6.2, after Table 4",
            "Table 4",
            t,
            "table4",
            ctl4,
        ),
        _check(
            "WAM: the analytic solvers solve 100 % within limits",
            "6.2, Table 3",
            "Tables 3-4",
            t,
            "table3",
            ANALYTIC,
            lambda r: all(r[m].within == 100.0 for m in ANALYTIC),
            lambda r: ", ".join(pct(r, m, "within") for m in ANALYTIC),
        ),
        _check(
            "WAM: the analytic solver (optimised) is the fastest method",
            "6.2, Table 3",
            "Table 3",
            t,
            "table3",
            ("wam_analytic",),
            lambda r: min(r, key=lambda m: r[m].mean_all) in ANALYTIC,
            lambda r: (
                "fastest "
                + min(r, key=lambda m: r[m].mean_all)
                + f"; wam_analytic {r['wam_analytic'].mean_all:.0f} µs"
            ),
        ),
    ]


def chatter_claim() -> Claim:
    """The transpose chatters near singular goals (Figure 17)."""
    f_t, it_t = reversal_fraction("transpose")
    f_p, it_p = reversal_fraction("pinv")
    return Claim(
        "transpose chatters near a singular goal (many reversing steps)",
        "5.3.2 Fig. 17, 6.2",
        "scenario_vertical_singular_goal_transpose.png",
        f_t > 0.2 and f_t > f_p,
        f"reversing joint steps: transpose {100 * f_t:.0f} % of {it_t} iterations, "
        f"pinv {100 * f_p:.0f} % of {it_p}",
    )


#: The case of Figures 45-46 (section 6.1): start q0 [rad] and goal (x, y) [m].
FIGURE_45 = ((1.1211, 1.0413, -0.4748, 1.4810), (0.2430, -0.8709))


def figure45_claim() -> Claim:
    """Figures 45-46: smooth gets stuck on this case, cont_tp_clamping_sf reaches it."""
    q0, goal = FIGURE_45
    res = {m: solve_scenario(q0, goal, m) for m in ("smooth", "cont_tp_clamping_sf")}
    ok = {m: r.position_error <= SCENARIO_TOL for m, r in res.items()}
    return Claim(
        "4R, the case of Figure 45: smooth gets stuck at the joint limits, "
        "cont_tp_clamping_sf reaches the goal (Figure 46)",
        "6.1, Figs. 45-46",
        "Figs. 45-46",
        (not ok["smooth"]) and ok["cont_tp_clamping_sf"],
        ", ".join(f"{m}: {r.status}, error {r.position_error:.3g} m" for m, r in res.items()),
    )


def trajectory_claims(rows: dict) -> list[Claim]:
    """Claims about the section 6.2 trajectory (``rows``: method -> Summary)."""
    out = []
    limited = [m for m in LIMITED if m in rows]
    if "smooth" in rows and limited:
        s = rows["smooth"]
        best = min(limited, key=lambda m: rows[m].max_jump)
        out.append(
            Claim(
                "trajectory: smooth respects the limits all the time and makes the smallest "
                "leaps of the limit-handling methods",
                "6.2, Figs. 48-54",
                "Figs. 48-54",
                s.limit_violations == 0 and best == "smooth",
                f"smooth: {s.limit_violations} violations, largest jump {s.max_jump:.3f} rad; "
                f"smallest jump: {best}; "
                + ", ".join(f"{m} {rows[m].max_jump:.2f}" for m in limited),
            )
        )
    if "smooth" in rows:
        out.append(
            Claim(
                "trajectory: smooth converges at every waypoint",
                "6.2, Fig. 47",
                "Fig. 47",
                rows["smooth"].reached == 50,
                f"smooth reaches {rows['smooth'].reached} of 50 waypoints, largest error "
                f"{rows['smooth'].max_position_error:.3g} m",
            )
        )
    if "cont_tp_clamping" in rows and "cont_tp_clamping_sf" in rows:
        a, b = rows["cont_tp_clamping"], rows["cont_tp_clamping_sf"]
        out.append(
            Claim(
                "trajectory: cont_tp_clamping does not converge without the smooth filter, "
                "cont_tp_clamping_sf does",
                "6.2, Fig. 47",
                "Fig. 47",
                a.reached < b.reached and b.reached == 50,
                f"waypoints reached: cont_tp_clamping {a.reached}, cont_tp_clamping_sf {b.reached}",
            )
        )
    unl = [m for m in UNLIMITED if m in rows and m != "transpose"]
    if unl and "transpose" in rows:
        out.append(
            Claim(
                "trajectory: the methods that ignore limits all converge, except transpose",
                "6.2, Fig. 47",
                "Fig. 47",
                all(rows[m].reached == 50 for m in unl) and rows["transpose"].reached < 50,
                ", ".join(f"{m} {rows[m].reached}" for m in [*unl, "transpose"]),
            )
        )
    return out
