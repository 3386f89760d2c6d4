"""Manifests of the folders the commands write (``smoothik bench --out``,
``smoothik reach --out``): a JSON file naming its tool and listing, as relative
POSIX paths, every file and sub-folder the tool put there, so that replacing
the folder's content removes those and nothing else."""

from __future__ import annotations

import json
from pathlib import Path


def is_safe(rel: object, manifest: str) -> bool:
    """A relative path inside the folder (no ``..``, not absolute, not the manifest)."""
    if not isinstance(rel, str) or not rel:
        return False
    p = Path(rel)
    return not p.is_absolute() and ".." not in p.parts and rel != manifest


def read(folder: Path, manifest: str, tool: str) -> dict | None:
    """The manifest ``folder/manifest`` written by ``tool``: its JSON object with
    ``files`` and ``dirs`` kept to safe paths (:func:`is_safe`); None when there
    is none, it is a link or unreadable, or another tool wrote it."""
    path = folder / manifest
    if path.is_symlink() or not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("tool") != tool:
        return None
    for key in ("files", "dirs"):
        entries = data.get(key)
        entries = entries if isinstance(entries, list) else []
        data[key] = [e for e in entries if is_safe(e, manifest)]
    return data
