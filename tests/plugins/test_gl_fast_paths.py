"""The renderer's fast paths give the image of the plain ones: the skin tangents' fit, the wrinkle draw
groups, the colour map's flat triangles, and the two-pass FXAA."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.intensity import parse_au_list
from facs_engine_plugins.gl.scene import SceneRenderer
from facs_engine_plugins.gl.skin_maps import FLAT_MARGIN, SkinMaps
from facs_engine_plugins.gl.skin_tangents import SkinTangents


def test_skin_tangents_recover_an_affine_map_across_the_midline():
    # a planar grid, mirrored: s = |x| / 4 with the side's sign, t = y / 3; P = A (sigma, t) + b
    xs, ys = np.meshgrid(np.arange(-4, 5), np.arange(0, 4))
    x, y = xs.ravel().astype(float), ys.ravel().astype(float)
    side = np.sign(x)
    st = np.c_[np.abs(x) / 4, y / 3]
    A = np.array([[2.0, 0.5], [0.3, 1.5], [0.1, -0.4]])  # columns: dP/dsigma, dP/dt
    P = (A @ np.c_[side * st[:, 0], st[:, 1]].T).T + [1.0, 2.0, 3.0]
    n = xs.shape[1]
    quads = [(r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c) for r in range(ys.shape[0] - 1) for c in range(n - 1)]
    tris = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])
    tan = SkinTangents(tris, st.astype(np.float32), side.astype(np.float32))(P.astype(np.float32))
    assert np.allclose(tan[:, :3], A[:, 0], atol=1e-4) and np.allclose(tan[:, 3:], A[:, 1], atol=1e-4)
    sub = SkinTangents(tris, st.astype(np.float32), side.astype(np.float32)).subset(np.array([0, 13]))
    out = sub(P.astype(np.float32))
    assert np.allclose(out[[0, 13]], tan[[0, 13]]) and not out[1].any()


@pytest.fixture(scope="module")
def maps(rig):
    return SkinMaps.from_rig(rig)


def test_wrinkle_groups_hold_each_changeable_triangle_once_with_its_regions(rig, maps):
    every = np.ones((len(maps.baked.atlas.regions), 2), np.float32)
    active = maps.active(every)
    among = np.arange(len(rig.mesh.triangles), dtype=np.int32)
    tris, groups = maps.groups(active, among)
    assert np.array_equal(np.sort(tris), maps.triangles(active))
    members = [set(maps.region_triangles[k].tolist()) for k in active.regions]
    for first, count, slots in groups:
        for t in tris[first : first + count]:
            assert [j for j, m in enumerate(members) if t in m] == list(slots)


def test_flat_triangles_see_only_the_flat_colour(rig, maps):
    rgb = maps.baked.color[..., :3]
    h, w = rgb.shape[:2]
    skin = np.zeros(len(rig.mesh.triangles), bool)
    for part in rig.mesh.parts:
        if part.group == "skin":
            skin[part.triangles[0] : part.triangles[1]] = True
    flat = np.flatnonzero(skin & ~maps.color_detail)
    assert len(flat) > 0.5 * skin.sum()  # most of the default face's skin
    st = maps.attributes[:, :2][rig.mesh.triangles[flat]]
    lo, hi = st.min(axis=1), st.max(axis=1)
    values, counts = np.unique(rgb.reshape(-1, 3), axis=0, return_counts=True)
    mode = values[counts.argmax()]
    for (s0, t0), (s1, t1) in zip(lo[::7], hi[::7]):
        x0, x1 = max(int(s0 * w) - FLAT_MARGIN, 0), min(int(np.ceil(s1 * w)) + FLAT_MARGIN, w)
        y0, y1 = max(int(t0 * h) - FLAT_MARGIN, 0), min(int(np.ceil(t1 * h)) + FLAT_MARGIN, h)
        block = rgb[y0:y1, x0:x1].reshape(-1, 3)
        assert (block == mode).all()


@pytest.mark.gl
def test_two_pass_fxaa_is_the_one_pass_image(rig, maps):
    intensities = parse_au_list("AU6E+AU12E+AU25C")
    verts = rig.pose(intensities).vertices
    r = SceneRenderer(rig.mesh, width=320, height=240, creases=rig.face.lattice.creases, maps=maps)
    try:
        assert r.vao_edges is not None
        two = r.image(verts, "front", intensities=intensities)
        edges, r.vao_edges = r.vao_edges, None  # the filter alone, on every pixel of the face's rectangle
        one = r.image(verts, "front", intensities=intensities)
        edges.release()
    finally:
        r.release()
    assert np.array_equal(one, two)
