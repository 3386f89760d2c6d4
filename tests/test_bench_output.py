"""``smoothik bench --out``: nothing the tool did not create is deleted,
renamed or overwritten; --out is checked before the run; the report is moved
into place at the end (issue 11, item 2)."""

import json
import os
from pathlib import Path

import pytest

from smoothik.bench import output, report
from smoothik.cli import main


def _tiny_bench(out) -> int:
    """The smallest bench run (planar 4R, pinv, quick) writing to ``out``; its exit code."""
    args = ["--robots", "planar4r", "--methods", "pinv", "--out", str(out)]
    return main(["bench", "--quick", "--no-progress", *args])


@pytest.fixture
def no_run(monkeypatch):
    """Fails the test if the benchmark itself starts (the checks come first)."""

    def refuse(*_args, **_kwargs):
        raise AssertionError("the benchmark ran before --out was checked")

    monkeypatch.setattr(report, "run_tables", refuse)


def _tree(root) -> dict:
    """Every file under ``root`` (relative path -> content), symlinks as their target."""
    out = {}
    for dirpath, _dirs, names in os.walk(root):
        for name in names:
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            is_link = os.path.islink(path)
            out[rel] = "-> " + os.readlink(path) if is_link else Path(path).read_text()
    return out


def test_the_issue_repro_keeps_the_users_files(tmp_path, capsys, no_run):
    """mkdir -p proj/src; echo {} > proj/results.json; echo code > proj/src/main.py;
    smoothik bench ... --out proj: a usage error, and proj/src/main.py survives."""
    proj = tmp_path / "proj"
    (proj / "src").mkdir(parents=True)
    (proj / "results.json").write_text("{}\n")
    (proj / "src" / "main.py").write_text("code\n")
    before = _tree(tmp_path)
    assert _tiny_bench(proj) == 2
    assert "not a smoothik report" in capsys.readouterr().err
    assert (proj / "src" / "main.py").read_text() == "code\n"
    assert _tree(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["proj"]


def test_a_regular_file_or_a_symlink_as_out_is_a_usage_error(tmp_path, capsys, no_run):
    """Neither is renamed, replaced or followed."""
    target = tmp_path / "data.txt"
    target.write_text("precious")
    link = tmp_path / "link"
    link.symlink_to(target)
    folder = tmp_path / "folder"
    folder.mkdir()
    dir_link = tmp_path / "dir_link"
    dir_link.symlink_to(folder, target_is_directory=True)
    before = _tree(tmp_path)
    for out, word in [(target, "is a file"), (link, "symbolic link"), (dir_link, "symbolic link")]:
        assert _tiny_bench(out) == 2
        assert word in capsys.readouterr().err
    assert _tree(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.txt", "dir_link", "folder", "link"]


def test_out_dot_is_refused_before_the_run(tmp_path, monkeypatch, capsys, no_run):
    """``--out .`` in a folder with the user's files: exit 2 at once, not a
    traceback after the whole benchmark."""
    (tmp_path / "notes.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    assert _tiny_bench(".") == 2
    assert "not a smoothik report" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    assert sorted(p.name for p in tmp_path.parent.iterdir() if ".partial-" in p.name) == []


def _staged(tmp_path, files: dict) -> object:
    """A staging folder (as :func:`output.stage` makes) holding ``files``."""
    stage = tmp_path / f".stage{len(list(tmp_path.iterdir()))}"
    for rel, text in files.items():
        (stage / rel).parent.mkdir(parents=True, exist_ok=True)
        (stage / rel).write_text(text)
    return stage


def test_replacing_a_report_touches_only_what_its_manifest_lists(tmp_path):
    """A second report replaces the first one's files, keeps the user's, and
    removes a sub-folder of the first only when it is empty."""
    out = tmp_path / "report"
    output.publish(_staged(tmp_path, {"a.md": "1", "figs/b.png": "1", "old/c.png": "1"}), out)
    manifest = json.loads((out / output.MANIFEST).read_text())
    assert manifest["files"] == ["a.md", "figs/b.png", "old/c.png"]
    (out / "notes.txt").write_text("mine")
    (out / "figs" / "mine.txt").write_text("mine too")
    output.publish(_staged(tmp_path, {"a.md": "2", "d.md": "2"}), out)
    assert _tree(out) == {
        "a.md": "2",
        "d.md": "2",
        "notes.txt": "mine",
        os.path.join("figs", "mine.txt"): "mine too",
        output.MANIFEST: (out / output.MANIFEST).read_text(),
    }
    assert not (out / "old").exists()
    assert json.loads((out / output.MANIFEST).read_text())["files"] == ["a.md", "d.md"]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".stage")] == []


def test_a_new_file_never_overwrites_a_users_file(tmp_path):
    """A file of the new report with the name of a file the tool did not write:
    refused, and nothing in the folder changes."""
    out = tmp_path / "report"
    output.publish(_staged(tmp_path, {"a.md": "1"}), out)
    (out / "b.md").write_text("mine")
    before = _tree(out)
    with pytest.raises(output.OutputError, match=r"b\.md"):
        output.publish(_staged(tmp_path, {"a.md": "2", "b.md": "2"}), out)
    assert _tree(out) == before


def test_a_manifest_cannot_reach_outside_its_folder(tmp_path):
    """Entries with '..' or absolute paths, or a manifest of another tool, are ignored."""
    outside = tmp_path / "outside.txt"
    outside.write_text("keep")
    out = tmp_path / "report"
    out.mkdir()
    entries = ["../outside.txt", str(outside), "a.md"]
    manifest = {"tool": output.TOOL, "files": entries, "dirs": [".."]}
    (out / output.MANIFEST).write_text(json.dumps(manifest))
    assert output.read_manifest(out) == {"files": ["a.md"], "dirs": []}
    output.publish(_staged(tmp_path, {"a.md": "1"}), out)
    assert outside.read_text() == "keep"
    (out / output.MANIFEST).write_text(json.dumps({"tool": "other", "files": ["a.md"]}))
    with pytest.raises(output.OutputError, match="not a smoothik report"):
        output.check_target(out)


def test_an_empty_folder_is_accepted_and_a_new_one_is_created(tmp_path):
    """An empty existing folder, or a path under folders that do not exist yet."""
    empty = tmp_path / "empty"
    empty.mkdir()
    output.check_target(empty)
    output.publish(_staged(tmp_path, {"a.md": "1"}), empty)
    assert (empty / "a.md").read_text() == "1"
    deep = tmp_path / "x" / "y" / "report"
    stage = output.stage(deep)
    assert stage.parent == deep.parent
    (stage / "a.md").write_text("1")
    output.publish(stage, deep)
    assert sorted(p.name for p in deep.iterdir()) == [output.MANIFEST, "a.md"]


def test_a_bench_report_can_be_rerun_into_its_folder(tmp_path, capsys):
    """The real benchmark: its folder gets a manifest of what it wrote, and a
    second run replaces the report while a file the user put there stays."""
    out = tmp_path / "report"
    assert _tiny_bench(out) == 0
    files = json.loads((out / output.MANIFEST).read_text())["files"]
    assert {"report.md", "results.json", "results.csv"} <= set(files)
    assert sorted(files) == sorted(p.name for p in out.iterdir() if p.name != output.MANIFEST)
    (out / "notes.txt").write_text("mine")
    assert _tiny_bench(out) == 0
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "report.md").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]
    capsys.readouterr()
