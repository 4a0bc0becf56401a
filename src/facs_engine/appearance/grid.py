"""Pixel grids over the parametric plane: which (u, v) each texel of a baked map stands for."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..uv import UVDomain


@dataclass(frozen=True)
class TextureGrid:
    """A texture over the designed half's parametric plane, ``pixels_per_cell`` texels per design cell.

    Image order, as :func:`facs_engine.uv.skin_uv`: texel (y, x) covers design
    (u, v) = ((x + 1/2) / width x u_max, (y + 1/2) / height x v_max), texture (s, t) = ((x + 1/2) / width,
    (y + 1/2) / height). Row 0 is the top row (next to the crown), column 0 the front midline.
    """

    domain: UVDomain
    pixels_per_cell: float

    @property
    def width(self) -> int:
        return max(1, int(round(self.domain.u_max * self.pixels_per_cell)))

    @property
    def height(self) -> int:
        return max(1, int(round(self.domain.v_max * self.pixels_per_cell)))

    @property
    def cell(self) -> tuple[float, float]:
        """(du, dv): the parametric size of one texel."""
        return self.domain.u_max / self.width, self.domain.v_max / self.height

    def box(self, u0: float, u1: float, v0: float, v1: float) -> tuple[int, int, int, int]:
        """(y0, y1, x0, x1) texel box (end exclusive) covering a parametric rectangle, clipped."""
        du, dv = self.cell
        x0, x1 = int(np.floor(u0 / du)), int(np.ceil(u1 / du))
        y0, y1 = int(np.floor(v0 / dv)), int(np.ceil(v1 / dv))
        return max(0, y0), min(self.height, y1), max(0, x0), min(self.width, x1)

    def uv(self, box: tuple[int, int, int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(h, w) parametric u and v of the texel centres of a box (default: the whole texture)."""
        y0, y1, x0, x1 = box if box is not None else (0, self.height, 0, self.width)
        du, dv = self.cell
        return np.meshgrid((np.arange(x0, x1) + 0.5) * du, (np.arange(y0, y1) + 0.5) * dv)


def sample_bilinear(image: np.ndarray, st: np.ndarray) -> np.ndarray:
    """Sample an image (H, W, C), top row first, at texture coordinates st (N, 2) in the image
    convention of :func:`facs_engine.uv.skin_uv`, bilinearly with clamp-to-edge, as a GL sampler
    would. Returns (N, C) float64."""
    img = np.asarray(image, dtype=np.float64)
    H, W = img.shape[:2]
    x = np.clip(st[:, 0] * W - 0.5, 0, W - 1)
    y = np.clip(st[:, 1] * H - 0.5, 0, H - 1)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, W - 1), np.minimum(y0 + 1, H - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bottom = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bottom * fy
