"""Per-vertex skin tangents for the wrinkle shading: dP/dσ and dP/dt of the deforming mesh, where
σ = side * s is the skin's texture coordinate s signed by the side (so it runs on across the midline,
where the mirrored halves' s meet at 0) and t the other texture coordinate.

The tangents are a least-squares fit over each vertex's one-ring in the rest (σ, t), so they are a
fixed linear function of the current positions: one sparse product per frame
(:meth:`SkinTangents.__call__`). The Gouraud wrinkle program turns them into the gradients of σ and t
per vertex (the dual basis in the tangent plane) instead of per pixel from screen-space derivatives:
on llvmpipe every per-pixel operation counts.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class SkinTangents:
    """``tangents(positions)`` -> (V, 6) float32 [dP/dσ, dP/dt] per vertex, cm per texture unit.

    triangles : (T, 3) int, the triangles the fit may use (the skin's); st : (V, 2) rest texture
    (s, t); side : (V,) +1, -1 or 0 (``skin_side``). A vertex outside those triangles, or whose
    one-ring does not span (σ, t), gets zero tangents (the shader then leaves its light alone).
    """

    def __init__(self, triangles: np.ndarray, st: np.ndarray, side: np.ndarray):
        V = len(st)
        self.n_vertices = V
        u = np.c_[np.asarray(st[:, 0], np.float64) * np.sign(side), np.asarray(st[:, 1], np.float64)]
        tri = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        e = np.r_[tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]
        e = np.unique(np.sort(e, axis=1), axis=0)
        i, j = np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]]  # both directions: i's neighbour j
        du = u[j] - u[i]  # (E, 2)
        M = np.zeros((V, 2, 2))
        np.add.at(M, i, du[:, :, None] * du[:, None, :])
        det = M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] ** 2
        scale = np.maximum(M[:, 0, 0] * M[:, 1, 1], 1e-30)
        ok = det > 1e-6 * scale  # the ring spans both directions
        inv = np.zeros_like(M)
        inv[ok, 0, 0], inv[ok, 1, 1] = M[ok, 1, 1] / det[ok], M[ok, 0, 0] / det[ok]
        inv[ok, 0, 1] = inv[ok, 1, 0] = -M[ok, 0, 1] / det[ok]
        c = np.einsum("eab,eb->ea", inv[i], du)  # (E, 2): the weight of P_j - P_i in [dP/dσ, dP/dt]
        rows = np.r_[2 * i, 2 * i + 1, 2 * i, 2 * i + 1]
        cols = np.r_[j, j, i, i]
        vals = np.r_[c[:, 0], c[:, 1], -c[:, 0], -c[:, 1]]
        self.operator = sp.csr_matrix((vals, (rows, cols)), shape=(2 * V, V), dtype=np.float32)
        self.vertices: np.ndarray | None = None  # all
        self._out = np.zeros((V, 6), np.float32)

    def subset(self, vertices: np.ndarray) -> "SkinTangents":
        """The same tangents at ``vertices`` only ((n,) int): its call fills just their rows (the others stay zero)."""
        sub = object.__new__(SkinTangents)
        sub.n_vertices = self.n_vertices
        sub.vertices = np.asarray(vertices, dtype=np.int64)
        sub.operator = self.operator[np.c_[2 * sub.vertices, 2 * sub.vertices + 1].ravel()]
        sub._out = np.zeros((self.n_vertices, 6), np.float32)
        return sub

    def __call__(self, positions: np.ndarray) -> np.ndarray:
        """(V, 3) cm -> (V, 6) float32 [dP/dσ, dP/dt] into a buffer of this object's (valid until the next call)."""
        t = self.operator @ np.asarray(positions, dtype=np.float32)
        if self.vertices is None:
            self._out[:] = t.reshape(self.n_vertices, 6)
        else:
            self._out[self.vertices] = t.reshape(-1, 6)
        return self._out
