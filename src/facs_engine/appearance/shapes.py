"""Curves and soft shapes over the parametric plane, evaluated at arrays of (u, v) points (pure numpy)."""

from __future__ import annotations

import numpy as np

from ..models.appearance import Band, Blob, Outline

#: Curve samples per control-point segment of a smooth curve.
CURVE_SAMPLES = 16
#: Resampling step of curves for the distance search, cells (distance error <= half of it).
DENSE_STEP = 0.02


def smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def curve(points, closed: bool, smooth: bool) -> np.ndarray:
    """(K, 2) polyline of a control polygon: itself, or the uniform Catmull-Rom curve through its points
    (closed: the last sample repeats the first)."""
    P = np.asarray(points, dtype=np.float64)
    if not smooth or len(P) < 3:
        return np.vstack([P, P[:1]]) if closed else P
    if closed:
        ext = np.vstack([P[-1:], P, P[:2]])
        segs = len(P)
    else:
        ext = np.vstack([2 * P[0] - P[1], P, 2 * P[-1] - P[-2]])
        segs = len(P) - 1
    t = np.linspace(0.0, 1.0, CURVE_SAMPLES, endpoint=False)[:, None]
    out = []
    for k in range(segs):
        p0, p1, p2, p3 = ext[k], ext[k + 1], ext[k + 2], ext[k + 3]
        out.append(
            0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2 + (-p0 + 3 * p1 - 3 * p2 + p3) * t**3)
        )
    out.append((P[:1] if closed else P[-1:]))
    return np.vstack(out)


def control_arclength(points, line: np.ndarray, smooth: bool) -> np.ndarray:
    """Arc-length parameter (0..1) along ``line`` of each control point (for per-point profiles)."""
    n = len(points)
    per = CURVE_SAMPLES if smooth and n >= 3 else 1
    s = _cumlen(line)
    idx = np.arange(n) * per
    return s[np.minimum(idx, len(s) - 1)] / max(s[-1], 1e-12)


def _cumlen(line: np.ndarray) -> np.ndarray:
    return np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))]


def densify(line: np.ndarray, step: float = DENSE_STEP) -> np.ndarray:
    """The polyline resampled so consecutive points are at most ``step`` apart (its corners kept)."""
    seg = np.linalg.norm(np.diff(line, axis=0), axis=1)
    k = np.maximum(1, np.ceil(seg / step).astype(int))
    t = np.concatenate([np.arange(n) / n for n in k])
    start = np.repeat(np.arange(len(seg)), k)
    pts = line[start] + t[:, None] * (line[start + 1] - line[start])
    return np.vstack([pts, line[-1:]])


def polyline_distance(
    pts: np.ndarray, line: np.ndarray, max_distance: float = np.inf
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Distance of points (N, 2) to a polyline (K, 2), to within ``DENSE_STEP / 2``; points farther
    than ``max_distance`` get distance inf (parameter and side then undefined) and cost little.

    Returns (N,) distance, (N,) arc-length parameter 0..1 of the nearest point, and (N,) signed offset
    across the curve at the nearest point (along its normal; > 0 right of the curve's direction as seen
    in the front view, u to the right and v down), continuous past the curve's ends where a side sign
    would jump; and (N,) how far past an end the point lies, along the end's tangent (0 beside the curve).
    The polyline is resampled densely and searched with a k-d tree: O(N log K), not O(N K).
    """
    from scipy.spatial import cKDTree

    dense = densify(np.asarray(line, dtype=np.float64))
    cum = _cumlen(dense)
    d, k = cKDTree(dense).query(pts, distance_upper_bound=max_distance)
    k = np.minimum(k, len(dense) - 1)
    tangent = np.gradient(dense, axis=0)
    tangent = (tangent / np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12))[k]
    rel = pts - dense[k]
    across = tangent[:, 0] * rel[:, 1] - tangent[:, 1] * rel[:, 0]
    ahead = (rel * tangent).sum(axis=1)
    past = np.where(k == 0, np.maximum(0.0, -ahead), np.where(k == len(dense) - 1, np.maximum(0.0, ahead), 0.0))
    return d, cum[k] / max(cum[-1], 1e-12), across, past


def inside_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(N,) bool: even-odd rule for a closed polygon (K, 2) whose last point repeats the first.

    Points are grouped by v (a texel grid has one v per row), so each group costs one set of edge
    crossings and a sorted search."""
    x0, y0, x1, y1 = poly[:-1, 0], poly[:-1, 1], poly[1:, 0], poly[1:, 1]
    out = np.zeros(len(pts), dtype=bool)
    vals, inverse = np.unique(pts[:, 1], return_inverse=True)
    order = np.argsort(inverse, kind="stable")
    bounds = np.searchsorted(inverse[order], np.arange(len(vals) + 1))
    for g, y in enumerate(vals):
        idx = order[bounds[g] : bounds[g + 1]]
        crosses = (y0 > y) != (y1 > y)
        xs = np.sort(x0[crosses] + (y - y0[crosses]) * (x1[crosses] - x0[crosses]) / (y1[crosses] - y0[crosses]))
        out[idx] = (len(xs) - np.searchsorted(xs, pts[idx, 0], side="right")) % 2 == 1
    return out


def _profile_at(values, knots: np.ndarray, t: np.ndarray) -> np.ndarray:
    v = np.atleast_1d(np.asarray(values, dtype=np.float64))
    if len(v) == 1:
        return np.full_like(t, v[0])
    return np.interp(t, knots, v)


def outline_polygon(shape: Outline) -> np.ndarray:
    """The outline's closed polyline; one that starts and ends on u = 0 is closed through its mirror
    image, so it has no edge on the midline."""
    P = np.asarray(shape.points, dtype=np.float64)
    if abs(P[0, 0]) < 1e-9 and abs(P[-1, 0]) < 1e-9:
        P = np.vstack([P, P[-2:0:-1] * np.array([-1.0, 1.0])])
    return curve(P, closed=True, smooth=shape.smooth)


def coverage(shape, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Coverage 0..1 of a shape (Outline, Band or Blob) at points (u, v) (arrays of one shape)."""
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    if isinstance(shape, Outline):
        poly = outline_polygon(shape)
        pts = np.stack([u, v], -1).reshape(-1, 2)
        d = polyline_distance(pts, poly, shape.softness)[0]
        sd = np.where(inside_polygon(pts, poly), d, -d)
        return smoothstep(-shape.softness / 2, shape.softness / 2, sd).reshape(u.shape)
    if isinstance(shape, Band):
        line = curve(shape.points, closed=False, smooth=shape.smooth)
        pts = np.stack([u, v], -1).reshape(-1, 2)
        d, t, _, _ = polyline_distance(pts, line, max(np.atleast_1d(shape.width)) / 2 + shape.softness)
        knots = control_arclength(shape.points, line, shape.smooth)
        half = _profile_at(shape.width, knots, t) / 2
        dens = _profile_at(shape.density, knots, t)
        # Past the curve's ends the band fades out (its caps are round, not cut).
        c = smoothstep(-shape.softness / 2, shape.softness / 2, half - d) * dens
        return c.reshape(u.shape)
    if isinstance(shape, Blob):
        return gaussian(u, v, shape.center, shape.sigma, shape.angle_deg)
    raise TypeError(type(shape).__name__)


def gaussian(u, v, center, sigma, angle_deg: float = 0.0) -> np.ndarray:
    """exp(-r²/2) of an elliptic gaussian with radii ``sigma`` turned by ``angle_deg``."""
    a = np.radians(angle_deg)
    du, dv = u - center[0], v - center[1]
    x = np.cos(a) * du + np.sin(a) * dv
    y = -np.sin(a) * du + np.cos(a) * dv
    return np.exp(-0.5 * ((x / sigma[0]) ** 2 + (y / sigma[1]) ** 2))


def bounds(shape) -> tuple[float, float, float, float]:
    """(u0, u1, v0, v1) outside which the shape's coverage is 0 (gaussians: 3.5 sigma)."""
    if isinstance(shape, Blob):
        r = 3.5 * max(shape.sigma)
        pts = np.array([[shape.center[0] - r, shape.center[1] - r], [shape.center[0] + r, shape.center[1] + r]])
        pad = 0.0
    elif isinstance(shape, Outline):
        pts = outline_polygon(shape)
        pad = shape.softness
    else:
        pts = curve(shape.points, closed=False, smooth=shape.smooth)
        pad = max(np.atleast_1d(shape.width)) / 2 + shape.softness
    (u0, v0), (u1, v1) = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    return float(u0), float(u1), float(v0), float(v1)
