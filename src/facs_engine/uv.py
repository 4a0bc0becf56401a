"""Texture coordinates of the head from the lattice's parametric (row, col) coordinates.

TO BE UNIFIED with the formats-obj helper's ``skin_uv(mesh)`` (issue 12): one function for OBJ ``vt``
and glTF ``TEXCOORD_0``. Until then this is the glTF back end's.

u runs round the head: 0.5 on the front midline, 0.5 + col/(m-1)/2 on the designed (left) half up to
1 at the back midline, mirrored to 0.5 - ... on the right half; v = row/(n-1), 0 at the top row (glTF's
v points down the image). The mesh has one vertex per lattice point, so the back-midline column is
shared by both halves: its quads on the right half span u 0..1 there (a seam a texture must avoid or
split). Eyes and teeth get (0, 0).
"""

from __future__ import annotations

import numpy as np

from .face_mesh import FaceMesh


def skin_uv(mesh: FaceMesh) -> np.ndarray:
    """(V, 2) float32 texture coordinates (u, v) in 0..1 for every mesh vertex."""
    topo = mesh.skin
    n, m = topo.n_rows, topo.n_cols
    uv = np.zeros((len(mesh.rest), 2), dtype=np.float32)
    col = topo.col.astype(np.float64) / max(m - 1, 1)
    side = np.where(topo.side < 0, -1.0, 1.0)
    uv[: topo.n_vertices, 0] = 0.5 + 0.5 * side * col
    uv[: topo.n_vertices, 1] = np.clip(topo.row, 0, None) / max(n - 1, 1)
    uv[topo.crown] = (0.5, 0.0)
    return uv
