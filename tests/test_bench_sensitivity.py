"""The bench's parameter-sensitivity grid (Table 3, issue 19): cells are real
solves, the report shows the thesis's numbers beside every cell, and the
``joint_limit_error`` option works from Python."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import smoothik as sik
from smoothik import robots
from smoothik.bench import sensitivity
from smoothik.bench.goals import make_problems
from smoothik.bench.run import Settings, fk_check
from smoothik.cli import main


def direct_counts(robot, method, params, problems, settings):
    """(solved, solved within limits) counted from one ``Robot.ik`` call per goal."""
    solved = within = 0
    for p in problems:
        r = robot.ik(
            p.goal,
            method=method,
            q0=p.q0,
            task="pose",
            tol=settings.tol,
            tol_orientation=settings.tol_orientation,
            max_iter=settings.max_iter,
            stall_window=settings.stall_window,
            params=params,
        )
        ok = fk_check(robot, p.goal, r.q, settings)[0]
        solved += ok
        within += ok and bool(robot.within_limits(r.q))
    return solved, within


@pytest.mark.parametrize(
    "method, params",
    [
        ("smooth", {"beta": 0.05, "lambda_jl": 0.1, "gamma_max": np.pi / 4}),
        ("smooth", {"beta": 0.2, "lambda_jl": 0.3, "joint_limit_error": "printed"}),
        ("cont_tp_clamping", {"beta": 0.2, "lambda_jl": 0.1, "joint_limit_error": "printed"}),
        ("cont_tp_clamping", {"beta": 0.05, "lambda_jl": 0.5}),
    ],
)
def test_cell_counts_equal_direct_ik_counts(method, params):
    """A cell's counts are those of ``ik`` calls on the same goals, one at a time."""
    wam = robots.wam()
    problems = make_problems(wam, 12, 2024, "zero")
    settings = Settings()
    cell = sensitivity.solve_cell(wam, method, params, problems, settings)
    assert (cell.solved, cell.within) == direct_counts(wam, method, params, problems, settings)
    assert cell.goals == 12 and cell.params == params


def test_the_option_changes_the_solves_from_python():
    """``joint_limit_error`` is a listed choice, validated by name, and changes
    the answers on the WAM, whose joints 4 and 5 have off-centre ranges."""
    listing = {m["id"]: m["params"] for m in sik.methods()}
    for m in ("tp_clamping", "cont_tp_clamping", "cont_tp_clamping_sf", "smooth"):
        assert listing[m]["joint_limit_error"] == "centred"
    wam = robots.wam()
    q0 = np.array([0.3, 0.2, -0.1, 3.0, 1.2, 0.2, 0.1])
    goal = wam.fk(np.array([0.4, 0.1, 0.0, 2.9, 1.0, 0.3, 0.2]))
    runs = {
        form: wam.ik(
            goal,
            method="cont_tp_clamping",
            q0=q0,
            max_iter=1,
            params={"joint_limit_error": form, "beta": 0.2},
        )
        for form in ("centred", "printed")
    }
    assert not np.allclose(runs["centred"].q, runs["printed"].q)
    with pytest.raises(ValueError, match="centred"):
        wam.ik(goal, method="smooth", params={"joint_limit_error": "centered"})


def test_matching_uses_two_standard_errors_of_the_difference():
    """sigma is the binomial standard error of our share minus the thesis's."""
    s = sensitivity.sigma(62.1, 500)
    assert s == pytest.approx(100 * np.sqrt(0.621 * 0.379 * (1 / 500 + 1 / 1000)))
    goals = 500
    edge = round(62.1 + 2 * s - 0.5)  # % solved just inside 2 sigma
    inside = sensitivity.Cell("smooth", {}, goals, 5 * edge, 5 * edge)
    outside = sensitivity.Cell("smooth", {}, goals, 5 * (edge + 2), 5 * (edge + 2))
    assert sensitivity.matches(inside) == (True, True)
    assert sensitivity.matches(outside) == (False, False)


@pytest.fixture(scope="module")
def wam_report(tmp_path_factory):
    """A --quick bench of the WAM with the grid's methods and one more that
    takes beta (re-run at the best setting)."""
    out = tmp_path_factory.mktemp("sens") / "report"
    args = ["bench", "--quick", "--no-progress", "--robots", "wam", "--out", str(out)]
    assert main([*args, "--methods", "pinv,smooth,cont_tp_clamping,clamping"]) == 0
    return out


@pytest.mark.slow
def test_report_shows_every_cell_beside_the_thesis(wam_report):
    """The section lists every cell of the quick grid with the thesis's numbers
    beside it, the marks agree with the JSON, and the findings are there."""
    text = (wam_report / "report.md").read_text()
    data = json.loads((wam_report / "results.json").read_text())["sensitivity"]
    assert "## Parameter sensitivity" in text
    section = text.split("## Parameter sensitivity", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "`" in line]
    grid = sensitivity.QUICK_GRID
    n_smooth = len(sensitivity.settings_of("smooth", grid))
    n_ctpc = len(sensitivity.settings_of("cont_tp_clamping", grid))
    assert len(rows) == len(data["cells"]) == n_smooth + n_ctpc
    thesis = {"smooth": "62.1 / 62.0", "cont_tp_clamping": "29.5 / 29.4"}
    for row, cell in zip(rows, data["cells"], strict=False):
        cols = [c.strip() for c in row.strip("|").split("|")]
        method = cell["method"]
        assert method in cols[0] and cols[7] == thesis[method]
        assert float(re.sub("[^0-9.]", "", cols[5])) == pytest.approx(cell["solved"], abs=0.05)
        assert ("✓" in cols[5]) == cell["matches_solved"]
        assert cols[8] == ("yes" if cell["matches_solved"] and cell["matches_within"] else "no")
    assert data["goals"] == sensitivity.QUICK_GOALS
    assert any("shared setting" in f for f in data["findings"])
    assert all(f in section for f in data["findings"])


@pytest.mark.slow
def test_claim_is_stated_at_defaults_and_at_the_best_setting(wam_report):
    """Both verdicts of "smooth is the best control-based method within
    limits" are in the report, the second from the grid's best setting."""
    data = json.loads((wam_report / "results.json").read_text())
    verdicts = {c["claim"]: c for c in data["claims"] if "highest share within" in c["claim"]}
    assert len(verdicts) == 2 and all(c["holds"] is not None for c in verdicts.values())
    best = next(c for k, c in verdicts.items() if "best-fitting" in k)
    smooth_best = data["sensitivity"]["best"][0]
    assert f"smooth {smooth_best['within']:.1f}" in best["evidence"]
    assert "clamping" in best["evidence"]  # re-run at the best setting (takes beta)
    refit = {c["method"] for c in data["sensitivity"]["refit"]}
    assert refit == {"clamping"}


def test_best_pair_minimises_the_distance_to_both_thesis_numbers():
    """The best-fitting shared setting is the pair closest to 62.1 % and 29.5 %."""
    base = {"lambda_jl": 0.1, "joint_limit_error": "centred"}
    cells = [
        sensitivity.Cell("smooth", {"beta": 0.05, "gamma_max": 0.2, **base}, 100, 62, 62),
        sensitivity.Cell("smooth", {"beta": 0.2, "gamma_max": 0.2, **base}, 100, 40, 40),
        sensitivity.Cell("cont_tp_clamping", {"beta": 0.05, **base}, 100, 80, 80),
        sensitivity.Cell("cont_tp_clamping", {"beta": 0.2, **base}, 100, 30, 30),
    ]
    s, c = sensitivity.best_pair(cells)
    assert s.params["beta"] == c.params["beta"] == 0.2
