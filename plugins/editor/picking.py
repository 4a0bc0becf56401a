"""Picking in a view, pure numpy: the ray under a pixel, the nearest lattice point, a box's points.

Pixels are a view's own: x right, y down, origin at the view's top-left corner (what
:meth:`Camera.project` returns). Points are projected with the view's camera; a point behind the
camera (perspective) is never picked.
"""

from __future__ import annotations

import numpy as np

from facs_engine_plugins.gl.camera import Camera

#: How far (pixels) from a point a click still picks it.
PICK_RADIUS = 10.0
#: Depth (cm) behind the front-most candidate that still counts as the surface seen.
LAYER = 1.5


def project(camera: Camera, points: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """(N, 2) pixel positions of (N, 3) ``points`` and an (N,) bool mask of those in front of the camera."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    clip = np.c_[p, np.ones(len(p))] @ camera.matrix(width / height).T
    w = clip[:, 3]
    front = w > 1e-9
    ndc = clip[:, :2] / np.where(front, w, 1.0)[:, None]
    px = np.c_[(ndc[:, 0] + 1) * 0.5 * width, (1 - ndc[:, 1]) * 0.5 * height]
    return px, front


def depth(camera: Camera, points: np.ndarray) -> np.ndarray:
    """(N,) distance of ``points`` in front of the camera along its view direction, cm."""
    return (np.asarray(points, dtype=np.float64).reshape(-1, 3) - camera.eye()) @ -camera.direction()


def ray(camera: Camera, x: float, y: float, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """(origin (3,), unit direction (3,)) of the ray through view pixel (x, y)."""
    inv = np.linalg.inv(camera.matrix(width / height))
    nx, ny = 2.0 * x / width - 1.0, 1.0 - 2.0 * y / height
    near = inv @ np.array([nx, ny, -1.0, 1.0])
    far = inv @ np.array([nx, ny, 1.0, 1.0])
    a, b = near[:3] / near[3], far[:3] / far[3]
    d = b - a
    return a, d / np.linalg.norm(d)


def nearest(
    camera: Camera, points: np.ndarray, x: float, y: float, width: int, height: int, radius: float = PICK_RADIUS,
    layer: float = LAYER, hidden_beyond: float = np.inf,
) -> int | None:
    """Index of the point to pick at pixel (x, y): of the points drawn within ``radius`` pixels, those
    within ``layer`` cm of the front-most one (the surface the user sees, not the back of the head
    behind it), and of those the nearest on screen. Points deeper than ``hidden_beyond`` (cm from
    the camera, e.g. behind an eye the ray hits) are not picked. None when there is none."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    px, front = project(camera, pts, width, height)
    d = np.hypot(px[:, 0] - x, px[:, 1] - y)
    z = depth(camera, pts)
    ok = front & (d <= radius) & (z <= hidden_beyond)
    if not ok.any():
        return None
    cand = np.flatnonzero(ok)
    cand = cand[z[cand] <= z[cand].min() + layer]
    return int(cand[np.argmin(d[cand])])


def in_box(camera: Camera, points: np.ndarray, box: tuple[float, float, float, float], width: int, height: int) -> np.ndarray:
    """(K,) indices of the points drawn inside ``box`` = (x0, y0, x1, y1) view pixels (any corner order)."""
    x0, y0, x1, y1 = box
    px, front = project(camera, points, width, height)
    inside = (px[:, 0] >= min(x0, x1)) & (px[:, 0] <= max(x0, x1)) & (px[:, 1] >= min(y0, y1)) & (px[:, 1] <= max(y0, y1))
    return np.flatnonzero(inside & front)


def ray_sphere(origin: np.ndarray, direction: np.ndarray, centre: np.ndarray, radius: float) -> float | None:
    """Distance along the ray to its first hit of the sphere, or None when it misses."""
    oc = np.asarray(origin) - np.asarray(centre)
    b = float(oc @ direction)
    c = float(oc @ oc) - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    t = -b - np.sqrt(disc)
    if t < 0:
        t = -b + np.sqrt(disc)
    return t if t >= 0 else None


def plane_point(origin: np.ndarray, direction: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Where the ray meets the plane through ``point`` with ``normal`` (the ray's origin if parallel)."""
    denom = float(direction @ normal)
    if abs(denom) < 1e-12:
        return np.asarray(origin, dtype=np.float64)
    t = float((np.asarray(point) - origin) @ normal) / denom
    return np.asarray(origin) + t * np.asarray(direction)
