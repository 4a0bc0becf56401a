"""Prefabricated components (paper §1.1): eyeball spheres and polygonal teeth, built in their own frame.

Each builder returns vertices, triangles and the triangle ranges of its materials; the face mesh
places them with the face's transforms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .models.face import EyeComponent, TeethComponent


@dataclass(frozen=True)
class ComponentGeometry:
    """Geometry in the component's frame.

    vertices : (N, 3) float64; triangles : (T, 3) int32, counter-clockwise outside;
    materials : ((name, first triangle, end triangle), ...) contiguous ranges.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    materials: tuple[tuple[str, int, int], ...]


def eyeball(spec: EyeComponent, segments: int = 32) -> ComponentGeometry:
    """A sphere of ``spec.radius`` about the origin looking along +z, with pupil, iris and sclera zones.

    Rings are placed exactly on the pupil and iris edges so the colours have crisp borders.
    """
    R = spec.radius
    pupil = np.arcsin(spec.pupil_radius / R)
    iris = np.arcsin(spec.iris_radius / R)
    # Polar angle from the gaze axis (+z), 0 .. pi.
    thetas = np.concatenate(
        [np.linspace(0, pupil, 3)[1:], np.linspace(pupil, iris, 4)[1:], np.linspace(iris, np.pi, 15)[1:-1]]
    )
    phis = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    st, ct = np.sin(thetas)[:, None], np.cos(thetas)[:, None]
    ring = np.stack([st * np.cos(phis), st * np.sin(phis), np.repeat(ct, segments, axis=1)], -1)
    front, back = np.array([[0, 0, R]]), np.array([[0, 0, -R]])
    verts = np.concatenate([front, R * ring.reshape(-1, 3), back])
    n_rings = len(thetas)

    def rid(k: int, s: np.ndarray) -> np.ndarray:
        return 1 + k * segments + (s % segments)

    s = np.arange(segments)
    tris: list[np.ndarray] = []
    ranges = []
    # Triangles are built ring band by ring band; the band's outer ring angle decides its material.
    edges = [pupil, iris, np.pi + 1]
    names = ["pupil", "iris", "sclera"]
    band_mat = []
    bands = [np.stack([np.zeros(segments, int), rid(0, s + 1), rid(0, s)], -1)]
    band_mat.append(0)
    for k in range(n_rings - 1):
        a, b = rid(k, s), rid(k, s + 1)
        c, d = rid(k + 1, s + 1), rid(k + 1, s)
        bands.append(np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]))
        band_mat.append(int(np.searchsorted(edges, thetas[k + 1] - 1e-9)))
    last = len(verts) - 1
    bands.append(np.stack([rid(n_rings - 1, s), rid(n_rings - 1, s + 1), np.full(segments, last)], -1))
    band_mat.append(2)
    start = 0
    for mat in range(3):
        chunk = [b for b, bm in zip(bands, band_mat) if bm == mat]
        tri = np.concatenate(chunk)
        tris.append(tri)
        ranges.append((names[mat], start, start + len(tri)))
        start += len(tri)
    triangles = np.concatenate(tris).astype(np.int32)
    return ComponentGeometry(verts, _outward(verts, triangles, np.zeros(3)), tuple(ranges))


def teeth_row(spec: TeethComponent) -> ComponentGeometry:
    """``spec.count`` tapered boxes along a parabolic arch; the front centre at the origin, the arch toward -z.

    Skull-attached teeth grow downward from y = 0, jaw-attached ones upward; a tooth at arch
    position x is ``spec.edge_rise * (x / half width)**2`` shorter than ``spec.height`` (the incisal curve).
    """
    half_w, depth, h = spec.arch_width / 2, spec.arch_depth, spec.height
    sign = -1.0 if spec.attach == "skull" else 1.0
    # Arc-length spacing along z = -depth * (x / half_w)^2.
    xs = np.linspace(-half_w, half_w, 801)
    zs = -depth * (xs / half_w) ** 2
    arc = np.concatenate([[0], np.cumsum(np.hypot(np.diff(xs), np.diff(zs)))])
    targets = (np.arange(spec.count) + 0.5) / spec.count * arc[-1]
    cx = np.interp(targets, arc, xs)
    cz = -depth * (cx / half_w) ** 2
    tooth_w = arc[-1] / spec.count * 0.92
    thick = min(tooth_w * 1.1, h * 0.7)
    verts, tris = [], []
    for k in range(spec.count):
        tangent = np.array([1.0, 0.0, -2 * depth * cx[k] / half_w**2])
        tangent /= np.linalg.norm(tangent)
        normal = np.array([-tangent[2], 0.0, tangent[0]])  # outward (toward +z at the front)
        centre = np.array([cx[k], 0.0, cz[k]])
        base = len(verts)
        crown = h - spec.edge_rise * (cx[k] / half_w) ** 2
        for level, (y, taper) in enumerate(((0.0, 1.0), (sign * crown, 0.8))):
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = centre + tangent * du * tooth_w / 2 * taper + normal * dv * thick / 2 * taper
                verts.append(p + np.array([0.0, y, 0.0]))
        quads = [(0, 1, 2, 3), (4, 7, 6, 5), (0, 4, 5, 1), (1, 5, 6, 2), (2, 6, 7, 3), (3, 7, 4, 0)]
        for q in quads:
            a, b, c, d = (base + i for i in q)
            tris += [(a, b, c), (a, c, d)]
    v = np.asarray(verts)
    t = np.asarray(tris, dtype=np.int32)
    return ComponentGeometry(v, _outward_boxes(v, t, spec.count), (("teeth", 0, len(t)),))


def _outward(verts: np.ndarray, tris: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Flip triangles whose normal points toward ``centre`` (a convex solid)."""
    p = verts[tris]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    inward = np.einsum("ij,ij->i", n, p.mean(1) - centre) < 0
    out = tris.copy()
    out[inward] = out[inward][:, [0, 2, 1]]
    return out


def _outward_boxes(verts: np.ndarray, tris: np.ndarray, count: int) -> np.ndarray:
    per = len(tris) // count
    return np.concatenate(
        [_outward(verts, tris[k * per : (k + 1) * per], verts[k * 8 : k * 8 + 8].mean(0)) for k in range(count)]
    )
