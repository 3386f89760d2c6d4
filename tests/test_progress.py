"""Progress of long runs (smoothik.progress): a live tqdm bar on a terminal, and
in a captured log (a file, a pipe, CI) a few summary lines and no ``\\r`` frame."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

import smoothik.progress as progress_module
from smoothik.cli import main
from smoothik.progress import Progress


class Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_a_log_gets_one_summary_line_and_no_frames():
    log = io.StringIO()
    with Progress(1000, "reach", stream=log, unit="samples", initial=200) as bar:
        for _ in range(80):
            bar.step(10)
    text = log.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("reach: 1000/1000 samples in ")
    assert "samples/s" in lines[0]
    assert bar.rate > 0 and bar.done == 1000


def test_a_long_stage_in_a_log_says_it_is_alive_once_per_heartbeat(monkeypatch):
    monkeypatch.setattr(progress_module, "HEARTBEAT_S", 0.0)
    log = io.StringIO()
    with Progress(3, "sensitivity (WAM)", stream=log, unit="cells") as bar:
        for _ in range(3):
            bar.step()
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue()
    assert lines[:3] == [f"sensitivity (WAM): {k}/3 cells, 0 s so far" for k in (1, 2, 3)]
    assert lines[3].startswith("sensitivity (WAM): 3/3 cells in ")
    assert len(lines) == 4


def test_a_terminal_gets_a_live_bar_redrawn_in_place():
    tty = Terminal()
    with Progress(1000, "reach", stream=tty, unit="samples", initial=200) as bar:
        bar.step(300)
    text = tty.getvalue()
    assert "\r" in text  # redrawn in place
    assert "500/1000" in text and "samples/s" in text
    assert text.endswith("\n")


@pytest.mark.parametrize("stream", [io.StringIO(), Terminal()], ids=["log", "terminal"])
def test_disabled_progress_writes_nothing(stream):
    with Progress(10, "table1", enabled=False, stream=stream) as bar:
        bar.step(10)
    assert stream.getvalue() == ""


def test_a_stream_that_cannot_say_is_not_a_terminal():
    class Closed(io.StringIO):
        def isatty(self) -> bool:
            raise ValueError("I/O operation on closed file")

    assert not progress_module.is_terminal(Closed())


REACH = ["reach", "--robot", "planar3r", "--resolution", "0.1", "--orientations", "4"]
REACH += ["--shard-voxels", "24", "--no-figures"]


def test_the_reach_command_in_a_captured_log(tmp_path, capsys):
    assert main([*REACH, "--out", str(tmp_path / "m")]) == 0
    err = capsys.readouterr().err
    assert "\r" not in err
    assert [line.split(":")[0] for line in err.splitlines()] == ["reach"]
    assert main([*REACH, "--out", str(tmp_path / "q"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_the_bench_command_logged_to_a_file_has_no_frames(tmp_path):
    """As the main job's log is kept: stderr to a file (not a terminal)."""
    log = tmp_path / "bench.log"
    argv = ["bench", "--quick", "--robots", "planar4r", "--out", str(tmp_path / "r")]
    with open(log, "w") as f:
        res = subprocess.run(
            [sys.executable, "-m", "smoothik", *argv],
            stdout=f,
            stderr=subprocess.STDOUT,
            timeout=600,
            cwd=tmp_path,
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )
    text = Path(log).read_text()
    assert res.returncode == 0, text[-2000:]
    assert "\r" not in text
    lines = text.splitlines()
    assert [line.split(":")[0] for line in lines[:2]] == ["table1", "table2"]
    assert lines[-1].startswith("report written to")
    assert len(lines) <= 10
