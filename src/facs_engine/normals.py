"""Per-frame vertex normals (paper §5): the mean of the adjacent faces' unit normals, with the crease rule.

On a crease row (the upper-lid edge) a vertex averages only the two quads of the cell row above it
(the lid's outer surface) that touch it, so the lid's edge reads as an edge.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # scipy is imported when a normal computation is compiled (back ends import this module early)
    import scipy.sparse as sp

    from .lattice import SkinTopology

#: Below this many triangles a second thread costs more than it saves.
THREAD_MIN_TRIANGLES = 40_000
#: Above this share of moved vertices a frame recomputes every normal: the subsets' gathers and scatters
#: cost about what they save (on the smile, 29 % moved: 4.0 against 4.9 ms a frame; a synthetic third: no gain).
INCREMENTAL_MAX_MOVED = 0.25
_TINY = np.float32(1e-30)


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

    Per frame, in float32, in place in buffers made once: the vertices as three coordinate planes
    (``take`` on a contiguous plane is several times faster than gathering (T, 3, 3) rows), unit face
    normals from them, one incidence product per axis, and the normalisation. Large meshes run as two
    halves on two threads (triangles, then vertex rows; numpy and scipy's kernel release the GIL).

    Frame to frame an expression moves part of the face: a call where at most
    ``INCREMENTAL_MAX_MOVED`` of the vertices moved (exact comparison with the last call's) recomputes
    only the faces around them and the vertices of those faces, by the same float32 operations in the
    same order, so the result is bit for bit that of a full computation. Not to be called from two
    threads at once (the buffers are shared).
    """

    def __init__(self, n_vertices: int, triangles: np.ndarray, skin: SkinTopology | None = None, creases=(),
                 threads: int | None = None):
        from .operator import _csr_matvec

        self.triangles = np.ascontiguousarray(triangles)
        self._matvec = _csr_matvec  # scipy's C++ kernel (releases the GIL), or None
        A = incidence(n_vertices, self.triangles, skin, creases)
        A.sort_indices()
        self.matrix = A
        V, T = n_vertices, len(self.triangles)
        if threads is None:
            threads = 2 if T >= THREAD_MIN_TRIANGLES and (os.cpu_count() or 1) >= 2 else 1
        self.threads = threads if _csr_matvec is not None else 1
        corners = [np.ascontiguousarray(self.triangles[:, k], dtype=np.intp) for k in range(3)]
        self._corners = corners
        self._planes = np.empty((3, V), dtype=np.float32)
        self._spare = np.empty((3, V), dtype=np.float32)
        self._fresh = False  # the buffers hold the last call's vertices, face and vertex normals
        self._face = np.empty((3, T), dtype=np.float32)  # unit face normals, one plane per axis
        self._summed = np.empty((3, V), dtype=np.float32)
        tri_cuts = np.linspace(0, T, self.threads + 1).astype(int)
        # Vertex bands of equal non-zeros, each with its own rows of the matrix.
        row_cuts = [0, *(int(np.searchsorted(A.indptr, A.nnz * k // self.threads)) for k in range(1, self.threads)), V]
        self._parts = []  # per thread: its triangles and vertex rows, and its scratch planes
        for k in range(self.threads):
            t0, t1 = tri_cuts[k], tri_cuts[k + 1]
            r0, r1 = row_cuts[k], row_cuts[k + 1]
            self._parts.append(dict(
                tris=slice(t0, t1), corners=[c[t0:t1] for c in corners], work=np.empty((7, t1 - t0), dtype=np.float32),
                rows=slice(r0, r1), band=A[r0:r1].tocsr(), norm=np.empty((2, r1 - r0), dtype=np.float32),
            ))

    def __call__(self, vertices: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """(V, 3) unit normals of ``vertices`` (V, 3), into ``out`` (a (V, 3) float32 array) if given."""
        v = np.asarray(vertices, dtype=np.float32)
        if out is None:
            out = np.empty((self.matrix.shape[0], 3), dtype=np.float32)
        moved = self._take_planes(v)
        self._fresh = False  # until this call has finished (an exception leaves the buffers mixed)
        if moved is None:
            self._run(self._face_normals)
            self._run(self._vertex_normals)
        elif len(moved):
            self._update(moved)
        self._fresh = True
        for k in range(3):  # column by column: ~5x faster than copying the transposed (3, V) at once
            out[:, k] = self._summed[k]
        return out

    def _take_planes(self, v: np.ndarray) -> np.ndarray | None:
        """Copy (V, 3) ``v`` into the coordinate planes; (M,) indices of the vertices that differ from the
        last call's, or None: recompute all. (The new planes go to a spare buffer first, so the comparison
        runs on contiguous planes.)"""
        spare = self._spare
        for k in range(3):  # column by column: ~5x faster than copying the transposed (3, V) at once
            spare[k] = v[:, k]
        old, self._planes, self._spare = self._planes, spare, self._planes
        if not self._fresh or not len(self.triangles):
            return None
        moved = np.not_equal(old[0], spare[0])
        for k in (1, 2):
            moved |= np.not_equal(old[k], spare[k])
        idx = np.flatnonzero(moved)
        return None if len(idx) > INCREMENTAL_MAX_MOVED * len(moved) else idx

    def _update(self, moved: np.ndarray) -> None:
        """Recompute the faces around the ``moved`` vertices and the vertices of those faces.

        np.take/np.put throughout: numpy's fancy indexing costs several times more at these sizes.
        """
        V = self._planes.shape[1]
        hit = np.zeros(V, dtype=bool)
        np.put(hit, moved, True)
        a, b, c = self._corners
        tri_hit = np.take(hit, a)
        tri_hit |= np.take(hit, b)
        tri_hit |= np.take(hit, c)
        tris = np.flatnonzero(tri_hit)
        part = dict(corners=[np.take(x, tris) for x in self._corners], work=np.empty((7, len(tris)), dtype=np.float32))
        face = np.empty((3, len(tris)), dtype=np.float32)
        self._face_normals(part, face)
        for k in range(3):
            np.put(self._face[k], tris, face[k], mode="clip")
        hit.fill(False)
        for x in part["corners"]:
            np.put(hit, x, True, mode="clip")
        rows = np.flatnonzero(hit)
        band = self.matrix[rows]  # scipy keeps each row's column order: the sums are the full call's
        summed = np.zeros((3, len(rows)), dtype=np.float32)
        self._vertex_normals(dict(band=band, norm=np.empty((2, len(rows)), dtype=np.float32)), summed)
        for k in range(3):
            np.put(self._summed[k], rows, summed[k], mode="clip")

    def _run(self, stage) -> None:
        if self.threads == 1:
            stage(self._parts[0])
            return
        from .operator import _pool

        jobs = [_pool().submit(stage, part) for part in self._parts[1:]]
        stage(self._parts[0])
        for job in jobs:
            job.result()

    def _face_normals(self, part, face: np.ndarray | None = None) -> None:
        """Unit normals of ``part``'s triangles into their columns of the face planes (or into ``face``)."""
        a, b, c = part["corners"]
        ux, uy, uz, wx, wy, wz, tmp = part["work"]
        fx, fy, fz = self._face[:, part["tris"]] if face is None else face
        # u = b - a, w = c - a per axis (corner a's gather lands in the face plane, free until the cross).
        # mode="clip": the indices were checked once (the mesh's); "raise" with out= buffers the
        # result to stay atomic, a third slower.
        for plane, u, w, f in zip(self._planes, (ux, uy, uz), (wx, wy, wz), (fx, fy, fz)):
            np.take(plane, a, out=f, mode="clip")
            np.take(plane, b, out=u, mode="clip")
            np.take(plane, c, out=w, mode="clip")
            u -= f
            w -= f
        for f, (p1, p2, m1, m2) in zip((fx, fy, fz), ((uy, wz, uz, wy), (uz, wx, ux, wz), (ux, wy, uy, wx))):
            np.multiply(p1, p2, out=f)  # n = u x w
            np.multiply(m1, m2, out=tmp)
            f -= tmp
        np.multiply(fx, fx, out=tmp)
        for f in (fy, fz):
            np.multiply(f, f, out=ux)
            tmp += ux
        np.sqrt(tmp, out=tmp)
        np.maximum(tmp, _TINY, out=tmp)  # a zero-area face: n is 0 and stays 0
        for f in (fx, fy, fz):
            f /= tmp

    def _vertex_normals(self, part, summed: np.ndarray | None = None) -> None:
        """Unit vertex normals of ``part``'s rows of the matrix into the summed planes (or into ``summed``, zeroed)."""
        band = part["band"]
        if summed is None:
            summed = self._summed[:, part["rows"]]
            summed.fill(0.0)
        for k in range(3):
            if self._matvec is None:  # pragma: no cover - a scipy without the private module
                summed[k] = band @ self._face[k]
            else:
                self._matvec(band.shape[0], band.shape[1], band.indptr, band.indices, band.data, self._face[k], summed[k])
        norm, sq = part["norm"]
        np.multiply(summed[0], summed[0], out=norm)
        for k in (1, 2):
            np.multiply(summed[k], summed[k], out=sq)
            norm += sq
        np.sqrt(norm, out=norm)
        np.maximum(norm, _TINY, out=norm)  # a vertex of no face: 0 stays 0
        summed /= norm
