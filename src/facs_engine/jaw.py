"""The mandible (paper §2.2): a rotation of the jaw skin block about the jaw axis, faded at the block's edges.

Each jaw vertex turns by ``w * angle`` about the axis, ``w`` in (0, 1] ramping down toward the block's
edges, so a faded point moves along an arc and keeps its distance to the axis.
"""

from __future__ import annotations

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


@dataclass(frozen=True)
class JawRig:
    """Compiled jaw: skin vertices (K,) int32 with weights (K,) float32 in (0, 1], pivot (3,), unit axis (3,)."""

    vertices: np.ndarray
    weights: np.ndarray
    pivot: np.ndarray
    axis: np.ndarray
    max_open_deg: float

    @classmethod
    def compile(cls, jaw: Jaw, topo: SkinTopology) -> "JawRig":
        b = jaw.block
        idx = np.unique(
            np.concatenate([topo.block_vertices(b.rows, b.cols, LEFT), topo.block_vertices(b.rows, b.cols, RIGHT)])
        )
        rows, cols = topo.row[idx], topo.col[idx]
        w_rows = edge_ramp(rows, b.rows[0], b.rows[1], jaw.falloff_rows, jaw.falloff_bottom_rows)
        # The midline is the inside of the mirrored block, so a block starting at column 0 fades only outward.
        fade_inner = jaw.falloff_cols if b.cols[0] > 0 else 0
        w_cols = edge_ramp(cols, b.cols[0], b.cols[1], fade_inner, jaw.falloff_cols)
        w = w_rows * w_cols
        keep = w > 0
        axis = np.asarray(jaw.axis, dtype=np.float64)
        return cls(
            idx[keep].astype(np.int32),
            w[keep].astype(np.float32),
            np.asarray(jaw.pivot, dtype=np.float64),
            axis / np.linalg.norm(axis),
            jaw.max_open_deg,
        )

    def rotate(self, points: np.ndarray, angle_deg: float, weights: np.ndarray | None = None) -> np.ndarray:
        """(N, 3) points rotated about the jaw axis by ``angle_deg * weights`` each (Rodrigues, per point)."""
        w = np.ones(len(points)) if weights is None else weights
        rotated = rotate_weighted(points - self.pivot, self.axis, np.radians(angle_deg) * w)
        return (rotated + self.pivot).astype(points.dtype, copy=False)

    def apply(self, skin: np.ndarray, angle_deg: float) -> None:
        """Rotate the jaw skin of (V, 3) ``skin`` in place."""
        if angle_deg == 0.0 or len(self.vertices) == 0:
            return
        skin[self.vertices] = self.rotate(skin[self.vertices], angle_deg, self.weights)
