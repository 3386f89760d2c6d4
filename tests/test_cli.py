"""The command line: `smoothik demo`, the usage errors of `smoothik bench`,
and the message for a missing optional package."""

import pytest

from smoothik.cli import main


def test_demo_prints_every_robot(capsys):
    """The demo prints FK for every built-in robot and exits 0."""
    assert main(["demo", "--no-jacobian"]) == 0
    out = capsys.readouterr().out
    for name in ["wam", "panda", "planar4r", "laparoscopic"]:
        assert f"== {name}:" in out


@pytest.mark.parametrize(
    "args, message",
    [
        (["--seed", "-1"], "--seed"),
        (["--seed", "1.5"], "--seed"),
        (["--tol", "inf"], "--tol"),
        (["--tol", "nan"], "--tol"),
        (["--tol", "0"], "--tol"),
        (["--tol-orientation", "-1"], "--tol-orientation"),
        (["--tol-orientation", "inf"], "--tol-orientation"),
        (["--goals", "0"], "--goals"),
        (["--goals", "many"], "--goals"),
    ],
)
def test_nonsensical_bench_options_are_usage_errors(tmp_path, capsys, args, message):
    """Exit 2 with argparse's one-line usage error naming the option; no traceback,
    nothing written (issue 11, item 14)."""
    with pytest.raises(SystemExit) as stop:
        main(["bench", "--quick", "--no-progress", "--out", str(tmp_path / "r"), *args])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_help_needs_no_benchmark_import(capsys):
    """``smoothik --help`` and ``bench --help`` exit 0 (the benchmark modules,
    and matplotlib, load only when the benchmark runs)."""
    for argv in (["--help"], ["bench", "--help"]):
        with pytest.raises(SystemExit) as stop:
            main(argv)
        assert stop.value.code == 0
    assert "--tol-orientation" in capsys.readouterr().out


def test_a_missing_optional_package_names_its_extra(monkeypatch, capsys):
    """A missing optional module ends the command with one line naming the extra."""
    import smoothik.cli as cli

    def missing(_args):
        raise ModuleNotFoundError("No module named 'matplotlib'", name="matplotlib")

    monkeypatch.setattr(cli, "_demo", missing)
    assert main(["demo"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install 'smoothik[plots]'" in err
