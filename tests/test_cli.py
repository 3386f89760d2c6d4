"""The command line: `smoothik demo`."""

from smoothik.cli import main


def test_demo_prints_every_robot(capsys):
    """The demo prints FK for every built-in robot and exits 0."""
    assert main(["demo", "--no-jacobian"]) == 0
    out = capsys.readouterr().out
    for name in ["wam", "panda", "planar4r", "laparoscopic"]:
        assert f"== {name}:" in out
