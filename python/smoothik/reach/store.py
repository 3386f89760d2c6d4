"""Map files: shards as they finish, the merged tables, and their checks.

Layout of a map folder (``--out``)::

    params.json            the MapParams and their digest (written first)
    shards/shard-NNNNNN.parquet          one shard's voxel rows
    shards/shard-NNNNNN.samples.parquet  its samples (keep_samples only)
    shards/shard-NNNNNN.json             sidecar: digest, shard, SHA-256 of each file
    voxels.parquet         every probed voxel, sorted by id
    samples.parquet        every sample, sorted by (voxel, k) (keep_samples only)
    summary.json           parameters, robot, version, totals, timings
    figures/               index slices and a 3-D view (PNG)
    .smoothik-map.json     the manifest: every file above that this map writes
                           (written first; :mod:`smoothik.reach.folder`)

Every file is written to a ``.tmp`` name in its final folder and renamed
(atomic on POSIX), so a killed run leaves whole files or none. The sidecar
is written last: a shard counts as done only when its sidecar exists, names
the map's digest, and every file's checksum matches (a corrupt or stale
shard is recomputed). The Parquet files hold data only (no timestamps), so
equal shards give byte-identical files; timings go to ``summary.json`` only.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

VOXEL_COLUMNS = ("voxel", "samples", "solved", "index", "w_min", "w_mean", "w_max")


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through ``path.tmp`` and a rename."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_json(path: Path, data: dict) -> None:
    """Atomically write ``data`` as sorted, indented JSON."""
    atomic_write_bytes(path, (json.dumps(data, indent=2, sort_keys=True) + "\n").encode())


def _write_table(path: Path, table: pa.Table) -> None:
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(table, tmp, compression="zstd")
    os.replace(tmp, path)


def voxel_table(arrays: dict, centres: np.ndarray, ijk: np.ndarray) -> pa.Table:
    """The voxel rows of ``arrays`` (see :func:`smoothik.reach.compute.compute_shard`)
    with their indices ``ijk`` (V, 3) and centres (V, 3) [m]."""
    cols = {"voxel": pa.array(arrays["voxel"])}
    for i, axis in enumerate("xyz"):
        cols["i" + axis] = pa.array(ijk[:, i].astype(np.int32))
    for i, axis in enumerate("xyz"):
        cols[axis] = pa.array(centres[:, i])
    for name in VOXEL_COLUMNS[1:]:
        cols[name] = pa.array(arrays[name])
    cols["bits"] = pa.array([bytes(row) for row in arrays["bits"]], type=pa.binary())
    return pa.table(cols)


def sample_table(arrays: dict) -> pa.Table:
    """The sample rows of ``arrays``: voxel, k, solved, w, q0..q{n-1}."""
    cols = {
        "voxel": pa.array(arrays["s_voxel"]),
        "k": pa.array(arrays["s_k"]),
        "solved": pa.array(arrays["s_solved"]),
        "w": pa.array(arrays["s_w"]),
    }
    for j in range(arrays["s_q"].shape[1]):
        cols[f"q{j}"] = pa.array(arrays["s_q"][:, j])
    return pa.table(cols)


def shard_paths(folder: Path, shard: int) -> tuple[Path, Path, Path]:
    """``(voxels, samples, sidecar)`` paths of ``shard`` in the shards folder."""
    stem = f"shard-{shard:06d}"
    return (folder / f"{stem}.parquet", folder / f"{stem}.samples.parquet", folder / f"{stem}.json")


def write_shard(folder: Path, shard: int, digest: str, vox: pa.Table, samp: pa.Table | None):
    """Write one finished shard: its tables, then its sidecar (checksums, digest)."""
    vpath, spath, side = shard_paths(folder, shard)
    _write_table(vpath, vox)
    files = {vpath.name: sha256(vpath)}
    if samp is not None:
        _write_table(spath, samp)
        files[spath.name] = sha256(spath)
    write_json(side, {"digest": digest, "shard": shard, "files": files})


def shard_done(folder: Path, shard: int, digest: str, samples: bool) -> bool:
    """Whether ``shard`` is finished for the map ``digest``: sidecar present and
    readable, same digest and shard, and every file's checksum as recorded."""
    vpath, spath, side = shard_paths(folder, shard)
    try:
        data = json.loads(side.read_text(encoding="utf-8"))
        if data.get("digest") != digest or data.get("shard") != shard:
            return False
        want = [vpath] + ([spath] if samples else [])
        files = data.get("files", {})
        return all(p.is_file() and files.get(p.name) == sha256(p) for p in want)
    except (OSError, ValueError, AttributeError):
        return False


def merge(folder: Path, out: Path, shards: int, samples: bool) -> None:
    """Concatenate the shards' tables in shard order (so rows sorted by voxel id,
    then orientation) into ``out/voxels.parquet`` (and ``samples.parquet``)."""
    vox = [pq.read_table(shard_paths(folder, s)[0]) for s in range(shards)]
    _write_table(out / "voxels.parquet", pa.concat_tables(vox).combine_chunks())
    if samples:
        samp = [pq.read_table(shard_paths(folder, s)[1]) for s in range(shards)]
        _write_table(out / "samples.parquet", pa.concat_tables(samp).combine_chunks())
