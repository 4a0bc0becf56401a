"""Texture coordinates of the skin: the lattice's parametric (column, row), the one definition for all.

Every skin vertex is a lattice point (row, col) of the designed half or of its mirror (see
:mod:`facs_engine.lattice`); both halves share the point's coordinates, so a texture is painted once for
the designed half and mirrored onto the other (no seam: the midline columns are shared). ::

    u = col / (m - 1)      0 at the front midline, 1 at the back midline
    v = row / (n - 1)      0 at the top row (next to the crown), 1 at the bottom row

in *image* convention: (0, 0) is the top-left corner of the image, v grows downward, so pixel
``image[y, x]`` of an H x W map covers the lattice near ``row = (y + 0.5) / H * (n - 1)``,
``col = (x + 0.5) / W * (m - 1)``. glTF uses this convention as it is; OBJ (and Blender's UV editor)
put (0, 0) at the bottom-left, so OBJ writers write ``vt u (1 - v)``; GL samplers take the image's first
row at t = 0, so an image uploaded top row first is sampled at (u, v) as it is.

``col`` and ``row`` are *design-lattice* coordinates: a refined face's mesh carries them
(``FaceMesh.row_params`` / ``col_params``, from ``Lattice.row_params`` / ``col_params``), so a map made
for the coarse face fits the refined one; explicit ``row_params`` / ``col_params`` override them.
The crown pole gets (0.5, 0): the top row's edge.

Left and right share the map; what differs between them (a one-sided AU's wrinkles) is told apart by
:func:`skin_side`, the side of each vertex (the appearance maps' weights are per side).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .lattice import SkinTopology


def _params(mesh, row_params, col_params) -> tuple[SkinTopology, np.ndarray, np.ndarray]:
    topo: SkinTopology = getattr(mesh, "skin", mesh)
    n, m = topo.n_rows, topo.n_cols
    row_params = getattr(mesh, "row_params", None) if row_params is None else row_params
    col_params = getattr(mesh, "col_params", None) if col_params is None else col_params
    rp = np.arange(n, dtype=np.float64) if row_params is None else np.asarray(row_params, dtype=np.float64)
    cp = np.arange(m, dtype=np.float64) if col_params is None else np.asarray(col_params, dtype=np.float64)
    if rp.shape != (n,) or cp.shape != (m,):
        raise ValueError(f"row/col params of shapes {rp.shape}, {cp.shape} do not fit a {n}x{m} lattice")
    return topo, rp, cp


def skin_uv(mesh, row_params: np.ndarray | None = None, col_params: np.ndarray | None = None) -> np.ndarray:
    """(S, 2) float32 (u, v) of the skin vertices 0..S-1 of ``mesh`` (a FaceMesh or a SkinTopology).

    ``row_params`` (n,) / ``col_params`` (m,): design-lattice coordinate of each lattice row / column;
    default the mesh's own (a FaceMesh of a refined face), else their indices.
    """
    topo, rp, cp = _params(mesh, row_params, col_params)
    u = (cp[topo.col] - cp[0]) / max(cp[-1] - cp[0], 1e-12)
    v = (rp[np.maximum(topo.row, 0)] - rp[0]) / max(rp[-1] - rp[0], 1e-12)
    crown = topo.row < 0
    u[crown], v[crown] = 0.5, 0.0
    return np.stack([u, v], axis=1).astype(np.float32)


def skin_side(mesh) -> np.ndarray:
    """(S,) float32 side of every skin vertex: +1 the designed half (.L), -1 the mirror (.R), 0 the
    midlines and the crown. Interpolated across a triangle it blends the two sides' wrinkle weights,
    so the midline takes half of each (as the muscles move it)."""
    topo: SkinTopology = getattr(mesh, "skin", mesh)
    return topo.side.astype(np.float32)


@dataclass(frozen=True)
class UVDomain:
    """The parametric plane the appearance maps cover: u (design col) in [0, u_max], v (design row)
    in [0, v_max]; texture (s, t) = (u / u_max, v / v_max), the :func:`skin_uv` convention."""

    u_max: float
    v_max: float

    def to_st(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Design (u, v) -> texture (s, t); a mirror-side u (< 0) maps like |u| (the map is shared)."""
        return np.abs(np.asarray(u, dtype=np.float64)) / self.u_max, np.asarray(v, dtype=np.float64) / self.v_max


def uv_domain(mesh) -> UVDomain:
    """The design lattice's extent (kept by refinement: its first and last rows and columns survive)."""
    _, rp, cp = _params(mesh, None, None)
    return UVDomain(float(cp[-1] - cp[0]), float(rp[-1] - rp[0]))


def skin_param_uv(mesh) -> np.ndarray:
    """(S, 2) float64 design (col, row) of every skin vertex, u signed (< 0 on the mirror half), the
    crown at (0, -1): the coordinates the face file's appearance section is written in."""
    topo, rp, cp = _params(mesh, None, None)
    out = np.empty((topo.n_vertices, 2), dtype=np.float64)
    body = topo.row >= 0
    out[body, 0] = cp[topo.col[body]] * np.where(topo.side[body] < 0, -1.0, 1.0)
    out[body, 1] = rp[topo.row[body]]
    out[topo.crown] = (0.0, -1.0)
    return out
