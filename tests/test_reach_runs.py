"""Runs of ``smoothik reach``: a killed run resumes to the same files, a corrupt
shard is recomputed, the CLI's outputs, and its refusals of bad input (exit 2,
one line, nothing written outside --out)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from smoothik.cli import main
from smoothik.reach import MapParams, build_map, folder, store

#: A planar map of about 20,000 samples in 90 shards (a few seconds).
ARGS = ["--robot", "planar3r", "--resolution", "0.035", "--orientations", "8"]
ARGS += ["--shard-voxels", "24", "--no-figures", "--no-progress"]


def _params() -> MapParams:
    return MapParams(robot="planar3r", resolution=0.035, orientations=8, shard_voxels=24)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "map"
    build_map(_params(), out, progress=False, figures=False)
    return out


def _sidecars(out: Path) -> int:
    folder = out / "shards"
    return len(list(folder.glob("shard-*.json"))) if folder.is_dir() else 0


def test_reach_killed_run_resumes_to_same_files(reference, tmp_path):
    out = tmp_path / "map"
    cmd = [sys.executable, "-m", "smoothik", "reach", *ARGS, "--threads", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while _sidecars(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = _sidecars(out)
    total = json.loads((out / "params.json").read_text())["grid"]["shards"]
    assert 3 <= done < total, "the run was not killed part-way"
    assert not (out / "voxels.parquet").exists()
    assert main(["reach", *ARGS, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["timings"]["shards_reused"] >= done
    assert (out / "voxels.parquet").read_bytes() == (reference / "voxels.parquet").read_bytes()


def test_reach_ctrl_c_keeps_shards_and_resumes(reference, tmp_path):
    out = tmp_path / "map"
    cmd = [sys.executable, "-m", "smoothik", "reach", *ARGS, "--threads", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while _sidecars(out) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "resume" in err and "Traceback" not in err
    (out / "voxels.parquet.tmp").write_bytes(b"partial")  # as a kill during the merge leaves
    assert main(["reach", *ARGS, "--out", str(out)]) == 0
    assert not (out / "voxels.parquet.tmp").exists()
    assert (out / "voxels.parquet").read_bytes() == (reference / "voxels.parquet").read_bytes()


def test_reach_corrupt_shard_recomputed(reference, tmp_path):
    out = tmp_path / "map"
    assert main(["reach", *ARGS, "--out", str(out)]) == 0
    first, _, _ = store.shard_paths(out / "shards", 5)
    data = bytearray(first.read_bytes())
    data[len(data) // 2] ^= 0xFF
    first.write_bytes(bytes(data))
    assert main(["reach", *ARGS, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["timings"]["shards_computed"] == 1
    assert (out / "voxels.parquet").read_bytes() == (reference / "voxels.parquet").read_bytes()


def test_reach_cli_outputs(tmp_path, capsys):
    out = tmp_path / "map"
    args = ["reach", "--robot", "planar3r", "--resolution", "0.1", "--orientations", "4"]
    assert main([*args, "--out", str(out), "--no-progress"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map"]
    names = {p.name for p in out.iterdir()}
    assert {"params.json", "voxels.parquet", "summary.json", "figures", "shards"} | {
        folder.MANIFEST
    } == names
    assert (out / "figures" / "index_xy.png").stat().st_size > 1000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["robot"]["name"] == "planar3r" and summary["totals"]["samples"] > 0
    assert summary["timings"]["samples_per_s"] > 0
    assert "map written to" in capsys.readouterr().out


def _usage_error(argv, capsys) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize(
    "bad",
    [
        ["--resolution", "0"],
        ["--resolution", "-0.1"],
        ["--resolution", "nan"],
        ["--resolution", "abc"],
        ["--orientations", "0"],
        ["--orientations", "2.5"],
        ["--seed", "-1"],
    ],
)
def test_reach_bad_numbers_are_usage_errors(bad, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["reach", "--robot", "planar3r", *bad, "--out", str(tmp_path / "m")])
    assert exc.value.code == 2
    assert not (tmp_path / "m").exists()
    assert "Traceback" not in capsys.readouterr().err


def test_reach_refusals(tmp_path, capsys):
    base = ["reach", "--robot", "planar3r", "--resolution", "0.1", "--orientations", "4"]
    base += ["--no-figures", "--no-progress"]
    err = _usage_error(["reach", "--robot", "nosuch", "--out", str(tmp_path / "a")], capsys)
    assert "unknown robot" in err
    fine = ["reach", "--robot", "panda", "--resolution", "0.0004"]
    err = _usage_error([*fine, "--out", str(tmp_path / "b")], capsys)
    assert "GiB" in err and "voxels" in err
    afile = tmp_path / "file"
    afile.write_text("x")
    assert "not a folder" in _usage_error([*base, "--out", str(afile)], capsys)
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert "not empty" in _usage_error([*base, "--out", str(other)], capsys)
    assert (other / "notes.txt").read_text() == "mine"
    planar_approach = [*base, "--sampling", "approach", "--out", str(tmp_path / "e")]
    assert "--sampling so3" in _usage_error(planar_approach, capsys)
    err = _usage_error([*base, "--out", str(tmp_path / "no" / "such")], capsys)
    assert "does not exist" in err
    urdf = tmp_path / "x.urdf"
    urdf.write_text("<robot name='x'/>")
    both = [*base, "--urdf", str(urdf), "--out", str(tmp_path / "c")]
    assert "exactly one" in _usage_error(both, capsys)
    broken = ["reach", "--urdf", str(urdf), "--out", str(tmp_path / "c")]
    assert "cannot load" in _usage_error(broken, capsys)
    assert not (tmp_path / "c").exists()
    missing = ["reach", "--urdf", str(tmp_path / "none.urdf")]
    assert "no such file" in _usage_error([*missing, "--out", str(tmp_path / "c")], capsys)
    assert "threads" in _usage_error(
        [*base, "--threads", "5000", "--out", str(tmp_path / "f")], capsys
    )
    t0 = time.monotonic()
    bad_ray = [*base, "--ray-address", "127.0.0.1:1"]
    err = _usage_error([*bad_ray, "--out", str(tmp_path / "d")], capsys)
    assert time.monotonic() - t0 < 30
    assert "Ray" in err
    assert not (tmp_path / "d").exists()


def test_reach_other_map_refused_unless_force(tmp_path, capsys):
    base = ["reach", "--robot", "planar3r", "--resolution", "0.1", "--no-figures", "--no-progress"]
    out = tmp_path / "map"
    assert main([*base, "--orientations", "4", "--out", str(out)]) == 0
    err = _usage_error([*base, "--orientations", "6", "--out", str(out)], capsys)
    assert "--force" in err
    assert main([*base, "--orientations", "6", "--out", str(out), "--force"]) == 0
    params = json.loads((out / "params.json").read_text())["params"]
    assert params["orientations"] == 6
    names = {p.name for p in (out / "shards").iterdir()}
    digest = json.loads((out / "params.json").read_text())["digest"]
    for name in names:
        if name.endswith(".json"):
            assert json.loads((out / "shards" / name).read_text())["digest"] == digest
    assert os.path.isfile(out / "voxels.parquet")


def _tree(out: Path) -> set[str]:
    return {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()}


SMALL = [
    "reach",
    "--robot",
    "planar3r",
    "--orientations",
    "4",
    "--shard-voxels",
    "100",
    "--no-progress",
]


def test_reach_manifest_lists_every_file_the_run_wrote(tmp_path):
    out = tmp_path / "map"
    assert main([*SMALL, "--resolution", "0.1", "--keep-samples", "--out", str(out)]) == 0
    listed = folder.read_manifest(out)
    assert listed is not None and listed["dirs"] == ["figures", "shards"]
    written = _tree(out) - {folder.MANIFEST}
    assert written <= set(listed["files"])
    assert {"samples.parquet", "figures/index_xy.png", "shards/shard-000000.json"} <= written
    assert set(listed["files"]) == written  # nothing planned is missing after a whole run


def test_reach_force_removes_only_what_the_manifest_lists(tmp_path):
    """Issue 26, E2: the user's files in the map's own folders survive --force."""
    out = tmp_path / "map"
    assert main([*SMALL, "--resolution", "0.05", "--out", str(out)]) == 0
    old_shards = {p.name for p in (out / "shards").glob("shard-0*")}
    mine = {
        "figures/my_plot.png": b"\x89PNG mine",
        "shards/shard-notes.txt": b"mine",
        "shards/shard-notes.txt.tmp": b"mine too",
        "notes.txt": b"mine",
    }
    for rel, data in mine.items():
        (out / rel).write_bytes(data)
    assert main([*SMALL, "--resolution", "0.2", "--out", str(out), "--force"]) == 0
    for rel, data in mine.items():
        assert (out / rel).read_bytes() == data, rel
    new_shards = {p.name for p in (out / "shards").glob("shard-0*")}
    assert len(new_shards) < len(old_shards)  # the old map's extra shards are gone
    listed = set(folder.read_manifest(out)["files"])
    assert _tree(out) - {folder.MANIFEST} - set(mine) == listed
    params = json.loads((out / "params.json").read_text())["params"]
    assert params["resolution"] == 0.2


def test_a_params_json_with_a_digest_is_not_a_map(tmp_path, capsys):
    out = tmp_path / "notmap"
    out.mkdir()
    (out / "params.json").write_text(json.dumps({"digest": "0" * 64}))
    (out / "data.csv").write_text("1,2,3")
    (out / "figures").mkdir()
    (out / "figures" / "plot.png").write_bytes(b"png")
    for extra in ([], ["--force"]):
        err = _usage_error([*SMALL, "--resolution", "0.2", "--out", str(out), *extra], capsys)
        assert "no smoothik map" in err and "version without manifests" in err
    assert _tree(out) == {"params.json", "data.csv", "figures/plot.png"}
    forged = out / folder.MANIFEST
    forged.write_text(json.dumps({"tool": "something else", "files": ["data.csv"]}))
    err = _usage_error([*SMALL, "--resolution", "0.2", "--out", str(out), "--force"], capsys)
    assert "no smoothik map" in err and (out / "data.csv").exists()


def test_reach_never_writes_over_a_file_it_did_not_write(tmp_path, capsys):
    out = tmp_path / "map"
    assert main([*SMALL, "--resolution", "0.2", "--no-figures", "--out", str(out)]) == 0
    shards = json.loads((out / "params.json").read_text())["grid"]["shards"]
    theirs = out / "shards" / f"shard-{shards + 2:06d}.parquet"
    theirs.write_bytes(b"not ours")
    finer = [*SMALL, "--resolution", "0.05", "--no-figures", "--out", str(out), "--force"]
    err = _usage_error(finer, capsys)
    assert theirs.name in err and "did not write" in err
    assert theirs.read_bytes() == b"not ours"
    assert (out / "voxels.parquet").exists()  # refused before anything was removed
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    theirs.unlink()
    (out / "figures").symlink_to(elsewhere, target_is_directory=True)
    err = _usage_error([*SMALL, "--resolution", "0.2", "--out", str(out)], capsys)
    assert "figures is not a folder" in err and not any(elsewhere.iterdir())
