"""URDF visual meshes: which files a URDF names, where they are, which are missing.

A ``<visual>`` mesh's ``filename`` is resolved as follows (first hit wins):

- ``package://PKG/REST``: ``D/PKG/REST`` then ``D/REST`` for each package
  folder ``D`` given (``--package-dir``), then, walking up from the URDF's own
  folder, ``A/REST`` for a folder ``A`` named ``PKG``, and ``A/PKG/REST``;
- ``file://ABS``: the absolute path;
- anything else: relative to the URDF's folder (absolute paths as given).

The XML is read with :mod:`xml.etree.ElementTree` (no mesh is loaded here), so
the scene model can be checked without a browser or a mesh library.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class MeshRef:
    """One ``<visual>`` mesh: the ``link`` that owns it, the ``filename`` as
    written and ``path`` where it was found (None: missing)."""

    link: str
    filename: str
    path: Path | None


def resolve_mesh_path(
    filename: str, urdf_dir: str | os.PathLike[str], package_dirs: Sequence[os.PathLike] = ()
) -> Path | None:
    """Where the mesh ``filename`` of a URDF in folder ``urdf_dir`` lies (the
    rules in the module doc), or None when no candidate exists."""
    urdf_dir = Path(urdf_dir).resolve()
    for candidate in _candidates(filename, urdf_dir, [Path(d) for d in package_dirs]):
        if candidate.is_file():
            return candidate
    return None


def _candidates(filename: str, urdf_dir: Path, package_dirs: list[Path]) -> list[Path]:
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        out = []
        for d in package_dirs:
            out += [d / package / rest, d / rest]
        for above in [urdf_dir, *urdf_dir.parents]:
            if above.name == package:
                out.append(above / rest)
            out.append(above / package / rest)
        return out
    if filename.startswith("file://"):
        return [Path(filename[len("file://") :])]
    path = Path(filename)
    return [path if path.is_absolute() else urdf_dir / path]


def read_urdf_text(path_or_xml: str | os.PathLike[str]) -> tuple[str, Path]:
    """The XML text of a URDF given as a path or as the XML itself, and the
    folder relative paths resolve against (the current folder for XML)."""
    text = os.fspath(path_or_xml)
    if text.lstrip().startswith("<"):
        return text, Path.cwd()
    path = Path(text)
    return path.read_text(encoding="utf-8"), path.resolve().parent


def mesh_refs(
    path_or_xml: str | os.PathLike[str], package_dirs: Sequence[os.PathLike] = ()
) -> list[MeshRef]:
    """Every visual mesh the URDF names, in file order, each resolved by
    :func:`resolve_mesh_path`. Collision meshes are not listed."""
    text, urdf_dir = read_urdf_text(path_or_xml)
    root = ET.fromstring(text)
    out = []
    for link in root.iter("link"):
        for visual in link.iter("visual"):
            for mesh in visual.iter("mesh"):
                filename = mesh.get("filename", "")
                out.append(
                    MeshRef(
                        link.get("name", ""),
                        filename,
                        resolve_mesh_path(filename, urdf_dir, package_dirs),
                    )
                )
    return out


def has_visuals(path_or_xml: str | os.PathLike[str]) -> bool:
    """Whether any link of the URDF has a ``<visual>`` element."""
    text, _ = read_urdf_text(path_or_xml)
    return any(True for _ in ET.fromstring(text).iter("visual"))


def missing_meshes(refs: Sequence[MeshRef]) -> list[str]:
    """The filenames (as written in the URDF) that were not found, once each."""
    return list(dict.fromkeys(r.filename for r in refs if r.path is None))
