"""`smoothik bench`: the report folder of a --quick run, bad input, determinism."""

from __future__ import annotations

import csv
import json
import os

import numpy as np
import pytest

from smoothik import robots
from smoothik.bench import claims
from smoothik.bench.goals import make_problems
from smoothik.bench.run import Settings, solve_one, within_turns
from smoothik.bench.trajectory import mode_switches
from smoothik.cli import main


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    """One --quick run into a temporary folder, shared by the tests below."""
    out = tmp_path_factory.mktemp("bench") / "report"
    assert main(["bench", "--quick", "--no-progress", "--out", str(out)]) == 0
    return out


@pytest.mark.slow
def test_quick_report_has_every_file(quick_report):
    """report.md, results.json/csv and every figure named in the JSON exist."""
    data = json.loads((quick_report / "results.json").read_text())
    text = (quick_report / "report.md").read_text()
    for name in data["figures"].values():
        assert (quick_report / name).stat().st_size > 1000
        assert f"]({name})" in text
    ids = set(data["figures"])
    assert {"fig2", "fig3", "fig30", "fig34", "fig35", "fig36", "fig47", "fig54"} <= ids
    assert sum(k.startswith("joint_limit_forcing/") for k in ids) == 13
    assert set(data["tables"]) == {"table1", "table2", "table3", "table4"}
    with open(quick_report / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == sum(r["count"] for t in data["tables"].values() for r in t)
    assert not [p for p in os.listdir(quick_report.parent) if ".partial-" in p]


@pytest.mark.slow
def test_quick_report_numbers_are_sane(quick_report):
    """Rates in [0, 100], times positive, analytic rows at 100 % within limits,
    and the thesis's numbers beside ours."""
    data = json.loads((quick_report / "results.json").read_text())
    for rows in data["tables"].values():
        for r in rows:
            assert 0.0 <= r["within"] <= r["solved"] <= 100.0
            assert r["mean_all"] > 0 and r["p95"] >= r["median"] > 0
    table3 = {r["method"]: r for r in data["tables"]["table3"]}
    for m in ("wam_analytic", "wam_analytic_theta3"):
        assert table3[m]["solved"] == table3[m]["within"] == 100.0
    assert table3["smooth"]["thesis"]["solved"] == 62.1
    assert data["options"]["tol_position_m"] == 1e-4
    assert data["trajectory"]["rows"] and all(c["holds"] is not None for c in data["claims"])


@pytest.mark.slow
def test_robust_claims_hold(quick_report):
    """Claims that are robust at a few dozen goals hold: the analytic rows,
    the transpose's chattering, and the 4R methods without limits solving
    (nearly) everything from q = 0."""
    data = json.loads((quick_report / "results.json").read_text())
    verdict = {c["claim"]: c["holds"] for c in data["claims"]}
    robust = [
        k
        for k in verdict
        if k.startswith(("WAM: the analytic solvers solve", "transpose chatters"))
    ]
    assert len(robust) == 2 and all(verdict[k] for k in robust)
    table1 = {r["method"]: r for r in data["tables"]["table1"]}
    assert all(table1[m]["solved"] >= 95.0 for m in claims.UNLIMITED)


def test_transpose_chatters_more_than_pinv():
    """On the vertical singular goal, the transpose reverses most of its steps."""
    f_t, _ = claims.reversal_fraction("transpose")
    f_p, _ = claims.reversal_fraction("pinv")
    assert f_t > 0.2 and f_t > f_p


@pytest.mark.parametrize(
    "args, message",
    [
        (["--robots", "r2d2"], "unknown robot"),
        (["--methods", "pinv,nope"], "unknown method"),
        (["--goals", "0"], "positive"),
        (["--goals", "-3"], "positive"),
        (["--tol", "-1"], "positive"),
    ],
)
def test_bad_input_exits_non_zero(tmp_path, capsys, args, message):
    """Bad options give a message and a non-zero exit, and no report."""
    out = tmp_path / "r"
    try:
        code = main(["bench", "--quick", "--no-progress", "--out", str(out), *args])
    except SystemExit as stop:
        code = stop.code
    assert code != 0
    assert message in capsys.readouterr().err
    assert not out.exists()
    assert not list(tmp_path.iterdir())


def _tiny_bench(out) -> int:
    """The smallest bench run (planar 4R, pinv, quick) writing to ``out``; its exit code."""
    args = ["--robots", "planar4r", "--methods", "pinv", "--out", str(out)]
    return main(["bench", "--quick", "--no-progress", *args])


def test_unwritable_output_folder(tmp_path, capsys):
    """An output folder under a read-only parent: message, exit 2, nothing left."""
    parent = tmp_path / "ro"
    parent.mkdir()
    parent.chmod(0o500)
    try:
        if os.access(parent, os.W_OK):
            pytest.skip("running as a user who can write anywhere")
        code = _tiny_bench(parent / "report")
        assert code == 2
        assert "cannot write" in capsys.readouterr().err
        assert not list(parent.iterdir())
    finally:
        parent.chmod(0o700)


def test_refuses_to_replace_a_folder_that_is_not_a_report(tmp_path, capsys):
    """An existing non-report folder is kept; the staging folder is removed."""
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    code = _tiny_bench(out)
    assert code == 2 and "not a smoothik report" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]


@pytest.mark.parametrize("name", ["planar4r", "wam"])
def test_goals_are_deterministic_and_reachable(name):
    """Same seed, same goals and starts; another seed, other goals; starts within limits."""
    robot = robots.load(name)
    a = make_problems(robot, 20, 7, "random")
    b = make_problems(robot, 20, 7, "random")
    c = make_problems(robot, 20, 8, "random")
    z = make_problems(robot, 20, 7, "zero")
    for p, q, r in zip(a, b, z, strict=False):
        assert np.array_equal(p.goal, q.goal) and np.array_equal(p.q0, q.q0)
        assert np.array_equal(p.goal, r.goal) and not np.any(r.q0)
        assert robot.within_limits(p.q0) and robot.within_limits(p.q_goal)
    assert not np.allclose(a[0].goal, c[0].goal)
    with pytest.raises(ValueError):
        make_problems(robot, 0, 7, "zero")


def test_solved_means_independent_fk_check():
    """A solve is solved only when FK of its answer meets the tolerance."""
    robot = robots.wam()
    problem = make_problems(robot, 1, 3, "zero")[0]
    ok = solve_one(robot, "wam_analytic", problem, Settings(), "t")
    assert ok.solved and ok.position_error <= 1e-4 and ok.time_us > 0
    strict = solve_one(robot, "pinv", problem, Settings(max_iter=1), "t")
    assert strict.solved == (strict.position_error <= 1e-4 and strict.orientation_error <= 1e-3)


def test_within_turns_moves_revolute_joints_by_whole_turns():
    """A revolute joint whole turns outside its range counts as within; one
    whose every turn lies outside, or a WAM joint of range < 2 pi off by a
    non-integral turn, does not; the raw check is unchanged."""
    arm = robots.planar4r()
    turned = np.array([2 * np.pi + 0.1, 0.0, -0.3, -4 * np.pi + 1.2])
    assert within_turns(arm, turned) and not arm.within_limits(turned)
    assert not within_turns(arm, np.array([3.0, 0.0, 0.0, 0.0]))
    assert within_turns(arm, np.zeros(4))
    wam = robots.wam()
    q = np.zeros(7)
    q[3] = -0.9 - 2.0  # joint 4's range is about [-0.9, 3.1]: q + 2 pi = 3.38 > 3.1
    assert not within_turns(wam, q)
    q[3] = -2 * np.pi + 1.0
    assert within_turns(wam, q)


def test_mode_switches_counts_sign_flips_and_jumps():
    """A wrist sign flip and a large jump each count once; a smooth path none."""
    qs = np.zeros((4, 7)) + 0.1
    assert mode_switches(qs) == 0
    qs[2:, 5] = -0.1
    assert mode_switches(qs) == 1
    qs[3, 0] = 2.0
    assert mode_switches(qs) == 2


def test_a_continuous_zero_crossing_is_not_a_mode_switch_on_the_wam():
    """q6 crossing 0 in small steps within limits: the sign rule counts a switch,
    the analytic continuity check (used within limits on the WAM) none; the
    other wrist solution of the same pose (q5, q7 half a turn away) is one."""
    robot = robots.wam()
    a = np.array([0.3, 0.6, 0.2, 1.0, 0.4, 0.05, 1.2])
    qs = np.linspace(a, a * [1, 1, 1, 1, 1, -1, 1], 4)
    assert mode_switches(qs) == 1
    assert mode_switches(qs, robot) == 0
    flipped = a + np.array([0, 0, 0, 0, -np.pi, -0.1, -np.pi])
    assert robot.within_limits(flipped)
    np.testing.assert_allclose(robot.fk(flipped), robot.fk(a), atol=1e-12)
    assert mode_switches(np.array([a, flipped]), robot) == 1


def test_output_under_a_file_is_refused(tmp_path, capsys):
    """An output folder whose parent is a file cannot be written: message, exit 2."""
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    code = main(["bench", "--quick", "--no-progress", "--out", str(blocker / "report")])
    assert code == 2
    assert "cannot write" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
