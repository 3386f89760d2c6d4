"""``smoothik view``: export, bad input, serving until Ctrl-C, missing extra."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from smoothik.cli import main

pytest.importorskip("viser")

from browser.client import http_ok, wait_for

PANDA_URDF = Path(__file__).parent / "data" / "urdf" / "panda" / "panda.urdf"


def test_export_writes_a_self_contained_scene(tmp_path, capsys):
    out = tmp_path / "scene.html"
    assert main(["view", "--robot", "planar4r", "--export", str(out)]) == 0
    assert "__VISER_EMBED_DATA__" in out.read_text(encoding="utf-8")
    assert f"scene written to {out}" in capsys.readouterr().out


def _one_line_error(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("smoothik view: error:"), err
    return err[0]


def test_export_refuses_links_and_files_smoothik_did_not_write(tmp_path, capsys):
    """Issue 26, E3: never through a symlink, never over a foreign file."""
    thesis = tmp_path / "thesis.tex"
    thesis.write_text("\\documentclass{article}")
    link = tmp_path / "scene.html"
    link.symlink_to(thesis)
    notes = tmp_path / "notes.html"
    notes.write_text("<html><head><title>mine</title></head></html>")
    view = ["view", "--robot", "planar4r", "--export"]
    for extra in ([], ["--force"]):
        assert "symbolic link" in _one_line_error([*view, str(link), *extra], capsys)
        assert "did not write" in _one_line_error([*view, str(notes), *extra], capsys)
    assert thesis.read_text() == "\\documentclass{article}"
    assert notes.read_text() == "<html><head><title>mine</title></head></html>"
    dangling = tmp_path / "dangling.html"
    dangling.symlink_to(tmp_path / "nowhere.html")
    assert "symbolic link" in _one_line_error([*view, str(dangling)], capsys)
    assert not (tmp_path / "nowhere.html").exists()


def test_export_replaces_its_own_file_only_with_force(tmp_path, capsys):
    out = tmp_path / "scene.html"
    view = ["view", "--robot", "planar4r", "--export", str(out)]
    assert main(view) == 0
    first = out.read_text(encoding="utf-8")
    assert '<meta name="generator" content="smoothik view" />' in first[:2000]
    assert "--force" in _one_line_error(view, capsys)
    assert main([*view, "--force"]) == 0
    assert out.read_text(encoding="utf-8").startswith("<!doctype html>")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.html"]  # no temporary left


@pytest.mark.parametrize(
    ("target", "words"),
    [(".", "not a regular file"), ("no/such/x.html", "does not exist")],
)
def test_export_to_a_folder_or_a_missing_folder_is_a_usage_error(tmp_path, capsys, target, words):
    """Issue 26, E17: rc 2 and one line, no traceback."""
    argv = ["view", "--robot", "planar4r", "--export", str(tmp_path / target)]
    assert words in _one_line_error(argv, capsys)


def test_force_without_export_and_a_taken_port_are_refused(capsys):
    """Issue 26, E20: an explicit --port in use is refused, not moved."""
    assert "--export" in _one_line_error(["view", "--robot", "planar4r", "--force"], capsys)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        argv = ["view", "--robot", "planar4r", "--port", str(port), "--seconds", "0.1"]
        assert f"port {port} is in use" in _one_line_error(argv, capsys)


def test_urdf_with_missing_meshes_is_drawn_with_a_warning(tmp_path):
    out = tmp_path / "panda.html"
    argv = ["view", "--urdf", str(PANDA_URDF), "--tip", "panda_hand_tcp", "--export", str(out)]
    with pytest.warns(UserWarning, match=r"meshes not found.*link0\.dae"):
        assert main(argv) == 0
    assert out.stat().st_size > 10_000


@pytest.mark.parametrize(
    "argv",
    [
        ["view", "--robot", "nope"],
        ["view", "--robot", "wam", "--method", "nope"],
        ["view", "--urdf", "missing.urdf"],
        ["view", "--urdf", str(PANDA_URDF)],  # several leaves: --tip needed
        ["view", "--robot", "wam", "--host", "203.0.113.7", "--export", "x.html"],  # not ours
        ["view", "--robot", "wam", "--host", "no such host.invalid"],
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("smoothik view: error:")


def test_bad_port_and_no_robot_are_usage_errors():
    for argv in (["view", "--robot", "wam", "--port", "70000"], ["view"]):
        with pytest.raises(SystemExit) as exit_info:
            main(argv)
        assert exit_info.value.code == 2


def test_missing_viewer_extra_names_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "viser", None)
    assert main(["view", "--robot", "wam", "--export", "never.html"]) == 1
    assert "smoothik[viewer]" in capsys.readouterr().err
    assert not Path("never.html").exists()


def test_serves_on_localhost_until_ctrl_c():
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "smoothik", "view", "--robot", "planar4r", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()
    try:
        assert wait_for(lambda: any("smoothik viewer: http://" in x for x in lines), timeout=60)
        url = next(x for x in lines if "smoothik viewer:" in x).split()[2]
        assert url.startswith("http://127.0.0.1:")
        assert http_ok(url)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0
        assert wait_for(lambda: not http_ok(url, timeout=1.0), timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
    reader.join(timeout=5)
    assert not any("Traceback" in x for x in lines), "".join(lines)
