"""Skin texture coordinates as the appearance maps use them: design coordinates, shared halves, sides."""

from __future__ import annotations

import numpy as np
from appearance_data import app_face, app_mesh, appearance_face_dict  # noqa: F401 (fixtures)

from facs_engine.face_mesh import build_face_mesh
from facs_engine.models.face import FaceRig
from facs_engine.subdivision import refine
from facs_engine.uv import skin_param_uv, skin_side, skin_uv, uv_domain


def test_both_halves_share_the_map_and_sides_tell_them_apart(app_mesh):
    topo = app_mesh.skin
    st, side, uv = skin_uv(app_mesh), skin_side(app_mesh), skin_param_uv(app_mesh)
    i, j = topo.index(3, 2, "L"), topo.index(3, 2, "R")
    assert st[i].tolist() == st[j].tolist() and side[i] == 1.0 and side[j] == -1.0
    assert side[topo.index(3, 0)] == 0.0 and side[topo.crown] == 0.0
    assert tuple(uv[i]) == (2.0, 3.0) and tuple(uv[j]) == (-2.0, 3.0)
    d = uv_domain(app_mesh)
    assert (d.u_max, d.v_max) == (topo.n_cols - 1, topo.n_rows - 1)
    s, t = d.to_st(uv[:, 0], uv[:, 1])
    body = topo.row >= 0
    assert np.allclose(s[body], st[body, 0]) and np.allclose(t[body], st[body, 1])


def test_a_refined_mesh_keeps_design_coordinates():
    face = FaceRig.model_validate(appearance_face_dict())
    r = refine(face, [{"rows": [1, 6], "cols": [0, 5], "levels": 1}])
    mesh = build_face_mesh(r.face)
    assert np.array_equal(mesh.row_params, r.row_params) and np.array_equal(mesh.col_params, r.col_params)
    st = skin_uv(mesh)
    # the refined mesh's vertex at design (row 6, col 5) has the coarse vertex's texture coordinate
    coarse = build_face_mesh(face)
    fi = mesh.skin.index(int(np.flatnonzero(r.row_params == 6)[0]), int(np.flatnonzero(r.col_params == 5)[0]))
    assert st[fi].tolist() == skin_uv(coarse)[coarse.skin.index(6, 5)].tolist()
    # explicit params still win (and the refined mesh's own indices give other coordinates)
    assert not np.array_equal(skin_uv(mesh.skin), st)
    assert np.array_equal(skin_uv(mesh.skin, r.row_params, r.col_params), st)
