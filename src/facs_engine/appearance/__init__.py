"""Appearance of the skin over the lattice's parametric (u, v): colour maps and AU-driven wrinkle maps.

Pure numpy (no GL): textures are baked once per face; a frame costs one (W,) weight vector.
See docs/appearance.md for the data format, the maths and the renderer's integration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..face_mesh import FaceMesh
from ..models.appearance import Appearance
from ..models.face import FaceRig
from ..uv import UVDomain, uv_domain
from .atlas import WrinkleAtlas, pack_atlas
from .color_map import COLOR_PIXELS_PER_CELL, bake_color_map
from .weights import WrinkleDriver
from .wrinkles import WRINKLE_PIXELS_PER_CELL, WrinkleMaps, bake_wrinkles, channel_names

__all__ = [
    "BakedAppearance", "WrinkleAtlas", "WrinkleDriver", "WrinkleMaps", "bake_appearance", "bake_color_map",
    "bake_wrinkles", "channel_names", "pack_atlas",
]


@dataclass(frozen=True)
class BakedAppearance:
    """A face's baked maps: ``color`` (H, W, 4) uint8 sRGB (image order), ``wrinkles`` the channel
    tiles, ``atlas`` the same packed for the shader, ``domain`` the parametric extent they cover."""

    domain: UVDomain
    color: np.ndarray
    wrinkles: WrinkleMaps
    atlas: WrinkleAtlas


def bake_appearance(
    face: FaceRig,
    mesh: FaceMesh,
    color_pixels_per_cell: float = COLOR_PIXELS_PER_CELL,
    wrinkle_pixels_per_cell: float = WRINKLE_PIXELS_PER_CELL,
) -> BakedAppearance:
    """Bake a face's colour map and wrinkle channels (a face without ``appearance`` gets its base
    skin colour and no channels). ``mesh`` gives the parametric domain (the design lattice's extent)."""
    app = face.appearance or Appearance()
    domain = uv_domain(mesh)
    maps = bake_wrinkles(app, domain, wrinkle_pixels_per_cell)
    return BakedAppearance(domain, bake_color_map(app, domain, color_pixels_per_cell), maps, pack_atlas(maps))
