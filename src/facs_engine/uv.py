"""Texture coordinates of the skin: the lattice's parametric (column, row), the one definition for all.

Every skin vertex is a lattice point (row, col) of the designed half or of its mirror (see
:mod:`facs_engine.lattice`); both halves share the point's coordinates, so a texture is painted once for
the designed half and mirrored onto the other (no seam: the midline columns are shared). ::

    u = col / (m - 1)      0 at the front midline, 1 at the back midline
    v = row / (n - 1)      0 at the top row (next to the crown), 1 at the bottom row

in *image* convention: (0, 0) is the top-left corner of the image, v grows downward, so pixel
``image[y, x]`` of an H x W map covers the lattice near ``row = (y + 0.5) / H * (n - 1)``,
``col = (x + 0.5) / W * (m - 1)``. glTF uses this convention as it is; OBJ (and Blender's UV editor)
put (0, 0) at the bottom-left, so OBJ writers write ``vt u (1 - v)``.

For a face refined by ``subdivision:`` pass the refinement's ``row_params`` / ``col_params`` (design
coordinates of each refined row and column), so coordinates stay on the design lattice and a map made
for the coarse face fits the refined one. The crown pole gets (0.5, 0): the top row's edge.
"""

from __future__ import annotations

import numpy as np

from .lattice import SkinTopology


def skin_uv(mesh, row_params: np.ndarray | None = None, col_params: np.ndarray | None = None) -> np.ndarray:
    """(S, 2) float32 (u, v) of the skin vertices 0..S-1 of ``mesh`` (a FaceMesh or a SkinTopology).

    ``row_params`` (n,) / ``col_params`` (m,): design-lattice coordinate of each lattice row / column;
    default their indices (the mesh's lattice is the design lattice).
    """
    topo: SkinTopology = getattr(mesh, "skin", mesh)
    n, m = topo.n_rows, topo.n_cols
    rp = np.arange(n, dtype=np.float64) if row_params is None else np.asarray(row_params, dtype=np.float64)
    cp = np.arange(m, dtype=np.float64) if col_params is None else np.asarray(col_params, dtype=np.float64)
    if rp.shape != (n,) or cp.shape != (m,):
        raise ValueError(f"row/col params of shapes {rp.shape}, {cp.shape} do not fit a {n}x{m} lattice")
    u = (cp[topo.col] - cp[0]) / max(cp[-1] - cp[0], 1e-12)
    v = (rp[np.maximum(topo.row, 0)] - rp[0]) / max(rp[-1] - rp[0], 1e-12)
    crown = topo.row < 0
    u[crown], v[crown] = 0.5, 0.0
    return np.stack([u, v], axis=1).astype(np.float32)
