"""Per-frame vertex normals (paper §5): the mean of the adjacent faces' unit normals, with the crease rule.

On a crease row (the upper-lid edge) a vertex averages only the two quads of the cell row above it
(the lid's outer surface) that touch it, so the lid's edge reads as an edge.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # scipy is imported when a normal computation is compiled (back ends import this module early)
    import scipy.sparse as sp

    from .lattice import SkinTopology


def face_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T, 3) unit normals of (T, 3) triangles over (V, 3) vertices; zero-area faces give (0, 0, 0)."""
    p = vertices[triangles]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


def incidence(n_vertices: int, triangles: np.ndarray, skin: SkinTopology | None = None, creases=()) -> sp.csr_matrix:
    """(V, T) float32 matrix summing each vertex's adjacent face normals, honouring crease rows."""
    import scipy.sparse as sp

    T = len(triangles)
    rows = triangles.ravel()
    cols = np.repeat(np.arange(T), 3)
    keep = np.ones(len(rows), dtype=bool)
    extra_r, extra_c = [], []
    if skin is not None and len(creases):
        crease_rows = np.asarray(sorted(set(creases)), dtype=np.int64)
        # Only the skin rows that have a cell row above them (row >= 1) follow the rule.
        crease_rows = crease_rows[crease_rows >= 1]
        in_crease = np.zeros(n_vertices, dtype=bool)
        skin_v = np.arange(skin.n_vertices)
        in_crease[skin_v[np.isin(skin.row, crease_rows)]] = True
        keep = ~in_crease[rows]
        ring_len = skin.ring.shape[1]
        for r in crease_rows:
            for k in range(ring_len):
                v = skin.ring[r, k]
                for q in (k - 1, k):  # the two quads of the row above that share this vertex
                    for t in skin.quad_triangles[r - 1, q % ring_len]:
                        if v in triangles[t]:
                            extra_r.append(v)
                            extra_c.append(t)
    data = np.ones(int(keep.sum()) + len(extra_r), dtype=np.float32)
    r = np.concatenate([rows[keep], np.asarray(extra_r, dtype=np.int64)])
    c = np.concatenate([cols[keep], np.asarray(extra_c, dtype=np.int64)])
    return sp.csr_matrix((data, (r, c)), shape=(n_vertices, T))


class VertexNormals:
    """Compiled normal computation for fixed topology: ``normals(vertices) -> (V, 3) float32`` unit vectors.

    Per frame: face normals from coordinate planes (``take`` on contiguous arrays is several times faster
    than gathering (T, 3, 3) rows), then one incidence product per axis.
    """

    def __init__(self, n_vertices: int, triangles: np.ndarray, skin: SkinTopology | None = None, creases=()):
        self.triangles = np.ascontiguousarray(triangles)
        self.matrix = incidence(n_vertices, self.triangles, skin, creases)
        self._corners = [np.ascontiguousarray(self.triangles[:, k], dtype=np.intp) for k in range(3)]

    def __call__(self, vertices: np.ndarray) -> np.ndarray:
        v = np.asarray(vertices, dtype=np.float32)
        a, b, c = self._corners
        x, y, z = (np.ascontiguousarray(v[:, k]) for k in range(3))
        ax, ay, az = x.take(a), y.take(a), z.take(a)
        ux, uy, uz = x.take(b) - ax, y.take(b) - ay, z.take(b) - az
        wx, wy, wz = x.take(c) - ax, y.take(c) - ay, z.take(c) - az
        n = (uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx)
        length = np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        inv = np.divide(1.0, length, out=np.zeros_like(length), where=length > 0)  # zero-area faces count 0
        summed = np.empty((3, len(v)), dtype=np.float32)
        for k in range(3):
            summed[k] = _matvec(self.matrix, n[k] * inv)
        norm = np.sqrt((summed * summed).sum(axis=0))
        np.divide(summed, norm, out=summed, where=norm > 0)
        return np.ascontiguousarray(summed.T)


def _matvec(A: sp.csr_matrix, x: np.ndarray) -> np.ndarray:
    from .operator import _csr_matvec

    if _csr_matvec is None:  # pragma: no cover
        return A @ x
    y = np.zeros(A.shape[0], dtype=np.float32)
    _csr_matvec(A.shape[0], A.shape[1], A.indptr, A.indices, A.data, np.ascontiguousarray(x, dtype=np.float32), y)
    return y
