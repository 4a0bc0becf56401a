"""Small rotation and placement helpers on arrays (right-handed, degrees at the API, radians inside)."""

from __future__ import annotations

import numpy as np

from .models.face import Transform


def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """(3, 3) float64 rotation by ``angle`` radians about unit-normalised ``axis`` (right-hand rule)."""
    k = np.asarray(axis, dtype=np.float64)
    k = k / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


def euler_matrix(degrees: tuple[float, float, float]) -> np.ndarray:
    """(3, 3) rotation about x, then y, then z (angles in degrees): R = Rz @ Ry @ Rx."""
    rx, ry, rz = np.radians(degrees)
    X = axis_angle_matrix(np.array([1.0, 0, 0]), rx)
    Y = axis_angle_matrix(np.array([0, 1.0, 0]), ry)
    Z = axis_angle_matrix(np.array([0, 0, 1.0]), rz)
    return Z @ Y @ X


def place(points: np.ndarray, t: Transform, mirror: bool = False) -> np.ndarray:
    """Apply a component placement to (N, 3) points; ``mirror`` places the x = 0 mirror image.

    Mirroring reflects the placed points, so the caller must flip triangle winding.
    """
    scale = np.broadcast_to(np.asarray(t.scale, dtype=np.float64), (3,))
    out = (points * scale) @ euler_matrix(t.rotate_deg).T + np.asarray(t.translate, dtype=np.float64)
    if mirror:
        out = out * np.array([-1.0, 1.0, 1.0])
    return out


def rotate_about(points: np.ndarray, pivot: np.ndarray, R: np.ndarray) -> np.ndarray:
    """(N, 3) points rotated by (3, 3) ``R`` about ``pivot``."""
    return (points - pivot) @ R.T + pivot
