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

from .color import srgb_to_linear
from .skin_tangents import SkinTangents

#: Regions the shader sums per fragment at most (``MAX_ACTIVE`` in shaders/appearance.glsl).
MAX_ACTIVE = 16


def linear_rgba(image: np.ndarray) -> np.ndarray:
    """(H, W, 4) uint8 sRGB (alpha linear) -> (H, W, 4) float16 linear light."""
    c = np.asarray(image, dtype=np.float32) / 255.0
    c[..., :3] = srgb_to_linear(c[..., :3])
    return np.ascontiguousarray(c, dtype=np.float16)


_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class ActiveRegions:
    """The shader's per-frame wrinkle uniforms: ``count`` regions, arrays padded to MAX_ACTIVE."""

    count: int
    regions: tuple[int, ...]  # their indices in the atlas
    weight_l: np.ndarray  # (MAX_ACTIVE,) float32
    weight_r: np.ndarray  # (MAX_ACTIVE,) float32
    skin_rect: np.ndarray  # (MAX_ACTIVE, 4) float32, s0 t0 s1 t1
    atlas_rect: np.ndarray  # (MAX_ACTIVE, 4) float32


NO_REGIONS = ActiveRegions(
    0, (), np.zeros(MAX_ACTIVE, np.float32), np.zeros(MAX_ACTIVE, np.float32),
    np.zeros((MAX_ACTIVE, 4), np.float32), np.zeros((MAX_ACTIVE, 4), np.float32),
)  # fmt: skip


@dataclass(frozen=True)
class SkinMaps:
    """A face's maps and wrinkle driver.

    baked : the colour map and wrinkle atlas; attributes : (V, 3) float32 per mesh vertex
    (s, t, side) for the skin vertices (``skin_uv``, ``skin_side``), zeros for eyes and teeth;
    driver : AU intensities -> (2R,) channel weights (``region.L``, ``region.R``);
    region_triangles : per region, the (T_k,) int32 skin triangles whose (s, t) box meets its tile:
    the only triangles its wrinkles can change (the renderer draws just those with the wrinkle shader);
    texels_per_cm : the colour map's resolution on the rest skin (median over the skin's triangles);
    tangents : the skin's per-vertex tangents of the deforming mesh (the Gouraud wrinkle shading's frame);
    flat_albedo : (3,) float32 linear, the colour map's most common colour; color_detail : (T,) bool, the
    skin triangles that need the map: the others are drawn in ``flat_albedo`` without it at the levels up
    to FLAT_LEVELS (it is that colour all over them).
    """

    baked: BakedAppearance
    attributes: np.ndarray
    driver: WrinkleDriver
    region_triangles: tuple[np.ndarray, ...]
    texels_per_cm: float
    tangents: SkinTangents
    flat_albedo: np.ndarray
    color_detail: np.ndarray

    def color_lod(self, pixels_per_cm: float) -> float:
        """The colour map's mip level for a view that shows ``pixels_per_cm`` image pixels per cm."""
        return float(max(0.0, np.log2(self.texels_per_cm / max(pixels_per_cm, 1e-6))))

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
            baked = bake_appearance(rig.face, mesh)
            driver = WrinkleDriver.compile(rig.face.appearance, rig.action_units)
            skin = _skin_triangles(mesh)
            tpc = _texels_per_cm(mesh, skin, attrs[:, :2], baked.color.shape[:2])
            # |grad s|, |grad t| on the skin, 1/cm: turn the atlas's dh/ds, dh/dt (cm) into slopes
            per_cm = (tpc / baked.color.shape[1], tpc / baked.color.shape[0])
            tris = _region_triangles(mesh.triangles, skin, attrs[:, :2], baked.atlas, per_cm)
            tangents = SkinTangents(mesh.triangles[skin], attrs[:, :2], attrs[:, 2])
            flat, detail = _color_detail(mesh.triangles, skin, attrs[:, :2], baked.color)
            maps = cls(baked, attrs, driver, tris, tpc, tangents, flat, detail)
            _CACHE[rig] = maps
        return maps

    def weights(self, intensities: dict) -> np.ndarray:
        """(R, 2) float32 [L, R] weight of every region for a frame's AU intensities."""
        return self.driver.weights(intensities).reshape(-1, 2)

    def triangles(self, active: ActiveRegions) -> np.ndarray:
        """(T,) int32 sorted skin triangles that the ``active`` regions can change."""
        if not active.count:
            return np.zeros(0, np.int32)
        return np.unique(np.concatenate([self.region_triangles[k] for k in active.regions])).astype(np.int32)

    def groups(self, active: ActiveRegions, among: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int, np.ndarray]]]:
        """The triangles of ``among`` ((T,) int32 sorted) that the ``active`` regions can change, grouped by
        the set of active regions each one meets: (triangles, [(first, count, slots)]) with the triangles
        ordered by group, a group's ``count`` triangles from ``first``, and ``slots`` the positions in
        ``active`` of its regions (int array). One draw per group loops over just its regions: on
        llvmpipe a loop costs every pixel all its iterations (the lanes run masked, none skipped)."""
        if not active.count:
            return np.zeros(0, np.int32), []
        mask = np.zeros(int(among.max(initial=-1)) + 1, np.int64)
        for slot, k in enumerate(active.regions):
            tris = self.region_triangles[k]
            mask[tris[tris < len(mask)]] |= 1 << slot
        m = mask[among]
        order = np.argsort(m, kind="stable")
        tris, m = among[order], m[order]
        keep = m != 0
        tris, m = tris[keep], m[keep]
        sets, first, count = np.unique(m, return_index=True, return_counts=True)
        slots = [np.flatnonzero((int(b) >> np.arange(active.count)) & 1) for b in sets]
        return tris.astype(np.int32), [(int(f), int(c), sl) for f, c, sl in zip(first, count, slots)]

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
        return ActiveRegions(n, tuple(int(k) for k in idx), wl, wr, sr, ar)


def _skin_triangles(mesh) -> np.ndarray:
    """(T,) bool: the triangles of the skin parts."""
    skin = np.zeros(len(mesh.triangles), dtype=bool)
    for part in mesh.parts:
        if part.group == "skin":
            skin[part.triangles[0] : part.triangles[1]] = True
    return skin


def _texels_per_cm(mesh, skin: np.ndarray, st: np.ndarray, shape: tuple[int, int]) -> float:
    """Median over the skin's rest triangles of sqrt(texel area / surface area)."""
    h, w = shape
    t = mesh.triangles[skin]
    p = np.asarray(mesh.rest, dtype=np.float64)[t]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    q = st[t].astype(np.float64) * (w, h)
    d1, d2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    tex = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    ok = (area > 1e-9) & (tex > 0)
    return float(np.sqrt(np.median(tex[ok] / area[ok]))) if ok.any() else 1.0


#: A texel whose slope + darkening (at weight 1) is below this shows no wrinkle: it would change a
#: pixel by under a tenth of an 8-bit level (1/255 = 4e-3 of full scale).
DETAIL_EPS = 4e-4


def _region_triangles(
    triangles: np.ndarray, skin: np.ndarray, st: np.ndarray, atlas, per_cm: tuple[float, float]
) -> tuple[np.ndarray, ...]:
    """Per region, the skin triangles whose (s, t) bounding box holds a texel of the region's tile with
    detail (a summed-area table of the tile's non-zero texels; one texel of margin for filtering)."""
    corners = st[triangles].astype(np.float64)
    lo, hi = corners.min(axis=1), corners.max(axis=1)
    H, W = atlas.texels.shape[:2]
    out = []
    for (s0, t0, s1, t1), (a0, b0, a1, b1) in zip(atlas.skin_rect, atlas.atlas_rect):
        meets = skin & (s1 > s0) & (lo[:, 0] <= s1) & (hi[:, 0] >= s0) & (lo[:, 1] <= t1) & (hi[:, 1] >= t0)
        idx = np.flatnonzero(meets)
        if len(idx):
            x0, x1 = int(round(a0 * W)), int(round(a1 * W))
            y0, y1 = int(round(b0 * H)), int(round(b1 * H))
            tile = atlas.texels[y0:y1, x0:x1, :3]
            detail = np.abs(tile[..., 0]) * per_cm[0] + np.abs(tile[..., 1]) * per_cm[1] + np.abs(tile[..., 2])
            origin, size = np.array([s0, t0]), np.array([s1 - s0, t1 - t0])
            idx = idx[_boxes_touch(detail > DETAIL_EPS, (lo[idx] - origin) / size, (hi[idx] - origin) / size, 1)]
        out.append(idx.astype(np.int32))
    return tuple(out)


def _boxes_touch(busy: np.ndarray, lo: np.ndarray, hi: np.ndarray, margin: int) -> np.ndarray:
    """(N,) bool: the boxes lo..hi ((N, 2) in image coordinates 0..1, x then y) that hold a true texel of
    ``busy`` (h, w) within ``margin`` texels (a summed-area table)."""
    b = busy.astype(np.int64)
    sat = np.zeros((b.shape[0] + 1, b.shape[1] + 1), np.int64)
    sat[1:, 1:] = b.cumsum(0).cumsum(1)
    h, w = b.shape
    x0 = np.clip(np.floor(lo[:, 0] * w) - margin, 0, w).astype(int)
    x1 = np.clip(np.ceil(hi[:, 0] * w) + margin, 0, w).astype(int)
    y0 = np.clip(np.floor(lo[:, 1] * h) - margin, 0, h).astype(int)
    y1 = np.clip(np.ceil(hi[:, 1] * h) + margin, 0, h).astype(int)
    return (sat[y1, x1] - sat[y0, x1] - sat[y1, x0] + sat[y0, x0]) > 0


#: The colour map's levels at which flat skin triangles may skip it (the margin below covers their
#: bilinear reach: a texel of level L spans 2**L of level 0, and the filter one more of level L).
FLAT_LEVELS = 3
FLAT_MARGIN = 2 ** (FLAT_LEVELS + 1)


def _color_detail(triangles: np.ndarray, skin: np.ndarray, st: np.ndarray, color: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(flat albedo (3,) float32 linear, (T,) bool): the colour map's most common colour, and the skin
    triangles whose (s, t) box comes within FLAT_MARGIN texels of a texel of another colour: the only
    ones that need the map (the rest show that one colour at every level up to FLAT_LEVELS)."""
    rgb = np.asarray(color)[..., :3]
    values, counts = np.unique(rgb.reshape(-1, 3), axis=0, return_counts=True)
    mode = values[counts.argmax()]
    corners = st[triangles].astype(np.float64)
    detail = skin.copy()
    detail[skin] = _boxes_touch((rgb != mode).any(axis=2), corners[skin].min(axis=1), corners[skin].max(axis=1), FLAT_MARGIN)
    return srgb_to_linear(mode.astype(np.float32) / 255.0).astype(np.float32), detail


def color_level(lod: float, levels: int) -> int:
    """The mip level GL's nearest-mipmap filter takes for level of detail ``lod`` (of ``levels``)."""
    return 0 if lod <= 0.5 else min(int(np.ceil(lod + 0.5)) - 1, levels - 1)


class SkinTextures:
    """The colour map and the wrinkle atlas (RGBA16F, linear) in a moderngl context.

    The colour map is one RGBA8 texture per mip level (GL's own mipmaps of the linear map), each
    texel the *square root* of linear light, bilinear, no mipmapping: the renderer binds the level a
    view needs (:meth:`use_color`) and the shader squares what it fetches. On llvmpipe an 8-bit
    texture filters on its fast integer path and a texture without mipmaps skips the level
    selection: together the map cost 640x480 x1.08 the frame against x1.18 for linear half floats
    at an explicit level, and sRGB8's decode per fetch x1.24. Square-root encoding keeps 8 bits
    enough in the dark (an sRGB level at most, where plain linear 8 bits band).
    """

    def __init__(self, ctx, maps: SkinMaps):
        color = linear_rgba(maps.baked.color)
        h, w = color.shape[:2]
        # Image order, row 0 first: GL's first row is t = 0, the skin_uv convention (upload as is).
        full = ctx.texture((w, h), 4, color.tobytes(), dtype="f2")
        full.build_mipmaps()
        self.color_levels = []
        try:
            for level in range(1 + int(np.log2(max(w, h)))):
                lw, lh = max(w >> level, 1), max(h >> level, 1)
                lin = np.frombuffer(full.read(level=level), np.float16).astype(np.float32).reshape(lh, lw, 4)
                enc = np.round(np.sqrt(np.clip(lin, 0.0, 1.0)) * 255.0).astype(np.uint8)
                tex = ctx.texture((lw, lh), 4, enc.tobytes())
                tex.repeat_x = tex.repeat_y = False
                tex.filter = (ctx.LINEAR, ctx.LINEAR)
                self.color_levels.append(tex)
        finally:
            full.release()
        texels = np.ascontiguousarray(maps.baked.atlas.texels, dtype=np.float16)
        ah, aw = texels.shape[:2]
        self.wrinkles = ctx.texture((aw, ah), 4, texels.tobytes(), dtype="f2")
        self.wrinkles.repeat_x = self.wrinkles.repeat_y = False
        self.wrinkles.filter = (ctx.LINEAR, ctx.LINEAR)

    def use(self, wrinkle_unit: int) -> None:
        self.wrinkles.use(wrinkle_unit)

    def use_color(self, lod: float, unit: int) -> int:
        """Bind the colour map's level for level of detail ``lod`` (``SkinMaps.color_lod``); returns the level."""
        level = color_level(lod, len(self.color_levels))
        self.color_levels[level].use(unit)
        return level

    def release(self) -> None:
        for tex in self.color_levels:
            tex.release()
        self.color_levels = []
        self.wrinkles.release()
