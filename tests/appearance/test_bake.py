"""Baking colour and wrinkle maps: deterministic, local, and following subdivision."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.appearance import bake_appearance, bake_color_map, bake_wrinkles, channel_names, pack_atlas
from facs_engine.appearance.grid import TextureGrid, sample_bilinear
from facs_engine.appearance.wrinkles import region_bounds
from facs_engine.face_mesh import build_face_mesh
from facs_engine.models.face import FaceRig
from facs_engine.subdivision import refine_face
from facs_engine.uv import skin_param_uv, skin_uv, uv_domain

from appearance_data import app_face, app_mesh, appearance_face_dict  # noqa: F401 (fixtures)


def test_baking_is_deterministic(app_face, app_mesh):
    a = bake_appearance(app_face, app_mesh, 8, 12)
    b = bake_appearance(app_face, app_mesh, 8, 12)
    assert np.array_equal(a.color, b.color)
    assert np.array_equal(a.atlas.texels, b.atlas.texels)
    assert a.atlas.regions == b.atlas.regions == tuple(app_face.appearance.wrinkles)


def test_colour_map_paints_its_layers_and_leaves_the_base(app_face, app_mesh):
    domain = uv_domain(app_mesh)
    img = bake_color_map(app_face.appearance, domain, 8)
    grid = TextureGrid(domain, 8)
    assert img.shape == (grid.height, grid.width, 4) and img.dtype == np.uint8
    u, v = grid.uv()
    base = np.round(np.array(app_face.appearance.base_color) * 255)
    far = (u > 4.5) | (v < 0.5)
    assert np.abs(img[far][:, :3].astype(int) - base).max() <= 1
    # Inside the lips the colour is the lips' (the outline is closed through its mirror: no edge at u = 0).
    for uu in (0.0, 0.8):
        s, t = domain.to_st(np.array([uu]), np.array([5.3]))
        rgb = sample_bilinear(img, np.stack([s, t], 1))[0, :3]
        assert np.abs(rgb - np.array([0.7, 0.3, 0.3]) * 255).max() < 6, (uu, rgb)


def test_fade_tapers_the_lip_corners(app_face, app_mesh):
    domain = uv_domain(app_mesh)
    img = bake_color_map(app_face.appearance, domain, 16).astype(float)
    s, t = domain.to_st(np.array([0.5, 1.9]), np.array([5.3, 5.3]))
    centre, corner = sample_bilinear(img, np.stack([s, t], 1))[:, :3]
    base = np.array(app_face.appearance.base_color) * 255
    assert np.abs(corner - base).sum() < 0.8 * np.abs(centre - base).sum()


def test_each_wrinkle_region_changes_its_region_and_nowhere_else(app_face, app_mesh):
    maps = bake_wrinkles(app_face.appearance, uv_domain(app_mesh), 16)
    grid = maps.grid
    u, v = grid.uv()
    R = len(maps.tiles)
    assert maps.regions == tuple(app_face.appearance.wrinkles) and maps.channels == channel_names(app_face.appearance)
    for k, name in enumerate(maps.regions):
        w = np.zeros(2 * R)
        w[2 * k] = 1.0  # the left side's weight only
        comp = maps.compose(w, "L")
        changed = np.abs(comp).max(axis=-1) > 0
        u0, u1, v0, v1 = region_bounds(app_face.appearance.wrinkles[name])
        du, dv = grid.cell
        inside = (u >= u0 - du) & (u <= u1 + du) & (v >= v0 - dv) & (v <= v1 + dv)
        assert changed.sum() > 20, name
        assert not (changed & ~inside).any(), name
        assert np.abs(comp[..., 3]).max() > 1e-3, name
        # the right side of the face does not show a left-only weight
        assert not maps.compose(w, "R").any(), name
    # weights add: two regions at once are the sum of each
    w1, w2 = np.zeros(2 * R), np.zeros(2 * R)
    w1[0], w2[4] = 0.5, 1.0
    assert np.allclose(maps.compose(w1 + w2)[..., 3], maps.compose(w1)[..., 3] + maps.compose(w2)[..., 3])


def test_gradient_channels_are_the_height_s_derivatives(app_face, app_mesh):
    maps = bake_wrinkles(app_face.appearance, uv_domain(app_mesh), 32)
    tile = maps.tiles[maps.regions.index("dimple")]
    h = tile.texels[..., 3].astype(np.float64)
    ds, dt = 1 / maps.grid.width, 1 / maps.grid.height
    y, x = np.unravel_index(np.argmin(h), h.shape)
    # beside the pit's bottom, heights rise toward +s by about dh/ds x ds per texel
    x1 = x + 3
    predicted = h[y, x1] + tile.texels[y, x1, 0] * ds
    assert abs(h[y, x1 + 1] - predicted) < 0.25 * abs(h[y, x1 + 1] - h[y, x1]) + 1e-7
    y1 = y + 3  # one row down the image is one texel of t further (image convention)
    assert abs(h[y1 + 1, x] - (h[y1, x] + tile.texels[y1, x, 1] * dt)) < 0.25 * abs(h[y1 + 1, x] - h[y1, x]) + 1e-7


def test_atlas_holds_every_tile_at_its_rects(app_face, app_mesh):
    maps = bake_wrinkles(app_face.appearance, uv_domain(app_mesh), 12)
    atlas = pack_atlas(maps, width=256)
    H, W = atlas.texels.shape[:2]
    for k, tile in enumerate(maps.tiles):
        if tile.texels.size == 0:
            assert not atlas.skin_rect[k].any()
            continue
        a0, b0, a1, b1 = atlas.atlas_rect[k]
        x0, x1 = int(round(a0 * W)), int(round(a1 * W))
        y0, y1 = int(round(b0 * H)), int(round(b1 * H))
        assert np.array_equal(atlas.texels[y0:y1, x0:x1], tile.texels)
        s0, t0, s1, t1 = atlas.skin_rect[k]
        assert 0 <= s0 < s1 <= 1 and 0 <= t0 < t1 <= 1


def test_colour_maps_follow_subdivision():
    face = FaceRig.model_validate(appearance_face_dict())
    fine = refine_face(face, [{"rows": [1, 6], "cols": [0, 5], "levels": 2}])
    coarse_mesh, fine_mesh = build_face_mesh(face), build_face_mesh(fine)
    assert fine.lattice.shape != face.lattice.shape
    # Same parametric plane, so the same texture, texel for texel.
    assert uv_domain(coarse_mesh) == uv_domain(fine_mesh)
    a = bake_appearance(face, coarse_mesh, 8, 8)
    b = bake_appearance(fine, fine_mesh, 8, 8)
    assert np.array_equal(a.color, b.color) and np.array_equal(a.atlas.texels, b.atlas.texels)
    # A point that survives refinement keeps its (u, v), so it samples the same colour.
    cu, fu = skin_param_uv(coarse_mesh), skin_param_uv(fine_mesh)
    for (r, c) in [(1, 0), (6, 5), (7, 6), (0, 5), (7, 0)]:
        i = coarse_mesh.skin.index(r, c)
        fi = fine_mesh.skin.index(int(np.flatnonzero(fine_mesh.row_params == r)[0]), int(np.flatnonzero(fine_mesh.col_params == c)[0]))
        assert np.array_equal(cu[i], fu[fi])
        assert np.array_equal(sample_bilinear(a.color, skin_uv(coarse_mesh)[[i]]), sample_bilinear(b.color, skin_uv(fine_mesh)[[fi]]))
    # New points lie between their parents' coordinates.
    assert np.all(np.diff(fine_mesh.row_params) > 0) and np.all(np.diff(fine_mesh.col_params) > 0)
    # Refining the refined face again composes the coordinates (still the design lattice's): rows
    # outside the new step keep theirs, the ends stay the design lattice's ends.
    finer = refine_face(fine, [{"rows": [3, 8]}])
    kept = [p for k, p in enumerate(fine.lattice.row_params) if k < 3 or k > 8]
    assert set(kept) <= set(finer.lattice.row_params)
    assert finer.lattice.row_params[-1] == face.lattice.shape[0] - 1
    assert uv_domain(build_face_mesh(finer)) == uv_domain(coarse_mesh)


def test_strokes_groove_along_each_stroke_and_taper_to_their_tips(app_face):
    from facs_engine.appearance.wrinkles import region_field

    region = app_face.appearance.wrinkles["strokes"]
    h = lambda u, v: region_field(region, np.array([u], float), np.array([v], float))[0][0]  # noqa: E731
    assert h(4.0, 2.0) == pytest.approx(-region.depth, rel=1e-3)  # the first stroke's strong start, full depth
    assert h(4.6, 1.8) == pytest.approx(-0.6 * region.depth, rel=2e-2)  # its strength profile
    assert abs(h(5.2, 1.9)) < 1e-3 * region.depth  # a strength-0 tip fades out
    assert h(4.4, 2.55) == pytest.approx(-0.4 * region.depth, rel=2e-2)  # the second stroke, half-way to its tip
    assert abs(h(4.6, 2.2)) < 1e-3 * region.depth  # between the strokes the skin is smooth
    assert abs(h(4.0, 2.0 + 3 * 0.05)) < 0.02 * region.depth  # 3 half-widths off a stroke: nearly flat
