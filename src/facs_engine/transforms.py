"""Rotation and placement helpers on arrays (right-handed, degrees at the API, radians inside).

Rotations are scipy's :class:`~scipy.spatial.transform.Rotation`, imported on first use (scipy.spatial
is a large import, and the back ends import this module at start-up through the face mesh).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .models.face import Transform


def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """(3, 3) float64 rotation by ``angle`` radians about unit-normalised ``axis`` (right-hand rule)."""
    from scipy.spatial.transform import Rotation

    k = np.asarray(axis, dtype=np.float64)
    return Rotation.from_rotvec(k / np.linalg.norm(k) * angle).as_matrix()


def euler_matrix(degrees: tuple[float, float, float]) -> np.ndarray:
    """(3, 3) rotation about x, then y, then z (fixed axes, degrees): R = Rz @ Ry @ Rx."""
    if not any(degrees):  # most placements turn nothing: skip scipy.spatial's import (0.14-0.23 s)
        return np.eye(3)
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("xyz", degrees, degrees=True).as_matrix()


def place(points: np.ndarray, t: Transform, mirror: bool = False) -> np.ndarray:
    """Apply a component placement to (N, 3) points; ``mirror`` places the x = 0 mirror image.

    Mirroring reflects the placed points, so the caller must flip triangle winding.
    """
    scale = np.broadcast_to(np.asarray(t.scale, dtype=np.float64), (3,))
    out = (points * scale) @ euler_matrix(t.rotate_deg).T + np.asarray(t.translate, dtype=np.float64)
    if mirror:
        out = out * np.array([-1.0, 1.0, 1.0])
    return out


def rotation_axis_angle(R: np.ndarray) -> tuple[np.ndarray, float]:
    """(unit axis (3,), angle in radians, 0..pi) of a (3, 3) rotation; the x axis and 0 for the identity."""
    from scipy.spatial.transform import Rotation

    rotvec = Rotation.from_matrix(R).as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    if angle < 1e-12:
        return np.array([1.0, 0.0, 0.0]), 0.0
    return rotvec / angle, angle


def rotate_weighted(points: np.ndarray, axis: np.ndarray, angles: np.ndarray, pivot: np.ndarray | None = None,
                    dtype=np.float64, index: np.ndarray | None = None) -> np.ndarray:
    """(N, 3) points each turned by its own angle (radians) about a unit axis through ``pivot`` (3,).

    ``angles`` is (N,), or with ``index`` (N,) int, the (M,) distinct angles that ``index`` picks
    from (a rig's weights take few distinct values: the cosines are then M, not N). Without ``pivot``
    the points are relative to it already. Rodrigues' formula on three contiguous coordinate planes:
    per frame this runs over tens of thousands of skin points, where (N, 3) arrays with a broadcast
    inner dimension of 3 (``np.cross``, ``v[:, None] * k``) cost 5-10x more here, and N scipy
    Rotations more still. Arithmetic in float64; the result in ``dtype``.
    """
    kx, ky, kz = (float(a) for a in np.asarray(axis, dtype=np.float64).ravel())
    theta = np.asarray(angles, dtype=np.float64).ravel()
    cos, sin = np.cos(theta), np.sin(theta)
    if index is not None:
        cos, sin = np.take(cos, index), np.take(sin, index)  # take: fancy indexing is slower at these sizes
    origin = (0.0, 0.0, 0.0) if pivot is None else tuple(float(a) for a in np.asarray(pivot).ravel())
    x, y, z = (points[:, k].astype(np.float64) for k in range(3))
    for p, o in zip((x, y, z), origin):
        if o:
            p -= o
    along = kx * x + ky * y + kz * z  # (p . k) (1 - cos): the part along the axis that stays
    along *= 1.0 - cos
    out = np.empty((len(x), 3), dtype=dtype)
    for k, (p, cross, kk) in enumerate(((x, ky * z - kz * y, kx), (y, kz * x - kx * z, ky), (z, kx * y - ky * x, kz))):
        cross *= sin
        cross += p * cos
        cross += kk * along
        cross += origin[k]
        out[:, k] = cross
    return out
