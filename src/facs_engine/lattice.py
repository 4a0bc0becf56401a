"""The layered regular lattice as a closed surface: mirror the designed half, triangulate, index.

Vertex order of the skin (``V = n*m + n*(m-2) + 1``):

* ``0 .. n*m-1``: the designed half, ``row * m + col`` (x >= 0, the face's left);
* ``n*m .. n*m + n*(m-2) - 1``: the mirror of the non-midline columns 1..m-2, ``n*m + row*(m-2) + col-1``;
* the last vertex: the crown pole.

The midline columns (0 and m-1) are shared by both halves, so the surface has no seam at x = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .models.face import Lattice

LEFT, RIGHT = "L", "R"


@dataclass(frozen=True)
class SkinTopology:
    """Index maps and triangles of the mirrored lattice surface.

    Attributes
    ----------
    n_rows, n_cols : int
        Shape (n, m) of the designed half.
    triangles : (T, 3) int32
        Outward-facing (counter-clockwise seen from outside) triangles; quads first, then the crown fan.
    mirror : (V,) int32
        ``mirror[v]`` is the vertex at the mirrored position; midline vertices map to themselves.
    row, col : (V,) int32
        Design-lattice row and column of every vertex (the crown has row -1, col 0).
    side : (V,) int8
        +1 designed half (x > 0), -1 mirrored half, 0 midline or crown.
    quad_triangles : (n-1, 2m-2, 2) int32
        The two triangle indices of each quad, by (cell row, ring position).
    """

    n_rows: int
    n_cols: int
    triangles: np.ndarray
    mirror: np.ndarray
    row: np.ndarray
    col: np.ndarray
    side: np.ndarray
    ring: np.ndarray = field(repr=False)
    quad_triangles: np.ndarray = field(repr=False)

    @property
    def n_vertices(self) -> int:
        return len(self.mirror)

    @property
    def crown(self) -> int:
        return self.n_vertices - 1

    def index(self, row: int, col: int, side: str = LEFT) -> int:
        """Vertex index of design point (row, col) on side "L" (designed) or "R" (mirror)."""
        n, m = self.n_rows, self.n_cols
        if not (0 <= row < n and 0 <= col < m):
            raise IndexError(f"({row}, {col}) is outside the {n}x{m} lattice")
        if side == LEFT or col in (0, m - 1):
            return row * m + col
        return n * m + row * (m - 2) + col - 1

    def block_vertices(self, rows: tuple[int, int], cols: tuple[int, int], side: str) -> np.ndarray:
        """(K,) int32 vertex indices of a lattice block on one side (midline columns included once)."""
        n, m = self.n_rows, self.n_cols
        if not (0 <= rows[0] <= rows[1] < n and 0 <= cols[0] <= cols[1] < m):
            raise IndexError(f"block rows {list(rows)} cols {list(cols)} is outside the {n}x{m} lattice")
        rr, cc = np.meshgrid(np.arange(rows[0], rows[1] + 1), np.arange(cols[0], cols[1] + 1), indexing="ij")
        rr, cc = rr.ravel(), cc.ravel()
        idx = rr * m + cc
        if side != LEFT:
            interior = (cc > 0) & (cc < m - 1)
            idx = np.where(interior, n * m + rr * (m - 2) + cc - 1, idx)
        return idx.astype(np.int32)


def build_topology(n: int, m: int) -> SkinTopology:
    """Triangles and index maps for an n x m designed half (pure topology, no positions)."""
    half = n * m
    ring_len = 2 * m - 2
    # A ring walks round the head: front midline, the designed side to the back midline, then the mirror side back.
    ring = np.empty((n, ring_len), dtype=np.int64)
    rows = np.arange(n)[:, None]
    ring[:, :m] = rows * m + np.arange(m)[None, :]
    mirror_cols = np.arange(m - 2, 0, -1)  # m-2 .. 1
    ring[:, m:] = half + rows * (m - 2) + (mirror_cols - 1)[None, :]

    a = ring[:-1, :]
    b = np.roll(ring, -1, axis=1)[:-1, :]
    d = ring[1:, :]
    c = np.roll(ring, -1, axis=1)[1:, :]
    # Diagonal mirrored between the halves, so the triangulation (hence shading) is mirror-symmetric.
    on_designed = (np.arange(ring_len) < m - 1)[None, :].repeat(n - 1, axis=0)
    t1 = np.where(on_designed[..., None], np.stack([a, d, b], -1), np.stack([a, d, c], -1))
    t2 = np.where(on_designed[..., None], np.stack([b, d, c], -1), np.stack([a, c, b], -1))
    quads = np.stack([t1, t2], axis=2).reshape(-1, 3)
    n_quads_tris = len(quads)
    quad_triangles = np.arange(n_quads_tris, dtype=np.int32).reshape(n - 1, ring_len, 2)

    crown = half + n * (m - 2)
    fan = np.stack([np.full(ring_len, crown), ring[0], np.roll(ring[0], -1)], axis=-1)
    triangles = np.concatenate([quads, fan]).astype(np.int32)

    V = crown + 1
    row = np.empty(V, dtype=np.int32)
    col = np.empty(V, dtype=np.int32)
    side = np.zeros(V, dtype=np.int8)
    mirror = np.arange(V, dtype=np.int32)
    rr, cc = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    row[:half], col[:half] = rr.ravel(), cc.ravel()
    side[:half] = np.where((cc.ravel() == 0) | (cc.ravel() == m - 1), 0, 1)
    rr2, cc2 = np.meshgrid(np.arange(n), np.arange(1, m - 1), indexing="ij")
    row[half:crown], col[half:crown] = rr2.ravel(), cc2.ravel()
    side[half:crown] = -1
    designed_interior = rr2.ravel() * m + cc2.ravel()
    mirror[designed_interior] = np.arange(half, crown)
    mirror[half:crown] = designed_interior
    row[crown], col[crown] = -1, 0
    return SkinTopology(n, m, triangles, mirror, row, col, side, ring.astype(np.int32), quad_triangles)


def mirror_positions(half: np.ndarray, crown: np.ndarray) -> np.ndarray:
    """Full skin positions from the designed half.

    Parameters
    ----------
    half : (n, m, 3) float
        Designed-half lattice points.
    crown : (3,) float
        The pole.

    Returns
    -------
    (V, 3) float64 in the vertex order of :class:`SkinTopology`.
    """
    n, m, _ = half.shape
    mirrored = half[:, 1 : m - 1, :].copy()
    mirrored[..., 0] *= -1.0
    return np.concatenate([half.reshape(-1, 3), mirrored.reshape(-1, 3), np.asarray(crown, float)[None, :]])


def lattice_positions(lattice: Lattice) -> np.ndarray:
    """(V, 3) float64 rest positions of the mirrored lattice surface."""
    return mirror_positions(np.asarray(lattice.rows, dtype=np.float64), np.asarray(lattice.crown, dtype=np.float64))
