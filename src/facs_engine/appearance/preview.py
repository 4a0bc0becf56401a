"""CPU previews of the baked maps (pure numpy, no GL): for looking at the data, not a renderer.

* :func:`unwrap_preview` shows the colour map over the parametric plane with the wrinkles of a
  weight vector lit by a raking light (the maps as the texture sees them);
* :func:`front_preview` samples the lattice's biquadratic B-spline densely, displaces it by the
  wrinkle height, and splats it orthographically from the front with a z-buffer (skin only).
"""

from __future__ import annotations

import numpy as np

from ..subdivision import bspline_surface
from . import BakedAppearance
from .color_map import linear_to_srgb, srgb_to_linear
from .grid import sample_bilinear


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)


def unwrap_preview(baked: BakedAppearance, weights: np.ndarray, box: tuple[float, float, float, float] | None = None,
                   relief: float = 40.0) -> np.ndarray:
    """(h, w, 3) uint8: colour x (1 - darkening) x a light from the upper left on the wrinkle relief
    (the .L weights), over the parametric rectangle ``box`` = (u0, u1, v0, v1) (default: the whole
    designed half), at the wrinkle grid's resolution. ``relief`` exaggerates the slopes."""
    grid = baked.wrinkles.grid
    comp = baked.wrinkles.compose(weights)
    y0, y1, x0, x1 = grid.box(*box) if box else (0, grid.height, 0, grid.width)
    comp = comp[y0:y1, x0:x1]
    u, v = grid.uv((y0, y1, x0, x1))
    s, t = baked.domain.to_st(u, v)
    col = sample_bilinear(baked.color, np.stack([s.ravel(), t.ravel()], 1))[:, :3].reshape(u.shape + (3,)) / 255
    du, dv = grid.cell
    # slope per parametric cell -> a unit normal of the exaggerated relief (image y grows with v)
    gh_v, gh_u = np.gradient(comp[..., 3], dv, du)
    n = _unit(np.stack([-relief * gh_u, relief * gh_v, np.ones_like(gh_u)], -1))
    light = _unit(np.array([-0.4, 0.5, 0.75]))
    lam = 0.35 + 0.65 * np.clip(n @ light, 0, 1) / float(light[2])
    lin = srgb_to_linear(col) * lam[..., None] * (1 - comp[..., 2:3])
    return np.round(linear_to_srgb(lin) * 255).astype(np.uint8)


def front_preview(baked: BakedAppearance, half: np.ndarray, weights: np.ndarray, size: int = 512,
                  rows: tuple[float, float] = (4.5, 50.0), cols: float = 20.0, per_cell: int = 40,
                  row_params: np.ndarray | None = None, col_params: np.ndarray | None = None,
                  background=(0.62, 0.63, 0.65)) -> np.ndarray:
    """(size, size, 3) uint8 front view of the skin (designed half (n, m, 3) cm and its mirror) with the
    colour map and the wrinkles of ``weights`` (displaced along the normal), lit from the front-above."""
    net = np.asarray(half, dtype=np.float64)
    n, m, _ = net.shape
    rp = np.arange(n, dtype=np.float64) if row_params is None else np.asarray(row_params, dtype=np.float64)
    cp = np.arange(m, dtype=np.float64) if col_params is None else np.asarray(col_params, dtype=np.float64)
    # Prepend the mirror of column 1 so the B-spline reaches the midline.
    ext = np.concatenate([net[:, 1:2] * np.array([-1.0, 1, 1]), net], axis=1)
    cpe = np.r_[-cp[1], cp]
    vs = np.linspace(rows[0], rows[1], int((rows[1] - rows[0]) * per_cell))
    us = np.linspace(0.0, cols, int(cols * per_cell))
    P = bspline_surface(ext, vs, us, rp, cpe)  # (S, T, 3)
    img = np.empty((size, size, 3))
    img[:] = srgb_to_linear(background)
    zbuf = np.full((size, size), -np.inf)
    lo = np.array([-9.0, -12.5])
    scale = size / 21.0
    light = _unit(np.array([0.0, 0.45, 1.0]))
    for sign in (1.0, -1.0):
        Q = P * np.array([sign, 1.0, 1.0])
        comp = baked.wrinkles.compose(weights, "L" if sign > 0 else "R")
        uu, vv = np.meshgrid(us * sign, vs)
        s, t = baked.domain.to_st(uu, vv)
        st = np.stack([s.ravel(), t.ravel()], 1)
        h = sample_bilinear(comp[..., 2:4], st).reshape(uu.shape + (2,))
        dQv, dQu = np.gradient(Q, axis=(0, 1))
        normal = _unit(np.cross(dQv, dQu) * sign)  # outward on both halves
        D = Q + h[..., 1:2] * normal
        dDv, dDu = np.gradient(D, axis=(0, 1))
        nd = _unit(np.cross(dDv, dDu) * sign)
        col = sample_bilinear(baked.color, st)[:, :3].reshape(uu.shape + (3,)) / 255
        lin = srgb_to_linear(col) * (1 - h[..., 0:1])
        shade = lin * (0.3 + 0.75 * np.clip(nd @ light, 0, 1))[..., None]
        px = ((D[..., 0] - lo[0]) * scale).astype(int).ravel()
        py = (size - 1 - (D[..., 1] - lo[1]) * scale).astype(int).ravel()
        z = D[..., 2].ravel()
        ok = (px >= 0) & (px < size) & (py >= 0) & (py < size) & (nd[..., 2].ravel() > -0.2)
        order = np.argsort(z[ok], kind="stable")
        px, py, z, c = px[ok][order], py[ok][order], z[ok][order], shade.reshape(-1, 3)[ok][order]
        # Nearest wins: later (larger z) writes overwrite earlier ones.
        front = z > zbuf[py, px]
        img[py[front], px[front]] = c[front]
        np.maximum.at(zbuf, (py, px), z)
    return np.round(linear_to_srgb(img) * 255).astype(np.uint8)
