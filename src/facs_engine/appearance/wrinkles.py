"""Bake wrinkle regions into per-channel detail maps (height -> gradient + darkening), pure numpy.

A region's pattern gives a height field h(u, v) in cm (< 0 in a groove, > 0 on a bulge) times its soft
area mask, at weight 1. Both halves of the face share the map (:mod:`facs_engine.uv`); a region has
two weights, ``name.L`` and ``name.R``, and each half of the face shows the region at its side's
weight (the renderer blends them by the interpolated :func:`facs_engine.uv.skin_side`).

Each region is baked once, on its own tile (its bounding box) of a global grid over the designed
half's parametric plane, and stored as RGBA float32 texels:

* R, G: dh/ds, dh/dt, the height gradient in texture coordinates (cm per unit s, t), by central
  differences of the baked height; the shader turns a weighted sum of them into a normal with
  screen-space derivatives (no tangents needed, see wrinkle.glsl);
* B: darkening 0..1 (multiply the albedo by 1 - sum of weight x B);
* A: the height itself, cm (previews and exports; the shader does not need it).

Everything is linear in the weights, so a side's detail is sum_k w_k,side x region_k.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models.appearance import Appearance, Dimple, Fold, Lines, Pits, Radial, Strokes, WrinkleRegion
from ..uv import UVDomain
from .grid import TextureGrid
from .shapes import bounds, control_arclength, coverage, curve, gaussian, polyline_distance, smoothstep

#: Default texels per design cell of the wrinkle maps (finer than the colour map: grooves are narrow).
WRINKLE_PIXELS_PER_CELL = 24
SIDES = ("L", "R")


def channel_names(appearance: Appearance | None) -> tuple[str, ...]:
    """The W = 2R wrinkle weights, in order: ``region.L``, ``region.R`` for each region of the face file."""
    if appearance is None:
        return ()
    return tuple(f"{name}.{side}" for name in appearance.wrinkles for side in SIDES)


def groove(pattern, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(depth profile, darkening profile) of a pattern at (u, v): profile < 0 in grooves (-1 at the
    bottom), > 0 on bulges (height relative to the region's depth); darkening 0..1 in grooves."""
    if isinstance(pattern, Lines):
        a = np.radians(pattern.angle_deg)
        d = np.array([np.cos(a), np.sin(a)])
        n = np.array([-d[1], d[0]])
        du, dv = u - pattern.origin[0], v - pattern.origin[1]
        along = du * d[0] + dv * d[1]
        across = du * n[0] + dv * n[1] - pattern.bend * along**2
        s = pattern.spacing
        if pattern.count is None:
            off = across - s * np.round(across / s)
        else:
            c = pattern.count
            j = np.clip(np.round(across / s + (c - 1) / 2), 0, c - 1)
            off = across - (j - (c - 1) / 2) * s
        g = np.exp(-0.5 * (off / pattern.width) ** 2)
        return -g, g
    if isinstance(pattern, Radial):
        du, dv = u - pattern.center[0], v - pattern.center[1]
        r = np.hypot(du, dv)
        theta = np.arctan2(dv, du)
        g = np.zeros_like(u)
        for ang in np.radians(np.linspace(*pattern.angles_deg, pattern.count)):
            dist = r * np.abs(np.sin(theta - ang))
            ahead = np.cos(theta - ang) > 0
            g = np.maximum(g, np.where(ahead, np.exp(-0.5 * (dist / pattern.width) ** 2), 0.0))
        span = pattern.outer - pattern.inner
        along = smoothstep(pattern.inner, pattern.inner + 0.25 * span, r) * (1 - smoothstep(pattern.outer - 0.4 * span, pattern.outer, r))
        g = g * along
        return -g, g
    if isinstance(pattern, Fold):
        pts = np.stack([u, v], -1).reshape(-1, 2)
        w_max = max(np.atleast_1d(pattern.width))
        reach = 4 * w_max + (1.5 * w_max + 4.5 * pattern.bulge_width if pattern.bulge else 0.0)
        g, (dist, t, across, past), w, k = _stroke_groove(pattern, pts, reach)
        h = -g
        if pattern.bulge > 0:
            want = 1.0 if pattern.bulge_side == "right" else -1.0
            sd = np.where(np.isfinite(dist), across * want, -np.inf)  # > 0 on the bulge's side
            bw = pattern.bulge_width
            # the bulge runs beside the groove and rounds off past the curve's ends
            end = np.exp(-0.5 * (past / bw) ** 2)
            h = h + pattern.bulge * k * end * np.exp(-0.5 * ((sd - 1.5 * w - bw) / bw) ** 2)
        return h.reshape(u.shape), g.reshape(u.shape)
    if isinstance(pattern, Strokes):
        pts = np.stack([u, v], -1).reshape(-1, 2)
        g = np.zeros(len(pts))
        for st in pattern.strokes:
            g = np.maximum(g, _stroke_groove(st, pts, 4 * max(np.atleast_1d(st.width)))[0])
        g = g.reshape(u.shape)
        return -g, g
    if isinstance(pattern, Dimple):
        g = gaussian(u, v, pattern.center, pattern.sigma, pattern.angle_deg)
        return (-g, g) if pattern.kind == "dimple" else (g, np.zeros_like(g))
    if isinstance(pattern, Pits):
        return _pits(pattern, u, v)
    raise TypeError(type(pattern).__name__)


def _stroke_groove(stroke, pts: np.ndarray, reach: float):
    """(N,) groove profile 0..1 of one stroke (a fold's curve, or a line of ``strokes``) at (N, 2)
    points within ``reach`` cells, with ``polyline_distance``'s (distance, t, across, past) and the
    (N,) width and strength profiles at the nearest curve point."""
    line = curve(stroke.points, closed=False, smooth=stroke.smooth)
    near = polyline_distance(pts, line, reach)
    knots = control_arclength(stroke.points, line, stroke.smooth)
    w = _profile(stroke.width, knots, near[1])
    k = _profile(stroke.strength, knots, near[1])
    return np.exp(-0.5 * (near[0] / w) ** 2) * k, near, w, k


def _profile(values, knots, t):
    v = np.atleast_1d(np.asarray(values, dtype=np.float64))
    return np.full_like(t, v[0]) if len(v) == 1 else np.interp(t, knots, v)


def _pits(p: Pits, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pits on a jittered grid anchored at (0, 0): each grid cell's jitter comes from its own
    integer coordinates and the seed, so the pattern does not depend on the tile or resolution."""
    s = p.spacing
    v = v / p.aspect  # pits and grid stretched by aspect along v
    gi, gj = np.floor(u / s).astype(np.int64), np.floor(v / s).astype(np.int64)
    g = np.zeros_like(u)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            ci, cj = gi + di, gj + dj
            jx, jy = _hash2(ci, cj, p.seed)
            cu = (ci + 0.5 + p.jitter * (2 * jx - 1)) * s
            cv = (cj + 0.5 + p.jitter * (2 * jy - 1)) * s
            g = np.maximum(g, np.exp(-0.5 * (((u - cu) ** 2 + (v - cv) ** 2) / p.size**2)))
    return -g, g


def _hash2(i: np.ndarray, j: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Two deterministic uniforms in [0, 1) per integer cell (a small integer hash)."""
    h = (i * 73856093) ^ (j * 19349663) ^ (seed * 83492791 + 0x5BD1E995)
    h = (h ^ (h >> 13)) * 0x2C1B3C6D & 0xFFFFFFFF
    h = (h ^ (h >> 12)) * 0x297A2D39 & 0xFFFFFFFF
    a = (h & 0xFFFF) / 65536.0
    b = ((h >> 16) & 0xFFFF) / 65536.0
    return a, b


def region_bounds(region: WrinkleRegion) -> tuple[float, float, float, float]:
    """(u0, u1, v0, v1) outside which a region's field is 0."""
    if region.area is not None:
        u0, u1, v0, v1 = bounds(region.area)
    else:
        p = region.pattern
        if isinstance(p, Radial):
            c, r = p.center, p.outer
            u0, u1, v0, v1 = c[0] - r, c[0] + r, c[1] - r, c[1] + r
        elif isinstance(p, Fold):
            pts = curve(p.points, closed=False, smooth=p.smooth)
            w = max(np.atleast_1d(p.width))
            pad = 3.5 * w + (1.5 * w + 4.5 * p.bulge_width if p.bulge else 0.0)
            (u0, v0), (u1, v1) = pts.min(0) - pad, pts.max(0) + pad
        elif isinstance(p, Strokes):
            lines = [curve(st.points, closed=False, smooth=st.smooth) for st in p.strokes]
            pad = 3.5 * max(max(np.atleast_1d(st.width)) for st in p.strokes)
            allp = np.vstack(lines)
            (u0, v0), (u1, v1) = allp.min(0) - pad, allp.max(0) + pad
        else:  # a dimple or bulge (lines and pits require an area)
            r = 3.5 * max(p.sigma)
            u0, u1, v0, v1 = p.center[0] - r, p.center[0] + r, p.center[1] - r, p.center[1] + r
    return float(u0), float(u1), float(v0), float(v1)


def region_field(region: WrinkleRegion, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(height cm, darkening 0..1) of a region at weight 1 at design (u, v) of the designed half."""
    h, g = groove(region.pattern, u, v)
    if region.area is not None:
        m = coverage(region.area, u, v)
        h, g = h * m, g * m
    return h * region.depth, np.clip(g * region.darken, 0.0, 1.0)


@dataclass(frozen=True)
class WrinkleTile:
    """One region's baked map: ``texels`` (h, w, 4) float32 = (dh/ds, dh/dt, darkening, height cm)
    on texel box ``box`` = (y0, y1, x0, x1) of the global wrinkle grid (image order, end exclusive)."""

    name: str
    box: tuple[int, int, int, int]
    texels: np.ndarray


@dataclass(frozen=True)
class WrinkleMaps:
    """All regions of a face: ``tiles`` in the face file's order, on ``grid``. Channel ``2k`` of a
    weight vector is region k's .L weight, ``2k + 1`` its .R weight (:func:`channel_names`)."""

    grid: TextureGrid
    tiles: tuple[WrinkleTile, ...]

    @property
    def regions(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.tiles)

    @property
    def channels(self) -> tuple[str, ...]:
        return tuple(f"{t.name}.{side}" for t in self.tiles for side in SIDES)

    def compose(self, weights: np.ndarray, side: str = "L") -> np.ndarray:
        """(H, W, 4) float32 full-grid map that one side of the face shows for a (2R,) weight vector:
        the sum of the regions weighted by that side's weights (the CPU reference of the shader's
        sum; for previews, tests and exporters that bake a pose)."""
        w = np.asarray(weights, dtype=np.float32)
        if w.shape != (2 * len(self.tiles),):
            raise ValueError(f"need {2 * len(self.tiles)} weights (.L, .R per region), got shape {w.shape}")
        w = w[SIDES.index(side) :: 2]
        out = np.zeros((self.grid.height, self.grid.width, 4), dtype=np.float32)
        for wk, tile in zip(w, self.tiles):
            if wk:
                y0, y1, x0, x1 = tile.box
                out[y0:y1, x0:x1] += wk * tile.texels
        out[..., 2] = np.clip(out[..., 2], 0.0, 1.0)
        return out


def bake_wrinkles(
    appearance: Appearance | None, domain: UVDomain, pixels_per_cell: float = WRINKLE_PIXELS_PER_CELL
) -> WrinkleMaps:
    """Bake every wrinkle region of a face (once per face; a frame only weights them)."""
    grid = TextureGrid(domain, pixels_per_cell)
    tiles = []
    ds, dt = 1.0 / grid.width, 1.0 / grid.height
    for name, region in (appearance.wrinkles.items() if appearance is not None else ()):
        y0, y1, x0, x1 = grid.box(*region_bounds(region))
        u, v = grid.uv((y0, y1, x0, x1))
        h, dark = region_field(region, u, v)
        if h.size == 0 or min(h.shape) < 2:
            tiles.append(WrinkleTile(name, (y0, y0, x0, x0), np.zeros((0, 0, 4), np.float32)))
            continue
        texels = np.empty(h.shape + (4,), dtype=np.float32)
        g_row, g_col = np.gradient(h)  # per texel; s grows with columns, t with rows (image order)
        texels[..., 0] = g_col / ds
        texels[..., 1] = g_row / dt
        texels[..., 2] = dark
        texels[..., 3] = h
        tiles.append(WrinkleTile(name, (y0, y1, x0, x1), texels))
    return WrinkleMaps(grid, tuple(tiles))
