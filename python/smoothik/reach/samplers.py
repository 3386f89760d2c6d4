"""Deterministic orientation sets of a reachability map.

Every voxel of a map is probed with the same set of orientations (as in
Zacharias et al., 2007 and ROS's reuleaux), so that two voxels' indices are
comparable and the set is part of the map's parameters:

- :func:`so3_uniform`: ``K`` rotations spread uniformly over SO(3) by the
  super-Fibonacci spiral (Alexa, "Super-Fibonacci spirals: fast, low-discrepancy
  sampling of SO(3)", CVPR 2022), deterministic, no random generator;
- :func:`approach_directions`: Zacharias' scheme, ``K`` approach directions on
  the unit sphere (a Fibonacci lattice) times ``rolls`` rotations about each:
  the tool's z axis points along ``-d``, toward the voxel centre from the
  point ``d`` on a sphere around it;
- :func:`planar_angles`: ``K`` evenly spaced angles ``phi`` about the world z
  axis for planar arms (task ``planar_pose``).

Rotations are ``(K, 3, 3)`` float64 arrays, columns the tool axes in the world
(base) frame.
"""

from __future__ import annotations

import numpy as np

#: Super-Fibonacci constants (Alexa 2022): sqrt(2) and the real root of psi^4 = psi + 4.
_PHI = np.sqrt(2.0)
_PSI = 1.533751168755204288118041


def quaternions_to_matrices(quat: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(K, 4)`` as ``(w, x, y, z)`` to rotation matrices ``(K, 3, 3)``."""
    q = np.asarray(quat, dtype=float)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def so3_uniform(count: int) -> np.ndarray:
    """``count`` rotations ``(count, 3, 3)`` uniform on SO(3) (super-Fibonacci spiral).

    >>> R = so3_uniform(8)
    >>> R.shape, bool(np.allclose(R @ R.transpose(0, 2, 1), np.eye(3)))
    ((8, 3, 3), True)
    """
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    s = np.arange(count, dtype=float) + 0.5
    r = np.sqrt(s / count)
    big_r = np.sqrt(1.0 - s / count)
    alpha = 2.0 * np.pi * s / _PHI
    beta = 2.0 * np.pi * s / _PSI
    quat = np.stack(
        [r * np.sin(alpha), r * np.cos(alpha), big_r * np.sin(beta), big_r * np.cos(beta)], axis=1
    )
    return quaternions_to_matrices(quat)


def fibonacci_sphere(count: int) -> np.ndarray:
    """``count`` unit vectors ``(count, 3)`` spread evenly on the sphere (Fibonacci lattice)."""
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    i = np.arange(count, dtype=float) + 0.5
    z = 1.0 - 2.0 * i / count
    rho = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    theta = np.pi * (1.0 + np.sqrt(5.0)) * i
    return np.stack([rho * np.cos(theta), rho * np.sin(theta), z], axis=1)


def approach_directions(count: int, rolls: int = 1) -> np.ndarray:
    """Zacharias' orientations: ``count`` approach directions times ``rolls`` rolls.

    Row ``k * rolls + j`` has its z axis along ``-d_k`` (``d_k`` the k-th
    Fibonacci point) and is turned by ``2 pi j / rolls`` about that axis.
    Shape ``(count * rolls, 3, 3)``.

    >>> R = approach_directions(4, rolls=2)
    >>> R.shape, bool(np.allclose(np.linalg.det(R), 1.0))
    ((8, 3, 3), True)
    """
    if rolls < 1:
        raise ValueError(f"rolls must be >= 1, got {rolls}")
    d = fibonacci_sphere(count)
    out = np.empty((count * rolls, 3, 3))
    for k, dk in enumerate(d):
        z = -dk
        helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        x = np.cross(helper, z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        for j in range(rolls):
            a = 2.0 * np.pi * j / rolls
            xr = np.cos(a) * x + np.sin(a) * y
            yr = np.cross(z, xr)
            out[k * rolls + j] = np.stack([xr, yr, z], axis=1)
    return out


def planar_angles(count: int) -> np.ndarray:
    """``count`` angles ``phi`` [rad] in ``[-pi, pi)``, evenly spaced, shape ``(count,)``."""
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    return -np.pi + 2.0 * np.pi * np.arange(count) / count


def nearest_rotation(rotations: np.ndarray, R: np.ndarray) -> int:
    """Index of the rotation of ``rotations`` ``(K, 3, 3)`` nearest to ``R`` ``(3, 3)``
    by geodesic angle (largest ``trace(R_k^T R)``)."""
    traces = np.einsum("kij,ij->k", rotations, np.asarray(R, dtype=float))
    return int(np.argmax(traces))
