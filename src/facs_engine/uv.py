"""Texture coordinates of the skin: the lattice's own parametric (u, v) = (design col, design row).

One definition for every consumer (the renderer's textures, OBJ ``vt``, glTF ``TEXCOORD_0``):

* parametric ``u`` is the design column, signed: 0 on the front midline, +col on the designed half
  (the face's left), -col on the mirror; ``v`` the design row (0 below the crown, n-1 the neck).
  The crown pole is (0, -1). Refinement keeps both (``Lattice.row_params`` / ``col_params``).
* texture ``(s, t)`` in [0, 1]², OpenGL/OBJ convention (t = 0 at the image's bottom row):
  ``s = (u + U) / 2U`` with U the design lattice's last column (the back midline), and
  ``t = (R - v) / (R + 1)`` with R its last row, so the crown is at t = 1 and the neck at t = 0.
  Images baked by :mod:`facs_engine.appearance` are stored top row first (row 0 = the crown, PNG
  order): upload them flipped (``np.flipud``) to GL; glTF (origin top-left) uses ``1 - t``.

The back midline is the one seam: it belongs to the designed half (u = +U) in :func:`skin_uv`;
:func:`uv_layout` duplicates it (u = -U) for the mirror side's triangles that touch it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .face_mesh import FaceMesh


@dataclass(frozen=True)
class UVDomain:
    """Extent of the parametric plane: u in [-u_max, u_max], v in [-1, v_max] (design cols, rows)."""

    u_max: float
    v_max: float

    @property
    def v_min(self) -> float:
        return -1.0

    def to_st(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Parametric (u, v) -> texture (s, t), see the module docs."""
        s = (np.asarray(u, dtype=np.float64) + self.u_max) / (2.0 * self.u_max)
        t = (self.v_max - np.asarray(v, dtype=np.float64)) / (self.v_max - self.v_min)
        return s, t


def uv_domain(mesh: FaceMesh) -> UVDomain:
    """The parametric extent of a mesh's design lattice (kept by refinement)."""
    rp, cp = _params(mesh)
    return UVDomain(float(cp[-1]), float(rp[-1]))


def _params(mesh: FaceMesh) -> tuple[np.ndarray, np.ndarray]:
    topo = mesh.skin
    rp = mesh.row_params if mesh.row_params is not None else np.arange(topo.n_rows, dtype=np.float64)
    cp = mesh.col_params if mesh.col_params is not None else np.arange(topo.n_cols, dtype=np.float64)
    return rp, cp


def skin_param_uv(mesh: FaceMesh) -> np.ndarray:
    """(V_skin, 2) float64 parametric (u, v) of every skin vertex (u signed: < 0 on the mirror half)."""
    topo = mesh.skin
    rp, cp = _params(mesh)
    uv = np.empty((topo.n_vertices, 2), dtype=np.float64)
    body = topo.row >= 0
    uv[body, 0] = cp[topo.col[body]] * np.where(topo.side[body] < 0, -1.0, 1.0)
    uv[body, 1] = rp[topo.row[body]]
    uv[topo.crown] = (0.0, -1.0)
    return uv


def skin_uv(mesh: FaceMesh) -> np.ndarray:
    """(V_skin, 2) float32 texture coordinates (s, t) of every skin vertex (see the module docs)."""
    uv = skin_param_uv(mesh)
    s, t = uv_domain(mesh).to_st(uv[:, 0], uv[:, 1])
    return np.stack([s, t], axis=1).astype(np.float32)


@dataclass(frozen=True)
class UVLayout:
    """Skin texture coordinates with the back-midline seam split.

    uv : (V_skin + S, 2) float32 (s, t); the first V_skin rows are :func:`skin_uv`, then one row per
    duplicated back-midline vertex (u = -U). vertex : (V_skin + S,) int32 the skin vertex of each row.
    triangles : (T_skin, 3) int32 skin triangles indexing ``uv`` (OBJ ``vt`` indices; for GL, draw
    ``positions[vertex]`` with these triangles).
    """

    uv: np.ndarray
    vertex: np.ndarray
    triangles: np.ndarray


def uv_layout(mesh: FaceMesh) -> UVLayout:
    """Texture coordinates without a seam smear: mirror-side triangles touching the back midline
    use a copy of its vertices at u = -U (otherwise they would stretch over the whole texture)."""
    topo = mesh.skin
    V = topo.n_vertices
    s, e = mesh.part("skin").triangles
    tris = mesh.triangles[s:e].astype(np.int32).copy()
    back = (topo.col == topo.n_cols - 1) & (topo.row >= 0)
    mirror_side = (topo.side[tris] < 0).any(axis=1)
    fix = mirror_side[:, None] & back[tris]
    dup = np.unique(tris[fix])
    remap = np.full(V, -1, dtype=np.int32)
    remap[dup] = V + np.arange(len(dup), dtype=np.int32)
    tris[fix] = remap[tris[fix]]
    base = skin_uv(mesh)
    extra = base[dup].copy()
    extra[:, 0] = 0.0  # s of u = -U
    return UVLayout(
        np.concatenate([base, extra]), np.concatenate([np.arange(V, dtype=np.int32), dup.astype(np.int32)]), tris
    )
