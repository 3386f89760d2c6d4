"""The report folder of ``smoothik bench``: where it may write, and how it
replaces an earlier report without touching anything it did not create.

Rules:

- ``--out`` must be a new path, an empty folder, or a folder this tool wrote
  before: one holding the manifest :data:`MANIFEST`, which lists every file
  (and every sub-folder) the tool put there. A regular file, a symbolic link,
  or a non-empty folder without a manifest is refused *before* the run
  (:func:`check_target`), with an :class:`OutputError` that says what to do.
- The report is written into a hidden temporary folder beside the target
  (:func:`stage`), and moved into place only at the end (:func:`publish`):
  a new target is the renamed stage; an existing one gets the files listed in
  its old manifest removed, the new files moved in, and a new manifest.
  Anything else in the folder (a file the user added) is left as it is, and
  a new file that would overwrite such a file is refused.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from pathlib import Path

from smoothik import _manifest

#: Name of the manifest file in a report folder.
MANIFEST = ".smoothik-report.json"
#: What the manifest says about its writer.
TOOL = "smoothik bench"


class OutputError(Exception):
    """An output folder the tool may not write or replace (a usage error)."""


def read_manifest(folder: Path) -> dict | None:
    """The manifest of ``folder`` (``{"files": [...], "dirs": [...]}``,
    relative POSIX paths), or None when there is none or it is not ours."""
    data = _manifest.read(folder, MANIFEST, TOOL)
    return None if data is None else {"files": data["files"], "dirs": data["dirs"]}


def check_target(out: Path) -> None:
    """Raises :class:`OutputError` unless ``out`` may receive a report: it does
    not exist (its nearest existing parent is a folder), or it is a real
    folder that is empty or holds a manifest."""
    if out.is_symlink():
        raise OutputError(f"--out {out} is a symbolic link; give a folder path")
    if out.exists():
        if not out.is_dir():
            raise OutputError(f"--out {out} is a file, not a folder; give a folder path")
        if read_manifest(out) is None and any(out.iterdir()):
            hint = (
                " (a report from a version without manifests: delete it yourself)"
                if (out / "results.json").exists()
                else ""
            )
            raise OutputError(
                f"--out {out} exists and is not a smoothik report: a non-empty folder "
                f"without {MANIFEST}{hint}; give a new or empty folder"
            )
        return
    parent = out.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise OutputError(f"cannot write the output folder {out}: {parent} is not a folder")


def stage(out: Path) -> Path:
    """Checks ``out`` (:func:`check_target`) and creates the hidden temporary
    folder beside it that the report is written into."""
    check_target(out)
    parent = out.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        return Path(tempfile.mkdtemp(prefix=f".{out.absolute().name}.partial-", dir=parent))
    except OSError as err:
        raise OutputError(f"cannot write the output folder {out}: {err}") from err


def _listing(folder: Path) -> tuple[list[str], list[str]]:
    """Files and sub-folders under ``folder``, relative POSIX paths, sorted."""
    files, dirs = [], []
    for root, subdirs, names in os.walk(folder):
        rel = Path(root).relative_to(folder)
        dirs += [(rel / d).as_posix() for d in subdirs]
        files += [(rel / n).as_posix() for n in names if (rel / n).as_posix() != MANIFEST]
    return sorted(files), sorted(dirs)


def _write_manifest(folder: Path, files: list[str], dirs: list[str]) -> None:
    data = {"tool": TOOL, "files": files, "dirs": dirs}
    (folder / MANIFEST).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def publish(staged: Path, out: Path) -> None:
    """Moves the report in ``staged`` to ``out`` (see the module rules) and
    removes ``staged``. Checks ``out`` again first: it may have changed
    during the run."""
    check_target(out)
    files, dirs = _listing(staged)
    if not out.exists():
        _write_manifest(staged, files, dirs)
        staged.rename(out)
        return
    old = read_manifest(out) or {"files": [], "dirs": []}
    owned = set(old["files"])
    clash = [f for f in files if f not in owned and os.path.lexists(out / f)]
    clash += [d for d in dirs if os.path.lexists(out / d) and not (out / d).is_dir()]
    if clash:
        raise OutputError(
            f"--out {out} holds {', '.join(clash[:5])}, which smoothik bench did not write; "
            "not overwriting it (move it away or choose another folder)"
        )
    for rel in old["files"]:
        path = out / rel
        if path.is_symlink() or path.is_file():
            path.unlink()
    for rel in dirs:
        (out / rel).mkdir(parents=True, exist_ok=True)
    for rel in files:
        os.replace(staged / rel, out / rel)
    # Folders the old report created and the new one does not use: removed
    # only when empty (a user's file inside keeps them).
    for rel in sorted(set(old["dirs"]) - set(dirs), key=len, reverse=True):
        with contextlib.suppress(OSError):
            (out / rel).rmdir()
    kept = [d for d in old["dirs"] if (out / d).is_dir() and d not in dirs]
    _write_manifest(out, files, sorted(set(dirs) | set(kept)))
    shutil.rmtree(staged, ignore_errors=True)
