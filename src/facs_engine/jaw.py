"""The mandible (paper §2.2): a rotation of the jaw skin block about the jaw axis, faded at the block's edges.

Each jaw vertex turns by ``w * angle`` about the axis, ``w`` in (0, 1] ramping down toward the block's
edges, so a faded point moves along an arc and keeps its distance to the axis. At the mouth corners an
optional ``lip_corner`` blend pulls the weights toward one shared value (:func:`corner_blend`), so the
lips' margins there turn alike and the open mouth is an oval, not a box.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .lattice import LEFT, RIGHT, SkinTopology
from .models.face import Jaw
from .transforms import rotate_weighted


def edge_ramp(index: np.ndarray, first: int, last: int, fade_first: int, fade_last: int) -> np.ndarray:
    """Weight along one lattice direction: 0 outside [first, last], rising linearly over ``fade_first``
    steps after ``first`` (``first`` itself gets 1/(fade_first + 1)) and falling likewise before
    ``last``; 1 in between.

    Linear in the lattice index, not smoothstep: the index already follows the designer's spacing, and
    a smoothstep's steeper middle folds the throat's wide rows when the jaw opens fully.
    """
    i = np.asarray(index, dtype=np.float64)
    up = np.clip((i - first + 1) / (fade_first + 1), 0.0, 1.0) if fade_first else np.ones_like(i)
    down = np.clip((last - i + 1) / (fade_last + 1), 0.0, 1.0) if fade_last else np.ones_like(i)
    inside = (i >= first) & (i <= last)
    return np.where(inside, up * down, 0.0)


def corner_blend(rows: np.ndarray, cols: np.ndarray, corner_rows: tuple[int, int], fade_rows: int,
                 col_factors: list[float], fold_col_factors: list[float] | None = None,
                 upper_col_factors: list[float] | None = None) -> np.ndarray:
    """(K,) float64 blend factor in [0, 1] of the mouth-corner weight for vertices at lattice (rows, cols).

    ``col_factors[col]`` (0 past the list's end) in the rows ``corner_rows`` themselves and outside them,
    fading linearly to 0 over ``fade_rows`` rows above and below (the first row outside gets
    ``fade_rows / (fade_rows + 1)``); ``fold_col_factors[col]`` strictly between them and
    ``upper_col_factors[col]`` from the first of them up (each defaults to ``col_factors``).
    """
    def by_col(factors: list[float] | None) -> np.ndarray:
        f = np.asarray(list(col_factors if factors is None else factors) + [0.0], dtype=np.float64)
        return f[np.minimum(np.asarray(cols), len(f) - 1)]

    r = np.asarray(rows, dtype=np.float64)
    fold, upper = (r > corner_rows[0]) & (r < corner_rows[1]), r <= corner_rows[0]
    factor = np.select([fold, upper], [by_col(fold_col_factors), by_col(upper_col_factors)], by_col(None))
    off = np.maximum(corner_rows[0] - r, 0.0) + np.maximum(r - corner_rows[1], 0.0)  # rows outside corner_rows
    return factor * np.clip(1.0 - off / (fade_rows + 1), 0.0, 1.0)


@dataclass(frozen=True)
class JawRig:
    """Compiled jaw: skin vertices (K,) int32 with weights (K,) float32 in (0, 1], pivot (3,), unit axis (3,).

    ``levels`` (M,) are the distinct weights and ``level_of`` (K,) picks each vertex's: the ramps give
    few distinct values, so a frame takes M cosines, not K.
    """

    vertices: np.ndarray
    weights: np.ndarray
    pivot: np.ndarray
    axis: np.ndarray
    max_open_deg: float
    levels: np.ndarray
    level_of: np.ndarray

    @classmethod
    def compile(cls, jaw: Jaw, topo: SkinTopology) -> "JawRig":
        b, lc = jaw.block, jaw.lip_corner
        blocks = [(b.rows, b.cols)]
        if lc is not None:  # the corner region reaches above the block (the upper lip)
            top, bottom = max(lc.rows[0] - lc.fade_rows, 0), min(lc.rows[1] + lc.fade_rows, topo.n_rows - 1)
            width = max(len(f or []) for f in (lc.col_factors, lc.fold_col_factors, lc.upper_col_factors))
            blocks.append(((top, bottom), (0, min(width, topo.n_cols) - 1)))
        idx = np.unique(np.concatenate(
            [topo.block_vertices(r, c, side) for r, c in blocks for side in (LEFT, RIGHT)]
        ))
        rows, cols = topo.row[idx], topo.col[idx]
        w_rows = edge_ramp(rows, b.rows[0], b.rows[1], jaw.falloff_rows, jaw.falloff_bottom_rows)
        # The midline is the inside of the mirrored block, so a block starting at column 0 fades only outward.
        fade_inner = jaw.falloff_cols if b.cols[0] > 0 else 0
        w_cols = edge_ramp(cols, b.cols[0], b.cols[1], fade_inner, jaw.falloff_cols)
        w = w_rows * w_cols
        if lc is not None:
            g = corner_blend(rows, cols, lc.rows, lc.fade_rows, lc.col_factors, lc.fold_col_factors,
                             lc.upper_col_factors)
            w = (1.0 - g) * w + g * lc.weight
        keep = w > 0
        axis = np.asarray(jaw.axis, dtype=np.float64)
        weights = w[keep].astype(np.float32)
        levels, level_of = np.unique(weights, return_inverse=True)
        return cls(
            idx[keep].astype(np.int32),
            weights,
            np.asarray(jaw.pivot, dtype=np.float64),
            axis / np.linalg.norm(axis),
            jaw.max_open_deg,
            levels.astype(np.float64),
            level_of.astype(np.intp),
        )

    def rotate(self, points: np.ndarray, angle_deg: float) -> np.ndarray:
        """(N, 3) points rotated rigidly about the jaw axis by ``angle_deg`` (teeth, chin parts)."""
        return rotate_weighted(points, self.axis, np.full(len(points), np.radians(angle_deg)), self.pivot,
                               dtype=points.dtype)

    def apply(self, skin: np.ndarray, angle_deg: float) -> None:
        """Rotate the jaw skin of (V, 3) ``skin`` in place, each vertex by ``angle_deg`` times its weight."""
        if angle_deg == 0.0 or len(self.vertices) == 0:
            return
        flat = skin.reshape(-1) if skin.flags.c_contiguous else None
        if flat is None:
            skin[self.vertices] = self._turn(skin[self.vertices], angle_deg, skin.dtype)
            return
        # take/put on the flat buffer: (V, 3) fancy indexing costs 5-15x more here at 25k rows.
        picked = flat.take(self._flat_index).reshape(-1, 3)
        np.put(flat, self._flat_index, self._turn(picked, angle_deg, skin.dtype).reshape(-1), mode="clip")

    def _turn(self, points: np.ndarray, angle_deg: float, dtype) -> np.ndarray:
        return rotate_weighted(points, self.axis, np.radians(angle_deg) * self.levels, self.pivot, dtype=dtype,
                               index=self.level_of)

    @functools.cached_property
    def _flat_index(self) -> np.ndarray:
        """(3K,) intp: the jaw vertices' x, y, z positions in a flattened (V, 3) array."""
        return (self.vertices.astype(np.intp)[:, None] * 3 + np.arange(3)).ravel()
