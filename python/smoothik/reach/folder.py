"""The map folder (``--out``): what counts as a map, and the manifest of its files.

A folder counts as a map only when it holds the manifest :data:`MANIFEST`
written by ``smoothik reach`` (a ``params.json`` with a digest is not
enough). The manifest is written before any other file and lists every file
and sub-folder the map's run writes (:func:`planned`: the parameters, the
merged tables, the summary, each shard's files and the figures); a listed
file's ``NAME.tmp`` (the half-written file of a killed run) belongs to it too.
Removing or replacing a map touches only what its manifest lists.

Rules (:func:`prepare`), checked before any work:

- ``out`` that is a link or a file, whose parent does not exist or cannot be
  written, or that is a non-empty folder without a manifest: refused.
- A map with the same digest: resumed (the manifest is kept, extended with
  any file this version plans that the old one did not list).
- A map with another digest: refused unless ``force``; with it, the files
  its manifest lists are removed and its empty folders with them.
- Anything else in the folder (a file the user added, in ``figures/`` or
  ``shards/`` too) is left as it is; a planned file that would overwrite
  such a file, or a listed folder that is a link or a file, is refused.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from smoothik import _manifest
from smoothik.reach import store
from smoothik.reach.params import ReachError

#: Name of the manifest file in a map folder.
MANIFEST = ".smoothik-map.json"
#: What the manifest says about its writer.
TOOL = "smoothik reach"


def planned(shards: int, keep_samples: bool, figures: list[str]) -> tuple[list[str], list[str]]:
    """``(files, dirs)`` a run of a map with ``shards`` shards writes, relative
    POSIX paths (``figures``: the figure files, e.g. ``figures/index_xy.png``)."""
    files = ["params.json", "voxels.parquet", "summary.json"]
    files += ["samples.parquet"] if keep_samples else []
    for s in range(shards):
        vox, samp, side = store.shard_paths(Path("shards"), s)
        files += [vox.as_posix(), side.as_posix()] + ([samp.as_posix()] if keep_samples else [])
    files = sorted(files + list(figures))
    return files, sorted({Path(f).parent.as_posix() for f in files} - {"."})


def read_manifest(out: Path) -> dict | None:
    """The manifest of ``out`` (``{"digest", "files", "dirs"}``), or None when
    there is none, it is a link, or another tool wrote it."""
    data = _manifest.read(out, MANIFEST, TOOL)
    if data is None:
        return None
    return {"digest": data.get("digest"), "files": data["files"], "dirs": data["dirs"]}


def _write_manifest(out: Path, digest: str, files: list[str], dirs: list[str]) -> None:
    data = {"tool": TOOL, "digest": digest, "files": sorted(files), "dirs": sorted(dirs)}
    store.write_json(out / MANIFEST, data)


def _create(out: Path) -> None:
    if not out.parent.is_dir():
        raise ReachError(f"--out {out}: parent folder {out.parent} does not exist")
    try:
        out.mkdir()
    except OSError as err:
        raise ReachError(f"--out {out}: cannot create the folder ({err.strerror})") from None


def prepare(out: Path, digest: str, files: list[str], dirs: list[str], force: bool) -> None:
    """Apply the rules of the module doc to ``out`` for a map ``digest`` that
    writes ``files`` and ``dirs`` (see :func:`planned`), then write its manifest
    (creating ``out`` when new). Raises :class:`ReachError` before touching anything."""
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise ReachError(f"--out {out} is not a folder")
    old = None
    if not out.exists():
        _create(out)
    elif any(out.iterdir()):
        old = read_manifest(out)
        if old is None:
            hint = (
                " (a map from a version without manifests: delete it yourself)"
                if (out / "params.json").is_file()
                else ""
            )
            raise ReachError(
                f"--out {out} is not empty and holds no smoothik map (no {MANIFEST}){hint}; "
                "choose a new or empty folder"
            )
        if old["digest"] != digest and not force:
            raise ReachError(
                f"--out {out} holds a map with other parameters; use --force to replace it "
                "or choose a new folder"
            )
    owned = set(old["files"]) if old else set()
    _refuse_clashes(out, [f for f in files if f not in owned], dirs)
    if old is not None and old["digest"] != digest:
        remove_listed(out, old["files"], [d for d in old["dirs"] if d not in dirs])
        old = None
    keep = old or {"files": [], "dirs": []}
    _write_manifest(
        out, digest, list(set(files) | set(keep["files"])), list(set(dirs) | set(keep["dirs"]))
    )
    for d in dirs:
        (out / d).mkdir(exist_ok=True)


def _refuse_clashes(out: Path, new_files: list[str], dirs: list[str]) -> None:
    """Refuse files the map would write over that it did not write, and listed
    folders that are links or files."""
    bad_dirs = [d for d in dirs if (out / d).is_symlink() or (out / d).is_file()]
    if bad_dirs:
        raise ReachError(f"--out {out}: {', '.join(bad_dirs)} is not a folder; not writing there")
    clash = [f for f in new_files if os.path.lexists(out / f)]
    if clash:
        more = f" and {len(clash) - 3} more" if len(clash) > 3 else ""
        raise ReachError(
            f"--out {out} holds {', '.join(clash[:3])}{more}, which smoothik reach did not "
            "write; not overwriting it (move it away or choose another folder)"
        )


def remove_listed(out: Path, files: list[str], dirs: list[str]) -> None:
    """Remove ``files`` (and their ``.tmp`` leftovers) from ``out``, then each of
    ``dirs`` that is left empty. Links are removed, never followed."""
    for rel in files:
        for path in (out / rel, out / (rel + ".tmp")):
            if path.is_symlink() or path.is_file():
                path.unlink()
    for rel in sorted(dirs, key=len, reverse=True):
        with contextlib.suppress(OSError):
            (out / rel).rmdir()


def remove_stale_tmp(out: Path) -> None:
    """Remove the ``.tmp`` leftovers of a killed run: those of the files the
    manifest of ``out`` lists, and no other."""
    manifest = read_manifest(out)
    for rel in manifest["files"] if manifest else []:
        tmp = out / (rel + ".tmp")
        if tmp.is_symlink() or tmp.is_file():
            tmp.unlink()
