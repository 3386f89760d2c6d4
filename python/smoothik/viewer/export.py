"""Writing the viewer's scene to an HTML file without touching anyone else's files.

The file smoothik writes carries :data:`MARKER` in its ``<head>``. A target
path is refused (:class:`ExportError`, a ``ValueError``) when it is a
symbolic link, a folder or anything but a regular file, when its folder does
not exist, and when it is an existing file smoothik did not write; an
existing file smoothik wrote is replaced only with ``force``. The file is
written beside the target under a temporary name and renamed over it
(atomic: a reader sees the old file or the new one, never half of one).
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

#: The tag that marks an HTML file written by smoothik's viewer.
MARKER = '<meta name="generator" content="smoothik view" />'
#: Bytes read from an existing file to look for :data:`MARKER`.
HEAD_BYTES = 8192


class ExportError(ValueError):
    """An export target smoothik may not write (a usage error)."""


def written_by_smoothik(path: Path) -> bool:
    """Whether the regular file ``path`` carries :data:`MARKER` near its start."""
    try:
        with open(path, "rb") as f:
            head = f.read(HEAD_BYTES)
    except OSError:
        return False
    return MARKER.encode() in head


def check_target(path: Path, force: bool) -> None:
    """Raise :class:`ExportError` unless ``path`` may receive the scene (module rules)."""
    if path.is_symlink():
        raise ExportError(f"cannot export to {path}: a symbolic link (not writing through it)")
    if path.exists():
        if not path.is_file():
            raise ExportError(f"cannot export to {path}: not a regular file; give a file path")
        if not written_by_smoothik(path):
            raise ExportError(
                f"cannot export to {path}: the file exists and smoothik did not write it; "
                "not replacing it"
            )
        if not force:
            raise ExportError(
                f"cannot export to {path}: the file exists; replace it with --force (force=True)"
            )
    parent = path.absolute().parent
    if not parent.is_dir():
        raise ExportError(f"cannot export to {path}: folder {parent} does not exist")


def mark(html: str) -> str:
    """``html`` with :data:`MARKER` as the first element of its ``<head>``."""
    lower = html.lower()
    at = lower.find("<head>")
    if at < 0:
        return MARKER + "\n" + html
    at += len("<head>")
    return html[:at] + "\n    " + MARKER + html[at:]


def write_scene(path, html: str, force: bool = False) -> Path:
    """Write ``html`` (marked) to ``path`` under the module's rules; returns the path."""
    path = Path(path)
    check_target(path, force)
    data = mark(html).encode("utf-8")
    tmp = path.absolute().parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
    try:  # a new file (O_EXCL), created with the user's umask like any other
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except OSError as err:
        raise ExportError(f"cannot export to {path}: {err.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        check_target(path, force)  # again: it may have changed meanwhile
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path
