"""Segment–triangle and triangle–triangle intersection of meshes (the face's collision checks).

One Möller–Trumbore test with two touching rules:

* ``touching=True`` counts contact as a hit (a segment ending on a triangle, or grazing its edge):
  the strict rule for a skin that must not even touch itself;
* ``touching=False`` counts only proper crossings (the interior of the segment through the interior
  of the triangle): for separate meshes that may rest against each other (teeth in the lips).

Used by ``au_library/faces/check_default.py`` and the inventory tests.
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-9


def segments_cross_triangles(O: np.ndarray, D: np.ndarray, P0: np.ndarray, P1: np.ndarray, P2: np.ndarray,
                             touching: bool = True, eps: float = _EPS) -> np.ndarray:
    """Does segment k (O[k] .. O[k] + D[k]) cross triangle k (P0[k], P1[k], P2[k])?

    Parameters
    ----------
    O, D, P0, P1, P2 : (K, 3) float64, cm — rows paired.
    touching : bool — count contact (inclusive bounds) or only proper crossings (exclusive bounds).

    Returns
    -------
    (K,) bool
    """
    e1, e2 = P1 - P0, P2 - P0
    pv = np.cross(D, e2)
    det = np.einsum("ij,ij->i", e1, pv)
    good = np.abs(det) > 1e-14
    inv = np.where(good, 1.0 / np.where(good, det, 1.0), 0.0)
    tv = O - P0
    u = np.einsum("ij,ij->i", tv, pv) * inv
    qv = np.cross(tv, e1)
    v = np.einsum("ij,ij->i", D, qv) * inv
    t = np.einsum("ij,ij->i", e2, qv) * inv
    lo, hi = (-eps, 1 + eps) if touching else (eps, 1 - eps)
    return good & (u >= lo) & (v >= lo) & (u + v <= hi) & (t >= lo) & (t <= hi)


def _boxes(V: np.ndarray, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    Q = V[T]
    return Q.min(1), Q.max(1)


def candidate_pairs(Va: np.ndarray, Ta: np.ndarray, Vb: np.ndarray | None = None, Tb: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Triangle pairs (a, b) whose bounding boxes overlap (uniform-grid broad phase).

    With one mesh (``Vb is None``) the pairs are a < b and share no vertex; with two, every
    overlapping pair of a triangle of A and one of B.

    Returns
    -------
    A, B : (P,) int64 triangle indices into Ta and Tb (or Ta).
    """
    same = Vb is None
    if same:
        Vb, Tb = Va, Ta
    loa, hia = _boxes(Va, Ta)
    lob, hib = _boxes(Vb, Tb)
    Q = Va[Ta]
    cell = 1.5 * float(np.median(np.linalg.norm(Q[:, 1] - Q[:, 0], axis=1)))
    lo = np.concatenate([loa, lob]) if not same else loa
    hi = np.concatenate([hia, hib]) if not same else hia
    a = np.floor(lo / cell).astype(np.int64)
    n = np.floor(hi / cell).astype(np.int64) - a + 1
    cnt = n.prod(1)
    tri = np.repeat(np.arange(len(lo)), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    nr = n[tri]
    ix = a[tri, 0] + k % nr[:, 0]
    iy = a[tri, 1] + (k // nr[:, 0]) % nr[:, 1]
    iz = a[tri, 2] + k // (nr[:, 0] * nr[:, 1])
    key = ((ix + 4096) << 42) | ((iy + 4096) << 21) | (iz + 4096)
    order = np.argsort(key, kind="stable")
    key, tri = key[order], tri[order]
    start = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    end = np.r_[start[1:], len(key)]
    i = np.arange(len(key))
    c = np.repeat(end, end - start) - i - 1  # later members of the same cell
    ii = np.repeat(i, c)
    jj = ii + 1 + (np.arange(c.sum()) - np.repeat(np.cumsum(c) - c, c))
    A, B = np.minimum(tri[ii], tri[jj]), np.maximum(tri[ii], tri[jj])
    N = len(lo)
    pk = np.unique(A * N + B)
    A, B = pk // N, pk % N
    if same:
        keep = A != B
    else:  # one triangle of each mesh
        na = len(Ta)
        keep = (A < na) & (B >= na)
        B = B - na
    A, B = A[keep], B[keep]
    overlap = np.all((loa[A] <= hib[B]) & (lob[B] <= hia[A]), axis=1)
    A, B = A[overlap], B[overlap]
    if same:
        shared = (Ta[A][:, :, None] == Ta[B][:, None, :]).any((1, 2))
        A, B = A[~shared], B[~shared]
    return A, B


def _pair_hits(Va, Ta, A, Vb, Tb, B, touching):
    """Does an edge of triangle Ta[A[k]] cross triangle Tb[B[k]]? (K,) bool."""
    P0, P1, P2 = (Vb[Tb[B, k]] for k in range(3))
    hit = np.zeros(len(A), dtype=bool)
    for e in range(3):
        O = Va[Ta[A, e]]
        hit |= segments_cross_triangles(O, Va[Ta[A, (e + 1) % 3]] - O, P0, P1, P2, touching)
    return hit


def self_intersections(V: np.ndarray, T: np.ndarray, touching: bool = True) -> np.ndarray:
    """(k, 2) pairs of triangles of one mesh that share no vertex and intersect (an edge of one crosses the other).

    V : (N, 3) positions, cm; T : (F, 3) int triangles.
    """
    V = np.asarray(V, dtype=np.float64)
    A, B = candidate_pairs(V, T)
    hit = _pair_hits(V, T, A, V, T, B, touching) | _pair_hits(V, T, B, V, T, A, touching)
    return np.stack([A[hit], B[hit]], 1)


def mesh_intersections(Va: np.ndarray, Ta: np.ndarray, Vb: np.ndarray, Tb: np.ndarray,
                       touching: bool = False) -> np.ndarray:
    """(k, 2) pairs (triangle of A, triangle of B) of two separate meshes that cross each other."""
    Va, Vb = np.asarray(Va, dtype=np.float64), np.asarray(Vb, dtype=np.float64)
    if not len(Ta) or not len(Tb):
        return np.zeros((0, 2), dtype=np.int64)
    A, B = candidate_pairs(Va, Ta, Vb, Tb)
    hit = _pair_hits(Va, Ta, A, Vb, Tb, B, touching) | _pair_hits(Vb, Tb, B, Va, Ta, A, touching)
    return np.stack([A[hit], B[hit]], 1)


def sphere_clearance(V: np.ndarray, T: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Smallest distance outside a sphere of the mesh's vertices and points on its triangles, cm.

    Negative where the mesh enters the sphere (skin inside an eyeball). V : (N, 3); T : (F, 3).
    Only triangles within 1 cm of the sphere are sampled (vertices, edge midpoints, centroid).
    """
    c = np.asarray(centre, dtype=np.float64)
    Q = np.asarray(V, dtype=np.float64)[T]
    q = Q[np.linalg.norm(Q.mean(1) - c, axis=1) < radius + 1.0]
    if not len(q):
        return np.inf
    best = np.inf
    for w in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5), (1 / 3, 1 / 3, 1 / 3)):
        best = min(best, float((np.linalg.norm(np.einsum("k,tkj->tj", np.array(w), q) - c, axis=1) - radius).min()))
    return best


def rigidly_moved(rest: np.ndarray, posed: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Where the rigid motion that best maps ``rest`` onto ``posed`` (Kabsch fit) takes ``point``.

    rest, posed : (N, 3) the same points before and after a rigid motion (an eyeball's vertices);
    point : (3,) e.g. the eyeball's rest centre. Returns (3,) float64.
    """
    X, Y = np.asarray(rest, dtype=np.float64), np.asarray(posed, dtype=np.float64)
    mx, my = X.mean(0), Y.mean(0)
    U, _, Wt = np.linalg.svd((X - mx).T @ (Y - my))
    d = np.sign(np.linalg.det(U @ Wt))
    R = (U @ np.diag([1, 1, d]) @ Wt).T
    return my + R @ (np.asarray(point, dtype=np.float64) - mx)


def eye_clearance(rig, vertices: np.ndarray) -> float:
    """Smallest distance of a posed head's skin outside any of its eyeballs, cm (negative: skin inside).

    rig : a compiled ``Rig`` (its mesh parts, rest positions and eye components);
    vertices : (V, 3) the posed head. Each eyeball's centre follows the eye's rigid motion.
    """
    radius = next(c.radius for c in rig.face.components.values() if c.kind == "eye")
    skin = vertices[: rig.mesh.n_skin]
    best = np.inf
    for p in rig.mesh.parts:
        if p.attach == "eye":
            s, e = p.vertices
            centre = rigidly_moved(rig.rest[s:e], vertices[s:e], p.pivot)
            best = min(best, sphere_clearance(skin, rig.mesh.skin.triangles, centre, radius))
    return best
