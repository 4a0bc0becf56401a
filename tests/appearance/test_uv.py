"""Skin texture coordinates: the lattice's (u, v), mirrored, with the back-midline seam split."""

from __future__ import annotations

import numpy as np
from appearance_data import app_mesh, app_face  # noqa: F401 (fixtures)

from facs_engine.uv import skin_param_uv, skin_uv, uv_domain, uv_layout


def test_skin_uv_is_the_signed_design_column_and_row(app_mesh):
    topo = app_mesh.skin
    uv = skin_param_uv(app_mesh)
    st = skin_uv(app_mesh)
    assert st.shape == (topo.n_vertices, 2) and st.dtype == np.float32
    assert st.min() >= 0.0 and st.max() <= 1.0
    i, j = topo.index(3, 2, "L"), topo.index(3, 2, "R")
    assert tuple(uv[i]) == (2.0, 3.0) and tuple(uv[j]) == (-2.0, 3.0)
    assert np.isclose(st[i, 0] + st[j, 0], 1.0) and st[i, 1] == st[j, 1]
    assert st[topo.index(4, 0), 0] == 0.5  # the front midline is the texture's centre column
    assert tuple(uv[topo.crown]) == (0.0, -1.0) and st[topo.crown, 1] == 1.0
    assert st[topo.index(topo.n_rows - 1, 0), 1] == 0.0
    d = uv_domain(app_mesh)
    assert (d.u_max, d.v_max) == (topo.n_cols - 1, topo.n_rows - 1)


def test_layout_splits_the_back_seam(app_mesh):
    plain = skin_uv(app_mesh)[app_mesh.triangles[: len(app_mesh.skin.triangles)]]
    assert (np.ptp(plain[..., 0], axis=1) > 0.5).any()  # without the split some triangles span the texture
    lay = uv_layout(app_mesh)
    spans = np.ptp(lay.uv[lay.triangles][..., 0], axis=1)
    # (the crown fan spans from the pole, u = 0, to its ring: at most half the width, over plain skin)
    body = ~(lay.vertex[lay.triangles] == app_mesh.skin.crown).any(axis=1)
    assert spans[body].max() < 0.2 and spans.max() <= 0.5
    # Each uv row belongs to a skin vertex, and the triangles index the same vertices as the mesh's.
    assert np.array_equal(lay.vertex[lay.triangles], app_mesh.triangles[: len(lay.triangles)])
    back = app_mesh.skin.col[lay.vertex[app_mesh.skin.n_vertices :]]
    assert (back == app_mesh.skin.n_cols - 1).all() and len(back) == app_mesh.skin.n_rows
