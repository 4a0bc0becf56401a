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


def rotate_weighted(points: np.ndarray, axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(N, 3) points (relative to the pivot) each turned by its own angle (N,) radians about a unit axis.

    Rodrigues' formula, vectorised: per frame this runs over every skin point, where building N
    scipy Rotations would cost several times more.
    """
    k = np.asarray(axis, dtype=np.float64)
    theta = np.asarray(angles, dtype=np.float64)[:, None]
    cos, sin = np.cos(theta), np.sin(theta)
    # (points @ k)[:, None] * k, not np.outer: the same numbers, and np.outer took 6 ms at 10k points here.
    return points * cos + np.cross(k, points) * sin + (points @ k)[:, None] * k * (1.0 - cos)
