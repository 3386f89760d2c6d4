"""Cartesian paths for `Robot.ik_path`: interpolation and common shapes.

Poses are (4, 4) homogeneous transforms in the world frame; lengths in
metres, angles in radians. Translation is interpolated linearly and rotation
by slerp (the straight Cartesian segment path mode follows).

Bad input raises the library's errors (all ``ValueError`` subclasses): a
non-finite number :class:`~smoothik.NonFiniteError`, a wrong shape
:class:`~smoothik.WrongShapeError`, a pose that is not rigid (the core's rule:
last row ``[0, 0, 0, 1]``, rotation block orthonormal with determinant +1,
within 1e-6) :class:`~smoothik.NotRigidTransformError`, a zero axis
:class:`~smoothik.InvalidAxisError`, and a step that is not positive or a path
of more than :data:`MAX_POSES` poses :class:`~smoothik.ParameterOutOfRangeError`
(checked before any pose is made).

>>> import numpy as np
>>> from smoothik.path import interpolate
>>> a, b = np.eye(4), np.eye(4)
>>> b[0, 3] = 0.1
>>> interpolate([a, b], max_step=0.01).shape
(11, 4, 4)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from smoothik._core import (
    InvalidAxisError,
    NonFiniteError,
    NotRigidTransformError,
    ParameterOutOfRangeError,
    WrongShapeError,
)

__all__ = ["MAX_POSES", "arc", "circle", "interpolate", "line", "slerp"]

_F64 = npt.NDArray[np.float64]

#: The most poses a helper returns (a longer path: a larger step, or pieces).
MAX_POSES = 100_000
#: The core's tolerance of a rigid transform (``smoothik::model::transform::RIGID_TOLERANCE``).
RIGID_TOLERANCE = 1e-6


def _finite(what: str, x: _F64) -> None:
    if not np.all(np.isfinite(x)):
        raise NonFiniteError(f"{what} must be finite, got {x.ravel()[~np.isfinite(x.ravel())][0]}")


def _pose(what: str, value: npt.ArrayLike) -> _F64:
    """``value`` as a checked (4, 4) rigid transform."""
    m = np.asarray(value, dtype=float)
    if m.shape != (4, 4):
        raise WrongShapeError(f"{what} must have shape (4, 4), got {m.shape}")
    _finite(what, m)
    bottom = m[3]
    if np.abs(bottom - [0.0, 0.0, 0.0, 1.0]).sum() > 1e-9:
        raise NotRigidTransformError(
            f"{what} is not a rigid transform: last row is {bottom.tolist()}, expected [0, 0, 0, 1]"
        )
    r = m[:3, :3]
    ortho = float(np.abs(r.T @ r - np.eye(3)).max())
    det = float(np.linalg.det(r))
    if ortho > RIGID_TOLERANCE or abs(det - 1.0) > RIGID_TOLERANCE:
        raise NotRigidTransformError(
            f"{what} is not a rigid transform: rotation block is not a rotation "
            f"(|R^T R - I| = {ortho:.3e}, det R = {det:.6f})"
        )
    return m


def _vector3(what: str, value: npt.ArrayLike) -> _F64:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,):
        raise WrongShapeError(f"{what} must have shape (3,), got {v.shape}")
    _finite(what, v)
    return v


def _positive(what: str, value: float) -> float:
    v = float(value)
    if np.isnan(v):
        raise NonFiniteError(f"{what} must be finite, got nan")
    if not v > 0:
        raise ParameterOutOfRangeError(f"{what} = {v:g} is out of range: must be > 0")
    return v


def _check_count(what: str, count: float) -> int:
    """``count`` poses, refused beyond :data:`MAX_POSES` (before any is made)."""
    if not count <= MAX_POSES:
        raise ParameterOutOfRangeError(
            f"{what} would give about {count:.3g} poses, more than {MAX_POSES}; "
            "use a larger step or cut the path into pieces"
        )
    return int(count)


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


def _matrices(q: _F64) -> _F64:
    """Rotation matrices (N, 3, 3) of unit quaternions (N, 4) (w, x, y, z)."""
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def _segment(a: _F64, b: _F64, t: _F64) -> _F64:
    """Poses (N, 4, 4) at fractions ``t`` (N,) of the segment from ``a`` to ``b``."""
    qa, qb = _quat(a[:3, :3]), _quat(b[:3, :3])
    d = float(np.dot(qa, qb))
    if d < 0:
        qb, d = -qb, -d
    t = t[:, None]
    if d > 0.9995:
        q = qa + t * (qb - qa)
    else:
        th = np.arccos(d)
        q = (np.sin((1 - t) * th) * qa + np.sin(t * th) * qb) / np.sin(th)
    out = np.zeros((len(t), 4, 4))
    out[:, :3, :3] = _matrices(q / np.linalg.norm(q, axis=1, keepdims=True))
    out[:, :3, 3] = (1 - t) * a[:3, 3] + t * b[:3, 3]
    out[:, 3, 3] = 1.0
    return out


def slerp(a: npt.ArrayLike, b: npt.ArrayLike, t: float) -> _F64:
    """The pose at fraction `t` (0: `a`, 1: `b`) of the segment from `a` to
    `b`: translation linear, rotation by slerp along the shorter arc.

    >>> import numpy as np
    >>> b = np.eye(4); b[2, 3] = 1.0
    >>> float(slerp(np.eye(4), b, 0.25)[2, 3])
    0.25
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return _segment(a, b, np.array([float(t)]))[0]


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
        raise WrongShapeError(f"waypoints must have shape (K, 4, 4) with K >= 1, got {w.shape}")
    for k, m in enumerate(w):
        _pose(f"waypoints[{k}]", m)
    max_step, max_angle = _positive("max_step", max_step), _positive("max_angle", max_angle)
    counts = []
    for a, b in itertools.pairwise(w):
        dp = float(np.linalg.norm(b[:3, 3] - a[:3, 3]))
        counts.append(max(1.0, np.ceil(max(dp / max_step, _angle(a, b) / max_angle) - 1e-9)))
    _check_count("interpolate", 1 + float(np.sum(counts)))
    out = [w[:1]]
    for (a, b), steps in zip(itertools.pairwise(w), counts, strict=False):
        n = int(steps)
        out.append(_segment(a, b, np.arange(1, n + 1) / n))
    return np.concatenate(out)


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
    s = _pose("start", start)
    c, u = _vector3("center", center), _vector3("axis", axis)
    if not np.any(u):
        raise InvalidAxisError(f"axis must be non-zero, got {u.tolist()}")
    u = u / np.abs(u).max()  # scaled first: a tiny axis is a direction too
    u = u / np.linalg.norm(u)
    angle = float(angle)
    if not np.isfinite(angle):
        raise NonFiniteError(f"angle must be finite, got {angle}")
    max_step = _positive("max_step", max_step)
    r = s[:3, 3] - c
    radius = float(np.linalg.norm(r - np.dot(r, u) * u))
    steps = max(1, _check_count("arc", np.ceil(abs(angle) * radius / max_step)))
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    th = angle * np.arange(steps + 1) / steps
    # Rodrigues: rot(th) r = r + sin(th) k r + (1 - cos(th)) k k r
    kr, kkr = k @ r, k @ (k @ r)
    out = np.repeat(s[None], steps + 1, axis=0)
    out[:, :3, 3] = c + r + np.sin(th)[:, None] * kr + (1 - np.cos(th))[:, None] * kkr
    return out


def circle(
    start: npt.ArrayLike, center: npt.ArrayLike, axis: npt.ArrayLike, max_step: float = 0.005
) -> _F64:
    """A full circle from `start` about `center` along `axis` (see `arc`)."""
    return arc(start, center, axis, 2 * np.pi, max_step)
