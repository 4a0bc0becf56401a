"""Bake a face's colour layers into an RGBA texture over the parametric plane (per texel, pure numpy)."""

from __future__ import annotations

import numpy as np

from ..models.appearance import Appearance, ColorLayer
from ..uv import UVDomain
from .grid import TextureGrid
from .shapes import bounds, coverage

#: Default texels per design cell of the colour map (the default face: 528 x 864).
COLOR_PIXELS_PER_CELL = 16


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def layer_alpha(layer: ColorLayer, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(h, w) opacity of one layer at texel centres: coverage x opacity x fade(u)."""
    a = coverage(layer.shape, u, v) * layer.opacity
    if layer.fade:
        a = a * smooth_interp(u, np.asarray(layer.fade, dtype=np.float64))
    return a


def smooth_interp(x: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """Piecewise interpolation of [[x_k, y_k], ...] with a smoothstep between knots (no kinks, so a
    fade leaves no visible edge), constant beyond the ends."""
    xs, ys = knots[:, 0], knots[:, 1]
    if len(xs) == 1:
        return np.full_like(x, ys[0], dtype=np.float64)
    k = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2)
    t = np.clip((x - xs[k]) / (xs[k + 1] - xs[k]), 0.0, 1.0)
    return ys[k] + (ys[k + 1] - ys[k]) * t * t * (3.0 - 2.0 * t)


def bake_color_map(
    appearance: Appearance, domain: UVDomain, pixels_per_cell: float = COLOR_PIXELS_PER_CELL
) -> np.ndarray:
    """(H, W, 4) uint8 sRGB texture of the designed half (shared by both), top row first (see
    :class:`TextureGrid`); alpha 255.

    Layers are composited bottom first in linear light over ``base_color``: ``normal`` mixes toward
    the layer's colour by its alpha, ``multiply`` multiplies by mix(1, colour, alpha). Each layer
    is evaluated only inside its bounding box, so the cost is the painted area, not the texture.
    """
    grid = TextureGrid(domain, pixels_per_cell)
    lin = np.empty((grid.height, grid.width, 3), dtype=np.float64)
    lin[:] = srgb_to_linear(appearance.base_color)
    for layer in appearance.layers.values():
        y0, y1, x0, x1 = grid.box(*bounds(layer.shape))
        if y1 <= y0 or x1 <= x0:
            continue
        u, v = grid.uv((y0, y1, x0, x1))
        a = layer_alpha(layer, u, v)[..., None]
        col = srgb_to_linear(layer.color)
        tile = lin[y0:y1, x0:x1]
        if layer.blend == "normal":
            tile[:] = tile * (1 - a) + col * a
        else:
            tile[:] = tile * (1 - a + col * a)
    rgba = np.empty((grid.height, grid.width, 4), dtype=np.uint8)
    rgba[..., :3] = np.round(linear_to_srgb(lin) * 255)
    rgba[..., 3] = 255
    return rgba
