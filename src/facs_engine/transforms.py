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


def rotation_axis_angle(R: np.ndarray) -> tuple[np.ndarray, float]:
    """(unit axis (3,), angle in radians) of a (3, 3) rotation; the x axis and 0 for the identity."""
    angle = float(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))
    if angle < 1e-12:
        return np.array([1.0, 0.0, 0.0]), 0.0
    if np.pi - angle < 1e-6:  # half turn: the axis is the column of R + I with the largest norm
        M = R + np.eye(3)
        axis = M[:, np.argmax(np.linalg.norm(M, axis=0))]
        return axis / np.linalg.norm(axis), angle
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2.0 * np.sin(angle))
    return axis / np.linalg.norm(axis), angle


def rotate_weighted(points: np.ndarray, axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(N, 3) points (relative to the pivot) each turned by its own angle (N,) radians about a unit axis."""
    k = np.asarray(axis, dtype=np.float64)
    theta = np.asarray(angles, dtype=np.float64)[:, None]
    cos, sin = np.cos(theta), np.sin(theta)
    return points * cos + np.cross(k, points) * sin + np.outer(points @ k, k) * (1.0 - cos)
