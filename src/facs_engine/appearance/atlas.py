"""Pack the wrinkle tiles into one texture for the renderer, with each channel's two rectangles."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .wrinkles import WrinkleMaps


@dataclass(frozen=True)
class WrinkleAtlas:
    """What the shader samples (see docs/appearance.md and wrinkle.glsl).

    texels : (H, W, 4) float32 atlas, image order (row 0 first: upload as is, sampled at (s, t))
    skin_rect : (R, 4) float32 each region's tile in skin texture coordinates (s0, t0, s1, t1)
    atlas_rect : (R, 4) float32 the same tile in atlas texture coordinates (s0, t0, s1, t1)
    regions : (R,) region names; weight-vector entries 2k and 2k + 1 are region k's .L and .R weights;
    an empty region has zero rects (both in the image convention of :func:`facs_engine.uv.skin_uv`)
    """

    texels: np.ndarray
    skin_rect: np.ndarray
    atlas_rect: np.ndarray
    regions: tuple[str, ...]


def pack_atlas(maps: WrinkleMaps, width: int = 1024, gap: int = 2) -> WrinkleAtlas:
    """Shelf-pack the tiles (tallest first) into an atlas ``width`` texels wide (wider if a tile is),
    ``gap`` empty texels between tiles so bilinear filtering never bleeds one into another."""
    tiles = maps.tiles
    grid = maps.grid
    C = len(tiles)
    width = max([width] + [t.texels.shape[1] + 2 * gap for t in tiles])
    order = sorted(range(C), key=lambda k: -tiles[k].texels.shape[0])
    places: dict[int, tuple[int, int]] = {}
    x = y = gap
    shelf_h = 0
    for k in order:
        h, w = tiles[k].texels.shape[:2]
        if h == 0 or w == 0:
            continue
        if x + w + gap > width:
            y, x = y + shelf_h + gap, gap
            shelf_h = 0
        places[k] = (y, x)
        x += w + gap
        shelf_h = max(shelf_h, h)
    height = max(1, y + shelf_h + gap)
    atlas = np.zeros((height, width, 4), dtype=np.float32)
    skin_rect = np.zeros((C, 4), dtype=np.float32)
    atlas_rect = np.zeros((C, 4), dtype=np.float32)
    for k, (ay, ax) in places.items():
        t = tiles[k]
        h, w = t.texels.shape[:2]
        atlas[ay : ay + h, ax : ax + w] = t.texels
        y0, y1, x0, x1 = t.box
        skin_rect[k] = (x0 / grid.width, y0 / grid.height, x1 / grid.width, y1 / grid.height)
        atlas_rect[k] = (ax / width, ay / height, (ax + w) / width, (ay + h) / height)
    return WrinkleAtlas(atlas, skin_rect, atlas_rect, maps.regions)
