"""The face's appearance maps for the renderer: the baked colour map, the wrinkle atlas, and the
per-frame wrinkle weights (docs/appearance.md, "Integration").

:class:`SkinMaps` is the CPU side, made once per rig (baking takes about a second; it is cached per
rig): the textures, the skin's per-vertex (s, t, side), and the driver that turns a frame's AU
intensities into region weights. :meth:`SkinMaps.active` gives the shader's per-frame arrays for the
regions with a non-zero weight (a neutral frame has none). :class:`SkinTextures` is the GL side.
No GL import here: the context's objects are made by the caller's ``ctx``.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from facs_engine.appearance import BakedAppearance, WrinkleDriver, bake_appearance
from facs_engine.uv import skin_side, skin_uv

#: Regions the shader sums per fragment at most (``MAX_ACTIVE`` in shaders/appearance.glsl).
MAX_ACTIVE = 16

_GL_SRGB8_ALPHA8 = 0x8C43

_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class ActiveRegions:
    """The shader's per-frame wrinkle uniforms: ``count`` regions, arrays padded to MAX_ACTIVE."""

    count: int
    weight_l: np.ndarray  # (MAX_ACTIVE,) float32
    weight_r: np.ndarray  # (MAX_ACTIVE,) float32
    skin_rect: np.ndarray  # (MAX_ACTIVE, 4) float32, s0 t0 s1 t1
    atlas_rect: np.ndarray  # (MAX_ACTIVE, 4) float32


NO_REGIONS = ActiveRegions(
    0, np.zeros(MAX_ACTIVE, np.float32), np.zeros(MAX_ACTIVE, np.float32),
    np.zeros((MAX_ACTIVE, 4), np.float32), np.zeros((MAX_ACTIVE, 4), np.float32),
)  # fmt: skip


@dataclass(frozen=True)
class SkinMaps:
    """A face's maps and wrinkle driver.

    baked : the colour map and wrinkle atlas; attributes : (V, 3) float32 per mesh vertex
    (s, t, side) for the skin vertices (``skin_uv``, ``skin_side``), zeros for eyes and teeth;
    driver : AU intensities -> (2R,) channel weights (``region.L``, ``region.R``).
    """

    baked: BakedAppearance
    attributes: np.ndarray
    driver: WrinkleDriver

    @classmethod
    def from_rig(cls, rig) -> "SkinMaps | None":
        """The maps of ``rig.face`` (None when the face has no ``appearance:`` section); cached per rig."""
        if rig.face.appearance is None:
            return None
        maps = _CACHE.get(rig)
        if maps is None:
            mesh = rig.mesh
            attrs = np.zeros((mesh.rest.shape[0], 3), dtype=np.float32)
            uv = skin_uv(mesh)
            attrs[: len(uv), :2] = uv
            attrs[: len(uv), 2] = skin_side(mesh)
            maps = cls(bake_appearance(rig.face, mesh), attrs, WrinkleDriver.compile(rig.face.appearance, rig.action_units))
            _CACHE[rig] = maps
        return maps

    def weights(self, intensities: dict) -> np.ndarray:
        """(R, 2) float32 [L, R] weight of every region for a frame's AU intensities."""
        return self.driver.weights(intensities).reshape(-1, 2)

    def active(self, weights: np.ndarray) -> ActiveRegions:
        """The shader arrays for (R, 2) region weights: the regions with a non-zero weight on a side
        (the first MAX_ACTIVE of them) and a tile."""
        atlas = self.baked.atlas
        w = np.asarray(weights, dtype=np.float32).reshape(-1, 2)
        has_tile = atlas.skin_rect[:, 2] > atlas.skin_rect[:, 0]
        idx = np.flatnonzero(w.any(axis=1) & has_tile)[:MAX_ACTIVE]
        if not len(idx):
            return NO_REGIONS
        n = len(idx)
        wl, wr = np.zeros(MAX_ACTIVE, np.float32), np.zeros(MAX_ACTIVE, np.float32)
        sr, ar = np.zeros((MAX_ACTIVE, 4), np.float32), np.zeros((MAX_ACTIVE, 4), np.float32)
        wl[:n], wr[:n] = w[idx, 0], w[idx, 1]
        sr[:n], ar[:n] = atlas.skin_rect[idx], atlas.atlas_rect[idx]
        return ActiveRegions(n, wl, wr, sr, ar)


class SkinTextures:
    """The colour map (sRGB8_ALPHA8, mipmapped) and the wrinkle atlas (RGBA16F) in a moderngl context."""

    def __init__(self, ctx, maps: SkinMaps):
        color = np.ascontiguousarray(maps.baked.color, dtype=np.uint8)
        h, w = color.shape[:2]
        # Image order, row 0 first: GL's first row is t = 0, the skin_uv convention (upload as is).
        self.color = ctx.texture((w, h), 4, color.tobytes(), internal_format=_GL_SRGB8_ALPHA8)
        self.color.repeat_x = self.color.repeat_y = False
        self.color.build_mipmaps()
        self.color.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        texels = np.ascontiguousarray(maps.baked.atlas.texels, dtype=np.float16)
        ah, aw = texels.shape[:2]
        self.wrinkles = ctx.texture((aw, ah), 4, texels.tobytes(), dtype="f2")
        self.wrinkles.repeat_x = self.wrinkles.repeat_y = False
        self.wrinkles.filter = (ctx.LINEAR, ctx.LINEAR)

    def use(self, color_unit: int, wrinkle_unit: int) -> None:
        self.color.use(color_unit)
        self.wrinkles.use(wrinkle_unit)

    def release(self) -> None:
        self.color.release()
        self.wrinkles.release()
