"""The appearance maps in the renderer: wrinkles change their region's pixels and nowhere else, the
colour map changes only skin pixels, and the lighting presets (lab flat, default symmetric)."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.errors import FacsError
from facs_engine.intensity import parse_au_list
from facs_engine_plugins.gl.scene import SceneRenderer
from facs_engine_plugins.gl.settings import RenderSettings
from facs_engine_plugins.gl.skin_maps import SkinMaps

pytestmark = pytest.mark.gl

SIZE = 320


@pytest.fixture(scope="module")
def maps(rig):
    m = SkinMaps.from_rig(rig)
    assert m is not None, "the default face has an appearance section"
    return m


@pytest.fixture(scope="module")
def mapped(rig, maps):
    # MSAA, not the default FXAA: a post-process filter would spread any change along the edges it
    # smooths, and these tests locate the changes to the pixel
    r = SceneRenderer(rig.mesh, width=SIZE, height=SIZE, creases=rig.face.lattice.creases, maps=maps, aa="msaa")
    yield r
    r.release()


def _footprint(rig, maps, renderer, vertices, regions: list[str], pad: int = 2) -> np.ndarray:
    """(H, W) bool: the bounding boxes of the projected skin triangles that touch a region's tile."""
    atlas = maps.baked.atlas
    st = maps.attributes[:, :2]
    tri = rig.mesh.triangles
    touch = np.zeros(len(tri), dtype=bool)
    for name in regions:
        s0, t0, s1, t1 = atlas.skin_rect[atlas.regions.index(name)]
        inside = (st[:, 0] >= s0) & (st[:, 0] <= s1) & (st[:, 1] >= t0) & (st[:, 1] <= t1)
        # a triangle whose corners straddle the tile also shows part of it
        lo, hi = st[tri].min(axis=1), st[tri].max(axis=1)
        touch |= inside[tri].any(axis=1) | ((lo[:, 0] <= s1) & (hi[:, 0] >= s0) & (lo[:, 1] <= t1) & (hi[:, 1] >= t0))
    skin = np.zeros(len(tri), dtype=bool)
    for part in rig.mesh.parts:
        if part.group == "skin":
            skin[part.triangles[0] : part.triangles[1]] = True
    touch &= skin
    xy = renderer.camera("front").project(vertices, SIZE, SIZE)
    mask = np.zeros((SIZE, SIZE), dtype=bool)
    for t in tri[touch]:
        p = xy[t]
        x0, y0 = np.floor(p.min(axis=0)).astype(int) - pad
        x1, y1 = np.ceil(p.max(axis=0)).astype(int) + pad
        mask[max(y0, 0) : max(y1, 0), max(x0, 0) : max(x1, 0)] = True
    return mask


def _diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a.astype(int) - b.astype(int)).max(axis=2) > 0


@pytest.mark.parametrize("au", [1, 4, 6, 9, 12, 17])
def test_a_wrinkle_changes_pixels_in_its_region_and_nowhere_else(rig, maps, mapped, au):
    regions = sorted(rig.action_units[au].wrinkles)
    assert regions, f"AU{au} names wrinkles"
    intensities = parse_au_list(f"AU{au}E")
    verts = rig.pose(intensities).vertices
    without = mapped.image(verts, "front", intensities={})
    with_ = mapped.image(verts, "front", intensities=intensities)
    changed = _diff(without, with_)
    assert changed.sum() > 40, (au, changed.sum())  # the wrinkle is visible
    outside = changed & ~_footprint(rig, maps, mapped, verts, regions)
    assert not outside.any(), (au, np.argwhere(outside)[:10])


def test_zero_wrinkle_weights_render_exactly_as_without_the_feature(rig, mapped):
    verts = rig.pose(parse_au_list("AU4E")).vertices
    mapped.set_vertices(verts)
    mapped.set_intensities({})
    base = (mapped.render("front"), mapped.read())[1]
    mapped.set_wrinkle_weights(np.zeros((len(mapped.maps.baked.atlas.regions), 2)))
    assert np.array_equal(base, mapped.image(camera="front"))
    # AUs that name no wrinkle (AU26) leave the weights at zero
    assert np.array_equal(base, mapped.image(camera="front", intensities={"AU26": 1.0}))


def test_one_sided_au_wrinkles_one_side(rig, mapped):
    intensities = parse_au_list("L6E")
    verts = rig.pose(intensities).vertices
    changed = _diff(mapped.image(verts, "front", intensities={}), mapped.image(verts, "front", intensities=intensities))
    cols = np.flatnonzero(changed.any(axis=0))
    # the subject's left is the image's right in the front view; the midline takes half
    assert cols.size and cols.min() >= SIZE // 2 - 2, cols.min()


def test_colour_map_changes_only_skin_pixels(rig, maps, mapped):
    verts = rig.pose(parse_au_list("AU25E+AU26E")).vertices  # teeth visible
    on = mapped.image(verts, "front", intensities={})
    plain = SceneRenderer(rig.mesh, width=SIZE, height=SIZE, creases=rig.face.lattice.creases, appearance=False, maps=maps, aa="msaa")
    try:
        assert plain.maps is None
        off = plain.image(verts, "front")
        # the skin drawn black (no albedo, no highlight) marks the pixels that are not skin
        plain.ranges = [r if r.material not in ("skin", "lips") else r.__class__(r.material, (0.0, 0.0, 0.0), 0.0, r.shininess, r.first, r.count) for r in plain.ranges]
        marker = plain.image(verts, "front")
    finally:
        plain.release()
    changed = _diff(on, off)
    assert changed.mean() > 0.05  # the map shows (lips, brows, tints)
    not_skin = marker.max(axis=2) > 30
    # one pixel in from every skin edge (MSAA mixes the two there)
    from scipy.ndimage import binary_erosion

    # (a skin sample inside a pixel's MSAA footprint may still move it by a level or two)
    clearly = np.abs(on.astype(int) - off.astype(int)).max(axis=2) > 2
    assert not (clearly & binary_erosion(not_skin, iterations=1)).any()


def _forehead(img: np.ndarray, bg) -> np.ndarray:
    ref = np.round(np.asarray(bg) * 255).astype(int)
    fg = np.abs(img.astype(int) - ref).max(axis=2) > 6
    rows, cols = np.flatnonzero(fg.any(axis=1)), np.flatnonzero(fg.any(axis=0))
    h, w = rows[-1] - rows[0], cols[-1] - cols[0]
    cx = (cols[0] + cols[-1]) // 2
    return img[rows[0] + int(0.10 * h) : rows[0] + int(0.30 * h), cx - int(0.3 * w) : cx + int(0.3 * w)].astype(float).mean(axis=2)


def test_lab_lighting_is_flat_on_the_forehead(rig, maps):
    spreads = {}
    for name in ("lab", "default", "studio"):
        r = SceneRenderer(rig.mesh, width=SIZE, height=SIZE, creases=rig.face.lattice.creases, maps=maps, lighting=name)
        try:
            patch = _forehead(r.image(rig.rest, "front", intensities={}), r.background)
            spreads[name] = patch.std() / patch.mean()  # relative: the presets differ in brightness
            if name == "lab":
                assert r.background == pytest.approx((0.5, 0.5, 0.5))
        finally:
            r.release()
    assert spreads["lab"] < 0.025, spreads  # measured 0.021 (default 0.031, studio 0.042)
    assert spreads["lab"] < 0.75 * spreads["default"] and spreads["lab"] < 0.6 * spreads["studio"], spreads


def test_default_lighting_keeps_the_neutral_face_symmetric(rig, mapped):
    a = mapped.image(rig.rest, "front", intensities={}).astype(int)
    assert (np.abs(a - a[:, ::-1]).max(axis=2) > 32).mean() < 0.001


def test_lighting_setting_takes_a_preset_or_a_file(tmp_path):
    assert RenderSettings(lighting="lab").lighting_preset.occlusion == 0.0
    p = tmp_path / "dim.yaml"
    p.write_text("schema_version: 1\nlighting: dim\nkey: {direction: [0, 0, 1], intensity: 0.3}\nsky: [0.1, 0.1, 0.1]\nground: [0.1, 0.1, 0.1]\n")
    assert RenderSettings(lighting=str(p)).lighting_preset.key.intensity == 0.3
    with pytest.raises(ValueError, match="unknown lighting 'labb'.*lab"):
        RenderSettings(lighting="labb")
    with pytest.raises(FacsError, match="render settings: lighting: .*unknown lighting 'nowhere.yaml'"):
        SceneRenderer(None, lighting="nowhere.yaml")  # type: ignore[arg-type]  (refused before any GL)
