"""Cartesian paths for `Robot.ik_path`: interpolation and common shapes.

Poses are (4, 4) homogeneous transforms in the world frame; lengths in
metres, angles in radians. Translation is interpolated linearly and rotation
by slerp (the straight Cartesian segment path mode follows).

>>> import numpy as np
>>> from smoothik.path import interpolate
>>> a, b = np.eye(4), np.eye(4)
>>> b[0, 3] = 0.1
>>> interpolate([a, b], max_step=0.01).shape
(11, 4, 4)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

__all__ = ["arc", "circle", "interpolate", "line", "slerp"]

_F64 = npt.NDArray[np.float64]


def _quat(r: _F64) -> _F64:
    """Unit quaternion (w, x, y, z) of a rotation matrix."""
    t = np.trace(r)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
    v = np.asarray(q, dtype=float)
    return v / np.linalg.norm(v)


def _matrix(q: _F64) -> _F64:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def slerp(a: npt.ArrayLike, b: npt.ArrayLike, t: float) -> _F64:
    """The pose at fraction `t` (0: `a`, 1: `b`) of the segment from `a` to
    `b`: translation linear, rotation by slerp along the shorter arc.

    >>> import numpy as np
    >>> b = np.eye(4); b[2, 3] = 1.0
    >>> float(slerp(np.eye(4), b, 0.25)[2, 3])
    0.25
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    qa, qb = _quat(a[:3, :3]), _quat(b[:3, :3])
    d = float(np.dot(qa, qb))
    if d < 0:
        qb, d = -qb, -d
    if d > 0.9995:
        q = qa + t * (qb - qa)
    else:
        th = np.arccos(d)
        q = (np.sin((1 - t) * th) * qa + np.sin(t * th) * qb) / np.sin(th)
    out = np.eye(4)
    out[:3, :3] = _matrix(q / np.linalg.norm(q))
    out[:3, 3] = (1 - t) * a[:3, 3] + t * b[:3, 3]
    return out


def _angle(a: _F64, b: _F64) -> float:
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def interpolate(
    waypoints: Sequence[npt.ArrayLike] | npt.ArrayLike,
    max_step: float = 0.005,
    max_angle: float = 0.02,
) -> _F64:
    """Poses through `waypoints` (K, 4, 4): every segment cut into equal
    steps of at most `max_step` m of translation and `max_angle` rad of
    rotation (linear / slerp); the waypoints are kept. Returns (M, 4, 4).
    """
    w = np.asarray(waypoints, dtype=float)
    if w.ndim != 3 or w.shape[1:] != (4, 4) or len(w) == 0:
        raise ValueError(f"waypoints must have shape (K, 4, 4) with K >= 1, got {w.shape}")
    if not (max_step > 0 and max_angle > 0):
        raise ValueError("max_step and max_angle must be > 0")
    if not np.all(np.isfinite(w)):
        k = int(np.argwhere(~np.isfinite(w))[0][0])
        raise ValueError(f"waypoints[{k}] is not finite")
    out = [w[0]]
    for a, b in zip(w[:-1], w[1:]):
        dp = float(np.linalg.norm(b[:3, 3] - a[:3, 3]))
        steps = max(1, int(np.ceil(max(dp / max_step, _angle(a, b) / max_angle) - 1e-9)))
        out.extend(slerp(a, b, s / steps) for s in range(1, steps + 1))
    return np.asarray(out)


def line(
    start: npt.ArrayLike, end: npt.ArrayLike, max_step: float = 0.005, max_angle: float = 0.02
) -> _F64:
    """The straight segment from pose `start` to pose `end`, interpolated."""
    return interpolate([start, end], max_step, max_angle)


def arc(
    start: npt.ArrayLike,
    center: npt.ArrayLike,
    axis: npt.ArrayLike,
    angle: float,
    max_step: float = 0.005,
) -> _F64:
    """Poses moving the position of `start` by `angle` rad about the line
    through `center` along `axis` (right hand), orientation kept; steps of
    at most `max_step` m of arc length. Returns (M, 4, 4), `start` first.
    """
    s = np.asarray(start, dtype=float)
    c, u = np.asarray(center, dtype=float), np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    r = s[:3, 3] - c
    radius = float(np.linalg.norm(r - np.dot(r, u) * u))
    steps = max(1, int(np.ceil(abs(angle) * radius / max_step)))
    out = []
    for i in range(steps + 1):
        th = angle * i / steps
        k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        rot = np.eye(3) + np.sin(th) * k + (1 - np.cos(th)) * (k @ k)
        p = s.copy()
        p[:3, 3] = c + rot @ r
        out.append(p)
    return np.asarray(out)


def circle(
    start: npt.ArrayLike, center: npt.ArrayLike, axis: npt.ArrayLike, max_step: float = 0.005
) -> _F64:
    """A full circle from `start` about `center` along `axis` (see `arc`)."""
    return arc(start, center, axis, 2 * np.pi, max_step)
